"""Commissioning: zero the length transducers on the cylinders' end stops.

A transducer's zero is found where the true length is known: at an end stop. :func:`zeroing_sweep` builds the
reference a rig runs for it. One actuator at a time (the other held at the centre pose) traverses to a few
millimetres short of a stop, creeps onto it at a low, constant speed, overshoots it by `overtravel_m` (so that the
cylinder meets its stop whatever its zero error, up to that much), dwells, and returns. Every move starts and
ends at rest with cosine-blended velocity, far inside the planner's velocity and acceleration limits. The
supervisor runs it with ``end_stop_overtravel_m`` (commissioning only) so that the reference may pass the stops.

:func:`estimate_zero` reads the zero errors off the log of that run, from what a rig logs (the calibrated length
readings and the chamber pressures). The contact is where the measured hydraulic force A_cap·p_cap − A_rod·p_rod
leaves its creeping value F_creep (the load, friction and cushion then; unchanged at contact but for the
friction's and the cushion's share of a creep this slow) towards the stop. The stop is stiff but not rigid:
pressed on with the contact force F − F_creep it gives (F − F_creep)/k_stop, so in contact

    reading = stop + zero error + (F − F_creep) / k_stop,

a straight line in the force. Its intercept, fitted over the contact, is stop + zero error, and its slope gives the
stop's stiffness, so the estimate does not lean on the described ``end_stop_stiffness_npm`` (reported beside
it). Each stop gives one estimate per transducer; their mean is the zero error, their difference a check of the
transducer's gain against the described stroke (reported, not used).

:func:`zero_sensors` runs the sweep on the simulated plant (the configuration's [truth], with any injected zero
error) and estimates; its ``config`` is the configuration with [sensors] ``displacement_offset_m`` updated (the
calibration the controller's I/O subtracts) and the [truth] zero error cleared.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..settings import Config

__all__ = ["Sweep", "Zeroing", "estimate_zero", "zero_sensors", "zeroing_sweep"]

_ENDS = ("min", "max")


@dataclass
class Sweep:
    t: np.ndarray  # (N,) s, from 0 at the controller rate
    s: np.ndarray  # (N, 2) reference lengths, m
    s_dot: np.ndarray  # (N, 2) m/s
    s_ddot: np.ndarray  # (N, 2) m/s²
    centre_m: np.ndarray  # (2,) lengths of the centre pose the sweep starts from, returns to and holds
    legs: list  # per stop: axis, end ("min"/"max"), stop_m; sample indices creep_from, creep_to, dwell_to
    creep_mps: float
    overtravel_m: float


def _blend_move(distance_m: float, speed_mps: float, blend_s: float, dt_s: float) -> np.ndarray:
    """Positions (from 0 to `distance_m`, sign included) of a move at constant `speed_mps` whose speed rises
    and falls along half-cosines of `blend_s` (shorter for a move too short for both): at rest at both ends."""
    d = abs(distance_m)
    if d == 0:
        return np.zeros(1)
    blend = min(blend_s, d / speed_mps)  # a short move is all blends
    cruise = d / speed_mps - blend
    total = cruise + 2 * blend
    t = np.arange(0.0, total + dt_s / 2, dt_s)
    v = np.full(t.size, speed_mps)
    up, down = t < blend, t > total - blend
    v[up] = speed_mps * 0.5 * (1 - np.cos(np.pi * t[up] / blend))
    v[down] = speed_mps * 0.5 * (1 - np.cos(np.pi * (total - t[down]) / blend))
    x = np.concatenate([[0.0], np.cumsum(0.5 * (v[1:] + v[:-1]) * dt_s)])
    x *= d / x[-1]  # the trapezoid rule's residue spread over the move: it ends exactly at the distance
    return math.copysign(1.0, distance_m) * x


def zeroing_sweep(
    cfg: Config | None = None,
    *,
    pose=(0.0, 0.0),
    creep_mps: float = 0.002,
    approach_m: float = 0.004,
    overtravel_m: float = 0.0015,
    traverse_mps: float = 0.02,
    dwell_s: float = 0.4,
    settle_s: float = 1.0,
) -> Sweep:
    """The zeroing reference: for actuator 1 then 4, to the lower then the upper end stop and back to the centre
    pose (`pose`: roll, pitch, rad). Each stop is approached at `traverse_mps` to `approach_m` short of it, then
    at `creep_mps` to `overtravel_m` past it, held `dwell_s`, and left. `settle_s` of rest at the start and
    between legs. Raises ValueError naming a bad argument."""
    from ..mechanism import Mechanism

    cfg = Config.default() if cfg is None else cfg
    for name, v, lo, hi in (
        ("creep_mps", creep_mps, 1e-4, 0.02),
        ("approach_m", approach_m, 1e-3, 0.05),
        ("overtravel_m", overtravel_m, 1e-4, 0.0045),
        ("traverse_mps", traverse_mps, 1e-3, 0.1),
        ("dwell_s", dwell_s, 0.05, 10.0),
        ("settle_s", settle_s, 0.1, 10.0),
    ):
        if not (isinstance(v, int | float) and math.isfinite(v) and lo <= v <= hi):
            raise ValueError(f"{name} must be in [{lo:g}, {hi:g}], got {v!r}")
    if (approach_m - overtravel_m) / creep_mps < 1.0:
        raise ValueError(
            f"approach_m − overtravel_m ({approach_m - overtravel_m:g} m) must take at least 1 s at creep_mps "
            f"({creep_mps:g} m/s): the estimate reads the creeping force before any contact the zero error allows"
        )
    dt = 1.0 / float(cfg.controller.rate_hz)
    mech = Mechanism(cfg.mechanism)
    centre = np.asarray(mech.inverse(float(pose[0]), float(pose[1])), dtype=float).reshape(2)
    ends = mech.end_stops  # (2, 2): per actuator, [min, max]
    pieces, legs = [np.tile(centre, (round(settle_s / dt), 1))], []
    n = pieces[0].shape[0]

    def add(axis: int, offsets: np.ndarray, base: np.ndarray) -> None:
        nonlocal n
        p = np.tile(base, (offsets.size, 1))
        p[:, axis] += offsets
        pieces.append(p[1:])
        n += offsets.size - 1

    for axis in range(2):
        for end in _ENDS:
            stop = float(ends[axis, 0 if end == "min" else 1])
            toward = -1.0 if end == "min" else 1.0
            here = centre.copy()
            add(axis, _blend_move(stop - toward * approach_m - centre[axis], traverse_mps, 1.0, dt), here)
            here[axis] = stop - toward * approach_m
            creep_from = n
            add(axis, _blend_move(toward * (approach_m + overtravel_m), creep_mps, 0.25, dt), here)
            creep_to = n
            here[axis] = stop + toward * overtravel_m
            add(axis, np.zeros(round(dwell_s / dt) + 1), here)
            dwell_to = n
            add(axis, _blend_move(centre[axis] - here[axis], traverse_mps, 1.0, dt), here)
            here[axis] = centre[axis]
            add(axis, np.zeros(round(settle_s / dt) + 1), here)
            legs.append(
                {
                    "axis": axis,
                    "end": end,
                    "stop_m": stop,
                    "creep_from": creep_from,
                    "creep_to": creep_to,
                    "dwell_to": dwell_to,
                }
            )
    s = np.concatenate(pieces)
    s_dot = np.gradient(s, dt, axis=0, edge_order=2)
    s_ddot = np.gradient(s_dot, dt, axis=0, edge_order=2)
    return Sweep(np.arange(s.shape[0]) * dt, s, s_dot, s_ddot, centre, legs, float(creep_mps), float(overtravel_m))


def supervisor_for(cfg: Config, sweep: Sweep) -> Config:
    """A copy of `cfg` whose supervisor lets the sweep's reference pass the end stops by its overtravel (plus
    0.5 mm, so that the reference is never the one clamped): commissioning only."""
    from ..mechanism import Mechanism

    c = cfg.copy()
    over = sweep.overtravel_m + 0.5e-3
    ends = Mechanism(cfg.mechanism).end_stops
    c.supervisor.end_stop_overtravel_m = over
    c.supervisor.soft_limits = "explicit"
    c.supervisor.soft_min_m = (ends[:, 0] - over).tolist()
    c.supervisor.soft_max_m = (ends[:, 1] + over).tolist()
    return c


@dataclass
class Zeroing:
    displacement_offset_m: np.ndarray  # (2,) the new [sensors] displacement_offset_m: calibration + found, m
    found_m: np.ndarray  # (2,) the zero error the sweep found beyond the calibration it ran with, m
    stops: list  # per stop: actuator, end, stop_m, reading_m, contact_force_n, zero_error_m, stiffness, spread_m
    stroke_error_m: np.ndarray  # (2,) upper-stop estimate less lower-stop estimate: a gain check, m
    config: Config  # `cfg` with [sensors] displacement_offset_m updated and the [truth] zero error cleared
    log: dict = field(default_factory=dict)  # the run's t, s_ref, s_measured, pressure_measured (zero_sensors)

    def table(self) -> list[dict]:
        return [dict(r) for r in self.stops]


def _force(model, pressure_measured: np.ndarray, axis: int) -> np.ndarray:
    """The measured hydraulic force A_cap·p_cap − A_rod·p_rod, with the areas of the controller's model (the C++
    ServoModel: what the rig is described as), N."""
    a = model.axis(axis)
    return a.area_cap_m2 * pressure_measured[:, 2 * axis] - a.area_rod_m2 * pressure_measured[:, 2 * axis + 1]


def estimate_zero(log, cfg: Config, sweep: Sweep, *, contact_force_n: float = 300.0) -> Zeroing:
    """The zero errors from the log of `sweep` run on the rig configured by `cfg` (a SimulationResult, or
    :func:`loadersim.harness.identify.read_log`'s dict). Raises ValueError naming the stop where the reading shows
    no contact (a zero error beyond the overtravel, or a log of another run)."""
    from ..simulator import STATES, fault_names

    get = (lambda k: log.get(k)) if isinstance(log, dict) else (lambda k: getattr(log, k, None))
    t, r, p = np.asarray(get("t")), np.asarray(get("s_measured")), np.asarray(get("pressure_measured"))
    dt = 1.0 / float(cfg.controller.rate_hz)
    if t.size != sweep.t.size:
        raise ValueError(f"the log has {t.size} samples, the zeroing sweep {sweep.t.size}: not a log of this sweep")
    s_ref = get("s_ref")
    if s_ref is not None and np.max(np.abs(np.asarray(s_ref) - sweep.s)) > 1e-6:
        raise ValueError("the log's reference is not the zeroing sweep's (by more than 1 µm): not a log of this sweep")
    state, faults = get("state"), get("faults")
    if faults is not None and np.any(np.asarray(faults) != 0):
        k = int(np.flatnonzero(np.asarray(faults))[0])
        raise ValueError(
            f"the sweep faulted at t = {t[k] - t[0]:.3f} s ({', '.join(fault_names(int(faults[k])))}): zero from a "
            "clean run"
        )
    if state is not None and np.any(np.asarray(state) != STATES.index("ENGAGED")):
        k = int(np.flatnonzero(np.asarray(state) != STATES.index("ENGAGED"))[0])
        raise ValueError(
            f"the sweep left ENGAGED at t = {t[k] - t[0]:.3f} s ({STATES[int(state[k])]}): zero from a clean run"
        )
    if not (np.all(np.isfinite(r)) and np.all(np.isfinite(p))):
        raise ValueError("the log holds non-finite length or pressure readings: zeroing needs a clean run")
    from ..sizing import servo_model

    model = servo_model(cfg)
    win = max(round(0.02 / dt), 1)  # 20 ms: the measured force, averaged over the pressure noise
    stops, per_axis = [], {0: {}, 1: {}}
    for leg in sweep.legs:
        i, end, stop = leg["axis"], leg["end"], leg["stop_m"]
        toward = -1.0 if end == "min" else 1.0
        a, b = leg["creep_from"], leg["creep_to"]
        force = _force(model, p, i)
        # contact: the hydraulic force leaves its creeping value towards the stop by more than `contact_force_n`
        # (its 20 ms mean: the pressure noise averaged out). The reading alone does not show it sharply: pressed
        # on by the loop's stiffness, the stop gives way at a fraction of the creep speed.
        base = slice(a + round(0.3 / dt), a + round(0.6 / dt))
        f0 = float(np.median(force[base]))
        smooth = np.convolve(force[a:b], np.ones(win) / win, mode="valid")
        off = np.flatnonzero(toward * (smooth - f0) > contact_force_n)
        off = off[off > round(0.6 / dt)]
        if off.size == 0:
            raise ValueError(
                f"actuator {(1, 4)[i]}, {end} end stop: no contact through the whole creep (the force never rose by "
                f"{contact_force_n:g} N): a zero error beyond the overtravel ({1e3 * sweep.overtravel_m:g} mm)? "
                "Zero with a larger overtravel_m"
            )
        contact = a + int(off[0])  # the first 20 ms window that has risen
        pre = slice(contact - round(0.3 / dt), contact - round(0.05 / dt))
        f_creep = float(np.median(force[pre]))
        # in contact: from 50 ms after it to the end of the dwell (the reference starts back after it)
        span = slice(contact + round(0.05 / dt), leg["dwell_to"])
        d_force = force[span] - f_creep
        if d_force.size < 100 or np.ptp(d_force) < 10 * contact_force_n:
            raise ValueError(
                f"actuator {(1, 4)[i]}, {end} end stop: too little contact to read (the force rose by "
                f"{np.ptp(d_force) if d_force.size else 0.0:.0f} N over {d_force.size} samples)"
            )
        slope, intercept = np.polyfit(d_force, r[span, i], 1)  # reading = stop + zero + ΔF / k
        z = float(intercept - stop)
        est = r[span, i] - intercept - slope * d_force  # the line's residuals
        per_axis[i][end] = z
        stops.append(
            {
                "actuator": (1, 4)[i],
                "end": end,
                "stop_m": stop,
                "contact_at_s": float(t[contact] - t[0]),
                "reading_m": float(np.median(r[span, i])),
                "contact_force_n": float(np.median(force[span]) - f_creep),
                "zero_error_m": z,
                "stop_stiffness_npm": float(1.0 / slope) if slope > 0 else math.inf,
                "described_stiffness_npm": float(cfg.hydraulics.cylinder[i].end_stop_stiffness_npm),
                "spread_m": float(np.std(est)),
                "samples": int(est.size),
            }
        )
    found = np.array([0.5 * (per_axis[i]["min"] + per_axis[i]["max"]) for i in range(2)])
    stroke = np.array([per_axis[i]["max"] - per_axis[i]["min"] for i in range(2)])
    new = np.asarray(cfg.sensors.displacement_offset_m, dtype=float) + found
    c = cfg.copy()
    c.sensors.displacement_offset_m = new.tolist()
    c.truth.displacement_offset_m = [0.0, 0.0]
    c.source = f"{cfg.source}, zeroed"
    return Zeroing(new, found, stops, stroke, c)


def zero_sensors(cfg: Config | None = None, **sweep_args) -> Zeroing:
    """Zero the simulated rig: run :func:`zeroing_sweep` (its keyword arguments) closed loop on the plant `cfg`
    describes, [truth] included (inject a zero error with ``truth.displacement_offset_m``), and estimate. The run
    must end ENGAGED without a fault; the result's ``log`` holds what the estimate read."""
    from ..simulator import Simulator, fault_names

    cfg = Config.default() if cfg is None else cfg
    sweep = zeroing_sweep(cfg, **sweep_args)
    res = Simulator(supervisor_for(cfg, sweep)).run(sweep.t, sweep.s, sweep.s_dot, sweep.s_ddot)
    if not res.ok or res.events["faults"]:
        raise RuntimeError(
            f"the zeroing sweep stopped: status {res.status}, faults {fault_names(res.events['faults'])}"
        )
    z = estimate_zero(res, cfg, sweep)
    z.log = {"t": res.t, "s_ref": res.s_ref, "s_measured": res.s_measured, "pressure_measured": res.pressure_measured}
    return z
