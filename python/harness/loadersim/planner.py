"""Motion planning (paper §5): the loader's ride → the platform's motion, in two layers.

The paper's kinematic layer (what its study uses):
  1. the ride's body rates ω_x, ω_y, resampled to the plan rate (the controller's, 2 kHz);
  2. drift removal: a first-order high-pass at ``drift_hz`` (0.02 Hz) on the rates, so that their integral, the
     attitude, stays bounded; nothing else is taken out;
  3. the low-pass limit f_gr: a Butterworth filter of ``filter_order`` — causal (``sosfilt``, as it must run in
     real time) or, offline, zero-phase (``sosfiltfilt``);
  4. the inverse velocity problem (3.3) at the current pose, s_dot = J⁻¹·(ω_x, ω_y) in the platform frame,
     integrated to s by RK4 in C++ (``integrate_inverse_velocity``, cpp/kinematics);
  5. from it ω_z (3.2), the velocity of O_k (3.4), the drive forces F1, F4 (3.6–3.7) and powers N_i = F_i·ṡ_i.

The reference the controller gets: the C++ planner's causal chain (cpp/planner/planner.hpp, ``_core.Planner``),
the same code the live controller runs on its UDP cues, fed the ride's rates on the plan's time base:
  6. steps 2–4 again, causal and sample by sample (the same Butterworth designs, the same RK4 steps);
  7. roll and pitch of that motion through a washout (first-order high-pass at ``washout_hz``: a sustained tilt
     returns to the middle), scaled about the middle, clamped to the workspace box (counted);
  8. the inverse position problem, ṡ and s̈ by backward differences, then the supervisor's own pass-through
     governor (cpp/controller/governor.hpp) with the planner's limits (C++ ``planner_limits``) — the workspace
     lengths, ``velocity_fraction``/``accel_fraction`` of the supervisor's velocity and acceleration limits, so
     that the supervisor, 2 mm further out and 11 % higher, has nothing left to do, and the hydraulic envelope.
     Every sample a limit acts on is counted per actuator and limit;
  9. its forces and powers, what the hardware must deliver.
``zero_phase`` applies to the paper's layer only (an offline study); the reference is always causal.

The plan starts with ``lead_in_s`` at rest in the middle (t < 0), so that the filters, the integration and the
servo start from rest; figures are taken over t ≥ 0.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from . import _core
from .mechanism import Mechanism
from .ride import Ride
from .settings import Config, PlanSettings

__all__ = [
    "STUDY_GRID_HZ",
    "Plan",
    "Reference",
    "StudyResult",
    "force_accel_envelope",
    "governor_limits",
    "plan",
    "study",
]

_FROM_CONFIG = object()
STUDY_GRID_HZ = (1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 12, 14, 16, 18, 20)  # the f_gr grid of Figs. 6–7, plus "no filter"


@dataclass
class Reference:
    """The reference the controller gets (washed out, scaled, limited), with what it asks of the hardware."""

    s: np.ndarray  # (N, 2) actuator lengths s1, s4, m
    s_dot: np.ndarray  # (N, 2) m/s
    s_ddot: np.ndarray  # (N, 2) m/s²
    force: np.ndarray  # (N, 2) drive forces (3.7) for this motion, N
    s_requested: np.ndarray  # (N, 2) what the governor was asked for (after washout, scaling, workspace clamp), m
    power: np.ndarray  # (N, 2) F_i·ṡ_i, W
    roll: np.ndarray | None  # (N,) rad, forward problem of s (None inside the study, which does not use it)
    pitch: np.ndarray | None  # (N,) rad
    acted: np.ndarray  # (N, 2) governor masks per sample: 0 passed through; else 16 | 1 position, 2 velocity,
    #                     4 acceleration, 8 jump (cpp/controller/governor.hpp)
    limits: dict  # the planner's limits: s_min_m, s_max_m, v_max_mps, a_max_mps2 (2 each)
    events: dict  # every scaling and limiting event, counted (see plan())


@dataclass
class Plan:
    """Both layers of the plan on one time base (the plan rate)."""

    t: np.ndarray  # (N,) s; t < 0 is the lead-in at rest
    f_gr_hz: float | None  # None: no low-pass
    settings: PlanSettings
    omega_loader: np.ndarray  # (N, 2) the ride's ω_x, ω_y as resampled (zero in the lead-in), rad/s
    omega_filtered: np.ndarray  # (N, 2) ω_x, ω_y after drift removal and low-pass: the platform's commanded rates
    s: np.ndarray  # (N, 2) paper layer: integrated lengths, m
    s_dot: np.ndarray  # (N, 2) m/s, inverse velocity (3.3)
    s_ddot: np.ndarray  # (N, 2) m/s²
    force: np.ndarray  # (N, 2) N, (3.7)
    power: np.ndarray  # (N, 2) W
    omega_z: np.ndarray  # (N,) platform-frame yaw rate that the mechanism adds (3.2), rad/s
    v_ok: np.ndarray  # (N, 3) velocity of the cab mass centre O_k, base frame (3.4), m/s
    roll: np.ndarray  # (N,) rad, paper layer
    pitch: np.ndarray  # (N,) rad
    reference: Reference
    ride: Ride  # the ride on the plan's time base (t ≥ 0 part)
    notes: dict = field(default_factory=dict)  # the paper layer is not limited: where it leaves the hardware, counted
    source: str = ""

    @property
    def dt_s(self) -> float:
        return float(self.t[1] - self.t[0])

    @property
    def rate_hz(self) -> float:
        return 1.0 / self.dt_s

    @property
    def ride_mask(self) -> np.ndarray:
        """True on the samples of the ride itself (t ≥ 0), False on the lead-in."""
        return self.t >= -1e-12


def _filter(sos: np.ndarray, x: np.ndarray, zero_phase: bool) -> np.ndarray:
    from scipy import signal

    return signal.sosfiltfilt(sos, x, axis=0) if zero_phase else signal.sosfilt(sos, x, axis=0)


def _gradient(x: np.ndarray, dt: float) -> np.ndarray:
    return np.gradient(x, dt, axis=0, edge_order=2)


def force_accel_envelope(
    cfg: Config, mech: Mechanism | None = None, force_fraction: float | None = None, grid: int = 5
):
    """The acceleration each actuator can give the platform anywhere in the workspace box at velocity v, with
    `force_fraction` of its force capability (default: the configuration's): a(v) = a_rest − a_drop·v², m/s².
    Returns (a_rest (2,), a_drop (2,)). The C++ planner_limits (cpp/planner/planner.hpp) computes it, on the
    controller's model of the rig: the capability at speed is F_0 − C·v² (both lands of the valve fully open),
    the static force that holds the pose is taken off, and what is left divided by the largest row sum of the
    actuator-space mass matrix, worst case over a grid × grid of poses. (`mech` is kept for callers; the model's
    mechanism is the configuration's.)"""
    lim = _limits(cfg, force_fraction, grid)
    return np.asarray(lim["a_rest_mps2"]), np.asarray(lim["a_drop_mps2_per_mps2"])


def _limits(cfg: Config, force_fraction: float | None = None, grid: int = 5) -> dict:
    import copy

    from .simulator import Simulator

    settings = copy.copy(cfg.plan)
    if force_fraction is not None:
        settings.force_fraction = float(force_fraction)
    return _core.planner_limits(Simulator(cfg)._core, settings, grid)


def governor_limits(cfg: Config, mech: Mechanism | None = None) -> dict:
    """The planner's limits for `cfg` (docs/planning.md, step 9): stroke window, velocity, and the acceleration
    bound with its velocity envelope, per actuator, from the C++ planner_limits (the live controller computes the
    same). `plan` computes them unless given (`study` does it once); `mech` is kept for callers."""
    lim = {k: np.asarray(v) for k, v in _limits(cfg).items()}
    lim["a_force_at_v_max_mps2"] = lim["a_rest_mps2"] - lim["a_drop_mps2_per_mps2"] * lim["v_max_mps"] ** 2
    return lim


def _reference(pre: _Prepared, f_gr_hz: float | None, attitude: bool = True) -> Reference:
    """The limited reference: the C++ planner's causal chain (cpp/planner, what the live controller runs) fed the
    ride's rates on the plan's time base. `attitude` False leaves its own roll and pitch (the forward problem of
    the governed lengths) out, as the study does, which does not use them."""
    import copy

    settings = copy.copy(pre.cfg.plan)
    settings.f_gr_hz = 0.0 if f_gr_hz is None else float(f_gr_hz)
    planner = _core.Planner()
    planner.configure(
        pre.mech._model, settings, pre.rate, {k: list(v) for k, v in pre.limits.items() if k in _LIMIT_KEYS}
    )
    out = planner.run(np.ascontiguousarray(pre.w_loader))
    c = out["counters"]
    s, v, a, acted = out["s"], out["s_dot"], out["s_ddot"], out["acted"]
    events = {
        "workspace_roll_samples": int(c["workspace_roll_samples"]),
        "workspace_pitch_samples": int(c["workspace_pitch_samples"]),
        "workspace_clamp_max_deg": [float(np.degrees(x)) for x in c["workspace_clamp_max_rad"]],
    }
    for name in ("position", "velocity", "acceleration", "jump"):
        events[f"{name}_samples"] = [int(x) for x in c[f"{name}_samples"]]
    # every sample the governor set rather than passed through: at a limit, or catching up after one
    events["limited_samples"] = [int(x) for x in c["limited_samples"]]
    events["samples"] = int(c["samples"])
    # the governor's share: applied vs asked (the workspace clamp's share is workspace_clamp_max_deg)
    events["max_deviation_m"] = [float(x) for x in c["max_deviation_m"]]
    events["washout_hz"] = settings.washout_hz
    events["scale"] = [settings.roll_scale, settings.pitch_scale]
    mech = pre.mech
    force = mech.inverse_dynamics(s, v, a)
    pose = mech.forward(s) if attitude else None
    return Reference(
        s=s,
        s_dot=v,
        s_ddot=a,
        force=force,
        s_requested=out["s_requested"],
        power=force * v,
        roll=pose.roll if attitude else None,
        pitch=pose.pitch if attitude else None,
        acted=acted,
        limits={k: np.asarray(v).tolist() for k, v in pre.limits.items()},
        events=events,
    )


_LIMIT_KEYS = ("s_min_m", "s_max_m", "v_max_mps", "a_max_mps2", "a_rest_mps2", "a_drop_mps2_per_mps2")


@dataclass
class _Prepared:
    """What a plan needs that does not depend on f_gr: computed once per ride (and once per study)."""

    cfg: Config
    mech: Mechanism
    rate: float
    dt: float
    t: np.ndarray  # (N,) s, lead-in included
    on_grid: Ride
    w_loader: np.ndarray  # (N, 2) the ride's ω_x, ω_y on the plan's time base, zero in the lead-in
    w_drift_free: np.ndarray  # (N, 2) after the drift removal
    limits: dict


def _prepare(ride: Ride, cfg: Config, rate_hz: float | None, limits: dict | None) -> _Prepared:
    from scipy import signal

    settings = cfg.plan
    settings.validate()
    if not isinstance(ride, Ride):
        raise TypeError(f"ride must be a loadersim.ride.Ride, got {type(ride).__name__}")
    rate = float(cfg.controller.rate_hz if rate_hz is None else rate_hz)
    mech = Mechanism(cfg.mechanism, source=cfg.source)
    dt = 1.0 / rate
    on_grid = ride.resample(rate)
    n_lead = round(settings.lead_in_s * rate)
    n = n_lead + on_grid.n
    t = (np.arange(n) - n_lead) * dt  # the ride starts at t = 0
    w_loader = np.zeros((n, 2))
    w_loader[n_lead:] = on_grid.omega[:, :2]
    hp = signal.butter(1, settings.drift_hz, "highpass", fs=rate, output="sos")
    w = _filter(hp, w_loader, settings.zero_phase)
    lim = governor_limits(cfg, mech) if limits is None else limits
    return _Prepared(cfg, mech, rate, dt, t, on_grid, w_loader, w, lim)


def _check_f_gr(f_gr_hz, rate: float) -> float | None:
    if f_gr_hz is None:
        return None
    f_gr_hz = float(f_gr_hz)
    if not (np.isfinite(f_gr_hz) and 0 < f_gr_hz < 0.45 * rate):
        raise ValueError(f"f_gr_hz must be in (0, {0.45 * rate:g}) Hz at the plan rate {rate:g} Hz, got {f_gr_hz}")
    return f_gr_hz


def _paper_layer(pre: _Prepared, f_gr_hz: float | None, source: str):
    """The paper's kinematic layer at one cut-off: filtered rates, s, ṡ, s̈, forces; raises where it leaves the
    reachable set."""
    from scipy import signal

    settings = pre.cfg.plan
    w = pre.w_drift_free
    if f_gr_hz is not None:
        lp = signal.butter(settings.filter_order, f_gr_hz, fs=pre.rate, output="sos")
        w = _filter(lp, w, settings.zero_phase)
    try:
        s, s_dot = pre.mech._model.integrate_inverse_velocity(
            pre.mech.neutral_lengths(), np.ascontiguousarray(w), pre.dt, "platform"
        )
    except ValueError as e:
        if not str(e).startswith("sample "):
            raise
        k = int(str(e).split()[1])
        raise ValueError(
            f"{source}: the paper's kinematic plan leaves the reachable set at t = {pre.t[k]:.3f} s ({e}); the "
            f"ride tilts further than the platform can: scale it or raise drift_hz"
        ) from None
    s_ddot = _gradient(s_dot, pre.dt)
    force = pre.mech.inverse_dynamics(s, s_dot, s_ddot)
    pose = pre.mech.forward(s)
    return w, s, s_dot, s_ddot, force, pose


def plan(
    ride: Ride,
    f_gr_hz=_FROM_CONFIG,
    cfg: Config | None = None,
    *,
    rate_hz: float | None = None,
    limits: dict | None = None,
) -> Plan:
    """Plan the platform motion for `ride` with low-pass limit `f_gr_hz` (None: no low-pass; default: the
    configuration's ``plan.f_gr_hz``, where 0 also means none). The plan rate is the controller's unless
    `rate_hz` is given; `limits` are governor_limits(cfg), computed when not given. Raises ValueError if the
    paper's layer leaves the mechanism's reachable set (the ride tilts further than the platform can; its
    reference layer is limited, the paper's is not)."""
    cfg = Config.default() if cfg is None else cfg
    if f_gr_hz is _FROM_CONFIG:
        cfg.plan.validate()
        f_gr_hz = cfg.plan.f_gr_hz or None
    rate = float(cfg.controller.rate_hz if rate_hz is None else rate_hz)
    f_gr_hz = _check_f_gr(f_gr_hz, rate)
    pre = _prepare(ride, cfg, rate_hz, limits)
    return _plan(pre, f_gr_hz, ride.source)


def _plan(pre: _Prepared, f_gr_hz: float | None, source: str) -> Plan:
    mech, settings = pre.mech, pre.cfg.plan
    w, s, s_dot, s_ddot, force, pose = _paper_layer(pre, f_gr_hz, source)
    J = mech.angular_jacobian(s, "platform")
    omega_z = np.einsum("nj,nj->n", J[:, 2, :], s_dot)
    v_ok = np.einsum("nij,nj->ni", mech.point_jacobian(s, mech.com), s_dot)
    ref = _reference(pre, f_gr_hz)
    ends = mech.end_stops
    roll_max, pitch_max = mech.workspace
    notes = {
        "paper_outside_end_stops_samples": [
            int(np.count_nonzero((s[:, i] < ends[i, 0]) | (s[:, i] > ends[i, 1]))) for i in range(2)
        ],
        "paper_outside_workspace_roll_samples": int(np.count_nonzero(np.abs(pose.roll) > roll_max)),
        "paper_outside_workspace_pitch_samples": int(np.count_nonzero(np.abs(pose.pitch) > pitch_max)),
    }
    return Plan(
        t=pre.t,
        f_gr_hz=f_gr_hz,
        settings=settings,
        omega_loader=pre.w_loader,
        omega_filtered=w,
        s=s,
        s_dot=s_dot,
        s_ddot=s_ddot,
        force=force,
        power=force * s_dot,
        omega_z=omega_z,
        v_ok=v_ok,
        roll=pose.roll,
        pitch=pose.pitch,
        reference=ref,
        ride=pre.on_grid,
        source=source,
        notes=notes,
    )


# ---- the paper's study (Figs. 6 and 7) ----------------------------------------------------------------------
def _pearson_blocks(a: np.ndarray, *bs: np.ndarray) -> list[np.ndarray]:
    """Pearson coefficients of the columns of a (N, i) with those of each b (N, j): one (i, j) per b, from one
    pass over the samples (one centred matrix, one Gram product); NaN where a column does not vary."""
    x = np.hstack([a, *bs])
    z = x - x.mean(axis=0)
    gram = z.T @ z
    sd = np.sqrt(np.diag(gram))
    scale = np.outer(sd, sd)
    with np.errstate(invalid="ignore", divide="ignore"):
        c = np.where(scale > 0, gram / scale, np.nan)
    out, col, ni = [], a.shape[1], a.shape[1]
    for b in bs:
        out.append(c[:ni, col : col + b.shape[1]])
        col += b.shape[1]
    return out


def _layer_figures(s_dot: np.ndarray, omega: np.ndarray, power: np.ndarray, omega_loader: np.ndarray) -> dict:
    """Pearson 2×2 (rows ṡ1, ṡ4; columns ω_x, ω_y), the same against the loader's rates, median |N_i|."""
    p, p_loader = _pearson_blocks(s_dot, omega, omega_loader)
    return {
        "pearson": p.tolist(),
        "pearson_loader": p_loader.tolist(),
        "median_power_w": np.median(np.abs(power), axis=0).tolist(),
    }


@dataclass
class StudyResult:
    """The study over f_gr: one row per cut-off (None = no filter), both layers."""

    rows: list[dict] = field(default_factory=list)
    source: str = ""

    def row(self, f_gr_hz: float | None) -> dict:
        for r in self.rows:
            if r["f_gr_hz"] == f_gr_hz:
                return r
        raise KeyError(f"f_gr = {f_gr_hz} Hz is not in the study (have {[r['f_gr_hz'] for r in self.rows]})")

    def column(self, key: str) -> np.ndarray:
        """A column over the filtered rows (f_gr ascending), e.g. 'eta1', 'p4', 'ref_eta1'."""
        return np.array([r[key] for r in self.rows if r["f_gr_hz"] is not None])

    @property
    def f_gr(self) -> np.ndarray:
        return np.array([r["f_gr_hz"] for r in self.rows if r["f_gr_hz"] is not None], dtype=float)

    def table(self) -> str:
        head = (
            f"{'f_gr Hz':>8}{'p1':>8}{'p4':>8}{'eta1':>8}{'eta4':>8}   {'ref p1':>7}{'ref p4':>7}{'ref eta1':>9}"
            f"{'ref eta4':>9}   {'corr(ṡ1,ωx)':>12}{'corr(ṡ4,ωy)':>12}"
        )
        lines = [head]
        for r in self.rows:
            f = "none" if r["f_gr_hz"] is None else f"{r['f_gr_hz']:g}"
            lines.append(
                f"{f:>8}{r['p1']:>8.3f}{r['p4']:>8.3f}{r['eta1']:>8.3f}{r['eta4']:>8.3f}   {r['ref_p1']:>7.3f}"
                f"{r['ref_p4']:>7.3f}{r['ref_eta1']:>9.3f}{r['ref_eta4']:>9.3f}   {r['pearson'][0][0]:>12.3f}"
                f"{r['pearson'][1][1]:>12.3f}"
            )
        return "\n".join(lines)


def study(
    ride: Ride,
    f_grs=STUDY_GRID_HZ,
    cfg: Config | None = None,
    *,
    rate_hz: float | None = None,
    progress=None,
    workers: int | None = None,
    reference: bool = True,
) -> StudyResult:
    """The paper's study (§5, Figs. 6–7) over the cut-offs `f_grs` and no filter, on both layers.

    p1 = corr(ṡ1, ω_y) and p4 = corr(ṡ4, ω_x): the geometry pairs actuator 1 with pitch and actuator 4 with roll
    (the paper's text says the reverse); the full 2×2 matrix is kept in each row. ω is the platform's commanded
    rate (the filtered one) for the paper's layer and J_ω·ṡ of the limited reference for ``ref_*``; the same
    coefficients against the loader's own (unfiltered) rates are in ``pearson_loader``. η_i = median|N_i|(f_gr) /
    median|N_i|(no filter), taken over the ride (t ≥ 0). `progress(i, n)` is called after each plan.

    What does not depend on f_gr (resampling, lead-in, drift removal, the planner's limits) is computed once; the
    cut-offs run on `workers` threads (default: the machine's cores), the C++ loops releasing the GIL.
    `reference` False plans the paper's layer only (its ``ref_*`` figures are then NaN): the calibration's fast
    path."""
    import os
    from concurrent.futures import ThreadPoolExecutor, as_completed

    cfg = Config.default() if cfg is None else cfg
    rate = float(cfg.controller.rate_hz if rate_hz is None else rate_hz)
    grid: list[float | None] = [_check_f_gr(f, rate) for f in f_grs] + [None]
    pre = _prepare(ride, cfg, rate_hz, None)
    mech = pre.mech
    m = slice(int(np.searchsorted(pre.t, -1e-12)), None)  # the ride, t ≥ 0 (the plan's time base is uniform)

    nan_layer = {"pearson": [[np.nan] * 2] * 2, "pearson_loader": [[np.nan] * 2] * 2, "median_power_w": [np.nan] * 2}

    def one(f):
        w, _, s_dot, _, force, _ = _paper_layer(pre, f, ride.source)
        paper = _layer_figures(s_dot[m], w[m], force[m] * s_dot[m], pre.w_loader[m])
        if not reference:
            return f, paper, nan_layer, {"limited_samples": None}
        ref = _reference(pre, f, attitude=False)
        J = mech.angular_jacobian(ref.s[m], "platform")
        w_ref = np.einsum("nij,nj->ni", J, ref.s_dot[m])[:, :2]
        return f, paper, _layer_figures(ref.s_dot[m], w_ref, ref.power[m], pre.w_loader[m]), ref.events

    n_workers = max(1, min(len(grid), os.cpu_count() or 1) if workers is None else int(workers))
    raw: dict = {}
    with ThreadPoolExecutor(max_workers=n_workers) as pool:
        futures = {pool.submit(one, f): k for k, f in enumerate(grid)}
        for done, fut in enumerate(as_completed(futures), start=1):
            raw[futures[fut]] = fut.result()
            if progress is not None:
                progress(done, len(grid))
    raw = [raw[k] for k in range(len(grid))]
    base, base_ref = raw[-1][1]["median_power_w"], raw[-1][2]["median_power_w"]
    rows = []
    for f, kin, refl, events in raw:
        rows.append(
            {
                "f_gr_hz": f,
                "p1": kin["pearson"][0][1],
                "p4": kin["pearson"][1][0],
                "eta1": kin["median_power_w"][0] / base[0],
                "eta4": kin["median_power_w"][1] / base[1],
                "ref_p1": refl["pearson"][0][1],
                "ref_p4": refl["pearson"][1][0],
                "ref_eta1": refl["median_power_w"][0] / base_ref[0],
                "ref_eta4": refl["median_power_w"][1] / base_ref[1],
                "pearson": kin["pearson"],
                "pearson_loader": kin["pearson_loader"],
                "ref_pearson": refl["pearson"],
                "median_power_w": kin["median_power_w"],
                "ref_median_power_w": refl["median_power_w"],
                "ref_limited_samples": events["limited_samples"],
            }
        )
    return StudyResult(rows=rows, source=ride.source)
