"""Loader motion in: measured IMU logs (:func:`read_csv`) and the synthetic ride model (:func:`synthetic`), both
returning a :class:`Ride`."""

from ._ride import PAPER_RIDE, Ride
from .csv_log import RideFileError, RideRepairWarning, read_csv
from .synthetic import DEFAULT_SEED, RideModelParams, synthetic

__all__ = [
    "DEFAULT_SEED",
    "PAPER_RIDE",
    "Ride",
    "RideFileError",
    "RideModelParams",
    "RideRepairWarning",
    "read_csv",
    "synthetic",
]
