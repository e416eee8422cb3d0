"""Linear model of the servo loop at one operating point (pose, payload), built analytically from the parameters
the C++ plant and controller use, as python-control systems with named signals.

Plant, per actuator i, small deviations about rest at the pose (continuous time):
    spool        ẍv = ωv²·(u − xv) − 2ζv·ωv·ẋv
    flows        q1 = Kq1·xv − Kc·δp1,  q2 = −Kq2·xv − Kc·δp2,  Kc = 2·Kc0 (null leakage, both lands)
                 Kq = Kv·(√Δp_in + √Δp_out)/2: the mean of the metering slopes either side of null (the land
                 that opens differs with the sign of xv; zero lap)
    chambers     δṗ1 = βe/V1·(q1 − A1·δṡ − C_il·(δp1 − δp2)),  δṗ2 = βe/V2·(q2 + A2·δṡ + C_il·(δp1 − δp2))
    mechanics    M·δs̈ = δF − K·δs,  δF_i = A1·δp1 − A2·δp2 − b·δṡ_i
                 M the actuator-space mass matrix and K = ∂F_static/∂s (central differences of the inverse
                 dynamics at rest), both from the kinematics core; Coulomb and Stribeck friction are left out
                 (they are what a small-signal amplitude of a few mm keeps small against the inertial force).
Operating pressures are the C++ rest state at the pose (`Simulator.run` starts there).
The plant is sampled with a zero-order hold at the controller period; the command computed at sample k acts
from k + 1 (a one-sample delay); the controller is pid_model's exact discrete PID plus the inner force loop
u = K_F·(F_d − F_m) + u_ff, with the linearised feed-forwards when asked (see `linear_model`).
"""

from __future__ import annotations

import numpy as np

from ..mechanism import Mechanism
from ..settings import Config
from ..simulator import Simulator
from ..sizing import _areas, _valve_gain
from .pid_model import pid_statespace

__all__ = ["linear_model", "linear_plant", "reference_response"]


def _rest_pressures(cfg: Config, s0: np.ndarray) -> np.ndarray:
    sim = Simulator(cfg)
    t = np.arange(2) * sim.dt_s
    return sim.run(t, np.tile(s0, (2, 1)), np.zeros((2, 2)), np.zeros((2, 2))).pressure[0]


def _operating_point(cfg: Config, pose, payload: float):
    """(scaled config, s0, M, K = ∂F_static/∂s, rest pressures (4)) at the pose."""
    c = cfg.with_payload(payload)
    mech = Mechanism(c.mechanism)
    s0 = mech.inverse(float(pose[0]), float(pose[1]))
    M = mech.mass_matrix(s0)
    h = 1e-6
    K = np.zeros((2, 2))
    zero = [0.0, 0.0]
    for j in range(2):
        d = np.zeros(2)
        d[j] = h
        K[:, j] = (mech.inverse_dynamics(s0 + d, zero, zero) - mech.inverse_dynamics(s0 - d, zero, zero)) / (2 * h)
    return c, s0, M, K, _rest_pressures(c, s0)


def linear_plant(cfg: Config, pose=(0.0, 0.0), payload: float = 1.0):
    """Continuous-time StateSpace of the plant: inputs u (valve commands, 2), outputs s (2, deviations, m) and
    F_m (2, hydraulic forces A1·p1 − A2·p2, deviations, N). States per actuator: xv, ẋv, p1, p2; then s, ṡ."""
    return _plant_at(_operating_point(cfg, pose, payload))


def _plant_at(op):
    import control as ct

    c, s0, M, K, p = op
    sup = c.hydraulics.supply
    PS, PT, beta = sup.supply_pressure_pa, sup.tank_pressure_pa, sup.bulk_modulus_pa
    # layout: actuator i → xv 4i, ẋv 4i+1, p1 4i+2, p2 4i+3 ... with 2 actuators that is 0..7; s 8..9; ṡ 10..11
    n = 12
    A = np.zeros((n, n))
    B = np.zeros((n, 2))
    Cs = np.zeros((2, n))
    Cf = np.zeros((2, n))
    Minv = np.linalg.inv(M)
    F_rows = np.zeros((2, n))  # δF as a function of the state
    for i in range(2):
        v, cy = c.hydraulics.valve[i], c.hydraulics.cylinder[i]
        wv = 2 * np.pi * v.bandwidth_hz
        kv = _valve_gain(c, i)
        A1, A2 = _areas(c, i)
        p1, p2 = p[2 * i], p[2 * i + 1]
        kq1 = kv * (np.sqrt(PS - p1) + np.sqrt(p1 - PT)) / 2
        kq2 = kv * (np.sqrt(PS - p2) + np.sqrt(p2 - PT)) / 2
        kc = 2 * v.null_leakage_m3ps_pa
        cil = cy.internal_leakage_m3ps_pa
        V1, V2 = _volumes(c, s0, i)
        xv, xvd, ip1, ip2, isx, isd = 4 * i, 4 * i + 1, 4 * i + 2, 4 * i + 3, 8 + i, 10 + i
        A[xv, xvd] = 1.0
        A[xvd, xv] = -(wv**2)
        A[xvd, xvd] = -2 * v.damping * wv
        B[xvd, i] = wv**2
        A[ip1, xv] = beta / V1 * kq1
        A[ip1, ip1] = -beta / V1 * (kc + cil)
        A[ip1, ip2] = beta / V1 * cil
        A[ip1, isd] = -beta / V1 * A1
        A[ip2, xv] = -beta / V2 * kq2
        A[ip2, ip2] = -beta / V2 * (kc + cil)
        A[ip2, ip1] = beta / V2 * cil
        A[ip2, isd] = beta / V2 * A2
        F_rows[i, ip1], F_rows[i, ip2], F_rows[i, isd] = A1, -A2, -cy.viscous_nspm
        Cs[i, isx] = 1.0
        Cf[i, ip1], Cf[i, ip2] = A1, -A2
    for i in range(2):
        A[8 + i, 10 + i] = 1.0
    A[10:12, :] = Minv @ F_rows
    A[10:12, 8:10] -= Minv @ K
    C = np.vstack([Cs, Cf])
    names = [f"{q}{a}" for a in ("1", "4") for q in ("xv", "xvdot", "pcap", "prod")] + ["s1", "s4", "sd1", "sd4"]
    return ct.ss(A, B, C, np.zeros((4, 2)), inputs=["u1", "u4"], outputs=["s1", "s4", "Fm1", "Fm4"], states=names)


def _volumes(c: Config, s: np.ndarray, i: int) -> tuple[float, float]:
    """Cap and rod chamber volumes of actuator i at the lengths s, m³ (as Plant::volumes inside the stroke)."""
    cy = c.hydraulics.cylinder[i]
    A1, A2 = _areas(c, i)
    lo, hi = c.mechanism.end_stop_min_m[i], c.mechanism.end_stop_max_m[i]
    x = s[i] - lo
    return cy.dead_volume_cap_m3 + A1 * x, cy.dead_volume_rod_m3 + A2 * (hi - lo - x)


def _land_roots(c: Config, p: np.ndarray, i: int) -> tuple[tuple[float, float], tuple[float, float]]:
    """(√d1, √d2) of the cap and rod lands, as the C++ feed-forward takes them (floored at Δp_min), for
    ṡ_ref ≥ 0 and for ṡ_ref < 0, at the pressures p (4)."""
    sup, floor = c.hydraulics.supply, c.controller.min_valve_drop_pa
    PS, PT = sup.supply_pressure_pa, sup.tank_pressure_pa
    p1, p2 = p[2 * i], p[2 * i + 1]
    r = lambda d: float(np.sqrt(max(d, floor)))  # noqa: E731
    return (r(PS - p1), r(p2 - PT)), (r(p1 - PT), r(PS - p2))


def flow_ff_scale(c: Config, p: np.ndarray, i: int) -> float:
    """∂u_ff/∂ṡ_ref of the C++ flow feed-forward (u_ff = k_flow·ṡ·(A1² + A2²)/(Kv·(A1·√d1 + A2·√d2))) at the
    rest pressures p (4), per unit k_flow, averaged over both flow directions (the land drops d1, d2 switch with
    the sign of ṡ_ref), s/m."""
    A1, A2 = _areas(c, i)
    kv = _valve_gain(c, i)
    return float(sum(0.5 * (A1**2 + A2**2) / (kv * (A1 * r1 + A2 * r2)) for r1, r2 in _land_roots(c, p, i)))


def compressibility_ff_scale(c: Config, p: np.ndarray, s0: np.ndarray, i: int) -> float:
    """∂u_ff/∂Ḟ_ff of the C++ flow feed-forward's compressibility part (u = k_flow·Ḟ_ff/(βe·Kv·(A1·√d1/V1 +
    A2·√d2/V2))) at the rest pressures p (4) and the chamber volumes at s0, per unit k_flow, averaged over both
    flow directions, 1/(N/s)."""
    A1, A2 = _areas(c, i)
    V1, V2 = _volumes(c, s0, i)
    k = c.hydraulics.supply.bulk_modulus_pa * _valve_gain(c, i)
    return float(sum(0.5 / (k * (A1 * r1 / V1 + A2 * r2 / V2)) for r1, r2 in _land_roots(c, p, i)))


def linear_model(
    cfg: Config, pose=(0.0, 0.0), payload: float = 1.0, feedforward: bool | None = None, loop_breaks: bool = False
):
    """Discrete closed loop (dt = controller period) assembled with `interconnect` from the ZOH-sampled plant,
    the one-sample command delay, the two PIDs, the force loops and, with feed-forward, the linearised
    inverse-dynamics (F_ff = k_id·(M·δs̈_ref + K·δs_ref)) and flow feed-forwards, u_ff = k_flow·(δṡ_ref·
    `flow_ff_scale` + Ḟ_ff·`compressibility_ff_scale`), Ḟ_ff the backward difference of F_ff and both scales
    the mean over both flow directions. `feedforward` defaults to the configuration's switches.
    Inputs r1, r4 (reference deviations, m) and, with feed-forward, rd1, rd4 (m/s) and rdd1, rdd4 (m/s²);
    outputs s1, s4 (m), u1, u4 (valve commands) and Fd1, Fd4 (force demands, N). With `loop_breaks`, extra
    inputs d1, d4 (added to the valve commands) and dF1, dF4 (added to the force demands) come last: the
    response of u_i to d_i is the input sensitivity 1/(1 + L_i) with the loop broken at that valve input and
    every other loop closed; that of Fd_i to dF_i the same at the position loop, inner loop closed."""
    import control as ct

    ctl = cfg.controller
    ff = ctl.feedforward if feedforward is None else bool(feedforward)
    use_id, use_flow = ff and ctl.id_feedforward, ff and ctl.flow_feedforward
    dt = Simulator(cfg).dt_s
    op = _operating_point(cfg, pose, payload)
    P = ct.sample_system(_plant_at(op), dt, "zoh", name="plant")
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
        c, _, M, K, p = op
        kid = np.diag([ctl.axis[i].id_ff_gain if use_id else 0.0 for i in range(2)])
        parts.append(
            ct.ss(
                [],
                [],
                [],
                np.hstack([kid @ K, np.zeros((2, 2)), kid @ M]),
                dt,
                inputs=["r1", "r4", "rd1", "rd4", "rdd1", "rdd4"],
                outputs=["Fff1", "Fff4"],
                name="id_ff",
            )
        )
        kflow = np.array([ctl.axis[i].flow_ff_gain if use_flow else 0.0 for i in range(2)])
        gflow = kflow * np.array([flow_ff_scale(c, p, i) for i in range(2)])
        gcomp = kflow * np.array([compressibility_ff_scale(c, p, op[1], i) for i in range(2)])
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
                np.hstack([np.diag(gflow), np.diag(gcomp)]),
                dt,
                inputs=["rd1", "rd4", "Fffdot1", "Fffdot4"],
                outputs=["uff1", "uff4"],
                name="flow_ff",
            )
        )

    for i, a in enumerate(("1", "4")):
        ax = ctl.axis[i]
        pid = pid_statespace(ax.position, dt)
        if ff:
            pid = ct.ss(
                pid.A,
                pid.B,
                pid.C,
                pid.D,
                dt,
                inputs=[f"r{a}", f"s{a}", f"Fff{a}"],
                outputs=[f"{fd_out}{a}"],
                name=f"pid{a}",
            )
        else:
            pid = ct.ss(
                pid.A,
                pid.B[:, :2],
                pid.C,
                pid.D[:, :2],
                dt,
                inputs=[f"r{a}", f"s{a}"],
                outputs=[f"{fd_out}{a}"],
                name=f"pid{a}",
            )
        kf = ax.force_gain_per_n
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
        parts += [pid, force]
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
