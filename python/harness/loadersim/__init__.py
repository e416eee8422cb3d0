"""loadersim: motion planning and servo control of a 2-DOF wheel-loader driving simulator.

The compiled core (``loadersim._core``) does the numerics; this package gives it a Python face that mirrors
the C++ API (``cpp/kinematics``). Start with :class:`Mechanism`.
"""

from ._core import MechanismParams, __version__
from .config import ConfigFileError
from .mechanism import Mechanism, Pose
from .settings import Config
from .simulator import SimulationResult, Simulator

__all__ = [
    "Config",
    "ConfigFileError",
    "Mechanism",
    "MechanismParams",
    "Pose",
    "SimulationResult",
    "Simulator",
    "__version__",
]
