"""Model-based tuning of the servo gains over the operating grid (issue 4).

The decision variables are, per axis, the inner force gain K_F, the outer crossover ωc = K_F·Kp·Kq/A1 (at low
frequency the force loop turns the cylinder into a velocity source, so it is this product, not Kp alone, that
sets the speed of the position loop), the integral corner ωi = Ki/Kp, the derivative time Td = Kd/Kp and the
derivative filter τ: ten numbers, searched in log coordinates within bounds. The objective is the worst-case
closed-loop bandwidth (first −3 dB crossing of s_i/r_i, feedback alone, linear loop) over every operating point:
pose × the truth grid (grid.truth_grid: payload × bulk modulus × valve gain of the plant, plus the nominal truth),
with the controller's model as described. At every point the linear loop must have

    PM ≥ 45°, GM ≥ 6 dB, Ms ≤ 1.7   with the loop broken at each valve input (all others closed) and at each
                                    position loop (inner loop closed)
    peak |s_i/r_i| ≤ 1.4,  ζ ≥ 0.15 for every closed-loop pole.

The feed-forward figures at 8 Hz (gain within ±1.5 dB and lag ≤ 15° at every point, within ±1 dB at the nominal
truth) are reported at every point. `Constraints(enforce_ff=True)` makes them constraints as well.

Constraints enter as a penalty: a sum of normalised violations over the points, added to a step, so an
infeasible candidate always scores worse than a feasible one. The search works on an active set of points: to
begin with, every pose at four corner plants of the truth grid (where the margins, the damping and the bandwidth
are worst). Round 1 polishes the starting gains (Nelder–Mead),
runs a differential evolution seeded with them, and polishes its best member. After each round every point of the
grid is checked, and the worst failing ones join the active set. A later round starts with a local repair and
falls back to the global search only if the repair fails. This goes on until the whole grid passes or the rounds
run out. The search works to slightly tighter limits than the constraints, so that the final check on a denser
frequency grid does not fail by a hair. Last, the flow feed-forward gain of each axis is chosen on a grid within
±15 % of its exact value, 1: the one that minimises the worst 8 Hz gain error of s/s_ref with feed-forward over the
grid, each point's error measured against its own limit (1 dB at the nominal truth, 1.5 dB elsewhere).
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
from .fastloop import INPUTS, OUTPUTS, AxisGainVector, PointModel, closed_loop, frequency_response, reference_response
from .frequency import first_crossing_hz
from .grid import POINT_COLUMNS, TruthFactors, operating_poses, truth_grid, truth_label
from .margins import LoopMetrics, figures, metric_freqs

__all__ = [
    "Constraints",
    "PointFigures",
    "TuneResult",
    "apply_gains",
    "build_points",
    "check",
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
    # with feed-forward, at 8 Hz: |gain| within ff_gain_db at every point (ff_gain_db_nominal at the nominal
    # truth), lag at most ff_lag_deg
    ff_gain_db: float = 1.5
    ff_gain_db_nominal: float = 1.0
    ff_lag_deg: float = 15.0
    # Whether the optimiser enforces the feed-forward figures (otherwise they are only reported). With the truth
    # varied and the controller's model nominal they are the hardest figures to meet, so they are on.
    enforce_ff: bool = True
    # The price of a flow feed-forward gain below 1 is slower tracking in the paper's dominant band. The linear
    # loop's |1 − s/s_ref| with feed-forward at track_hz, at the nominal middle point, stays within
    # track_error. The nonlinear large-signal error (2 Hz, 20/15 mm; `large_signal_error`) runs 0.1–0.5
    # percentage points above the linear figure (with the gains of issue 4: linear 1.38 / 1.30 % against
    # nonlinear 1.62 / 1.77 % at k_flow 0.95, 2.54 / 2.89 % against 2.69 / 3.29 % at 0.9), so 0.0145 keeps it
    # within LARGE_SIGNAL_ERROR (2 %). Checked on the nonlinear loop after the search.
    track_hz: float = 2.0
    track_error: float = 0.0145

    def tracking_violation(self, r: np.ndarray) -> float:
        """Normalised violation of the tracking proxy; r the complex s/s_ref per axis at track_hz."""
        return float(np.sum(np.maximum(0.0, (np.abs(1.0 - r) - self.track_error) / self.track_error)))

    def ff_limit_db(self, nominal: bool) -> float:
        return self.ff_gain_db_nominal if nominal else self.ff_gain_db

    bandwidth_hz: float = 8.0  # feedback alone, −3 dB, at every point (a hard constraint of the search)

    def bandwidth_violation(self, bandwidth_hz) -> float:
        return float(sum(max(0.0, (self.bandwidth_hz - b) / self.bandwidth_hz) for b in bandwidth_hz))

    def ff_error(self, r_8hz: np.ndarray, nominal: bool = False) -> float:
        """The feed-forward figure at 8 Hz relative to its limits: max over the axes of |gain dB|/limit and
        lag/ff_lag_deg (≤ 1: met)."""
        db = np.abs(20 * np.log10(np.abs(r_8hz)))
        lag = -np.degrees(np.angle(r_8hz))
        return float(max(np.max(db) / self.ff_limit_db(nominal), np.max(lag) / self.ff_lag_deg))

    def ff_violation(self, r_8hz: np.ndarray, nominal: bool = False) -> float:
        """Normalised violation of the feed-forward figures; r_8hz the complex s/s_ref per axis at 8 Hz."""
        db = 20 * np.log10(np.abs(r_8hz))
        lag = -np.degrees(np.angle(r_8hz))
        lim = self.ff_limit_db(nominal)
        v = np.sum(np.maximum(0.0, (np.abs(db) - lim) / lim))
        v += np.sum(np.maximum(0.0, (lag - self.ff_lag_deg) / self.ff_lag_deg))
        return float(v)

    def violation(self, m: LoopMetrics) -> float:
        """Sum of the normalised violations (0 when every constraint holds)."""
        v = 0.0
        v += sum(max(0.0, (self.pm_deg - p) / self.pm_deg) for p in m.pm_deg)
        v += sum(max(0.0, (self.gm_db - g) / self.gm_db) for g in m.gm_db)
        v += sum(max(0.0, (x - self.ms) / self.ms) for x in m.ms)
        v += max(0.0, (m.peak_t - self.peak_t) / self.peak_t)
        v += max(0.0, (self.zeta - m.zeta_min) / self.zeta)  # (an unstable mode, ζ < 0, counts more than 1)
        return float(v)


@dataclass
class PointFigures(TruthFactors):
    name: str
    roll_deg: float
    pitch_deg: float
    truth: dict  # the plant's truth factors
    bandwidth_hz: list  # per axis (1, 4), linear loop, feedback alone
    metrics: LoopMetrics
    ff_gain_db_8hz: list = field(default_factory=lambda: [np.nan, np.nan])  # with feed-forward, per axis
    ff_phase_deg_8hz: list = field(default_factory=lambda: [np.nan, np.nan])
    ff_max_abs_db_8hz: list = field(default_factory=lambda: [np.nan, np.nan])  # worst |dB| over 0.5–8 Hz
    meets: bool = False  # the loop constraints (margins, Ms, peak |T|, ζ)
    ff_meets: bool | None = None  # the feed-forward figures at 8 Hz (None: not evaluated)


_BREAKS = (("u1", "d1"), ("u4", "d4"), ("Fd1", "dF1"), ("Fd4", "dF4"))  # valve 1, valve 4, position 1, position 4
_S_PAIRS = [(OUTPUTS.index(o), INPUTS.index(i)) for o, i in _BREAKS]
_T_PAIRS = [(OUTPUTS.index(f"s{a}"), INPUTS.index(f"r{a}")) for a in ("1", "4")]


_IN_COLS = sorted({i for _, i in _S_PAIRS + _T_PAIRS})
_OUT_ROWS = sorted({o for o, _ in _S_PAIRS + _T_PAIRS})


def evaluate(pm: PointModel, gains, n_freqs: int = 600, constraints: Constraints = Constraints()) -> PointFigures:
    """The figures of the linear loop at one point with the given gains (one AxisGainVector per axis). One
    frequency grid (`margins.metric_freqs`, n_freqs points from 0.1 Hz to Nyquist) serves the margins and the
    −3 dB bandwidths."""
    sys_fb = closed_loop(pm, gains, feedforward=False)
    w = metric_freqs(pm.dt_s, n_freqs)
    H = frequency_response(sys_fb, w, pm.dt_s, inputs=_IN_COLS, outputs=_OUT_ROWS)
    S = [H[:, _OUT_ROWS.index(o), _IN_COLS.index(i)] for o, i in _S_PAIRS]
    T = [H[:, _OUT_ROWS.index(o), _IN_COLS.index(i)] for o, i in _T_PAIRS]
    m = figures(S, T, np.linalg.eigvals(sys_fb[0]), pm.dt_s)
    f_hz = w / (2 * np.pi)
    bw = [first_crossing_hz(f_hz, np.abs(T[a]), reference_gain=1.0) for a in range(2)]  # T(0) = 1
    return PointFigures(
        pm.name,
        float(np.degrees(pm.pose[0])),
        float(np.degrees(pm.pose[1])),
        dict(pm.truth),
        bw,
        m,
        meets=constraints.violation(m) == 0.0,
    )


_FF_HZ = np.linspace(0.5, 8.0, 16)


def _ff_response(pm: PointModel, gains, f_hz=_FF_HZ) -> np.ndarray:
    """(len(f), 2): s_i/s_ref,i with feed-forward for a sine on axis i alone (r, ṙ = jωr, r̈ = −ω²r)."""
    return reference_response(pm, gains, f_hz, feedforward=True)


def build_points(cfg: Config, truths=None, poses=None, workers: int = 2) -> list[PointModel]:
    """The PointModels of the operating grid: poses (default: the 9 of `operating_poses`) × truths (default:
    `grid.truth_grid()`, each laid over the configuration's own with `Config.with_truth`)."""
    from ..simulator import Simulator

    poses = operating_poses(cfg) if poses is None else poses
    truths = truth_grid() if truths is None else truths

    def per_truth(t):  # one Simulator per plant, linearised at every pose
        c = cfg.with_truth(**t)
        unit = PointModel.unit_config(c)
        sim = Simulator(unit)
        return [PointModel.build(c, (r, p), name=n, sim=sim, unit=unit) for n, r, p in poses]

    with ThreadPoolExecutor(max_workers=max(1, workers)) as ex:
        return [pm for group in ex.map(per_truth, truths) for pm in group]


# ---- decision vector, per axis (log10): K_F (1/N); the outer crossover ωc = K_F·Kp·(Kq/A1), rad/s (at low
# frequency the force loop makes the cylinder a velocity source, so Kp alone does not set the speed of the
# position loop); ωi = Ki/Kp, rad/s; Td = Kd/Kp, s; τ, s; and, when it is searched, the flow feed-forward gain
# k_flow (the exact inverse of the model's valve is 1) ------------------------------------------------------------
_BOUNDS_PER_AXIS = [
    (-6.5, -4.0),  # K_F, 1/N
    (np.log10(2 * np.pi * 1.0), np.log10(2 * np.pi * 40.0)),  # ωc, rad/s
    (-1.0, 2.5),  # ωi, rad/s
    (-5.0, -2.0),  # Td, s
    (-4.0, -2.0),  # τ, s
]
_FLOW_GAIN_BOUNDS = (np.log10(0.8), np.log10(1.15))


def _bounds(search_flow: bool) -> list:
    per_axis = _BOUNDS_PER_AXIS + ([_FLOW_GAIN_BOUNDS] if search_flow else [])
    return per_axis * 2


def _decode(x: np.ndarray, ff: list, velocity_gain: np.ndarray) -> list:
    """velocity_gain: Kq/A1 per axis at the reference point, (m/s) per unit valve command. `x` has 5 or 6
    entries per axis (6: the flow feed-forward gain is searched too; otherwise it is taken from `ff`)."""
    k = len(x) // 2
    out = []
    for a in range(2):
        lkf, lwc, lwi, ltd, ltau = x[k * a : k * a + 5]
        kflow = 10 ** x[k * a + 5] if k == 6 else ff[a][0]
        kf = 10**lkf
        kp = 10**lwc / (kf * velocity_gain[a])
        out.append(AxisGainVector(kp, kp * 10**lwi, kp * 10**ltd, 10**ltau, kf, float(kflow), ff[a][1]))
    return out


def _encode(g: list, velocity_gain: np.ndarray, search_flow: bool = False) -> np.ndarray:
    x = []
    for a in range(2):
        kd = max(g[a].kd, g[a].kp * 1e-5)
        x += [
            np.log10(g[a].force_gain_per_n),
            np.log10(g[a].force_gain_per_n * g[a].kp * velocity_gain[a]),
            np.log10(max(g[a].ki / g[a].kp, 0.1)),
            np.log10(kd / g[a].kp),
            np.log10(g[a].tau_s),
        ] + ([np.log10(g[a].flow_ff_gain)] if search_flow else [])
    b = _bounds(search_flow)
    return np.clip(np.array(x), [v[0] for v in b], [v[1] for v in b])


def _tracking_points(points: list) -> list:
    """The points where the 2 Hz tracking proxy is required: the middle pose at the nominal truth (where the
    nonlinear large-signal check runs), or the first point."""
    return [p for p in points if p.name == "middle" and p.nominal] or points[:1]


def _point_violation(pm: PointModel, gains, constraints: Constraints, n_freqs: int, tracking: bool):
    """(bandwidths (2), loop violation, requirement violation, feed-forward error) at one point, each normalised
    by its limit (0 when met). Loop: PM, GM, Ms, peak |T|, ζ and the feedback-alone bandwidth floor (a loop that
    can be trusted and is fast enough). Requirements: with `constraints.enforce_ff`, the feed-forward figures at
    the nominal truth and (with `tracking`) the 2 Hz proxy. The feed-forward error is the 8 Hz figure relative to
    its limit off the nominal truth (`Constraints.ff_error`, ≤ 1 when met; 0 when not enforced)."""
    f = evaluate(pm, gains, n_freqs, constraints)
    # the bandwidth floor counts ten times a margin: following the loader to 8 Hz is the rig's purpose, and the
    # margins are what a plant spread wider than any fixed gains can cover gives way on first
    loop = constraints.violation(f.metrics) + 10.0 * constraints.bandwidth_violation(f.bandwidth_hz)
    req = 0.0
    err = 0.0
    if constraints.enforce_ff:
        r = _ff_response(pm, gains, [8.0, constraints.track_hz])
        if pm.nominal:
            req += constraints.ff_violation(r[0], True)
        else:
            err = constraints.ff_error(r[0], False)
        if tracking:
            req += constraints.tracking_violation(r[1])
    return f.bandwidth_hz, loop, req, err


def _figures(x, points, ff, vgain, constraints, n_freqs, pool=None, tracking=()) -> tuple:
    """(worst bandwidth over the points, Hz; worst loop violation; worst requirement violation; worst
    feed-forward error) of decision vector x: the worst point of each, not the sum, so that where they cannot
    all be met the search finds the minimax compromise (docs/controller.md shows why they cannot over the whole
    truth grid). `pool` (a thread pool) spreads the points over its workers; the linear algebra releases the GIL."""
    gains = _decode(x, ff, vgain)
    ids = {id(p) for p in tracking}
    one = lambda pm: _point_violation(pm, gains, constraints, n_freqs, id(pm) in ids)  # noqa: E731
    results = list(pool.map(one, points)) if pool is not None else [one(pm) for pm in points]
    return (
        float(min(min(r[0]) for r in results)),
        float(max(r[1] for r in results)),
        float(max(r[2] for r in results)),
        float(max(r[3] for r in results)),
    )


def _score(worst_bw: float, loop: float, req: float, ff_err: float) -> float:
    """Lower is better, lexicographic in practice: the loop first (PM, GM, Ms, |T|, ζ, the bandwidth floor), then
    the requirements (nominal feed-forward, tracking), then the feed-forward error elsewhere, then the bandwidth.
    Each weight is ten times the next's largest plausible contribution."""
    return 100.0 * loop + 10.0 * req + max(ff_err - 1.0, 0.0) - min(worst_bw, 100.0) / 800.0


def _feasible(loop: float, req: float, ff_err: float) -> bool:
    return loop <= 0.0 and req <= 0.0 and ff_err <= 1.0


@dataclass
class TuneResult:
    gains: list  # AxisGainVector per axis
    config: Config  # the input configuration with the tuned gains
    points: list  # PointFigures over the whole grid, with the tuned gains
    feasible: bool  # every point meets every constraint, and the large-signal tracking its bound
    worst_bandwidth_hz: float
    active_points: list  # names of the points the optimiser worked on (pose/truth)
    evaluations: int
    seconds: float
    constraints: Constraints = field(default_factory=Constraints)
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
    return f"{pm.name}/{truth_label(pm.truth)}"


def _initial_active(points: list, with_nominal: bool = False) -> list:
    """Every pose at four corner plants of the truth grid: the most loop gain (light, stiff oil, high valve
    gain) where the margins are tightest; light with soft oil and heavy with stiff oil (the hydraulic modes'
    extremes); heavy, soft and low valve gain, where the bandwidth is lowest. With `with_nominal`, the nominal
    truth too (where the ±1 dB feed-forward figure holds)."""

    def t(p, key):
        return float(p.truth.get(key, 1.0))

    lo = {k: min(t(p, k) for p in points) for k in ("payload", "bulk_modulus", "valve_gain")}
    hi = {k: max(t(p, k) for p in points) for k in ("payload", "bulk_modulus", "valve_gain")}
    corners = [
        (lo["payload"], hi["bulk_modulus"], hi["valve_gain"]),
        (lo["payload"], lo["bulk_modulus"], hi["valve_gain"]),
        (hi["payload"], hi["bulk_modulus"], hi["valve_gain"]),
        (hi["payload"], lo["bulk_modulus"], lo["valve_gain"]),
    ]
    act = [
        p
        for p in points
        if (t(p, "payload"), t(p, "bulk_modulus"), t(p, "valve_gain")) in corners or (with_nominal and p.nominal)
    ]
    return act or points[:1]


# Large-signal tracking on the nonlinear C++ loop: the 2 Hz, 20 / 15 mm sine of tests/cpp/test_closed_loop.cpp (the
# paper's dominant band, at the stroke the workspace needs). A flow feed-forward gain below 1 costs tracking here;
# the search holds a linear proxy of it (Constraints.track_error) and the tuned gains are checked on the nonlinear
# loop afterwards: the RMS error must stay within LARGE_SIGNAL_ERROR of the reference RMS.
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


def _grid_figures(points, gains, constraints, workers) -> list:
    def one(pm):
        f = evaluate(pm, gains, 600, constraints)
        r = _ff_response(pm, gains)
        db = 20 * np.log10(np.abs(r))
        f.ff_gain_db_8hz = [float(db[-1, a]) for a in range(2)]
        f.ff_phase_deg_8hz = [float(np.degrees(np.angle(r[-1, a]))) for a in range(2)]
        f.ff_max_abs_db_8hz = [float(np.max(np.abs(db[:, a]))) for a in range(2)]
        f.ff_meets = constraints.ff_violation(r[-1], pm.nominal) == 0.0
        return f

    with ThreadPoolExecutor(max_workers=max(1, workers)) as ex:
        return list(ex.map(one, points))


def _simplex(x: np.ndarray, step: float) -> np.ndarray:
    """A Nelder–Mead start simplex of `step` decades along each coordinate (scipy's default, 5 % of each value,
    is a factor of 2 or more on these log coordinates)."""
    return np.vstack([x, x + step * np.eye(len(x))])


def _reference_velocity_gain(points: list) -> np.ndarray:
    """Kq/A1 per axis, (m/s) per unit valve command, at the middle pose, nominal truth (or the first point):
    the scale that turns the crossover coordinate into Kp."""
    ref = [p for p in points if p.name == "middle"] or points
    ref.sort(key=lambda p: sum(abs(float(v) - 1.0) for v in p.truth.values()))
    return 1.0 / ref[0].flow_scale


def _strict(constraints: Constraints) -> Constraints:
    """The limits the search works to: slightly tighter, so that the final check on the 600-point frequency grid
    (the optimiser uses n_freqs_search points) does not fail by a hair at a point it pushed to a boundary. The
    margins are a few times the largest grid difference seen (Ms 0.004, peak |T| 2e-4, PM/GM 0.05); ζ comes
    from the eigenvalues, which no frequency grid changes."""
    return replace(
        constraints,
        pm_deg=constraints.pm_deg + 0.3,
        gm_db=constraints.gm_db + 0.1,
        ms=constraints.ms - 0.01,
        peak_t=constraints.peak_t - 0.004,
        ff_gain_db=constraints.ff_gain_db - 0.02,
        ff_gain_db_nominal=constraints.ff_gain_db_nominal - 0.02,
    )


@dataclass
class _Search:
    """One tuning run's search: the cost over the active points, the global search (differential evolution)
    and the local polish (Nelder–Mead restarts)."""

    bounds: list
    ff: list
    vgain: float
    strict: Constraints
    n_freqs: int
    pool: ThreadPoolExecutor
    tracking: list
    maxiter: int
    popsize: int
    seed: int
    polish_iter: int

    def _figures(self, x, active):
        lo, hi = np.array([b[0] for b in self.bounds]), np.array([b[1] for b in self.bounds])
        return _figures(
            np.clip(x, lo, hi), active, self.ff, self.vgain, self.strict, self.n_freqs, self.pool, self.tracking
        )

    def round(self, rnd, rounds, active, best, global_search, progress):
        """A local search from `best` first; the global search where that leaves a constraint broken (or always,
        on request), then a local polish of its result. Returns (the new best, evaluations)."""
        from scipy.optimize import differential_evolution, minimize

        lo, hi = np.array([b[0] for b in self.bounds]), np.array([b[1] for b in self.bounds])
        count, seen = [0], [np.inf, False]  # evaluations; best score seen this round, and whether it is feasible

        def show():
            state = f"best score {seen[0]:.4f}" + (" (every constraint met)" if seen[1] else "")
            print(
                f"\r  round {rnd + 1}/{rounds}: {len(active)} active points, {count[0]} evaluations, {state}   ",
                end="",
                file=sys.stderr,
                flush=True,
            )

        def cost(x):
            count[0] += 1
            fig = self._figures(x, active)
            sc = _score(*fig)
            if sc < seen[0]:
                seen[0], seen[1] = sc, _feasible(*fig[1:])
            if progress and count[0] % 20 == 0:
                show()
            return sc

        def report(xk, convergence=0.0):
            if progress:
                show()

        def search(x0):
            res = differential_evolution(
                cost,
                self.bounds,
                x0=x0,
                maxiter=self.maxiter,
                popsize=self.popsize,
                seed=self.seed + rnd,
                tol=1e-6,
                polish=False,
                init="sobol",
                callback=report,
            )
            return res.x if res.fun <= cost(x0) else x0

        def polish(x0):  # Nelder–Mead copes with the max/min kinks of the objective; each restart from its
            x = x0  # own result re-opens a simplex that collapsed against a constraint
            for step in (0.05, 0.03, 0.02):
                loc = minimize(
                    cost,
                    x,
                    method="Nelder-Mead",
                    options={
                        "maxfev": self.polish_iter // 3,
                        "xatol": 1e-4,
                        "fatol": 1e-6,
                        "initial_simplex": _simplex(x, step),
                    },
                )
                if loc.fun <= cost(x):
                    x = np.clip(loc.x, lo, hi)
            return x

        best = polish(best)
        if global_search == "always" or (global_search == "auto" and not _feasible(*self._figures(best, active)[1:])):
            best = polish(search(best))
        if progress:
            show()
            print(file=sys.stderr)
        return best, count[0]


def tune(
    cfg: Config,
    poses=None,
    truths=None,
    constraints: Constraints = Constraints(),
    tune_feedforward: bool = True,
    rounds: int = 1,
    maxiter: int = 15,
    popsize: int = 8,
    polish_iter: int = 240,
    seed: int = 1,
    workers: int = 2,
    n_freqs_search: int = 64,
    global_search: str = "never",
    active_set: bool = False,
    progress: bool = False,
) -> TuneResult:
    """Tune both axes' gains over the grid; returns the gains, the config carrying them and the per-point
    figures (600-point frequency grid). `poses` defaults to the 9 grid poses ((name, roll, pitch) tuples, rad),
    `truths` to `grid.truth_grid()` (the plant varied; the controller's model is the configuration's). With
    `tune_feedforward` (and `constraints.enforce_ff`) the flow feed-forward gains are searched with the feedback
    gains. `global_search`: "auto" runs the differential evolution only where the local search from the
    configuration's gains leaves a constraint broken, "always" every round, "never" not at all. The
    configuration's own gains start the search, so a config whose gains already meet the constraints comes
    back no worse. With `active_set` the search starts on four corner plants per pose and adds the worst
    failing points round by round (fewer evaluations per candidate); by default every point is searched at once.
    Deterministic for a given seed."""
    if global_search not in ("auto", "always", "never"):
        raise ValueError(f"global_search must be 'auto', 'always' or 'never', got {global_search!r}")
    t0 = time.perf_counter()
    strict = _strict(constraints)
    points = build_points(cfg, truths, poses, workers)
    start = [AxisGainVector.from_config(cfg, a) for a in range(2)]
    ff = [(g.flow_ff_gain, g.id_ff_gain) for g in start]
    vgain = _reference_velocity_gain(points)
    search_flow = tune_feedforward and constraints.enforce_ff
    tracking = _tracking_points(points)
    active = _initial_active(points, constraints.enforce_ff) if active_set else list(points)
    active += [p for p in tracking if p not in active]
    bounds = _bounds(search_flow)
    best = _encode(start, vgain, search_flow)
    evals = 0
    pool = ThreadPoolExecutor(max_workers=max(1, workers))
    try:
        ctx = _Search(bounds, ff, vgain, strict, n_freqs_search, pool, tracking, maxiter, popsize, seed, polish_iter)
        for rnd in range(rounds):
            best, count = ctx.round(rnd, rounds, active, best, global_search, progress)
            evals += count
            fails = _figures_each(best, points, ff, vgain, strict, 600, pool, tracking)
            new = sorted(((v, p) for v, p in fails if v > 1e-12 and p not in active), key=lambda t: -t[0])
            if not new:
                break
            active = active + [p for _, p in new[:6]]  # the worst failing points join the active set
    finally:
        pool.shutdown()
    gains = _decode(best, ff, vgain)
    figs = _grid_figures(points, gains, constraints, workers)
    large = [float(e) for e in large_signal_error(apply_gains(cfg, gains))]
    return TuneResult(
        gains=gains,
        config=apply_gains(cfg, gains),
        points=figs,
        feasible=all(f.meets and f.ff_meets and min(f.bandwidth_hz) >= constraints.bandwidth_hz for f in figs)
        and max(large) <= LARGE_SIGNAL_ERROR,
        worst_bandwidth_hz=float(min(min(f.bandwidth_hz) for f in figs)),
        active_points=[_label(p) for p in active],
        evaluations=evals,
        seconds=time.perf_counter() - t0,
        constraints=constraints,
        large_signal_error=large,
    )


def check(
    cfg: Config, poses=None, truths=None, constraints: Constraints = Constraints(), workers: int = 2
) -> TuneResult:
    """The figures of the configuration's own gains over the grid (what `tune` reports for its result), without a
    search: `loadersim tune --check`."""
    t0 = time.perf_counter()
    points = build_points(cfg, truths, poses, workers)
    gains = [AxisGainVector.from_config(cfg, a) for a in range(2)]
    figs = _grid_figures(points, gains, constraints, workers)
    large = [float(e) for e in large_signal_error(cfg)]
    return TuneResult(
        gains=gains,
        config=cfg,
        points=figs,
        feasible=all(f.meets and f.ff_meets and min(f.bandwidth_hz) >= constraints.bandwidth_hz for f in figs)
        and max(large) <= LARGE_SIGNAL_ERROR,
        worst_bandwidth_hz=float(min(min(f.bandwidth_hz) for f in figs)),
        active_points=[],
        evaluations=0,
        seconds=time.perf_counter() - t0,
        constraints=constraints,
        large_signal_error=large,
    )


def _figures_each(x, points, ff, vgain, constraints, n_freqs, pool, tracking) -> list:
    """(violation, point) for every point, in the order given: the hard violation, plus the feed-forward error
    above its limit."""
    gains = _decode(x, ff, vgain)
    ids = {id(p) for p in tracking}

    def one(pm):
        _, loop, req, err = _point_violation(pm, gains, constraints, n_freqs, id(pm) in ids)
        return _score(100.0, loop, req, err) + 0.125, pm  # > 0 exactly where a constraint breaks

    return list(pool.map(one, points))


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
            [
                *POINT_COLUMNS,
                "bandwidth_hz_1",
                "bandwidth_hz_4",
            ]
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
                    p.bulk_modulus,
                    p.valve_gain,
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
    ax[4].set_xticklabels([f"{p.name} {truth_label(p.truth)}" for p in pts], rotation=90, fontsize=4)
    ax[4].set_xlabel("operating point (pose, the plant's payload / bulk modulus / valve gain factors)")
    for a in ax:
        a.grid(True, alpha=0.3)
        a.legend(fontsize=7, loc="upper right")
    ax[0].set_title("linear loop with the tuned gains over the operating grid (dashed: the constraints)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
