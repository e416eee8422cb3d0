"""The python-control model of the C++ PID (cpp/controller/include/loadersim/controller/pid.hpp), equation for
equation, so a linear design or margin computed here is of the controller that runs.

With sample time T, a = τ/(τ+T) and c = Kd/(τ+T), the C++ update in its unsaturated range is

    v[k]   = Kp·(r[k] − y[k]) + I[k] + D[k] + ff[k]
    D[k]   = a·D[k−1] − c·(y[k] − y[k−1])
    I[k+1] = I[k] + Ki·T·(r[k] − y[k])

i.e. in z:  V = (Kp + Ki·T/(z − 1))·R − (Kp + Ki·T/(z − 1) + c·(z − 1)/(z − a))·Y + FF.
The saturation, the directional integrator clamp and the back-calculation term act only when the output
clips; the linear model is the controller whenever it does not (the equivalence test drives both).

State order of `pid_statespace`: [I, D[k−1], y[k−1]]; inputs [r, y, ff]; output v. The C++ code starts with
y[−1] = y[0] (no derivative kick on the first sample): pass `initial_state(y0)`.
"""

from __future__ import annotations

import numpy as np

__all__ = ["initial_state", "pid_statespace", "pid_transfer_functions"]


def _check(gains, dt_s: float) -> tuple[float, float, float, float]:
    kp, ki, kd, tau = float(gains.kp), float(gains.ki), float(gains.kd), float(gains.tau_s)
    if not all(np.isfinite(x) for x in (kp, ki, kd, tau)) or min(kp, ki, kd) < 0 or tau <= 0:
        raise ValueError(f"gains: kp, ki, kd must be finite and >= 0 and tau_s > 0, got {kp}, {ki}, {kd}, {tau}")
    if not (np.isfinite(dt_s) and dt_s > 0):
        raise ValueError(f"dt_s must be positive and finite, got {dt_s!r}")
    return kp, ki, kd, tau


def pid_matrices(gains, dt_s: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(A (3, 3), B (3, 3), C (1, 3), D (1, 3)) of the unsaturated PID: state [I, D[k−1], y[k−1]], inputs
    (r, y, ff), output v."""
    kp, ki, kd, tau = _check(gains, dt_s)
    a = tau / (tau + dt_s)
    c = kd / (tau + dt_s)
    kit = ki * dt_s
    A = np.array([[1.0, 0.0, 0.0], [0.0, a, c], [0.0, 0.0, 0.0]])
    B = np.array([[kit, -kit, 0.0], [0.0, -c, 0.0], [0.0, 1.0, 0.0]])
    C = np.array([[1.0, a, c]])
    D = np.array([[kp, -kp - c, 1.0]])
    return A, B, C, D


def pid_statespace(gains, dt_s: float):
    """Discrete-time `control.StateSpace` (dt = dt_s) of the unsaturated PID: inputs (r, y, ff), output v."""
    import control as ct

    A, B, C, D = pid_matrices(gains, dt_s)
    return ct.ss(A, B, C, D, dt_s, inputs=["r", "y", "ff"], outputs=["v"], states=["I", "D_prev", "y_prev"])


def initial_state(y0: float) -> np.ndarray:
    """State matching a fresh C++ PidState whose first measurement is y0."""
    return np.array([0.0, 0.0, float(y0)])


def pid_transfer_functions(gains, dt_s: float):
    """(C_r, C_y): discrete transfer functions with V = C_r·R − C_y·Y (+ FF). C_r is the PI part on the error,
    C_y adds the filtered derivative on the measurement. Both have dt = dt_s."""
    import control as ct

    kp, ki, kd, tau = _check(gains, dt_s)
    a = tau / (tau + dt_s)
    c = kd / (tau + dt_s)
    z = ct.tf([1.0, 0.0], [1.0], dt_s)
    c_r = kp + ki * dt_s / (z - 1)
    c_y = c_r + c * (z - 1) / (z - a)
    return ct.minreal(c_r, verbose=False), ct.minreal(c_y, verbose=False)
