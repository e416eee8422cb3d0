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
from .simulator import OpenLoopResult, SimulationResult, Simulator


def montecarlo(cfg, n, duration_s, *, seed=0, client=None, batch_size=None, workers=2, reference=None):
    """Monte-Carlo robustness over random true plants on dask.distributed: :func:`loadersim.harness.montecarlo`
    (imported here on first use, so that ``import loadersim`` does not load the harness)."""
    from .harness.montecarlo import montecarlo as _mc

    return _mc(
        cfg, n, duration_s, seed=seed, client=client, batch_size=batch_size, workers=workers, reference=reference
    )


__all__ = [
    "Config",
    "ConfigFileError",
    "Mechanism",
    "MechanismParams",
    "OpenLoopResult",
    "Plan",
    "PlanSettings",
    "Pose",
    "Reference",
    "SimulationResult",
    "Simulator",
    "StudyResult",
    "__version__",
    "montecarlo",
    "plan",
    "ride",
    "study",
]
