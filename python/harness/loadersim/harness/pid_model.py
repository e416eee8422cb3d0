"""The python-control model of the C++ PID (cpp/controller/include/loadersim/controller/pid.hpp), equation for
equation, so a linear design or margin computed here is of the controller that runs.

With sample time T, a = τ/(τ+T) and c = Kd/(τ+T), the C++ update in its unsaturated range is

    v[k]   = Kp·(r[k] − y[k]) + I[k] + D[k] + ff[k]
    D[k]   = a·D[k−1] − c·(y[k] − y[k−1])
    I[k+1] = I[k] + Ki·T·(r[k] − y[k])

i.e. in z:  V = (Kp + Ki·T/(z − 1))·R − (Kp + Ki·T/(z − 1) + c·(z − 1)/(z − a))·Y + FF.
The saturation, the directional integrator clamp and the back-calculation term act only when the output
clips; the linear model is the controller whenever it does not (the equivalence test drives both).

The matrices come from the C++ `pid_linear` (pid.hpp), so the equation is written once. State order of
`pid_statespace`: [I, D[k−1], y[k−1]]; inputs [r, y, ff]; output v. The C++ code starts with
y[−1] = y[0] (no derivative kick on the first sample): pass `initial_state(y0)`.
"""

from __future__ import annotations

import numpy as np

from .. import _core

__all__ = ["initial_state", "pid_statespace", "pid_transfer_functions"]


def _gains(gains):
    """A C++ PidGains from anything with kp, ki, kd, tau_s (kt and the limits do not enter the linear form)."""
    if isinstance(gains, _core.PidGains):
        return gains
    g = _core.PidGains()
    g.kp, g.ki, g.kd, g.tau_s = float(gains.kp), float(gains.ki), float(gains.kd), float(gains.tau_s)
    return g


def pid_matrices(gains, dt_s: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(A (3, 3), B (3, 3), C (1, 3), D (1, 3)) of the unsaturated PID, from the C++ `pid_linear`
    (pid.hpp): state [I, D[k−1], y[k−1]], inputs (r, y, ff), output v."""
    try:
        lin = _core.pid_linear(_gains(gains), float(dt_s))
    except ValueError as e:
        raise ValueError(f"gains or dt_s: {e}") from None
    return np.asarray(lin.A), np.asarray(lin.B), np.asarray(lin.C).reshape(1, 3), np.asarray(lin.D).reshape(1, 3)


def pid_statespace(gains, dt_s: float):
    """Discrete-time `control.StateSpace` (dt = dt_s) of the unsaturated PID: inputs (r, y, ff), output v."""
    import control as ct

    A, B, C, D = pid_matrices(gains, dt_s)
    return ct.ss(A, B, C, D, dt_s, inputs=["r", "y", "ff"], outputs=["v"], states=["I", "D_prev", "y_prev"])


def initial_state(y0: float) -> np.ndarray:
    """State matching a fresh C++ PidState whose first measurement is y0."""
    return np.array([0.0, 0.0, float(y0)])


def pid_transfer_functions(gains, dt_s: float):
    """(C_r, C_y): discrete transfer functions with V = C_r·R − C_y·Y (+ FF), from the C++ state space. C_r is
    the PI part on the error, C_y adds the filtered derivative on the measurement. Both have dt = dt_s.

    The state space has two uncoupled parts, the integrator I and the derivative filter (D[k−1], y[k−1]), so
    each input's transfer function is built part by part (a low-order conversion each, which keeps the
    coefficients exact to rounding; converting the whole 3-state system at once does not)."""
    import control as ct

    A, B, C, D = pid_matrices(gains, dt_s)
    parts = ((slice(0, 1)), (slice(1, 3)))
    out = []
    for j, sign in ((0, 1.0), (1, -1.0)):
        h = ct.tf(float(D[0, j]), 1.0, dt_s)
        for k in parts:
            if np.any(B[k, j]) and np.any(C[0, k]):
                h = h + ct.tf(ct.ss(A[k, k], B[k, j : j + 1], C[:, k], 0.0, dt_s))
        out.append(ct.minreal(sign * h, verbose=False))
    return out[0], out[1]
