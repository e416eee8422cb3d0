"""Tuning harness (issue 4): the closed-loop frequency response measured on the nonlinear C++ simulation
(frequency, grid); the python-control model of the PID, equation for equation (pid_model); the linear closed
loop at an operating point (linear; fastloop, the same as numpy matrices); its robustness figures (margins); and
the model-based gain search over the operating grid (tuning).
"""

from .frequency import first_crossing_hz, measure_frequency_response
from .grid import BandwidthPoint, measure_grid, operating_poses, write_bandwidth_report
from .linear import linear_model, linear_plant, reference_response
from .margins import LoopMetrics, loop_metrics, write_margins_report
from .pid_model import initial_state, pid_statespace, pid_transfer_functions
from .tuning import Constraints, TuneResult, tune, write_tune_report

__all__ = [
    "BandwidthPoint",
    "Constraints",
    "LoopMetrics",
    "TuneResult",
    "first_crossing_hz",
    "initial_state",
    "linear_model",
    "linear_plant",
    "loop_metrics",
    "measure_frequency_response",
    "measure_grid",
    "operating_poses",
    "pid_statespace",
    "pid_transfer_functions",
    "reference_response",
    "tune",
    "write_bandwidth_report",
    "write_margins_report",
    "write_tune_report",
]
