"""The linear closed loop of `linear_model` assembled directly as numpy matrices, for the tuning optimiser.

`linear_model` builds the loop with python-control's `interconnect` and named signals: the readable model, and
the one the checks against the nonlinear simulation use. An optimiser evaluates the loop thousands of times over
the operating grid, so here the same equations are written out once as matrices. The part that does not depend
on the gains (the ZOH-sampled true plant, and the controller model's feed-forward scales per unit k_id and k_flow
at the operating point, both from the C++ linearisations) is computed once per point (`PointModel`); the gains
then only fill in a few entries. A test holds the two formulations
equal (tests/python/test_tuning.py).

Closed-loop state X = [plant x (12, linear.linear_plant's order), delayed command q (2), PID 1 (I, D[k−1],
y[k−1]), PID 4 (same), F_ff[k−1] (2)]; inputs w = [r1, r4, rd1, rd4, rdd1, rdd4, d1, d4, dF1, dF4];
outputs [s1, s4, u1, u4, Fd1, Fd4] (the signals of `linear_model(..., loop_breaks=True)`). Per sample k, axis i:
    v_i  = PID_i(r_i, s_i, ff_i),  ff_i = k_id,i·(K·r + V·ṙ + M·r̈)_i  (K, V, M: the model's, per unit k_id)
    Fd_i = v_i + dF_i,             uc_i = K_F,i·(Fd_i − Fm_i) + k_flow,i·(g_flow,i·ṙ_i + g_comp,i·Ḟ_ff,i)
    u    = q + d,                  x⁺ = Ad·x + Bd·u,  q⁺ = uc
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..settings import Config
from .grid import TruthFactors
from .linear import operating_point
from .pid_model import pid_matrices

__all__ = ["AxisGainVector", "PointModel", "closed_loop", "frequency_response", "reference_response"]

INPUTS = ("r1", "r4", "rd1", "rd4", "rdd1", "rdd4", "d1", "d4", "dF1", "dF4")
OUTPUTS = ("s1", "s4", "u1", "u4", "Fd1", "Fd4")


@dataclass(frozen=True)
class AxisGainVector:
    """The tuned gains of one axis: outer PID (kp N/m, ki N/(m·s), kd N·s/m, tau_s s), inner force gain (1/N),
    feed-forward gains (dimensionless)."""

    kp: float
    ki: float
    kd: float
    tau_s: float
    force_gain_per_n: float
    flow_ff_gain: float = 1.0
    id_ff_gain: float = 1.0

    @classmethod
    def from_config(cls, cfg: Config, axis: int, switches: bool = False) -> AxisGainVector:
        """The axis' gains; with `switches`, a feed-forward the configuration switches off gets gain 0 (the
        form the loop runs in), otherwise its gain as written (the form the tuner searches)."""
        a = cfg.controller.axis[axis]
        p = a.position
        c = cfg.controller
        k_flow, k_id = a.flow_ff_gain, a.id_ff_gain
        if switches:
            k_flow = k_flow if (c.feedforward and c.flow_feedforward) else 0.0
            k_id = k_id if (c.feedforward and c.id_feedforward) else 0.0
        return cls(p.kp, p.ki, p.kd, p.tau_s, a.force_gain_per_n, k_flow, k_id)


@dataclass
class PointModel(TruthFactors):
    """The gain-independent part of the linear loop at one operating point: the true plant (the configuration's
    truth) and the controller model's feed-forward scales."""

    name: str
    pose: tuple  # (roll, pitch), rad
    truth: dict  # the truth factors of the plant (key → factor)
    dt_s: float
    Ad: np.ndarray  # (12, 12)
    Bd: np.ndarray  # (12, 2)
    Cs: np.ndarray  # (2, 12): s
    Cf: np.ndarray  # (2, 12): Fm
    M: np.ndarray  # (2, 2) ∂F_id/∂s̈ of the controller's model, kg
    K: np.ndarray  # (2, 2) ∂F_id/∂s of the model, N/m
    V: np.ndarray  # (2, 2) ∂F_id/∂ṡ of the model, N·s/m (0 at rest)
    flow_scale: np.ndarray  # (2,) u_ff per (flow_ff_gain · ṙ), s/m
    comp_scale: np.ndarray  # (2,) u_ff per (flow_ff_gain · Ḟ_ff), s/N

    @staticmethod
    def unit_config(cfg: Config) -> Config:
        """`cfg` with every feed-forward on at unit gain: the configuration the scales are read from."""
        unit = cfg.copy()
        unit.controller.feedforward = unit.controller.flow_feedforward = unit.controller.id_feedforward = True
        axes = list(unit.controller.axis)
        for ax in axes:
            ax.flow_ff_gain = ax.id_ff_gain = 1.0
        unit.controller.axis = axes
        return unit

    @classmethod
    def build(cls, cfg: Config, pose=(0.0, 0.0), name: str = "", sim=None, unit: Config | None = None) -> PointModel:
        """At rest at `pose`; the plant is `cfg`'s truth, the feed-forward scales its model's (per unit gain).
        `unit` and `sim` (its Simulator), when given, are `unit_config(cfg)` and save rebuilding them."""
        from scipy.linalg import expm

        unit = cls.unit_config(cfg) if unit is None else unit
        op = operating_point(unit, pose, sim=sim)
        n = op.A.shape[0]
        aug = np.zeros((n + 2, n + 2))
        aug[:n, :n], aug[:n, n:] = op.A, op.B
        E = expm(aug * op.dt_s)
        lin = op.controller
        return cls(
            name,
            (float(pose[0]), float(pose[1])),
            cfg.truth_dict(),
            op.dt_s,
            E[:n, :n],
            E[:n, n:],
            op.C[:2],
            op.C[2:4],
            np.asarray(lin.id_acceleration),
            np.asarray(lin.id_position),
            np.asarray(lin.id_velocity),
            np.asarray(lin.flow_velocity),
            np.asarray(lin.flow_force_rate),
        )


def closed_loop(pm: PointModel, gains, feedforward: bool = False):
    """(A, B, C, D) of the discrete closed loop, inputs INPUTS, outputs OUTPUTS. `gains` is one
    AxisGainVector per axis; without `feedforward` the ṙ, r̈ columns and the ID term are zero."""
    nx = pm.Ad.shape[0]
    n = nx + 2 + 6 + 2
    iq, iz, iF = nx, nx + 2, nx + 8
    A = np.zeros((n, n))
    B = np.zeros((n, len(INPUTS)))
    C = np.zeros((len(OUTPUTS), n))
    D = np.zeros((len(OUTPUTS), len(INPUTS)))
    A[:nx, :nx] = pm.Ad
    A[:nx, iq : iq + 2] = pm.Bd
    B[:nx, 6:8] = pm.Bd
    for i in range(2):
        g = gains[i]
        Ap, Bp, Cp, Dp = pid_matrices(g, pm.dt_s)
        Cp, Dp = Cp[0], Dp[0]
        z = slice(iz + 3 * i, iz + 3 * i + 3)
        # ff_i as a row over the inputs: k_id·(K[i]·r + V[i]·ṙ + M[i]·r̈)
        ffw = np.zeros(len(INPUTS))
        if feedforward:
            ffw[0:2] = g.id_ff_gain * pm.K[i]
            ffw[2:4] = g.id_ff_gain * pm.V[i]
            ffw[4:6] = g.id_ff_gain * pm.M[i]
        # PID state update
        A[z, z] = Ap
        A[z, :nx] += np.outer(Bp[:, 1], pm.Cs[i])
        B[z, i] += Bp[:, 0]
        B[z] += np.outer(Bp[:, 2], ffw)
        # v_i = Cp·z + Dp_r·r_i + Dp_y·s_i + Dp_ff·ff_i; Fd_i = v_i + dF_i
        v_x = np.zeros(n)
        v_x[z] = Cp
        v_x[:nx] += Dp[1] * pm.Cs[i]
        v_w = Dp[2] * ffw
        v_w[i] += Dp[0]
        fd_x, fd_w = v_x, v_w.copy()
        fd_w[8 + i] += 1.0
        # q⁺_i = uc_i = K_F·(Fd_i − Fm_i) + g_flow·ṙ_i
        A[iq + i] = g.force_gain_per_n * fd_x
        A[iq + i, :nx] -= g.force_gain_per_n * pm.Cf[i]
        B[iq + i] = g.force_gain_per_n * fd_w
        if feedforward:
            B[iq + i, 2 + i] += g.flow_ff_gain * pm.flow_scale[i]
            # compressibility part: Ḟ_ff,i = (ff_i[k] − ff_i[k−1]) / T, the previous value held in state iF + i
            kc = g.flow_ff_gain * pm.comp_scale[i] / pm.dt_s
            B[iq + i] += kc * ffw
            A[iq + i, iF + i] -= kc
            B[iF + i] = ffw
        # outputs
        C[i, :nx] = pm.Cs[i]
        C[2 + i, iq + i] = 1.0
        D[2 + i, 6 + i] = 1.0
        C[4 + i] = fd_x
        D[4 + i] = fd_w
    return A, B, C, D


def frequency_response(sys, w_rad_s: np.ndarray, dt_s: float, inputs=None, outputs=None) -> np.ndarray:
    """Complex response (len(w), n_outputs, n_inputs) of the discrete (A, B, C, D) at z = e^{jωT}; `inputs` and
    `outputs` pick columns and rows by index."""
    A, B, C, D = sys
    if inputs is not None:
        B, D = B[:, inputs], D[:, inputs]
    if outputs is not None:
        C, D = C[outputs], D[outputs]
    z = np.exp(1j * np.asarray(w_rad_s) * dt_s)
    n = A.shape[0]
    X = np.linalg.solve(z[:, None, None] * np.eye(n) - A, np.broadcast_to(B, (len(z), *B.shape)))
    return C @ X + D


def reference_response(pm: PointModel, gains, f_hz, feedforward: bool) -> np.ndarray:
    """(len(f), 2): s_i/s_ref,i for a sine on axis i alone (r, ṙ = jωr, r̈ = −ω²r), with or without the
    feed-forwards (their gains k_id, k_flow are the AxisGainVectors')."""
    sys = closed_loop(pm, gains, feedforward=feedforward)
    w = 2 * np.pi * np.asarray(f_hz, dtype=float)
    H = frequency_response(sys, w, pm.dt_s, inputs=list(range(6)), outputs=[0, 1])
    out = np.empty((len(w), 2), dtype=complex)
    for a in range(2):
        out[:, a] = H[:, a, a] + 1j * w * H[:, a, 2 + a] - w**2 * H[:, a, 4 + a]
    return out
