"""The 2-DOF cab platform: kinematics and dynamics (Python face of cpp/kinematics).

Every method accepts one sample or N samples; with N samples the loop runs in C++ with the GIL released.
Vectors are in the base frame r (x forward, y left, z up; origin at O_p in the middle position) unless a
``frame=`` argument says otherwise. Lengths in m, angles in rad, forces in N (positive extends an actuator).
"""

from __future__ import annotations

from dataclasses import dataclass
from os import PathLike

import numpy as np

from . import _core
from .config import mechanism_params_from_toml

__all__ = ["Mechanism", "Pose"]

_POINTS = ("A1", "A2", "A3", "A4", "B1", "B2", "B3", "C4")


@dataclass(frozen=True)
class Pose:
    """Platform pose from the forward problem. Arrays gain a leading N axis for N samples."""

    roll: float | np.ndarray  # rad, about x_r
    pitch: float | np.ndarray  # rad, about y_p
    R: np.ndarray  # (3, 3) or (N, 3, 3): columns x_p, y_p, z_p in the base frame (3.1)
    origin: np.ndarray  # (3,) or (N, 3): O_p in the base frame, m


def _lengths(s, name: str = "s") -> tuple[np.ndarray, bool]:
    """(N, 2) float array and whether the caller gave a single sample."""
    a = np.asarray(s, dtype=float)
    if a.shape == (2,):
        return a.reshape(1, 2), True
    if a.ndim == 2 and a.shape[1] == 2:
        return np.ascontiguousarray(a), False
    raise ValueError(f"{name} must have shape (2,) or (N, 2), got {a.shape}")


def _like(x, n: int, name: str) -> np.ndarray:
    """A companion (N, 2) array for s: same number of samples."""
    a = np.asarray(x, dtype=float)
    if a.shape == (2,) and n == 1:
        return a.reshape(1, 2)
    if a.shape != (n, 2):
        raise ValueError(f"{name} must have shape {(2,) if n == 1 else (n, 2)} like s, got {a.shape}")
    return np.ascontiguousarray(a)


def _check_frame(frame: str) -> str:
    if frame not in ("base", "platform"):
        raise ValueError(f"frame must be 'base' or 'platform', got {frame!r}")
    return frame


class Mechanism:
    """Constant model of the mechanism (geometry and inertia, validated once): wraps the C++ ``Mechanism``
    (cpp/kinematics, bound as ``loadersim._core.Mechanism``).

    Build it with :meth:`default` or :meth:`from_toml`; it never changes afterwards.
    """

    def __init__(self, params: _core.MechanismParams | None = None, *, source: str = "parameters"):
        self._model = _core.Mechanism()  # C++ Mechanism; configured here, validated once per parameter set
        error = self._model.configure(_core.MechanismParams.defaults() if params is None else params)
        if error is not None:
            field, message = error
            raise ValueError(f"{source}: {field}: {message}")

    # ---- construction ---------------------------------------------------------------------------------
    @classmethod
    def default(cls) -> Mechanism:
        """The default geometry (docs/kinematics.md)."""
        return cls()

    @classmethod
    def from_toml(cls, path: str | PathLike) -> Mechanism:
        """Read the ``[mechanism]`` table of a loadersim TOML file; errors name the file, line and field."""
        params, locate = mechanism_params_from_toml(path)
        model = cls.__new__(cls)
        model._model = _core.Mechanism()
        error = model._model.configure(params)
        if error is not None:
            field, message = error
            raise ValueError(f"{locate(field)}: {field}: {message}")
        return model

    # ---- parameters -----------------------------------------------------------------------------------
    @property
    def params(self) -> _core.MechanismParams:
        """A copy of the validated parameters."""
        return self._model.params

    @property
    def points(self) -> dict[str, np.ndarray]:
        """Joint centres in the base frame, middle position, m: A1 A2 A3 A4 B1 B2 B3 C4."""
        p = self._model.params
        return {name: np.array(getattr(p, name)) for name in _POINTS}

    @property
    def mass(self) -> float:
        """Platform (cab + seat + operator) mass, kg."""
        return self._model.params.platform_mass_kg

    @property
    def com(self) -> np.ndarray:
        """Platform mass centre O_k in the platform frame, m."""
        return np.array(self._model.params.platform_com_m)

    @property
    def inertia(self) -> np.ndarray:
        """Platform inertia about O_k, platform axes (3, 3), kg m^2."""
        return np.array(self._model.params.platform_inertia_kgm2)

    @property
    def workspace(self) -> tuple[float, float]:
        """Half-ranges of the roll/pitch workspace box (roll_max, pitch_max), rad."""
        p = self._model.params
        return p.workspace_roll_max_rad, p.workspace_pitch_max_rad

    @property
    def end_stops(self) -> np.ndarray:
        """(2, 2): row i = actuator (1, 4), columns (fully retracted, fully extended) lengths, m."""
        p = self._model.params
        return np.column_stack([p.end_stop_min_m, p.end_stop_max_m])

    def workspace_lengths(self) -> np.ndarray:
        """(2, 2): row i = actuator (1, 4), columns (min, max) length over the workspace box, m."""
        return np.array(self._model.workspace_lengths)

    def neutral_lengths(self) -> np.ndarray:
        """Actuator lengths (s1, s4) in the middle position, m."""
        return np.array(self._model.neutral_lengths)

    # ---- kinematics -----------------------------------------------------------------------------------
    def forward(self, s) -> Pose:
        """Forward position problem (closed form): lengths (2,) or (N, 2) → Pose."""
        a, single = _lengths(s)
        roll, pitch, R, origin = self._model.forward(a)
        if single:
            return Pose(float(roll[0]), float(pitch[0]), R[0], origin[0])
        return Pose(roll, pitch, R, origin)

    def joints(self, s) -> dict[str, np.ndarray]:
        """Moving joint centres B1, B2, B3, C4 in the base frame, m: (3,) each, or (N, 3)."""
        a, single = _lengths(s)
        j = self._model.joints(a)
        out = {name: j[:, k, :] for k, name in enumerate(("B1", "B2", "B3", "C4"))}
        return {k: v[0] for k, v in out.items()} if single else out

    def inverse(self, roll, pitch) -> np.ndarray:
        """Inverse position problem (closed form): (roll, pitch) in rad → lengths (2,) or (N, 2), m."""
        r = np.asarray(roll, dtype=float)
        p = np.asarray(pitch, dtype=float)
        if r.shape != p.shape or r.ndim > 1:
            raise ValueError(f"roll and pitch must be scalars or 1-D arrays of one length, got {r.shape}, {p.shape}")
        out = self._model.inverse(np.atleast_1d(r), np.atleast_1d(p))
        return out[0] if r.ndim == 0 else out

    def angular_jacobian(self, s, frame: str = "base") -> np.ndarray:
        """J_omega (3, 2) or (N, 3, 2) of (3.2): omega = J @ s_dot, in ``frame`` ('base' or 'platform')."""
        a, single = _lengths(s)
        J = self._model.angular_jacobian(a, _check_frame(frame))
        return J[0] if single else J

    def point_jacobian(self, s, r_p) -> np.ndarray:
        """J_v (3, 2) or (N, 3, 2) of (3.4)–(3.5): base-frame velocity of platform point r_p = J @ s_dot.

        r_p is one point in the platform frame (m), used for every sample.
        """
        a, single = _lengths(s)
        r = np.asarray(r_p, dtype=float)
        if r.shape != (3,):
            raise ValueError(f"r_p must have shape (3,), got {r.shape}")
        J = self._model.point_jacobian(a, r)
        return J[0] if single else J

    def inverse_velocity(self, s, omega_xy, frame: str = "base") -> np.ndarray:
        """Inverse velocity problem (3.3): (omega_x, omega_y) in ``frame`` → s_dot (2,) or (N, 2), m/s."""
        a, single = _lengths(s)
        w = _like(omega_xy, a.shape[0], "omega_xy")
        out = self._model.inverse_velocity(a, w, _check_frame(frame))
        return out[0] if single else out

    # ---- dynamics -------------------------------------------------------------------------------------
    def inverse_dynamics(self, s, s_dot, s_ddot) -> np.ndarray:
        """Actuator forces F (2,) or (N, 2), N, for the motion (s, s_dot, s_ddot): (3.6)–(3.7)."""
        a, single = _lengths(s)
        out = self._model.inverse_dynamics(a, _like(s_dot, a.shape[0], "s_dot"), _like(s_ddot, a.shape[0], "s_ddot"))
        return out[0] if single else out

    def forward_dynamics(self, s, s_dot, F) -> np.ndarray:
        """Actuator accelerations s_ddot (2,) or (N, 2), m/s^2, under forces F (N)."""
        a, single = _lengths(s)
        out = self._model.forward_dynamics(a, _like(s_dot, a.shape[0], "s_dot"), _like(F, a.shape[0], "F"))
        return out[0] if single else out

    def mass_matrix(self, s) -> np.ndarray:
        """Actuator-space mass matrix (2, 2) or (N, 2, 2), kg."""
        a, single = _lengths(s)
        M = self._model.mass_matrix(a)
        return M[0] if single else M

    def motion(self, s, s_dot, s_ddot) -> dict[str, np.ndarray]:
        """Exact platform motion, base frame: omega, epsilon (rad/s, rad/s^2); v_origin, a_origin (O_p) and
        v_com, a_com (O_k) in m/s, m/s^2. Each (3,) or (N, 3)."""
        a, single = _lengths(s)
        m = self._model.motion(a, _like(s_dot, a.shape[0], "s_dot"), _like(s_ddot, a.shape[0], "s_ddot"))
        names = ("omega", "epsilon", "v_origin", "a_origin", "v_com", "a_com")
        return {k: (m[0, i] if single else m[:, i]) for i, k in enumerate(names)}

    def __repr__(self) -> str:
        s = self.neutral_lengths()
        return f"Mechanism(mass={self.mass:g} kg, neutral s=({s[0]:.4f}, {s[1]:.4f}) m)"
