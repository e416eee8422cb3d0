"""Tuning harness: the closed-loop frequency response measured on the nonlinear C++ simulation (frequency,
grid: over poses × the truth grid, the plant varied and the controller's model as described); the python-control
model of the PID from the C++ equations (pid_model); the linear closed loop at an operating point, assembled from
the C++ linearisations of the plant and of the controller (linear; fastloop, the same as numpy matrices); its
robustness figures (margins); the model-based gain search over the grid (tuning); and the Monte-Carlo sweep of
random true plants on dask.distributed (montecarlo).
"""

from .frequency import first_crossing_hz, measure_frequency_response
from .grid import BandwidthPoint, bandwidth_summary, measure_grid, operating_poses, truth_grid, write_bandwidth_report
from .linear import linear_model, linear_plant, linearize_controller, linearize_plant, reference_response
from .margins import LoopMetrics, loop_metrics, write_margins_report
from .montecarlo import DISTRIBUTIONS, MonteCarloResult, draw_truth, montecarlo
from .pid_model import initial_state, pid_statespace, pid_transfer_functions
from .tuning import Constraints, TuneResult, tune, write_tune_report

__all__ = [
    "DISTRIBUTIONS",
    "BandwidthPoint",
    "Constraints",
    "LoopMetrics",
    "MonteCarloResult",
    "TuneResult",
    "bandwidth_summary",
    "draw_truth",
    "first_crossing_hz",
    "initial_state",
    "linear_model",
    "linear_plant",
    "linearize_controller",
    "linearize_plant",
    "loop_metrics",
    "measure_frequency_response",
    "measure_grid",
    "montecarlo",
    "operating_poses",
    "pid_statespace",
    "pid_transfer_functions",
    "reference_response",
    "truth_grid",
    "tune",
    "write_bandwidth_report",
    "write_margins_report",
    "write_tune_report",
]
