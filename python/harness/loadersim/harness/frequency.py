"""Closed-loop frequency response of one axis on the nonlinear simulation, by stepped sines.

Each frequency is its own simulation (independent, so they run in parallel threads: the C++ loop releases
the GIL). The platform starts at rest at the pose; the reference is pose + amplitude·sin(ωt) on the chosen
actuator (the other holds), with consistent ṡ and s̈; after a settling time the response is fitted by least
squares to a + b·sin ωt + c·cos ωt over whole periods. Sensor noise is switched off for the measurement (it
would only add variance); everything else is the configured loop, supervisor included.
"""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor

import numpy as np

from ..settings import Config
from ..simulator import Simulator

__all__ = ["first_crossing_hz", "measure_frequency_response", "measurement_simulator"]


def _one(
    sim: Simulator,
    s0: np.ndarray,
    axis: int,
    f_hz: float,
    amplitude_m: float,
    settle_periods: int,
    measure_periods: int,
    settle_s: float = 0.0,
    measure_s: float = 0.0,
) -> tuple[float, float, str]:
    dt = sim.dt_s
    w = 2 * np.pi * f_hz
    # whole periods: at least the counts given, and at least the durations given
    p_settle = max(settle_periods, int(np.ceil(settle_s * f_hz - 1e-9)))
    p_measure = max(measure_periods, int(np.ceil(measure_s * f_hz - 1e-9)))
    n_settle = round(p_settle / f_hz / dt)
    n_measure = round(p_measure / f_hz / dt)
    t = np.arange(n_settle + n_measure) * dt
    s = np.tile(s0, (t.size, 1))
    sd = np.zeros_like(s)
    sdd = np.zeros_like(s)
    s[:, axis] += amplitude_m * np.sin(w * t)
    sd[:, axis] = amplitude_m * w * np.cos(w * t)
    sdd[:, axis] = -amplitude_m * w * w * np.sin(w * t)
    r = sim.run(t, s, s_ref_dot=sd, s_ref_ddot=sdd)
    final = r.state_names()[-1]
    ev = r.events
    governed = sum(ev["clamp_position"]) + sum(ev["clamp_velocity"]) + sum(ev["clamp_acceleration"])
    if final == "ENGAGED" and governed:
        final = "ENGAGED, governed"  # a supervisor limit acted: not a measurement of the servo loop alone
    tt, y = t[n_settle:], r.s[n_settle:, axis] - s0[axis]
    basis = np.column_stack([np.sin(w * tt), np.cos(w * tt), np.ones_like(tt)])
    b, c, _ = np.linalg.lstsq(basis, y, rcond=None)[0]
    return float(np.hypot(b, c) / amplitude_m), float(np.degrees(np.arctan2(c, b))), final


def measurement_simulator(cfg: Config, payload: float = 1.0, feedforward: bool = True) -> Simulator:
    """The Simulator a measurement runs on: `cfg` (with the payload factor applied to the machine described:
    `Config.with_payload`), the feed-forward on or off, the sensor noise off."""
    c = cfg.with_payload(payload) if payload != 1.0 else cfg.copy()
    c.controller.feedforward = bool(feedforward)
    c.sensors.displacement_noise_m = 0.0
    c.sensors.pressure_noise_pa = 0.0
    return Simulator(c)


def measure_frequency_response(
    cfg: Config,
    axis: int,
    freqs_hz,
    amplitude_m: float = 0.002,
    pose=(0.0, 0.0),
    payload: float = 1.0,
    feedforward: bool = True,
    settle_periods: int = 2,
    measure_periods: int = 2,
    workers: int = 2,
    strict: bool = True,
    sim: Simulator | None = None,
    settle_s: float = 0.5,
    measure_s: float = 1.0,
):
    """Gain (s/s_ref, absolute) and phase (deg) of `axis` (0: actuator 1, 1: actuator 4) at `freqs_hz` (Hz),
    measured on the nonlinear C++ loop at `pose` = (roll, pitch) rad with the payload factor (mass and inertia
    scaled together; `Config.with_payload`), the configuration's truth as its plant. Returns (freqs_hz, gain,
    phase_deg). A point where the supervisor left ENGAGED or one of its limits acted is not a measurement of the
    servo loop: with `strict` it raises RuntimeError, otherwise that point's gain and phase are NaN (and
    `first_crossing_hz` skips it). `sim`: a `measurement_simulator(cfg, payload, feedforward)` built already.
    Each frequency settles for whole periods, at least `settle_periods` and `settle_s` (the loop's slowest mode,
    the integral corner, has decayed well within 0.5 s), then is fitted over at least `measure_periods` and
    `measure_s`: a least-squares fit over whole periods of a steady response needs no more."""
    if axis not in (0, 1):
        raise ValueError(f"axis must be 0 (actuator 1) or 1 (actuator 4), got {axis!r}")
    freqs = np.asarray(freqs_hz, dtype=float)
    if freqs.ndim != 1 or freqs.size == 0 or np.any(~np.isfinite(freqs)) or np.any(freqs <= 0):
        raise ValueError("freqs_hz must be a non-empty 1-D array of positive frequencies")
    if not (np.isfinite(amplitude_m) and amplitude_m > 0):
        raise ValueError(f"amplitude_m must be positive, got {amplitude_m!r}")
    sim = measurement_simulator(cfg, payload, feedforward) if sim is None else sim
    from ..mechanism import Mechanism

    s0 = Mechanism(sim.cfg.mechanism).inverse(float(pose[0]), float(pose[1]))
    with ThreadPoolExecutor(max_workers=max(1, workers)) as ex:
        results = list(
            ex.map(
                lambda f: _one(
                    sim, s0, axis, float(f), amplitude_m, settle_periods, measure_periods, settle_s, measure_s
                ),
                freqs,
            )
        )
    valid = np.array([final == "ENGAGED" for _, _, final in results])
    if strict and not valid.all():
        k = int(np.argmin(valid))
        raise RuntimeError(f"at {freqs[k]:g} Hz the supervisor acted ({results[k][2]}): lower the amplitude")
    gain = np.array([g if ok else np.nan for (g, _, _), ok in zip(results, valid, strict=True)])
    phase = np.array([p if ok else np.nan for (_, p, _), ok in zip(results, valid, strict=True)])
    return freqs, gain, phase


def first_crossing_hz(freqs_hz, gain, dbdrop: float = -3.0, reference_gain: float | None = None) -> float:
    """First frequency where the gain falls below the reference times 10^(dbdrop/20), interpolated in
    log-frequency and dB between the bracketing samples; inf if it never does within the data. The reference is
    `reference_gain`, or, if None, the gain at the lowest frequency."""
    f = np.asarray(freqs_hz, dtype=float)
    g = np.asarray(gain, dtype=float)
    keep = np.isfinite(g)  # points the supervisor spoiled are left out
    f, g = f[keep], g[keep]
    if f.size == 0:
        return float("nan")
    g_db = 20 * np.log10(g)
    level = (g_db[0] if reference_gain is None else 20 * np.log10(reference_gain)) + dbdrop
    below = np.flatnonzero(g_db < level)
    if below.size == 0:
        return float("inf")
    k = int(below[0])
    if k == 0:
        return float(f[0])
    x0, x1 = np.log(f[k - 1]), np.log(f[k])
    y0, y1 = g_db[k - 1], g_db[k]
    return float(np.exp(x0 + (level - y0) * (x1 - x0) / (y1 - y0)))
