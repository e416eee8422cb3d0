"""Model-based tuning of the servo gains over the operating grid (issue 4).

The decision variables are, per axis, the inner force gain K_F, the outer crossover ωc = K_F·Kp·Kq/A1 (at low
frequency the force loop turns the cylinder into a velocity source, so it is this product, not Kp alone, that
sets the speed of the position loop), the integral corner ωi = Ki/Kp, the derivative time Td = Kd/Kp and the
derivative filter τ: ten numbers, searched in log coordinates within bounds. The objective is the worst-case
closed-loop bandwidth (first −3 dB crossing of s_i/r_i, feedback alone, linear loop) over every operating point:
pose × payload × bulk modulus. At every point the linear loop must have

    PM ≥ 45°, GM ≥ 6 dB, Ms ≤ 1.7   with the loop broken at each valve input (all others closed) and at each
                                    position loop (inner loop closed)
    peak |s_i/r_i| ≤ 1.4,  ζ ≥ 0.15 for every closed-loop pole.

The feed-forward figures at 8 Hz (gain within ±1 dB, lag ≤ 15°, nominal bulk modulus) are reported at every
point. `Constraints(enforce_ff=True)` makes them constraints as well (see Constraints).

Constraints enter as a penalty: a sum of normalised violations over the points, added to a step, so an
infeasible candidate always scores worse than a feasible one. The search works on an active set of points: to
begin with, every pose at the extreme payloads and bulk moduli. Round 1 polishes the starting gains (Nelder–Mead),
runs a differential evolution seeded with them, and polishes its best member. After each round every point of the
grid is checked, and the worst failing ones join the active set. A later round starts with a local repair and
falls back to the global search only if the repair fails. This goes on until the whole grid passes or the rounds
run out. The search works to slightly tighter limits than the constraints, so that the final check on a denser
frequency grid does not fail by a hair. Last, the flow feed-forward gain of each axis is chosen on a grid within
±15 % of its exact value, 1: the one that minimises the worst |dB| error of s/s_ref with feed-forward over
0.5–8 Hz at the nominal-βe points.
"""

from __future__ import annotations

import csv
import json
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path

import numpy as np

from ..settings import Config
from .fastloop import INPUTS, OUTPUTS, AxisGainVector, PointModel, closed_loop, frequency_response
from .frequency import first_crossing_hz
from .grid import operating_poses
from .margins import LoopMetrics, figures, metric_freqs

__all__ = [
    "Constraints",
    "PointFigures",
    "TuneResult",
    "apply_gains",
    "build_points",
    "evaluate",
    "tune",
    "write_tune_report",
]


@dataclass(frozen=True)
class Constraints:
    pm_deg: float = 45.0
    gm_db: float = 6.0
    ms: float = 1.7
    peak_t: float = 1.4
    zeta: float = 0.15
    # with feed-forward, at 8 Hz, at the nominal bulk modulus: |gain| within ff_gain_db, lag at most ff_lag_deg
    ff_gain_db: float = 1.0
    ff_lag_deg: float = 15.0
    # Whether the optimiser enforces the feed-forward figures (otherwise they are only reported). Off by default:
    # with the compressibility part of the flow feed-forward the shipped gains meet them everywhere, and the
    # extra feed-forward evaluations slow the search by half.
    enforce_ff: bool = False

    def ff_violation(self, r_8hz: np.ndarray) -> float:
        """Normalised violation of the feed-forward figures; r_8hz the complex s/s_ref per axis at 8 Hz."""
        db = 20 * np.log10(np.abs(r_8hz))
        lag = -np.degrees(np.angle(r_8hz))
        v = np.sum(np.maximum(0.0, (np.abs(db) - self.ff_gain_db) / self.ff_gain_db))
        v += np.sum(np.maximum(0.0, (lag - self.ff_lag_deg) / self.ff_lag_deg))
        return float(v)

    def violation(self, m: LoopMetrics) -> float:
        """Sum of the normalised violations (0 when every constraint holds)."""
        v = 0.0
        v += sum(max(0.0, (self.pm_deg - p) / self.pm_deg) for p in m.pm_deg)
        v += sum(max(0.0, (self.gm_db - g) / self.gm_db) for g in m.gm_db)
        v += sum(max(0.0, (x - self.ms) / self.ms) for x in m.ms)
        v += max(0.0, (m.peak_t - self.peak_t) / self.peak_t)
        v += max(0.0, (self.zeta - m.zeta_min) / self.zeta) * 4.0  # an unstable or ringing mode weighs most
        return float(v)


@dataclass
class PointFigures:
    name: str
    roll_deg: float
    pitch_deg: float
    payload: float
    bulk_modulus_gpa: float
    bandwidth_hz: list  # per axis (1, 4), linear loop, feedback alone
    metrics: LoopMetrics
    ff_gain_db_8hz: list = field(default_factory=lambda: [np.nan, np.nan])  # with feed-forward, per axis
    ff_phase_deg_8hz: list = field(default_factory=lambda: [np.nan, np.nan])
    ff_max_abs_db_8hz: list = field(default_factory=lambda: [np.nan, np.nan])  # worst |dB| over 0.5–8 Hz
    meets: bool = False  # the loop constraints (margins, Ms, peak |T|, ζ)
    ff_meets: bool | None = None  # the feed-forward figures at 8 Hz (None: not required here, βe not nominal)


_BREAKS = (("u1", "d1"), ("u4", "d4"), ("Fd1", "dF1"), ("Fd4", "dF4"))  # valve 1, valve 4, position 1, position 4
_S_PAIRS = [(OUTPUTS.index(o), INPUTS.index(i)) for o, i in _BREAKS]
_T_PAIRS = [(OUTPUTS.index(f"s{a}"), INPUTS.index(f"r{a}")) for a in ("1", "4")]
_BW_HZ = np.logspace(np.log10(0.5), np.log10(100.0), 160)


def evaluate(pm: PointModel, gains, n_freqs: int = 600, constraints: Constraints = Constraints()) -> PointFigures:
    """The figures of the linear loop at one point with the given gains (one AxisGainVector per axis)."""
    sys_fb = closed_loop(pm, gains, feedforward=False)
    w = metric_freqs(pm.dt_s, n_freqs)
    H = frequency_response(sys_fb, w, pm.dt_s)
    S = [H[:, o, i] for o, i in _S_PAIRS]
    T = [H[:, o, i] for o, i in _T_PAIRS]
    m = figures(S, T, np.linalg.eigvals(sys_fb[0]), pm.dt_s)
    Hb = frequency_response(sys_fb, 2 * np.pi * _BW_HZ, pm.dt_s, inputs=[0, 1], outputs=[0, 1])
    bw = [first_crossing_hz(_BW_HZ, np.abs(Hb[:, a, a]), reference_gain=1.0) for a in range(2)]  # T(0) = 1
    return PointFigures(
        pm.name,
        float(np.degrees(pm.pose[0])),
        float(np.degrees(pm.pose[1])),
        pm.payload,
        pm.bulk_modulus_pa / 1e9,
        bw,
        m,
        meets=constraints.violation(m) == 0.0,
    )


_FF_HZ = np.linspace(0.5, 8.0, 16)


def _ff_response(pm: PointModel, gains, f_hz=_FF_HZ) -> np.ndarray:
    """(len(f), 2): s_i/s_ref,i with feed-forward for a sine on axis i alone (r, ṙ = jωr, r̈ = −ω²r)."""
    sys_ff = closed_loop(pm, gains, feedforward=True)
    w = 2 * np.pi * np.asarray(f_hz)
    H = frequency_response(sys_ff, w, pm.dt_s, inputs=list(range(6)), outputs=[0, 1])
    out = np.empty((len(w), 2), dtype=complex)
    for a in range(2):
        out[:, a] = H[:, a, a] + 1j * w * H[:, a, 2 + a] - w**2 * H[:, a, 4 + a]
    return out


def build_points(
    cfg: Config, payloads=(0.8, 1.0, 1.2), bulk_moduli_pa=(0.7e9, 1.0e9, 1.4e9), poses=None, workers: int = 2
) -> list[PointModel]:
    """The PointModels of the operating grid: poses (default: the 9 of `operating_poses`) × payloads × bulk
    moduli."""
    poses = operating_poses(cfg) if poses is None else poses
    jobs = [(n, (r, p), pl, b) for n, r, p in poses for pl in payloads for b in bulk_moduli_pa]
    with ThreadPoolExecutor(max_workers=max(1, workers)) as ex:
        return list(ex.map(lambda j: PointModel.build(cfg, j[1], j[2], j[3], name=j[0]), jobs))


# ---- decision vector, per axis (log10): K_F (1/N); the outer crossover ωc = K_F·Kp·(Kq/A1), rad/s (at low
# frequency the force loop makes the cylinder a velocity source, so Kp alone does not set the speed of the
# position loop); ωi = Ki/Kp, rad/s; Td = Kd/Kp, s; τ, s ------------------------------------------------------
_BOUNDS_PER_AXIS = [
    (-6.5, -4.0),  # K_F, 1/N
    (np.log10(2 * np.pi * 1.0), np.log10(2 * np.pi * 40.0)),  # ωc, rad/s
    (-1.0, 2.5),  # ωi, rad/s
    (-5.0, -2.0),  # Td, s
    (-4.0, -2.0),  # τ, s
]


def _decode(x: np.ndarray, ff: list, velocity_gain: np.ndarray) -> list:
    """velocity_gain: Kq/A1 per axis at the reference point, (m/s) per unit valve command."""
    out = []
    for a in range(2):
        lkf, lwc, lwi, ltd, ltau = x[5 * a : 5 * a + 5]
        kf = 10**lkf
        kp = 10**lwc / (kf * velocity_gain[a])
        out.append(AxisGainVector(kp, kp * 10**lwi, kp * 10**ltd, 10**ltau, kf, *ff[a]))
    return out


def _encode(g: list, velocity_gain: np.ndarray) -> np.ndarray:
    x = []
    for a in range(2):
        kd = max(g[a].kd, g[a].kp * 1e-5)
        x += [
            np.log10(g[a].force_gain_per_n),
            np.log10(g[a].force_gain_per_n * g[a].kp * velocity_gain[a]),
            np.log10(max(g[a].ki / g[a].kp, 0.1)),
            np.log10(kd / g[a].kp),
            np.log10(g[a].tau_s),
        ]
    lo = np.array([b[0] for b in _BOUNDS_PER_AXIS] * 2)
    hi = np.array([b[1] for b in _BOUNDS_PER_AXIS] * 2)
    return np.clip(np.array(x), lo, hi)


def _figures(x, points, ff, vgain, constraints, n_freqs) -> tuple[float, float]:
    """(worst bandwidth over the points, Hz; summed violation) of decision vector x."""
    gains = _decode(x, ff, vgain)
    worst_bw = np.inf
    viol = 0.0
    for pm in points:
        f = evaluate(pm, gains, n_freqs, constraints)
        worst_bw = min(worst_bw, *f.bandwidth_hz)
        viol += constraints.violation(f.metrics)
        if constraints.enforce_ff and _nominal(pm):
            viol += constraints.ff_violation(_ff_response(pm, gains, [8.0])[0])
    return worst_bw, viol


def _nominal(pm: PointModel) -> bool:
    return abs(pm.bulk_modulus_pa - 1.0e9) < 1.0


def _score(x, points, ff, vgain, constraints, n_freqs) -> float:
    worst_bw, viol = _figures(x, points, ff, vgain, constraints, n_freqs)
    # feasible candidates rank by bandwidth alone; infeasible ones always below every feasible one
    return -min(worst_bw, 100.0) / 8.0 + (10.0 + 10.0 * viol if viol > 0 else 0.0)


@dataclass
class TuneResult:
    gains: list  # AxisGainVector per axis
    config: Config  # the input configuration with the tuned gains
    points: list  # PointFigures over the whole grid, with the tuned gains
    feasible: bool  # every point meets every constraint
    worst_bandwidth_hz: float
    active_points: list  # names of the points the optimiser worked on (pose/payload/β)
    evaluations: int
    seconds: float
    constraints: Constraints = field(default_factory=Constraints)
    feedforward_search: dict = field(default_factory=dict)  # per axis: k_flow, small-signal dB, large-signal error
    large_signal_error: list = field(default_factory=list)  # per axis, fraction of the reference RMS


def apply_gains(cfg: Config, gains) -> Config:
    """A copy of cfg with the controller gains replaced (kt, the back-calculation gain, is kept)."""
    out = cfg.copy()
    axes = list(out.controller.axis)
    for a in range(2):
        g, ax = gains[a], axes[a]
        pid = ax.position
        pid.kp, pid.ki, pid.kd, pid.tau_s = g.kp, g.ki, g.kd, g.tau_s
        ax.position = pid
        ax.force_gain_per_n = g.force_gain_per_n
        ax.flow_ff_gain, ax.id_ff_gain = g.flow_ff_gain, g.id_ff_gain
    out.controller.axis = axes
    return out


def _label(pm: PointModel) -> str:
    return f"{pm.name}/m{pm.payload:g}/β{pm.bulk_modulus_pa / 1e9:g}"


def _initial_active(points: list, with_nominal: bool = False) -> list:
    """Every pose at the extreme payloads × the extreme bulk moduli (where the margins and the damping are worst)
    and, `with_nominal`, the nominal one (where the feed-forward figures are required)."""
    pls = [p.payload for p in points]
    bs = [p.bulk_modulus_pa for p in points]
    act = [
        p
        for p in points
        if p.payload in (min(pls), max(pls))
        and (p.bulk_modulus_pa in (min(bs), max(bs)) or (with_nominal and _nominal(p)))
    ]
    return act or points[:1]


# The flow feed-forward gain is searched on a grid around its exact value, 1 (docs/controller.md). The small-signal
# figure comes from the linear loop. Large-signal tracking is what a gain below 1 costs, and the linear loop
# cannot show it, so each candidate is also run on the nonlinear C++ loop: the 2 Hz, 20 / 15 mm sine of
# tests/cpp/test_closed_loop.cpp (the paper's dominant band, at the stroke the workspace needs). Its RMS error
# must stay within LARGE_SIGNAL_ERROR of the reference RMS.
_FLOW_FF_GRID = np.linspace(0.85, 1.15, 13)
LARGE_SIGNAL_HZ = 2.0
LARGE_SIGNAL_AMPLITUDE_M = (0.020, 0.015)
LARGE_SIGNAL_ERROR = 0.02


def large_signal_error(cfg: Config) -> np.ndarray:
    """RMS tracking error / reference RMS per axis (2), nonlinear C++ loop with feed-forward, in the middle:
    LARGE_SIGNAL_HZ sines of LARGE_SIGNAL_AMPLITUDE_M on both axes at once, faded in over 0.5 s, scored over
    1–3 s."""
    from ..mechanism import Mechanism
    from ..simulator import Simulator

    sim = Simulator(cfg)
    t = np.arange(round(3.0 / sim.dt_s)) * sim.dt_s
    s0 = Mechanism(cfg.mechanism).inverse(0.0, 0.0)
    w = 2 * np.pi * LARGE_SIGNAL_HZ
    amp = np.asarray(LARGE_SIGNAL_AMPLITUDE_M)
    fade = np.clip(t / 0.5, 0.0, 1.0)
    r = s0 + np.outer(np.sin(w * t) * fade, amp)
    res = sim.run(t, r)
    if not res.ok:
        return np.full(2, np.inf)
    k = t >= 1.0
    return np.sqrt(np.mean((res.s[k] - r[k]) ** 2, axis=0)) / (amp / np.sqrt(2))


def _tune_ff(cfg: Config, points: list, gains: list, grid=_FLOW_FF_GRID) -> tuple[list, dict]:
    """Flow feed-forward gain per axis (the ID gain kept at its value): among the grid values whose large-signal
    error stays within LARGE_SIGNAL_ERROR, the one that minimises the worst |dB| of s/s_ref with feed-forward
    at 8 Hz over the nominal-βe points (linear loop). Returns the gains and a record of the search."""
    nominal = [p for p in points if abs(p.bulk_modulus_pa - 1e9) < 1.0] or points
    out = list(gains)
    record = {}
    for a in range(2):
        rows = []
        for k in grid:
            trial = list(out)
            trial[a] = replace(trial[a], flow_ff_gain=float(k))
            small = max(abs(float(20 * np.log10(np.abs(_ff_response(p, trial, [8.0])[0, a])))) for p in nominal)
            large = float(large_signal_error(apply_gains(cfg, trial))[a])
            rows.append((float(k), small, large))
        ok = [r for r in rows if r[2] <= LARGE_SIGNAL_ERROR]
        pick = min(ok, key=lambda r: r[1]) if ok else min(rows, key=lambda r: r[2])
        out[a] = replace(out[a], flow_ff_gain=pick[0])
        record[f"actuator{'14'[a]}"] = [
            {"flow_ff_gain": k, "worst_abs_db_8hz": sm, "large_signal_error_fraction": lg} for k, sm, lg in rows
        ]
    return out, record


def _grid_figures(points, gains, constraints, workers) -> list:
    def one(pm):
        f = evaluate(pm, gains, 600, constraints)
        r = _ff_response(pm, gains)
        db = 20 * np.log10(np.abs(r))
        f.ff_gain_db_8hz = [float(db[-1, a]) for a in range(2)]
        f.ff_phase_deg_8hz = [float(np.degrees(np.angle(r[-1, a]))) for a in range(2)]
        f.ff_max_abs_db_8hz = [float(np.max(np.abs(db[:, a]))) for a in range(2)]
        if _nominal(pm):  # the feed-forward requirement holds at the nominal bulk modulus
            f.ff_meets = constraints.ff_violation(r[-1]) == 0.0
        return f

    with ThreadPoolExecutor(max_workers=max(1, workers)) as ex:
        return list(ex.map(one, points))


def _simplex(x: np.ndarray, step: float) -> np.ndarray:
    """A Nelder–Mead start simplex of `step` decades along each coordinate (scipy's default, 5 % of each value,
    is a factor of 2 or more on these log coordinates)."""
    return np.vstack([x, x + step * np.eye(len(x))])


def _reference_velocity_gain(points: list) -> np.ndarray:
    """Kq/A1 per axis, (m/s) per unit valve command, at the middle pose, nominal payload and bulk modulus (or
    the first point): the scale that turns the crossover coordinate into Kp."""
    ref = [p for p in points if p.name == "middle"] or points
    ref.sort(key=lambda p: (abs(p.payload - 1.0), abs(p.bulk_modulus_pa - 1e9)))
    return 1.0 / ref[0].flow_scale


def tune(
    cfg: Config,
    poses=None,
    payloads=(0.8, 1.0, 1.2),
    bulk_moduli_pa=(0.7e9, 1.0e9, 1.4e9),
    constraints: Constraints = Constraints(),
    tune_feedforward: bool = True,
    rounds: int = 4,
    maxiter: int = 15,
    popsize: int = 8,
    polish_iter: int = 400,
    seed: int = 1,
    workers: int = 2,
    n_freqs_search: int = 160,
    progress: bool = False,
) -> TuneResult:
    """Tune both axes' gains over the grid; returns the gains, the config carrying them and the per-point
    figures (600-point frequency grid). `poses` defaults to the 9 grid poses ((name, roll, pitch) tuples, rad).
    The configuration's own gains are a member of the first population, so a config whose gains already meet
    the constraints comes back no worse. Deterministic for a given seed."""
    from scipy.optimize import differential_evolution, minimize

    t0 = time.perf_counter()
    # the search works to slightly tighter limits, so that the final check on the 600-point frequency grid
    # (the optimiser uses n_freqs_search points) does not fail by a hair at a point it pushed to a boundary.
    # The margins are a few times the largest grid difference seen (Ms 0.002, peak |T| 2e-5, PM/GM 0.02); ζ
    # comes from the eigenvalues, which no frequency grid changes.
    strict = replace(
        constraints,
        pm_deg=constraints.pm_deg + 0.2,
        gm_db=constraints.gm_db + 0.05,
        ms=constraints.ms - 0.006,
        peak_t=constraints.peak_t - 0.002,
    )
    points = build_points(cfg, payloads, bulk_moduli_pa, poses, workers)
    start = [AxisGainVector.from_config(cfg, a) for a in range(2)]
    ff = [(g.flow_ff_gain, g.id_ff_gain) for g in start]
    vgain = _reference_velocity_gain(points)
    active = _initial_active(points, constraints.enforce_ff)
    bounds = _BOUNDS_PER_AXIS * 2
    lo, hi = np.array([b[0] for b in bounds]), np.array([b[1] for b in bounds])
    best = _encode(start, vgain)
    evals = 0
    pool = ThreadPoolExecutor(max_workers=max(1, workers))
    try:
        for rnd in range(rounds):
            count, seen = [0], [np.inf]  # evaluations; best score seen this round

            def show(rnd=rnd, count=count, seen=seen, active=active):
                sc = seen[0]
                state = f"worst bandwidth {-8 * sc:.2f} Hz" if sc < 0 else "constraints not met yet"
                print(
                    f"\r  round {rnd + 1}/{rounds}: {len(active)} active points, {count[0]} evaluations, {state}   ",
                    end="",
                    file=sys.stderr,
                    flush=True,
                )

            def cost(x, active=active, count=count, seen=seen):
                count[0] += 1
                sc = _score(np.clip(x, lo, hi), active, ff, vgain, strict, n_freqs_search)
                seen[0] = min(seen[0], sc)
                if progress and count[0] % 20 == 0:
                    show()
                return sc

            def report(xk, convergence=0.0):
                if progress:
                    show()

            def search(x0, rnd=rnd):
                res = differential_evolution(
                    cost,
                    bounds,
                    x0=x0,
                    maxiter=maxiter,
                    popsize=popsize,
                    seed=seed + rnd,
                    tol=1e-6,
                    polish=False,
                    init="sobol",
                    callback=report,
                    workers=pool.map,
                    updating="deferred",
                )
                return res.x if res.fun <= cost(x0) else x0

            def violation(x, active=active):
                return _figures(np.clip(x, lo, hi), active, ff, vgain, strict, n_freqs_search)[1]

            def polish(x0):  # Nelder–Mead copes with the max/min kinks of the objective; one restart from its
                x = x0  # own result re-opens a simplex that collapsed against a constraint
                if cost(x) > 0:  # infeasible: first walk into the feasible set on the violation alone

                    def feasible(intermediate_result):
                        if intermediate_result.fun <= 0.0:
                            raise StopIteration

                    rep = minimize(
                        violation,
                        x,
                        method="Nelder-Mead",
                        callback=feasible,
                        options={"maxfev": polish_iter, "fatol": 0.0, "initial_simplex": _simplex(x, 0.02)},
                    )
                    if rep.fun < violation(x):
                        x = np.clip(rep.x, lo, hi)
                for _ in range(2):
                    loc = minimize(
                        cost,
                        x,
                        method="Nelder-Mead",
                        options={
                            "maxfev": polish_iter // 2,
                            "xatol": 1e-4,
                            "fatol": 1e-5,
                            "initial_simplex": _simplex(x, 0.05),
                        },
                    )

                    if loc.fun <= cost(x):
                        x = np.clip(loc.x, lo, hi)
                return x

            # a global search first; in later rounds a local repair for the points just added, and the global
            # search again only if the repair leaves a constraint broken
            # (the starting gains are polished first: a start that misses by a little seeds the population with
            # a feasible member)
            best = polish(search(polish(best))) if rnd == 0 else polish(best)
            if cost(best) > 0 and rnd > 0:
                best = polish(search(best))
            evals += count[0]
            if progress:
                show()
                print(file=sys.stderr)
            gains = _decode(best, ff, vgain)
            fails = [(_figures(best, [p], ff, vgain, strict, 600)[1], p) for p in points]
            new = sorted(((v, p) for v, p in fails if v > 0 and p not in active), key=lambda t: -t[0])
            if not new:
                break
            active = active + [p for _, p in new[:4]]  # the worst failing points join the active set
    finally:
        pool.shutdown()
    gains = _decode(best, ff, vgain)
    ff_search = {}
    if tune_feedforward:
        gains, ff_search = _tune_ff(cfg, points, gains)
    figs = _grid_figures(points, gains, constraints, workers)
    return TuneResult(
        gains=gains,
        config=apply_gains(cfg, gains),
        points=figs,
        feasible=all(f.meets for f in figs),
        worst_bandwidth_hz=float(min(min(f.bandwidth_hz) for f in figs)),
        active_points=[_label(p) for p in active],
        evaluations=evals,
        seconds=time.perf_counter() - t0,
        constraints=constraints,
        feedforward_search=ff_search,
        large_signal_error=[float(x) for x in large_signal_error(apply_gains(cfg, gains))],
    )


def write_tune_report(result: TuneResult, out_dir) -> dict:
    """gains.toml (the [controller] section, for `Config.with_gains` and `loadersim-controller --gains`),
    tune.csv (per point), tune.json (everything) and tune.png (margins and bandwidth per point)."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    files = {"gains": result.config.write_gains(out / "gains.toml")}
    breaks = ("valve1", "valve4", "position1", "position4")
    with open(out / "tune.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(
            ["pose", "roll_deg", "pitch_deg", "payload", "bulk_modulus_gpa", "bandwidth_hz_1", "bandwidth_hz_4"]
            + [f"pm_deg_{b}" for b in breaks]
            + [f"gm_db_{b}" for b in breaks]
            + [f"ms_{b}" for b in breaks]
            + [
                "peak_t",
                "zeta_min",
                "ff_gain_db_8hz_1",
                "ff_gain_db_8hz_4",
                "ff_phase_deg_8hz_1",
                "ff_phase_deg_8hz_4",
                "meets_loop_constraints",
                "meets_ff_8hz",
            ]
        )
        for p in result.points:
            m = p.metrics
            w.writerow(
                [
                    p.name,
                    f"{p.roll_deg:.2f}",
                    f"{p.pitch_deg:.2f}",
                    p.payload,
                    p.bulk_modulus_gpa,
                    *p.bandwidth_hz,
                    *m.pm_deg,
                    *m.gm_db,
                    *m.ms,
                    m.peak_t,
                    m.zeta_min,
                    *p.ff_gain_db_8hz,
                    *p.ff_phase_deg_8hz,
                    p.meets,
                    "" if p.ff_meets is None else p.ff_meets,
                ]
            )
    files["csv"] = out / "tune.csv"
    doc = {
        "gains": [asdict(g) for g in result.gains],
        "feasible": result.feasible,
        "worst_bandwidth_hz": result.worst_bandwidth_hz,
        "constraints": asdict(result.constraints),
        "active_points": result.active_points,
        "evaluations": result.evaluations,
        "seconds": result.seconds,
        "source": result.config.source,
        "large_signal_error_fraction": result.large_signal_error,
        "feedforward_search": result.feedforward_search,
        "points": [asdict(p) for p in result.points],
    }
    (out / "tune.json").write_text(json.dumps(doc, indent=2, default=float, allow_nan=True))
    files["json"] = out / "tune.json"
    files["png"] = _plot(result, out / "tune.png")
    return files


def _plot(result: TuneResult, path: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    c = result.constraints
    pts = result.points
    x = np.arange(len(pts))
    fig, ax = plt.subplots(5, 1, figsize=(12, 12), sharex=True)
    ax[0].plot(x, [p.bandwidth_hz[0] for p in pts], "o", label="actuator 1")
    ax[0].plot(x, [p.bandwidth_hz[1] for p in pts], "s", label="actuator 4")
    ax[0].axhline(8.0, color="k", ls="--", lw=1, label="8 Hz")
    ax[0].set_ylabel("−3 dB bandwidth, Hz")
    panels = [
        (1, "phase margin, deg", lambda m: m.pm_deg, c.pm_deg),
        (2, "gain margin, dB", lambda m: m.gm_db, c.gm_db),
        (3, "Ms (peak |S|), –", lambda m: m.ms, c.ms),
    ]
    labels = ("valve 1", "valve 4", "position 1", "position 4")
    for k, ylabel, get, lim in panels:
        for j, lab in enumerate(labels):
            ax[k].plot(x, [min(get(p.metrics)[j], 60.0) for p in pts], ".", label=lab)
        ax[k].axhline(lim, color="k", ls="--", lw=1)
        ax[k].set_ylabel(ylabel)
    ax[4].plot(x, [p.metrics.zeta_min for p in pts], "o", label="ζ_min")
    ax[4].plot(x, [p.metrics.peak_t for p in pts], "s", label="peak |T|")
    ax[4].axhline(c.zeta, color="C0", ls="--", lw=1)
    ax[4].axhline(c.peak_t, color="C1", ls="--", lw=1)
    ax[4].set_ylabel("ζ_min, –  /  peak |T|, –")
    ax[4].set_xticks(x)
    ax[4].set_xticklabels([f"{p.name} m{p.payload:g} β{p.bulk_modulus_gpa:g}" for p in pts], rotation=90, fontsize=6)
    ax[4].set_xlabel("operating point (pose, payload factor, bulk modulus GPa)")
    for a in ax:
        a.grid(True, alpha=0.3)
        a.legend(fontsize=7, loc="upper right")
    ax[0].set_title("linear loop with the tuned gains over the operating grid (dashed: the constraints)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
