"""The operating grid and the measured closed-loop bandwidth over it (nonlinear C++ loop).

9 poses (the middle, the four corners and four edge midpoints of the workspace box) × the truth grid × both axes
× feedback alone and with feed-forward. The truth grid varies the plant while the controller's model stays as
described: payload 0.8 / 1 / 1.2 (mass and inertia together) × bulk modulus 0.7 / 1 / 1.4 × valve gain 0.9 / 1.1,
plus the nominal truth (19 plants). Every robustness figure is therefore earned against a plant the controller
does not know exactly.
"""

from __future__ import annotations

import csv
import json
import sys
import threading
from concurrent.futures import ThreadPoolExecutor
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from ..mechanism import Mechanism
from ..settings import Config
from ..simulator import Simulator
from ..workspace import workspace_poses
from .frequency import first_crossing_hz, measure_frequency_response

__all__ = [
    "BandwidthPoint",
    "bandwidth_summary",
    "measure_grid",
    "operating_poses",
    "point_meets",
    "truth_grid",
    "truth_label",
    "write_bandwidth_report",
]

DEFAULT_FREQS_HZ = (0.5, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 12, 14, 17, 20)

TRUTH_PAYLOADS = (0.8, 1.0, 1.2)
TRUTH_BULK_MODULI = (0.7, 1.0, 1.4)
TRUTH_VALVE_GAINS = (0.9, 1.1)
# The varied truth factors, in grid order, and the columns that name a grid point in the CSV reports
TRUTH_GRID_KEYS = ("payload", "bulk_modulus", "valve_gain")
POINT_COLUMNS = ("pose", "roll_deg", "pitch_deg", *TRUTH_GRID_KEYS)


def truth_grid(
    payloads=TRUTH_PAYLOADS, bulk_moduli=TRUTH_BULK_MODULI, valve_gains=TRUTH_VALVE_GAINS, nominal: bool = True
) -> list[dict]:
    """The plants of the robustness grid as truth dicts (keys of `Config.with_truth`): the nominal truth first
    (with `nominal`), then payload × bulk modulus × valve gain."""
    out = [{"payload": 1.0, "bulk_modulus": 1.0, "valve_gain": 1.0}] if nominal else []
    out += [
        {"payload": float(p), "bulk_modulus": float(b), "valve_gain": float(v)}
        for p in payloads
        for b in bulk_moduli
        for v in valve_gains
    ]
    return out


def truth_label(truth: dict) -> str:
    """Short name of a truth: 'm1.2/β0.7/kv0.9'."""
    return f"m{truth.get('payload', 1.0):g}/β{truth.get('bulk_modulus', 1.0):g}/kv{truth.get('valve_gain', 1.0):g}"


def is_nominal(truth: dict) -> bool:
    return all(float(v) == 1.0 for v in truth.values())


class TruthFactors:
    """The truth factors of a point's plant, by name, for the classes that carry a `truth` dict."""

    truth: dict

    @property
    def payload(self) -> float:
        return float(self.truth.get("payload", 1.0))

    @property
    def bulk_modulus(self) -> float:
        return float(self.truth.get("bulk_modulus", 1.0))

    @property
    def valve_gain(self) -> float:
        return float(self.truth.get("valve_gain", 1.0))

    @property
    def nominal(self) -> bool:
        return is_nominal(self.truth)


def operating_poses(cfg: Config) -> list[tuple[str, float, float]]:
    """(name, roll, pitch) in rad: the 9 poses of the grid (the workspace table's poses)."""
    return workspace_poses(Mechanism(cfg.mechanism))


@dataclass
class BandwidthPoint:
    pose: str
    roll_deg: float
    pitch_deg: float
    truth: dict  # the plant's truth factors (the controller's model is the configuration's description)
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
    truths=None,
    feedforward=(False, True),
    poses=None,
    workers: int = 2,
    progress: bool = False,
) -> list[BandwidthPoint]:
    """Measures every (pose, truth, axis, feed-forward) point; the simulations run in `workers` threads.
    `truths` defaults to `truth_grid()`; each is laid over the configuration's own with `Config.with_truth`."""
    from .fastloop import AxisGainVector, PointModel
    from .fastloop import reference_response as linear_response
    from .frequency import measurement_simulator

    poses = poses or operating_poses(cfg)
    truths = truth_grid() if truths is None else list(truths)
    cfgs = [cfg.with_truth(**t) for t in truths]
    freqs = np.asarray(freqs_hz, dtype=float)
    # One Simulator per plant and feed-forward setting, one linear point per plant and pose: built as needed,
    # shared by the axes and sweeps that use them (threads read them; nothing in them changes).
    lock = threading.Lock()
    sims: dict = {}
    linear: dict = {}

    def simulator(k, ff):
        with lock:
            if (k, ff) not in sims:
                sims[(k, ff)] = measurement_simulator(cfgs[k], 1.0, ff)
            return sims[(k, ff)]

    def linear_point(k, name, r, p):
        with lock:
            if (k, name) not in linear:
                if ("unit", k) not in linear:  # the feed-forwards' scales per unit gain: one Simulator per plant
                    unit = PointModel.unit_config(cfgs[k])
                    linear[("unit", k)] = (unit, Simulator(unit))
                unit, sim = linear[("unit", k)]
                linear[(k, name)] = PointModel.build(cfgs[k], (r, p), name=name, sim=sim, unit=unit)
            return linear[(k, name)]

    jobs = [
        (name, r, p, k, axis, ff)
        for k in range(len(truths))
        for ff in feedforward
        for (name, r, p) in poses
        for axis in (0, 1)
    ]

    def one(job):
        name, r, p, k, axis, ff = job
        c = cfgs[k]
        sim = simulator(k, ff)
        f, g, ph = measure_frequency_response(
            c, axis, freqs, amplitude_m, (r, p), 1.0, ff, workers=1, strict=False, sim=sim
        )
        g_db = 20 * np.log10(g)
        # the linear prediction of the same response: the matrix form of linear_model (a test holds the two
        # equal), with the gains as the loop runs them (a switched-off feed-forward at gain 0)
        on = ff and c.controller.feedforward
        gains = [AxisGainVector.from_config(sim.cfg, a, switches=True) for a in range(2)]
        h = linear_response(linear_point(k, name, r, p), gains, f, on)[:, axis]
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
            c.truth_dict(),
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


# Targets of the grid (docs/controller.md): feedback alone −3 dB at or above 8 Hz; with feed-forward at 8 Hz the
# gain within ±1.5 dB (±1 dB at the nominal truth) and the phase lag at most 15°.
TARGET_BANDWIDTH_HZ = 8.0
TARGET_FF_GAIN_DB = 1.5
TARGET_FF_GAIN_DB_NOMINAL = 1.0
TARGET_FF_LAG_DEG = 15.0


def point_meets(p: BandwidthPoint) -> bool:
    """Whether a measured point meets its target (see TARGET_*); a point the supervisor spoiled does not."""
    if not p.feedforward:
        return bool(np.isfinite(p.bandwidth_hz) and p.bandwidth_hz >= TARGET_BANDWIDTH_HZ) or p.bandwidth_hz == np.inf
    lim = TARGET_FF_GAIN_DB_NOMINAL if is_nominal(p.truth) else TARGET_FF_GAIN_DB
    return bool(abs(p.gain_db_8hz) <= lim and -p.phase_deg_8hz <= TARGET_FF_LAG_DEG)


def bandwidth_summary(points: list[BandwidthPoint]) -> str:
    """The grid's figures against the targets, with the worst point of each, as text."""

    def name(p):
        return f"{p.pose} {truth_label(p.truth)} actuator {'14'[p.axis]}"

    lines = []
    fb = [p for p in points if not p.feedforward]
    if fb:
        w = min(fb, key=lambda p: p.bandwidth_hz if np.isfinite(p.bandwidth_hz) else np.inf)
        ok = sum(point_meets(p) for p in fb)
        lines.append(
            f"feedback alone, −3 dB: worst {w.bandwidth_hz:.2f} Hz at {name(w)}; {ok}/{len(fb)} points ≥ "
            f"{TARGET_BANDWIDTH_HZ:g} Hz"
        )
    ff = [p for p in points if p.feedforward]
    if ff:
        hi = max(ff, key=lambda p: p.gain_db_8hz)
        lo = min(ff, key=lambda p: p.gain_db_8hz)
        lag = min(ff, key=lambda p: p.phase_deg_8hz)
        nom = [p for p in ff if is_nominal(p.truth)]
        ok = sum(point_meets(p) for p in ff)
        lines.append(
            f"with feed-forward at 8 Hz: gain {lo.gain_db_8hz:+.2f} ({name(lo)}) … {hi.gain_db_8hz:+.2f} dB "
            f"({name(hi)}), worst lag {-lag.phase_deg_8hz:.1f}° ({name(lag)}); {ok}/{len(ff)} points within "
            f"±{TARGET_FF_GAIN_DB:g} dB (±{TARGET_FF_GAIN_DB_NOMINAL:g} dB at the nominal plant) and "
            f"{TARGET_FF_LAG_DEG:g}°"
            + (
                f"; nominal plant {min(p.gain_db_8hz for p in nom):+.2f} … {max(p.gain_db_8hz for p in nom):+.2f} dB"
                if nom
                else ""
            )
        )
    for flag in (False, True):
        lin = [p for p in points if p.feedforward == flag and p.linear_max_db_error_12hz is not None]
        if lin:
            db = max(lin, key=lambda p: p.linear_max_db_error_12hz)
            deg = max(lin, key=lambda p: p.linear_max_deg_error_12hz)
            ok = sum(p.linear_max_db_error_12hz <= 1 and p.linear_max_deg_error_12hz <= 5 for p in lin)
            lines.append(
                f"linear prediction vs measurement up to 12 Hz, {'with feed-forward' if flag else 'feedback alone'}: "
                f"worst {db.linear_max_db_error_12hz:.2f} dB ({name(db)}), {deg.linear_max_deg_error_12hz:.1f}° "
                f"({name(deg)}); {ok}/{len(lin)} points within 1 dB and 5°"
            )
    return "\n".join(lines)


def write_bandwidth_report(points: list[BandwidthPoint], out_dir: str | Path) -> dict[str, Path]:
    """CSV (one row per point), JSON (everything) and a Bode-magnitude/phase PNG per axis, with the 8 Hz line."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    csv_path, json_path = out / "bandwidth.csv", out / "bandwidth.json"
    keys = [
        *POINT_COLUMNS,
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
            w.writerow([p.truth.get(k, 1.0) if k in TRUTH_GRID_KEYS else getattr(p, k) for k in keys])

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
            f"actuator {'14'[axis]}: measured on the nonlinear loop, {len({p.pose for p in points})} poses × "
            f"{len({truth_label(p.truth) for p in points})} plants, the controller's model nominal\n"
            "solid: with feed-forward, dashed: feedback alone, dotted: linear prediction",
            fontsize=9,
        )
        fig.tight_layout()
        path = out / f"bode_actuator{'14'[axis]}.png"
        fig.savefig(path, dpi=110)
        plt.close(fig)
        files[f"bode{axis}"] = path
    return files
