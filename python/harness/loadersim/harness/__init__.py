"""Tuning harness (issue 4), first part: the closed-loop frequency response measured on the nonlinear C++
simulation, and the bandwidth read from a measured response. The python-control linear model and the gain
optimisation follow.
"""

from .frequency import first_crossing_hz, measure_frequency_response
from .grid import BandwidthPoint, measure_grid, operating_poses, write_bandwidth_report

__all__ = [
    "BandwidthPoint",
    "first_crossing_hz",
    "measure_frequency_response",
    "measure_grid",
    "operating_poses",
    "write_bandwidth_report",
]
