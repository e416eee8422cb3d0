"""Commissioning: excite the rig, and identify its plant from the log.

- :func:`excitation` builds a safe identification reference: a multisine about a pose, in both actuators at
  once, with Schroeder phases (a low crest factor) per axis, flat in velocity over its band, faded in and out so
  that it starts and ends at rest, and kept inside the planner's stroke, velocity and acceleration limits
  (``governor_limits``): if the amplitude asked would break one, the call says which and by how much.
- :func:`identify` fits the four `[truth]` factors (payload, bulk modulus, valve gain, friction) to a closed-loop
  log by output error: the closed loop is simulated on the log's reference with a candidate plant (the
  controller as configured, the sensors without noise or quantisation), and scipy.optimize.least_squares,
  started at the description, matches the simulated valve
  commands, chamber pressures and lengths to the logged ones. It reads only what a rig logs: the reference, the
  measured lengths, the measured pressures and the valve commands (``SimulationResult``, or the controller
  binary's CSV log read back by :func:`read_log`).

The confidence intervals are the wider of the Jacobian's at the optimum, s²·(JᵀJ)⁻¹, widened by the residuals'
autocorrelation (Bartlett's effective sample count, since neighbouring samples of a closed-loop log are not
independent), and a block jackknife. docs/controller.md gives the acceptance and coverage figures.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..settings import Config

__all__ = ["Excitation", "Identified", "excitation", "identify", "read_log"]

PARAMETERS = ("payload", "bulk_modulus", "valve_gain", "friction")
# the residual channels and the scale each is divided by (what one unit of misfit is worth)
_SCALES = {"valve": 0.01, "pressure": 1e5, "s": 1e-5}


@dataclass
class Excitation:
    t: np.ndarray  # (N,) s, from 0 at the controller rate
    s: np.ndarray  # (N, 2) reference lengths, m
    s_dot: np.ndarray  # (N, 2) m/s
    s_ddot: np.ndarray  # (N, 2) m/s²
    centre_m: np.ndarray  # (2,) the lengths of the pose it is about
    frequencies_hz: np.ndarray  # the multisine's lines
    peak_velocity_mps: np.ndarray  # (2,)
    peak_accel_mps2: np.ndarray  # (2,)


def excitation(
    cfg: Config | None,
    duration_s: float,
    *,
    pose=(0.0, 0.0),
    amplitude_m: float = 0.004,
    band_hz=(0.3, 15.0),
    seed: int = 0,
    fade_s: float = 0.5,
) -> Excitation:
    """A multisine of `duration_s` about `pose` (roll, pitch, rad) with peak amplitude `amplitude_m` per
    actuator, lines from `band_hz[0]` to `band_hz[1]` (a 1/f amplitude law: flat in velocity), Schroeder phases
    rotated by `seed`, faded in and out over `fade_s`. Raises ValueError naming the limit it would break."""
    from ..mechanism import Mechanism
    from ..planner import governor_limits

    cfg = Config.default() if cfg is None else cfg
    if not (isinstance(duration_s, int | float) and math.isfinite(duration_s) and duration_s > 2 * fade_s + 1.0):
        raise ValueError(f"duration_s must exceed twice fade_s plus 1 s, got {duration_s!r}")
    lo, hi = (float(b) for b in band_hz)
    if not (0 < lo < hi):
        raise ValueError(f"band_hz must be (low, high) with 0 < low < high, got {band_hz!r}")
    if not (math.isfinite(amplitude_m) and amplitude_m > 0):
        raise ValueError(f"amplitude_m must be positive, got {amplitude_m!r}")
    rate = float(cfg.controller.rate_hz)
    if hi >= rate / 4:
        raise ValueError(f"band_hz: {hi:g} Hz is too close to the controller's {rate:g} Hz")
    mech = Mechanism(cfg.mechanism)
    centre = np.asarray(mech.inverse(float(pose[0]), float(pose[1])), dtype=float).reshape(2)
    n = round(duration_s * rate)
    t = np.arange(n) / rate
    df = 1.0 / (duration_s - 2 * fade_s)  # lines an integer number of cycles over the steady part
    f = np.arange(math.ceil(lo / df), math.floor(hi / df) + 1) * df
    if f.size < 2:
        raise ValueError(f"band_hz {band_hz!r} holds fewer than two lines at {df:g} Hz spacing")
    k = np.arange(1, f.size + 1)
    rng = np.random.default_rng(seed)
    window = np.clip(np.minimum(t, t[-1] - t) / fade_s, 0.0, 1.0)
    window = 0.5 - 0.5 * np.cos(np.pi * window)  # raised-cosine fades
    s = np.empty((n, 2))
    for axis in range(2):
        phase = -np.pi * k * (k - 1) / f.size + rng.uniform(0, 2 * np.pi)  # Schroeder, rotated per axis
        amp = 1.0 / f  # flat velocity
        x = (amp[None, :] * np.sin(2 * np.pi * t[:, None] * f[None, :] + phase[None, :])).sum(axis=1)
        s[:, axis] = centre[axis] + amplitude_m * window * x / np.max(np.abs(x))
    s_dot = np.gradient(s, 1.0 / rate, axis=0, edge_order=2)
    s_ddot = np.gradient(s_dot, 1.0 / rate, axis=0, edge_order=2)
    lim = governor_limits(cfg, mech)
    v, a = np.max(np.abs(s_dot), axis=0), np.max(np.abs(s_ddot), axis=0)
    for i, name in enumerate(("actuator 1", "actuator 4")):
        if s[:, i].min() < lim["s_min_m"][i] or s[:, i].max() > lim["s_max_m"][i]:
            raise ValueError(
                f"amplitude_m = {amplitude_m:g} m about pose {tuple(pose)}: {name} leaves its stroke window "
                f"[{lim['s_min_m'][i]:.4f}, {lim['s_max_m'][i]:.4f}] m"
            )
        if v[i] > lim["v_max_mps"][i]:
            raise ValueError(
                f"amplitude_m = {amplitude_m:g} m: {name}'s peak velocity {v[i]:.3f} m/s exceeds the planner's "
                f"{lim['v_max_mps'][i]:.3f} m/s; lower the amplitude or the band's top"
            )
        if a[i] > lim["a_max_mps2"][i]:
            raise ValueError(
                f"amplitude_m = {amplitude_m:g} m: {name}'s peak acceleration {a[i]:.2f} m/s² exceeds the "
                f"planner's {lim['a_max_mps2'][i]:.2f} m/s²; lower the amplitude or the band's top"
            )
    return Excitation(t, s, s_dot, s_ddot, centre, f, v, a)


@dataclass
class Identified:
    payload: float
    bulk_modulus: float
    valve_gain: float
    friction: float
    ci: dict  # parameter → (low, high), 95 %
    config: Config  # the configuration whose description is the identified plant (its [truth] nominal)
    frequency_hz: np.ndarray = field(default_factory=lambda: np.zeros(0))
    measured_response: np.ndarray = field(default_factory=lambda: np.zeros((0, 2), complex))  # s_meas / s_ref
    fitted_response: np.ndarray = field(default_factory=lambda: np.zeros((0, 2), complex))
    coherence: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    cost: float = math.nan
    evaluations: int = 0

    def factors(self) -> dict:
        return {k: getattr(self, k) for k in PARAMETERS}


def read_log(path) -> dict:
    """A closed-loop log written by ``loadersim-controller --out`` read back: t, s_ref, s_measured,
    pressure_measured, valve (the columns :func:`identify` uses), and state and faults where the log has them.
    Missing columns are an error naming them."""
    from pathlib import Path

    path = Path(path)
    header, line_no = None, 0
    with open(path) as fh:
        for line in fh:
            line_no += 1
            if not line.startswith("#"):
                header = line.strip().split(",")
                break
    if header is None:
        raise ValueError(f"{path}: no header line")
    need = {
        "t": ["t_s"],
        "s_ref": ["s1_ref_m", "s4_ref_m"],
        "s_measured": ["s1_measured_m", "s4_measured_m"],
        "pressure_measured": ["p1_cap_measured_pa", "p1_rod_measured_pa", "p4_cap_measured_pa", "p4_rod_measured_pa"],
        "valve": ["valve1", "valve4"],
    }
    missing = [c for cols in need.values() for c in cols if c not in header]
    if missing:
        raise ValueError(f"{path}:{line_no}: the log has no column(s) {', '.join(missing)}")
    data = np.loadtxt(path, delimiter=",", comments="#", skiprows=line_no)
    data = np.atleast_2d(data)
    out = {k: data[:, [header.index(c) for c in cols]] for k, cols in need.items()}
    out["t"] = out["t"][:, 0]
    for k in ("state", "faults"):  # the supervisor's, when the log has them (the binary's does)
        if k in header:
            out[k] = data[:, header.index(k)].astype(np.int64)
    return out


def _log_of(result) -> dict:
    if isinstance(result, dict):
        return result
    return {
        "t": result.t,
        "s_ref": result.s_ref,
        "s_measured": result.s_measured,
        "pressure_measured": result.pressure_measured,
        "valve": result.valve,
    }


def _simulate(cfg: Config, factors: dict, log: dict):
    from ..simulator import Simulator

    # The sensor model without its noise and without its quantisation: both are measurement errors of zero mean,
    # and a quantised model makes the misfit a staircase in the factors (steps of about 0.1 % in friction at the
    # 1 µm and 100 Pa resolutions), which the finite-difference Jacobian reads as local minima.
    c = cfg.with_truth(**factors)
    c.sensors.displacement_noise_m = 0.0
    c.sensors.pressure_noise_pa = 0.0
    c.sensors.displacement_resolution_m = 0.0
    c.sensors.pressure_resolution_pa = 0.0
    t = log["t"] - log["t"][0]
    return Simulator(c).run(t, log["s_ref"])


def _residual(res, log: dict, m) -> np.ndarray:
    parts = [
        (res.valve[m] - log["valve"][m]) / _SCALES["valve"],
        (res.pressure_measured[m] - log["pressure_measured"][m]) / _SCALES["pressure"],
        (res.s_measured[m] - log["s_measured"][m]) / _SCALES["s"],
    ]
    return np.concatenate([p.ravel() for p in parts])


def _effective_fraction(r: np.ndarray, max_lag: int = 200) -> float:
    """n_eff / n of a residual sequence by Bartlett's formula, 1 / (1 + 2·Σρ_k) over the positive lags."""
    x = r - r.mean()
    v = float(x @ x)
    if v <= 0:
        return 1.0
    rho = [float(x[:-k] @ x[k:]) / v for k in range(1, min(max_lag, x.size - 1))]
    total = 0.0
    for q in rho:  # up to the first non-positive correlation
        if q <= 0:
            break
        total += q
    return 1.0 / (1.0 + 2.0 * total)


def identify(
    result,
    cfg: Config | None = None,
    *,
    start=None,
    skip_s: float = 0.5,
    decimate: int = 4,
    blocks: int = 5,
    max_iterations: int = 100,
) -> Identified:
    """Fit the plant's payload, bulk modulus, valve gain and friction (factors on `cfg`'s description) to the
    closed-loop log `result` (a SimulationResult, or :func:`read_log`'s dict). `start`: initial factors (default
    all 1, the description). The first `skip_s` of the log is left out of the
    misfit; every `decimate`-th sample is used; each fit stops after `max_iterations` steps (each costs five
    simulations of the closed loop: the point and a finite-difference Jacobian), each jackknife refit, started at
    the estimate, after three.

    The 95 % intervals are the wider of two: the Jacobian's, s²·(JᵀJ)⁻¹ with the residuals' effective sample count;
    and a block jackknife, the fit repeated with each of `blocks` consecutive stretches of the log left out, which
    also holds what the log's noise does through the closed loop. Their coverage is measured over random truths
    and noise by scripts/identify_coverage.py (docs/controller.md)."""
    from scipy.optimize import least_squares

    cfg = Config.default() if cfg is None else cfg
    log = _log_of(result)
    n = log["t"].size
    dt = float(np.median(np.diff(log["t"])))
    if abs(dt - 1.0 / cfg.controller.rate_hz) > 1e-9:
        raise ValueError(f"the log's step {dt:g} s is not the controller's {1.0 / cfg.controller.rate_hz:g} s")
    if not all(k in log for k in ("t", "s_ref", "s_measured", "pressure_measured", "valve")):
        raise ValueError("the log needs t, s_ref, s_measured, pressure_measured and valve")
    first = round(skip_s / dt)
    if n - first < 100 * decimate:
        raise ValueError(f"the log is too short to identify from ({n} samples)")
    samples = np.arange(first, n, int(decimate))
    x0 = np.array([1.0 if start is None else float(start.get(k, 1.0)) for k in PARAMETERS])
    lo, hi = np.array([0.2, 0.1, 0.2, 0.05]), np.array([5.0, 10.0, 5.0, 10.0])  # [truth]'s ranges, about
    evals = [0]
    cache: dict = {}

    def residual(x, idx):
        key = tuple(np.round(x, 12))
        if key not in cache:  # one simulation serves every block selection
            evals[0] += 1
            res = _simulate(cfg, dict(zip(PARAMETERS, x, strict=True)), log)
            cache.clear()
            cache[key] = res
        res = cache[key]
        if not res.ok:  # the candidate plant failed: a large, smooth misfit
            return np.full(idx.size * 8, 1e3)
        return _residual(res, log, idx)

    def fit(idx, x_start, max_nfev=None):
        # factors, not their logs: least_squares' relative finite-difference step needs x away from 0
        return least_squares(
            lambda x: residual(x, idx),
            x_start,
            bounds=(lo, hi),
            diff_step=2e-3,
            xtol=1e-3,
            ftol=1e-7,
            x_scale="jac",
            max_nfev=max_nfev,
        )

    sol = fit(samples, x0, max_nfev=max_iterations)
    est = dict(zip(PARAMETERS, sol.x, strict=True))
    # the Jacobian's intervals, widened for the residuals' autocorrelation
    r = sol.fun
    p = sol.x.size
    s2 = float(r @ r) / max(r.size - p, 1)
    try:
        cov = s2 * np.linalg.inv(sol.jac.T @ sol.jac) / _effective_fraction(r)
        half = 1.96 * np.sqrt(np.diag(cov))
    except np.linalg.LinAlgError:
        half = np.full(p, np.inf)
    # the block jackknife
    jk = []
    for b in np.array_split(samples, blocks):
        keep = np.setdiff1d(samples, b, assume_unique=True)
        jk.append(fit(keep, sol.x, max_nfev=3).x)
    jk = np.array(jk)
    half_jk = 1.96 * np.sqrt((blocks - 1) / blocks * np.sum((jk - jk.mean(axis=0)) ** 2, axis=0))
    half = np.maximum(half, half_jk)
    ci = {k: (float(sol.x[i] - half[i]), float(sol.x[i] + half[i])) for i, k in enumerate(PARAMETERS)}
    ident = _describe(cfg, est)
    f, h_meas, coh = _response(log["t"], log["s_ref"], log["s_measured"])
    fitted = _simulate(cfg, est, log)
    _, h_fit, _ = _response(log["t"], log["s_ref"], fitted.s_measured)
    return Identified(
        **est,
        ci=ci,
        config=ident,
        frequency_hz=f,
        measured_response=h_meas,
        fitted_response=h_fit,
        coherence=coh,
        cost=float(sol.cost),
        evaluations=evals[0],
    )


def _describe(cfg: Config, est: dict) -> Config:
    """A copy of `cfg` whose description is the plant with the factors `est` and whose [truth] is nominal."""
    from .. import _core

    c = cfg.copy()
    truth = _core.PlantTruth()
    for k, v in est.items():
        setattr(truth, k, float(v))
    c.mechanism, c.hydraulics = _core.apply_truth(truth, c.mechanism, c.hydraulics)
    c.truth = _core.PlantTruth()
    c.source = f"{cfg.source}, identified"
    return c


def _response(t, u, y, seg_s: float = 4.0):
    from scipy import signal

    fs = 1.0 / float(np.median(np.diff(t)))
    nper = min(int(seg_s * fs), t.size)
    out_h, out_c = [], []
    for i in range(2):
        f, pxy = signal.csd(u[:, i] - u[:, i].mean(), y[:, i] - y[:, i].mean(), fs=fs, nperseg=nper)
        _, pxx = signal.welch(u[:, i] - u[:, i].mean(), fs=fs, nperseg=nper)
        _, c = signal.coherence(u[:, i], y[:, i], fs=fs, nperseg=nper)
        out_h.append(np.where(pxx > 0, pxy / np.where(pxx > 0, pxx, 1.0), np.nan))
        out_c.append(c)
    return f, np.column_stack(out_h), np.column_stack(out_c)
