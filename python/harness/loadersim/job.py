"""The main job: ride → plan → closed loop → cues, study, transfer, power unit → figures for the report.

`run_job` does the work and returns a `JobResult` holding every array and figure; `report.py` writes it out.
Data flows one way: nothing here changes the ride, the plan or the configuration.
"""

from __future__ import annotations

import hashlib
import sys
import time
from dataclasses import dataclass, field

import numpy as np

from . import __version__
from .cues import compare, measured_transfer, model_transfer, platform_cues
from .hpu import size_power_unit
from .mechanism import Mechanism
from .planner import STUDY_GRID_HZ, plan, study
from .ride import Ride
from .settings import Config
from .simulator import STATES, Simulator, fault_names

__all__ = ["JobResult", "Progress", "config_hash", "run_job"]


def config_hash(cfg: Config) -> str:
    """sha256 of the configuration as written by Config.to_toml (first 16 hex digits)."""
    import tomli_w

    return hashlib.sha256(tomli_w.dumps(cfg.to_dict()).encode()).hexdigest()[:16]


class Progress:
    """A one-line progress bar on stderr (plain lines when stderr is not a terminal)."""

    def __init__(self, stages: list[tuple[str, float]], stream=None, enabled: bool = True):
        self.stages = stages  # (name, weight)
        self.total = sum(w for _, w in stages)
        self.done = 0.0
        self.stream = stream or sys.stderr
        self.enabled = enabled
        self.tty = getattr(self.stream, "isatty", lambda: False)()
        self.t0 = time.perf_counter()

    def show(self, name: str, fraction: float = 0.0) -> None:
        if not self.enabled:
            return
        w = dict(self.stages)[name]
        frac = min(1.0, (self.done + w * fraction) / self.total)
        bar = "#" * int(30 * frac) + "-" * (30 - int(30 * frac))
        line = f"[{bar}] {100 * frac:3.0f}%  {name:<28} {time.perf_counter() - self.t0:5.1f} s"
        if self.tty:
            self.stream.write("\r" + line)
        elif fraction == 0.0:
            self.stream.write(line + "\n")
        self.stream.flush()

    def finish(self, name: str) -> None:
        self.done += dict(self.stages)[name]

    def close(self) -> None:
        if self.enabled and self.tty:
            self.stream.write("\n")
            self.stream.flush()


@dataclass
class JobResult:
    ride: Ride
    cfg: Config
    plan: object  # planner.Plan
    sim: object  # simulator.SimulationResult
    loader_cues: dict  # omega, f (N, 3) at the ride's comparison point, loader axes
    platform_cues: dict  # omega, f, a_kin (N, 3) at O_k, platform axes
    fidelity: object  # cues.CueFidelity
    study: object  # planner.StudyResult
    transfer_model: dict
    transfer_measured: dict  # roll, pitch: f_hz, h, coherence
    power_unit: object  # hpu.PowerUnitSizing
    bandwidth: dict
    figures: dict  # the summary: tracking, peaks against limits, events
    meta: dict = field(default_factory=dict)


def _bandwidth(cfg: Config) -> dict:
    """The harness's linear loop at the middle position: feedback-alone −3 dB and the 8 Hz feed-forward figure
    per axis (the full nonlinear grid is `loadersim bandwidth`)."""
    from .harness.frequency import first_crossing_hz
    from .harness.linear import linear_model, reference_response

    f = np.geomspace(0.5, 60, 240)
    fb, ff = linear_model(cfg, feedforward=False), linear_model(cfg, feedforward=True)
    out = {}
    for i, name in enumerate(("actuator1", "actuator4")):
        g_fb = np.abs(reference_response(fb, i, f))
        h8 = reference_response(ff, i, [8.0])[0]
        out[name] = {
            "feedback_minus3db_hz": first_crossing_hz(f, g_fb, reference_gain=1.0),
            "ff_gain_db_8hz": float(20 * np.log10(abs(h8))),
            "ff_phase_deg_8hz": float(np.degrees(np.angle(h8))),
        }
    return out


def _figures(cfg: Config, mech: Mechanism, sim: Simulator, p, res, mask) -> dict:
    from .sizing import capability

    ref = p.reference
    sup = sim._core.supervisor_params
    # Tracking is measured while the servo follows the plan (ENGAGED); if the supervisor parked, say when and why.
    engaged_state = STATES.index("ENGAGED")
    engaged = mask & (res.state == engaged_state)
    left = np.flatnonzero(res.state != engaged_state)  # the lead-in included
    e = res.s[engaged] - ref.s[engaged]
    roll_err = np.degrees(res.roll[engaged] - ref.roll[engaged])
    pitch_err = np.degrees(res.pitch[engaged] - ref.pitch[engaged])
    force, sd = res.force[mask], res.s_dot[mask]
    cap = np.column_stack([capability(cfg, i, force[:, i], sd[:, i]) for i in range(2)])
    with np.errstate(divide="ignore", invalid="ignore"):
        use = np.where(cap > 0, np.abs(force) / cap, np.inf)
    power = force * sd
    ends = mech.end_stops
    if not np.any(engaged):  # parked before the ride began: no tracking to measure
        e = roll_err = pitch_err = np.full((1, 2), np.nan)
    return {
        "tracking_rms_mm": (1e3 * np.sqrt(np.mean(e**2, axis=0))).tolist(),
        "tracking_max_mm": (1e3 * np.max(np.abs(e), axis=0)).tolist(),
        "roll_error_rms_deg": float(np.sqrt(np.mean(roll_err**2))),
        "pitch_error_rms_deg": float(np.sqrt(np.mean(pitch_err**2))),
        "stroke_min_m": np.min(res.s[mask], axis=0).tolist(),
        "stroke_max_m": np.max(res.s[mask], axis=0).tolist(),
        "soft_limits_m": [list(sup.soft_min_m), list(sup.soft_max_m)],
        "end_stops_m": ends.tolist(),
        "peak_velocity_mps": np.max(np.abs(sd), axis=0).tolist(),
        "velocity_limit_mps": list(sup.velocity_limit_mps),
        "peak_force_n": np.max(np.abs(force), axis=0).tolist(),
        "peak_force_share_of_capability": np.max(use, axis=0).tolist(),
        "peak_power_w": np.max(np.abs(power), axis=0).tolist(),
        "median_power_w": np.median(np.abs(power), axis=0).tolist(),
        "plan_peak_force_n": np.max(np.abs(ref.force[mask]), axis=0).tolist(),
        "plan_peak_power_w": np.max(np.abs(ref.power[mask]), axis=0).tolist(),
        "peak_pressure_mpa": float(np.max(res.pressure[mask]) / 1e6),
        "pressure_limit_mpa": sup.pressure_limit_pa / 1e6,
        "planner_events": ref.events,
        "paper_layer_notes": p.notes,
        "supervisor_events": {k: (list(v) if isinstance(v, tuple) else v) for k, v in res.events.items()},
        "status": res.status,
        "final_state": STATES[int(res.state[-1])] if res.ok else res.status,
        "faults": fault_names(int(res.faults[-1])),
        "engaged_share": float(np.count_nonzero(engaged) / max(np.count_nonzero(mask), 1)),
        "left_engaged_at_s": float(p.t[left[0]]) if left.size else None,
    }


def run_job(
    ride: Ride,
    cfg: Config | None = None,
    f_gr_hz: float | None = 8.0,
    *,
    study_grid=STUDY_GRID_HZ,
    progress: bool = True,
    seed: int | None = None,
) -> JobResult:
    """The whole chain on `ride`. `seed` is recorded (the ride's seed, for the report)."""
    cfg = Config.default() if cfg is None else cfg
    t_start = time.perf_counter()
    bar = Progress(
        [("plan", 2), ("closed loop", 2), ("cues and transfer", 2), ("study", 10), ("bandwidth", 3)],
        enabled=progress,
    )
    timings = {}

    def stage(name):
        bar.show(name)
        return time.perf_counter()

    t0 = stage("plan")
    p = plan(ride, f_gr_hz, cfg)
    timings["plan_s"] = time.perf_counter() - t0
    bar.finish("plan")

    t0 = stage("closed loop")
    sim = Simulator(cfg)
    ref = p.reference
    res = sim.run(p.t, ref.s, ref.s_dot, ref.s_ddot, start="engaged")
    timings["closed_loop_s"] = time.perf_counter() - t0
    bar.finish("closed loop")

    t0 = stage("cues and transfer")
    mask = p.ride_mask
    mech = Mechanism(cfg.mechanism, source=cfg.source)
    if not res.ok:
        raise RuntimeError(
            f"the closed loop stopped at sample {res.failed_at} (t = {p.t[res.failed_at]:.3f} s): {res.status}"
        )
    s_ddot = np.gradient(res.s_dot, p.dt_s, axis=0, edge_order=2)
    pc = platform_cues(mech, res.s[mask], res.s_dot[mask], s_ddot[mask])
    on = p.ride
    lc = {"omega": on.omega, "f": on.accel_at(on.comparison_point_m)}
    where = "imu point" if on.cab_point_m is None else "cab point"
    point = (
        f"platform: O_k (cab mass centre); loader: the {where} "
        f"{np.array2string(on.comparison_point_m, precision=3)} m in the loader frame"
    )
    fid = compare(on.t, lc, pc, point)
    tm = model_transfer(cfg, f_gr_hz, np.geomspace(0.1, 30, 200))
    tmeas = {
        "roll": measured_transfer(on.t, lc["omega"][:, 0], pc["omega"][:, 0]),
        "pitch": measured_transfer(on.t, lc["omega"][:, 1], pc["omega"][:, 1]),
    }
    hpu = size_power_unit(
        p.t[mask], res.supply_flow[mask], res.supply_power[mask], cfg.hydraulics.supply.supply_pressure_pa
    )
    timings["cues_s"] = time.perf_counter() - t0
    bar.finish("cues and transfer")

    t0 = stage("study")
    grid = sorted(set(float(f) for f in study_grid) | {7.0, 8.0})
    st = study(ride, grid, cfg, progress=lambda k, n: bar.show("study", k / n))
    timings["study_s"] = time.perf_counter() - t0
    bar.finish("study")

    t0 = stage("bandwidth")
    bw = _bandwidth(cfg)
    timings["bandwidth_s"] = time.perf_counter() - t0
    bar.finish("bandwidth")
    bar.close()

    figures = _figures(cfg, mech, sim, p, res, mask)
    timings["total_s"] = time.perf_counter() - t_start
    meta = {
        "version": __version__,
        "config": cfg.source,
        "config_sha256_16": config_hash(cfg),
        "ride": ride.source,
        "seed": seed if seed is not None else ride.meta.get("seed"),
        "f_gr_hz": f_gr_hz,
        "duration_s": ride.duration_s,
        "plan_rate_hz": p.rate_hz,
        "timings": timings,
    }
    return JobResult(
        ride=ride,
        cfg=cfg,
        plan=p,
        sim=res,
        loader_cues=lc,
        platform_cues=pc,
        fidelity=fid,
        study=st,
        transfer_model=tm,
        transfer_measured=tmeas,
        power_unit=hpu,
        bandwidth=bw,
        figures=figures,
        meta=meta,
    )
