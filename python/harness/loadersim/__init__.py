"""loadersim: motion planning and servo control of a 2-DOF wheel-loader driving simulator.

The compiled core (``loadersim._core``) does the numerics; this package gives it a Python face that mirrors
the C++ API (``cpp/kinematics``). Start with :class:`Mechanism`; the main job is ``loadersim.ride`` →
:func:`plan` → :class:`Simulator` (docs/planning.md).
"""

from . import ride
from ._core import MechanismParams, __version__
from .config import ConfigFileError
from .mechanism import Mechanism, Pose
from .planner import Plan, Reference, StudyResult, plan, study
from .settings import Config, PlanSettings
from .simulator import SimulationResult, Simulator

__all__ = [
    "Config",
    "ConfigFileError",
    "Mechanism",
    "MechanismParams",
    "Plan",
    "PlanSettings",
    "Pose",
    "Reference",
    "SimulationResult",
    "Simulator",
    "StudyResult",
    "__version__",
    "plan",
    "ride",
    "study",
]
