"""The operating grid of issue 4 and the measured closed-loop bandwidth over it (nonlinear C++ loop).

9 poses (the middle, the four corners and four edge midpoints of the workspace box) × payloads 0.8 / 1 / 1.2
(mass and inertia scaled together) × both axes × feedback alone and with feed-forward.
"""

from __future__ import annotations

import csv
import json
import sys
from concurrent.futures import ThreadPoolExecutor
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from ..mechanism import Mechanism
from ..settings import Config
from ..workspace import workspace_poses
from .frequency import first_crossing_hz, measure_frequency_response
from .linear import linear_model, reference_response

__all__ = ["BandwidthPoint", "measure_grid", "operating_poses", "write_bandwidth_report"]

DEFAULT_FREQS_HZ = (0.5, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 12, 14, 17, 20)


def operating_poses(cfg: Config) -> list[tuple[str, float, float]]:
    """(name, roll, pitch) in rad: the 9 poses of the grid (the workspace table's poses)."""
    return workspace_poses(Mechanism(cfg.mechanism))


@dataclass
class BandwidthPoint:
    pose: str
    roll_deg: float
    pitch_deg: float
    payload: float
    axis: int
    feedforward: bool
    bandwidth_hz: float  # first −3 dB crossing (inf: none within the frequencies measured)
    gain_db_8hz: float
    phase_deg_8hz: float
    freqs_hz: list
    gain_db: list
    phase_deg: list
    # python-control prediction of the same response (linear_model with the same feed-forward setting) and its
    # worst deviation from the measurement up to 12 Hz
    linear_gain_db: list | None = None
    linear_phase_deg: list | None = None
    linear_max_db_error_12hz: float | None = None
    linear_max_deg_error_12hz: float | None = None


def measure_grid(
    cfg: Config,
    freqs_hz=DEFAULT_FREQS_HZ,
    amplitude_m: float = 0.002,
    payloads=(0.8, 1.0, 1.2),
    feedforward=(False, True),
    poses=None,
    workers: int = 2,
    progress: bool = False,
) -> list[BandwidthPoint]:
    """Measures every (pose, payload, axis, feed-forward) point; the simulations run in `workers` threads."""
    poses = poses or operating_poses(cfg)
    jobs = [
        (name, r, p, pl, axis, ff) for (name, r, p) in poses for pl in payloads for axis in (0, 1) for ff in feedforward
    ]
    freqs = np.asarray(freqs_hz, dtype=float)

    def one(job):
        name, r, p, pl, axis, ff = job
        f, g, ph = measure_frequency_response(cfg, axis, freqs, amplitude_m, (r, p), pl, ff, workers=1, strict=False)
        g_db = 20 * np.log10(g)
        h = reference_response(linear_model(cfg, (r, p), pl, feedforward=ff), axis, f)
        lg, lp = 20 * np.log10(np.abs(h)), np.degrees(np.angle(h))
        upto = (f <= 12.0) & np.isfinite(g_db)
        lin = {
            "linear_gain_db": lg.tolist(),
            "linear_phase_deg": lp.tolist(),
            "linear_max_db_error_12hz": float(np.max(np.abs(lg - g_db)[upto])),
            "linear_max_deg_error_12hz": float(np.max(np.abs(lp - ph)[upto])),
        }
        return BandwidthPoint(
            name,
            float(np.degrees(r)),
            float(np.degrees(p)),
            pl,
            axis,
            ff,
            first_crossing_hz(f, g),
            float(np.interp(8.0, f, g_db)),
            float(np.interp(8.0, f, ph)),
            f.tolist(),
            g_db.tolist(),
            ph.tolist(),
            **lin,
        )

    out: list[BandwidthPoint] = []
    with ThreadPoolExecutor(max_workers=max(1, workers)) as ex:
        for k, point in enumerate(ex.map(one, jobs), start=1):
            out.append(point)
            if progress:
                bar = "#" * (30 * k // len(jobs))
                print(f"\r[{bar:<30}] {k}/{len(jobs)} operating points", end="", file=sys.stderr, flush=True)
    if progress:
        print(file=sys.stderr)
    return out


def write_bandwidth_report(points: list[BandwidthPoint], out_dir: str | Path) -> dict[str, Path]:
    """CSV (one row per point), JSON (everything) and a Bode-magnitude/phase PNG per axis, with the 8 Hz line."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    csv_path, json_path = out / "bandwidth.csv", out / "bandwidth.json"
    keys = [
        "pose",
        "roll_deg",
        "pitch_deg",
        "payload",
        "axis",
        "feedforward",
        "bandwidth_hz",
        "gain_db_8hz",
        "phase_deg_8hz",
        "linear_max_db_error_12hz",
        "linear_max_deg_error_12hz",
    ]
    with open(csv_path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(keys)
        for p in points:
            w.writerow([getattr(p, k) for k in keys])

    def finite_or_none(v):  # strict JSON has no NaN/inf: a spoiled point is null, "no crossing" is null too
        if isinstance(v, list):
            return [finite_or_none(x) for x in v]
        return None if isinstance(v, float) and not np.isfinite(v) else v

    rows = [{k: finite_or_none(v) for k, v in asdict(p).items()} for p in points]
    json_path.write_text(json.dumps(rows, indent=1, allow_nan=False))
    files = {"csv": csv_path, "json": json_path}
    for axis in (0, 1):
        fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 7), sharex=True)
        for p in points:
            if p.axis != axis:
                continue
            style = "-" if p.feedforward else "--"
            a1.semilogx(p.freqs_hz, p.gain_db, style, lw=0.8, alpha=0.7)
            a2.semilogx(p.freqs_hz, p.phase_deg, style, lw=0.8, alpha=0.7)
            if p.linear_gain_db is not None:
                a1.semilogx(p.freqs_hz, p.linear_gain_db, ":", color="k", lw=0.6, alpha=0.5)
                a2.semilogx(p.freqs_hz, p.linear_phase_deg, ":", color="k", lw=0.6, alpha=0.5)
        for a in (a1, a2):
            a.axvline(8.0, color="k", lw=1.2)
            a.grid(True, which="both", alpha=0.3)
        a1.axhline(-3.0, color="r", lw=0.8)
        a1.set_ylabel("|s / s_ref|, dB")
        a2.set_ylabel("phase, deg")
        a2.set_xlabel("frequency, Hz")
        a1.set_title(
            f"actuator {'14'[axis]}: measured on the nonlinear loop, 9 poses × 3 payloads\n"
            "solid: with feed-forward, dashed: feedback alone, dotted: linear prediction",
            fontsize=9,
        )
        fig.tight_layout()
        path = out / f"bode_actuator{'14'[axis]}.png"
        fig.savefig(path, dpi=110)
        plt.close(fig)
        files[f"bode{axis}"] = path
    return files
