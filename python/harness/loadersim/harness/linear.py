"""Linear model of the servo loop at one operating point, as python-control systems with named signals,
assembled from the C++ linearisations: nothing physical is derived here.

- The plant: `Plant.linearize` (cpp/plant/linearize.hpp) about the true plant's rest state at the pose: the
  analytic derivatives of the laws the simulation integrates, with the mean metering slope across the valve's
  null and Coulomb/Stribeck friction left out (at a few millimetres the piston moves far faster than their
  slope region). States in the C++ order: s (2), ṡ (2), chamber pressures (4), spool positions (2), spool
  rates (2); input the valve commands; outputs s and F_m = A1·p1 − A2·p2.
- The controller: `Controller.linearize` (cpp/controller/linearize.hpp) on its own ServoModel, at the pose with
  the pressures the plant's transducers read there: the PIDs (`pid_linear`), the force gains, and the linearised
  inverse-dynamics and flow feed-forwards.

The configuration's [truth] makes the two differ: the plant is the true one, the controller's feed-forwards are
its model's. The plant is sampled with a zero-order hold at the controller period; the command computed at
sample k acts from k + 1 (a one-sample delay).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..mechanism import Mechanism
from ..settings import Config
from ..simulator import Simulator

__all__ = ["PLANT_STATES", "OperatingPoint", "linear_model", "linear_plant", "operating_point", "reference_response"]

PLANT_STATES = ("s1", "s4", "sd1", "sd4", "pcap1", "prod1", "pcap4", "prod4", "xv1", "xv4", "xvdot1", "xvdot4")


@dataclass
class OperatingPoint:
    """The plant and the controller linearised at rest at one pose."""

    cfg: Config  # the configuration the point was built from (payload applied)
    s0: np.ndarray  # (2,) lengths, m
    x0: np.ndarray  # (12,) the true plant's rest state
    A: np.ndarray  # (12, 12) continuous plant
    B: np.ndarray  # (12, 2)
    C: np.ndarray  # (4, 12): s1, s4, F_m1, F_m4
    D: np.ndarray  # (4, 2)
    controller: object  # _core.ControllerLinearization (the model's feed-forwards, the PIDs, K_F)
    dt_s: float

    @property
    def pressures(self) -> np.ndarray:
        """(4,) chamber pressures at rest (what the transducers read), Pa."""
        return self.x0[4:8]


def operating_point(cfg: Config, pose=(0.0, 0.0), payload: float = 1.0, sim: Simulator | None = None) -> OperatingPoint:
    """Linearise plant and controller at rest at `pose` = (roll, pitch) rad. `payload` scales the machine
    described (`Config.with_payload`: both sides); the configuration's truth scales the plant alone. `sim`, a
    Simulator already built from the same configuration, saves building another."""
    c = cfg.with_payload(payload) if payload != 1.0 else cfg
    sim = Simulator(c) if sim is None or payload != 1.0 else sim
    s0 = Mechanism(c.mechanism).inverse(float(pose[0]), float(pose[1]))
    x0 = np.asarray(sim.plant.rest_state(s0))
    A, B, C, D = sim.plant.linearize(x0, x0[8:10])  # the command that holds the spool where it rests
    lin = sim.controller.linearize(s0, x0[4:8])
    return OperatingPoint(c, s0, x0, np.asarray(A), np.asarray(B), np.asarray(C), np.asarray(D), lin, sim.dt_s)


def linearize_plant(cfg: Config, pose=(0.0, 0.0), truth: dict | None = None):
    """The true plant's continuous (A (12, 12), B (12, 2), C (4, 12), D (4, 2)) about its rest state at `pose`
    (C++ `Plant::linearize`): states PLANT_STATES, inputs the valve commands, outputs s1, s4, F_m1, F_m4. `truth`:
    [truth] factors laid over the configuration's own (`Config.with_truth`), or None for the configuration's."""
    op = operating_point(cfg.with_truth(**truth) if truth else cfg, pose)
    return op.A, op.B, op.C, op.D


def linearize_controller(cfg: Config, pose=(0.0, 0.0), truth: dict | None = None):
    """The controller's linear form (C++ `ControllerLinearization`: the PIDs' state spaces, the force gains and
    the feed-forwards of its own model) at rest at `pose`, with the chamber pressures the true plant's transducers
    read there (which depend on the truth)."""
    return operating_point(cfg.with_truth(**truth) if truth else cfg, pose).controller


def linear_plant(cfg: Config, pose=(0.0, 0.0), payload: float = 1.0):
    """Continuous-time StateSpace of the true plant at rest at the pose: inputs u1, u4 (valve commands),
    outputs s1, s4 (m) and Fm1, Fm4 (A1·p1 − A2·p2, N), deviations; states PLANT_STATES."""
    return _plant_ss(operating_point(cfg, pose, payload))


def _plant_ss(op: OperatingPoint):
    import control as ct

    return ct.ss(
        op.A, op.B, op.C, op.D, inputs=["u1", "u4"], outputs=["s1", "s4", "Fm1", "Fm4"], states=list(PLANT_STATES)
    )


def linear_model(
    cfg: Config, pose=(0.0, 0.0), payload: float = 1.0, feedforward: bool | None = None, loop_breaks: bool = False
):
    """Discrete closed loop (dt = controller period) assembled with `interconnect` from the ZOH-sampled plant,
    the one-sample command delay, the two PIDs, the force loops and, with feed-forward, the controller's
    linearised inverse-dynamics feed-forward F_ff = P_id·δs_ref + V_id·δṡ_ref + M_id·δs̈_ref and flow
    feed-forward u_ff = g_v·δṡ_ref + g_F·Ḟ_ff (Ḟ_ff the backward difference of F_ff). `feedforward` defaults to
    the configuration's switches. Inputs r1, r4 (reference deviations, m) and, with feed-forward, rd1, rd4 (m/s)
    and rdd1, rdd4 (m/s²); outputs s1, s4 (m), u1, u4 (valve commands) and Fd1, Fd4 (force demands, N). With
    `loop_breaks`, extra inputs d1, d4 (added to the valve commands) and dF1, dF4 (added to the force demands)
    come last: the response of u_i to d_i is the input sensitivity 1/(1 + L_i) with the loop broken at that valve
    input and every other loop closed; that of Fd_i to dF_i the same at the position loop, inner loop closed."""
    c = cfg.copy()
    if feedforward is not None:
        c.controller.feedforward = bool(feedforward)
    return closed_loop_ss(operating_point(c, pose, payload), loop_breaks)


def closed_loop_ss(op: OperatingPoint, loop_breaks: bool = False):
    """The interconnected discrete closed loop of `linear_model` at an operating point."""
    import control as ct

    lin = op.controller
    dt = op.dt_s
    ff = bool(op.cfg.controller.feedforward)
    P = ct.sample_system(_plant_ss(op), dt, "zoh", name="plant")
    delay = ct.ss(
        np.zeros((2, 2)),
        np.eye(2),
        np.eye(2),
        np.zeros((2, 2)),
        dt,
        inputs=["uc1", "uc4"],
        outputs=["ud1", "ud4"] if loop_breaks else ["u1", "u4"],
        name="delay",
    )
    parts = [P, delay]
    if loop_breaks:
        add = np.hstack([np.eye(2), np.eye(2)])
        parts.append(ct.ss([], [], [], add, dt, inputs=["ud1", "ud4", "d1", "d4"], outputs=["u1", "u4"], name="d_u"))
        parts.append(
            ct.ss([], [], [], add, dt, inputs=["Fdp1", "Fdp4", "dF1", "dF4"], outputs=["Fd1", "Fd4"], name="d_F")
        )
    fd_out = "Fdp" if loop_breaks else "Fd"
    if ff:
        parts.append(
            ct.ss(
                [],
                [],
                [],
                np.hstack([np.asarray(lin.id_position), np.asarray(lin.id_velocity), np.asarray(lin.id_acceleration)]),
                dt,
                inputs=["r1", "r4", "rd1", "rd4", "rdd1", "rdd4"],
                outputs=["Fff1", "Fff4"],
                name="id_ff",
            )
        )
        # Ḟ_ff as the C++ code forms it: (F_ff[k] − F_ff[k−1]) / T
        parts.append(
            ct.ss(
                np.zeros((2, 2)),
                np.eye(2),
                -np.eye(2) / dt,
                np.eye(2) / dt,
                dt,
                inputs=["Fff1", "Fff4"],
                outputs=["Fffdot1", "Fffdot4"],
                name="id_ff_rate",
            )
        )
        parts.append(
            ct.ss(
                [],
                [],
                [],
                np.hstack([np.diag(lin.flow_velocity), np.diag(lin.flow_force_rate)]),
                dt,
                inputs=["rd1", "rd4", "Fffdot1", "Fffdot4"],
                outputs=["uff1", "uff4"],
                name="flow_ff",
            )
        )

    for i, a in enumerate(("1", "4")):
        pl = lin.pid[i]
        Bp, Cp, Dp = np.asarray(pl.B), np.asarray(pl.C).reshape(1, 3), np.asarray(pl.D).reshape(1, 3)
        cols = [0, 1, 2] if ff else [0, 1]
        ins = [f"r{a}", f"s{a}", f"Fff{a}"] if ff else [f"r{a}", f"s{a}"]
        parts.append(
            ct.ss(pl.A, Bp[:, cols], Cp, Dp[:, cols], dt, inputs=ins, outputs=[f"{fd_out}{a}"], name=f"pid{a}")
        )
        kf = float(lin.force_gain_per_n[i])
        if ff:
            force = ct.ss(
                [],
                [],
                [],
                [[kf, -kf, 1.0]],
                dt,
                inputs=[f"Fd{a}", f"Fm{a}", f"uff{a}"],
                outputs=[f"uc{a}"],
                name=f"force{a}",
            )
        else:
            force = ct.ss(
                [], [], [], [[kf, -kf]], dt, inputs=[f"Fd{a}", f"Fm{a}"], outputs=[f"uc{a}"], name=f"force{a}"
            )
        parts.append(force)
    inputs = ["r1", "r4", "rd1", "rd4", "rdd1", "rdd4"] if ff else ["r1", "r4"]
    if loop_breaks:
        inputs += ["d1", "d4", "dF1", "dF4"]
    return ct.interconnect(parts, inputs=inputs, outputs=["s1", "s4", "u1", "u4", "Fd1", "Fd4"], name="closed_loop")


def reference_response(sys, axis: int, freqs_hz) -> np.ndarray:
    """Complex s/s_ref of `axis` at freqs_hz for a sine on that axis alone, combining the r, ṙ, r̈ inputs of a
    feed-forward model (ṙ = jω·r, r̈ = −ω²·r); for a feedback-alone model, the r → s entry."""
    import control as ct

    w = 2 * np.pi * np.asarray(freqs_hz, dtype=float)
    h = lambda j: ct.frequency_response(sys[axis, j], w).complex.ravel()  # noqa: E731
    if sys.ninputs == 2:
        return h(axis)
    return h(axis) + 1j * w * h(2 + axis) - w**2 * h(4 + axis)
