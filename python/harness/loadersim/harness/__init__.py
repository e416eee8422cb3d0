"""Tuning harness (issue 4), first part: the closed-loop frequency response measured on the nonlinear C++
simulation, and the bandwidth read from a measured response. The python-control model of the PID, equation for
equation (pid_model), and the linear closed loop at an operating point (linear: feedback alone), checked
against the nonlinear simulation; the gain optimisation follows.
"""

from .frequency import first_crossing_hz, measure_frequency_response
from .grid import BandwidthPoint, measure_grid, operating_poses, write_bandwidth_report
from .linear import linear_model, linear_plant, reference_response
from .margins import LoopMetrics, loop_metrics, write_margins_report
from .pid_model import initial_state, pid_statespace, pid_transfer_functions

__all__ = [
    "BandwidthPoint",
    "LoopMetrics",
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
    "write_bandwidth_report",
    "write_margins_report",
]
