"""The loader's cab motion as the planner takes it: the `Ride` object that measured logs and the synthetic
ride model both return.

Frames. The loader frame L is fixed to the loader's body (the front frame, which carries the cab): origin at the
centre of the rear axle (midway between the rear wheel centres), x forward towards the front axle, y left, z up
(ISO 8855). Angular velocity and specific force are given in L's axes, as a strapdown IMU bolted to the body
measures them. Points (the IMU's, the cab point) are in L, m.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

__all__ = ["PAPER_RIDE", "Ride"]

# The paper's measured ride (§4): the figures `Ride.summary` gives for any ride, as the paper gives them.
PAPER_RIDE = {
    "max_abs_omega_x_radps": 4.5,
    "max_abs_omega_y_radps": 3.0,
    "roll_range_deg": 12.6,
    "pitch_range_deg": 10.6,
    "max_abs_accel_x_mps2": 4.5,
    "max_abs_accel_y_mps2": 4.5,
}


@dataclass
class Ride:
    """A loader ride: body angular velocity and specific force at the IMU point, on a time base.

    ``t`` need not be uniform when it comes from a log; :meth:`resample` puts it on a uniform grid (the planner
    does this at the controller rate).
    """

    t: np.ndarray  # (N,) s, strictly increasing
    omega: np.ndarray  # (N, 3) body angular velocity in L axes, rad/s (x roll rate, y pitch rate, z yaw rate)
    accel: np.ndarray  # (N, 3) specific force at imu_point_m (a − g, as an accelerometer reads), L axes, m/s²
    imu_point_m: np.ndarray  # (3,) where the IMU sits, loader frame L, m
    roll: np.ndarray | None = None  # (N,) rad, body roll about x, where known
    pitch: np.ndarray | None = None  # (N,) rad, body pitch about y, where known
    cab_point_m: np.ndarray | None = None  # (3,) the loader point that O_k (cab mass centre) stands for; None: the IMU
    source: str = "ride"  # file name, or "synthetic(...)"
    repairs: dict[str, int] = field(default_factory=dict)  # every repair by rule name → samples repaired
    warnings: list[str] = field(default_factory=list)  # one line per repair rule that acted, human-readable
    meta: dict = field(default_factory=dict)  # model parameters, seed, units read, ...

    def __post_init__(self) -> None:
        self.t = np.asarray(self.t, dtype=float)
        self.omega = np.asarray(self.omega, dtype=float)
        self.accel = np.asarray(self.accel, dtype=float)
        self.imu_point_m = np.asarray(self.imu_point_m, dtype=float)
        n = self.t.size
        if self.t.ndim != 1 or n < 2:
            raise ValueError(f"{self.source}: t must be 1-D with at least 2 samples, got shape {self.t.shape}")
        for name in ("omega", "accel"):
            if getattr(self, name).shape != (n, 3):
                raise ValueError(f"{self.source}: {name} must have shape ({n}, 3), got {getattr(self, name).shape}")
        for name in ("roll", "pitch"):
            v = getattr(self, name)
            if v is not None:
                v = np.asarray(v, dtype=float)
                if v.shape != (n,):
                    raise ValueError(f"{self.source}: {name} must have shape ({n},), got {v.shape}")
                setattr(self, name, v)
        if self.imu_point_m.shape != (3,):
            raise ValueError(f"{self.source}: imu_point_m must have shape (3,), got {self.imu_point_m.shape}")
        if self.cab_point_m is not None:
            self.cab_point_m = np.asarray(self.cab_point_m, dtype=float)
            if self.cab_point_m.shape != (3,):
                raise ValueError(f"{self.source}: cab_point_m must have shape (3,), got {self.cab_point_m.shape}")
        for name in ("t", "omega", "accel", "roll", "pitch", "imu_point_m", "cab_point_m"):
            v = getattr(self, name)
            if v is not None and not np.all(np.isfinite(v)):
                bad_rows = (~np.isfinite(np.asarray(v).reshape(v.shape[0], -1))).any(axis=1)
                k = int(np.flatnonzero(bad_rows)[0])
                raise ValueError(f"{self.source}: {name}: sample {k} is not finite (read_csv repairs or refuses these)")
        if np.any(np.diff(self.t) <= 0):
            k = int(np.flatnonzero(np.diff(self.t) <= 0)[0])
            raise ValueError(f"{self.source}: t must increase strictly: t[{k + 1}] = {self.t[k + 1]} ≤ t[{k}]")

    # ---- properties ----------------------------------------------------------------------------------
    @property
    def n(self) -> int:
        return int(self.t.size)

    @property
    def duration_s(self) -> float:
        return float(self.t[-1] - self.t[0])

    @property
    def rate_hz(self) -> float:
        """Mean sample rate, Hz."""
        return (self.n - 1) / self.duration_s

    @property
    def comparison_point_m(self) -> np.ndarray:
        """The loader point compared with the platform's O_k: ``cab_point_m``, or the IMU point if not given."""
        return self.imu_point_m if self.cab_point_m is None else self.cab_point_m

    # ---- operations ----------------------------------------------------------------------------------
    def resample(self, rate_hz: float, duration_s: float | None = None, method: str = "cubic") -> Ride:
        """The ride on a uniform grid t0 + k/rate_hz, optionally cut to duration_s.

        method="cubic" (default): a not-a-knot cubic spline through the samples. An 8 Hz motion logged at 100 Hz
        keeps its amplitude to 0.1 %, where straight lines lose about 2 % (their gain is sinc²(f/f_s)).
        "linear": straight lines between samples, which never overshoot them."""
        if not (np.isfinite(rate_hz) and rate_hz > 0):
            raise ValueError(f"rate_hz must be positive, got {rate_hz!r}")
        if method not in ("cubic", "linear"):
            raise ValueError(f"method must be 'cubic' or 'linear', got {method!r}")
        span = self.duration_s if duration_s is None else min(float(duration_s), self.duration_s)
        n = int(np.floor(span * rate_hz + 1e-9)) + 1
        t = self.t[0] + np.arange(n) / rate_hz

        def lerp(x):
            if x is None:
                return None
            if method == "cubic" and self.n >= 4:
                from scipy.interpolate import CubicSpline

                return CubicSpline(self.t, x, axis=0)(t)
            if x.ndim == 1:
                return np.interp(t, self.t, x)
            return np.column_stack([np.interp(t, self.t, x[:, k]) for k in range(x.shape[1])])

        meta = dict(self.meta)
        meta["resampled_from_hz"] = self.rate_hz
        meta["resampled_by"] = method
        return replace(
            self,
            t=t,
            omega=lerp(self.omega),
            accel=lerp(self.accel),
            roll=lerp(self.roll),
            pitch=lerp(self.pitch),
            repairs=dict(self.repairs),
            warnings=list(self.warnings),
            meta=meta,
        )

    def angular_acceleration(self) -> np.ndarray:
        """(N, 3) body angular acceleration, rad/s², by second-order differences of omega."""
        return np.gradient(self.omega, self.t, axis=0, edge_order=2)

    def accel_at(self, point_m) -> np.ndarray:
        """(N, 3) specific force at another point of the rigid body, L axes, m/s².

        Rigid-body transfer from the IMU: f_Q = f_P + α × r + ω × (ω × r), r = Q − P (gravity is the same at
        both points, so it cancels in the difference).
        """
        r = np.asarray(point_m, dtype=float) - self.imu_point_m
        if r.shape != (3,):
            raise ValueError(f"point_m must have shape (3,), got {np.shape(point_m)}")
        w = self.omega
        return self.accel + np.cross(self.angular_acceleration(), r) + np.cross(w, np.cross(w, r))

    def attitude(self) -> tuple[np.ndarray, np.ndarray]:
        """(roll, pitch), rad: as recorded, or else integrated from omega (Euler-angle rates, start level)."""
        if self.roll is not None and self.pitch is not None:
            return self.roll, self.pitch
        roll = np.zeros(self.n)
        pitch = np.zeros(self.n)
        dt = np.diff(self.t)
        for k in range(self.n - 1):  # roll-pitch Euler rates from body rates (yaw does not enter)
            r, p = roll[k], pitch[k]
            wx, wy, wz = self.omega[k]
            roll[k + 1] = r + dt[k] * (wx + np.tan(p) * (wy * np.sin(r) + wz * np.cos(r)))
            pitch[k + 1] = p + dt[k] * (wy * np.cos(r) - wz * np.sin(r))
        return roll, pitch

    def summary(self) -> dict:
        """The figures the paper gives for its measured ride (§4), for this ride."""
        roll, pitch = self.attitude()
        return {
            "duration_s": self.duration_s,
            "rate_hz": self.rate_hz,
            "max_abs_omega_x_radps": float(np.max(np.abs(self.omega[:, 0]))),
            "max_abs_omega_y_radps": float(np.max(np.abs(self.omega[:, 1]))),
            "roll_range_deg": float(np.degrees(np.ptp(roll))),
            "pitch_range_deg": float(np.degrees(np.ptp(pitch))),
            "max_abs_accel_x_mps2": float(np.max(np.abs(self.accel[:, 0]))),
            "max_abs_accel_y_mps2": float(np.max(np.abs(self.accel[:, 1]))),
            "repairs": dict(self.repairs),
        }
