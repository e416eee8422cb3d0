"""Tuning harness (issue 4), first part: the closed-loop frequency response measured on the nonlinear C++
simulation, and the bandwidth read from a measured response. The python-control model of the PID, equation for
equation (pid_model), is the base of the linear design; the gain optimisation follows.
"""

from .frequency import first_crossing_hz, measure_frequency_response
from .grid import BandwidthPoint, measure_grid, operating_poses, write_bandwidth_report
from .pid_model import initial_state, pid_statespace, pid_transfer_functions

__all__ = [
    "BandwidthPoint",
    "first_crossing_hz",
    "initial_state",
    "measure_frequency_response",
    "measure_grid",
    "operating_poses",
    "pid_statespace",
    "pid_transfer_functions",
    "write_bandwidth_report",
]
