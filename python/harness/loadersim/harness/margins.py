"""Robustness figures of the linear closed loop at one operating point: the constraints issue 4 puts on tuning.

Each loop is broken in turn with all the others closed, at the valve input of each actuator and again at the
position loop (force demand, inner loop closed). The input sensitivity S_i = 1/(1 + L_i) is read from the
loop-break inputs of `linear_model(loop_breaks=True)` on a dense frequency grid below the Nyquist frequency
(the dense-grid evaluation avoids python-control 0.10.2's discrete `bandwidth`/margin pitfalls), and

    Ms  = max |S_i|                   PM = 180° + ∠L_i at the first |L_i| = 1 crossing
    GM  = 1/|L_i| where ∠L_i = −180° and |L_i| < 1 (the smallest gain-increase margin; inf if none)
    peak |T| = max |s_i/r_i|           ζ_min over the closed-loop poles, z → s = ln z / T
(feedback alone, as the margins are a property of the feedback loop).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..settings import Config
from .linear import linear_model

__all__ = ["LoopMetrics", "loop_metrics", "write_margins_report"]


@dataclass
class LoopMetrics:
    pm_deg: list  # per break point: valve 1, valve 4, position 1, position 4
    gm_db: list
    ms: list
    peak_t: float  # max over both axes of |s_i / r_i|
    zeta_min: float  # smallest damping ratio of the closed-loop poles (z = 0 and |s| < 0.1 rad/s left out)

    def meets(self, pm_deg=45.0, gm_db=6.0, ms=1.7, peak_t=1.4, zeta=0.15) -> bool:
        return (
            min(self.pm_deg) >= pm_deg
            and min(self.gm_db) >= gm_db
            and max(self.ms) <= ms
            and self.peak_t <= peak_t
            and self.zeta_min >= zeta
        )


def _margins(L: np.ndarray) -> tuple[float, float]:
    mag, ph = np.abs(L), np.unwrap(np.angle(L))
    pm = np.inf
    cross = np.flatnonzero((mag[:-1] >= 1) & (mag[1:] < 1))
    if cross.size:
        k = cross[0]
        t = (mag[k] - 1) / (mag[k] - mag[k + 1])
        pm = 180.0 + np.degrees(ph[k] + t * (ph[k + 1] - ph[k]))
        pm = (pm + 180.0) % 360.0 - 180.0
    gm = np.inf
    wrapped = (ph + np.pi) % (2 * np.pi) - np.pi  # phase crossover: ∠L passes −180°
    flips = np.flatnonzero((np.sign(wrapped[:-1]) != np.sign(wrapped[1:])) & (np.abs(wrapped[:-1]) > np.pi / 2))
    for k in flips:  # gain-increase margin: only crossings below |L| = 1 (a conditionally stable loop's
        m = 0.5 * (mag[k] + mag[k + 1])  # low-frequency crossings at |L| ≫ 1 are gain-reduction margins)
        if m < 1.0:
            gm = min(gm, -20 * np.log10(m))
    return float(pm), float(gm)


def figures(S: list, T: list, poles_z: np.ndarray, dt_s: float) -> LoopMetrics:
    """LoopMetrics from the four input sensitivities S (valve 1, valve 4, position 1, position 4) and the two
    s_i/r_i responses T, sampled on one frequency grid, and the discrete closed-loop poles."""
    pm, gm, ms = [], [], []
    for Si in S:
        p, g = _margins(1.0 / Si - 1.0)
        pm.append(p)
        gm.append(g)
        ms.append(float(np.max(np.abs(Si))))
    peak_t = max(float(np.max(np.abs(Ti))) for Ti in T)
    return LoopMetrics(pm, gm, ms, peak_t, least_damping(poles_z, dt_s))


def least_damping(poles_z, dt_s: float) -> float:
    """Smallest damping ratio of discrete poles, z → s = ln z / T; z = 0 (the delays, dead-beat) and |s| < 0.1
    rad/s (the integrators' slow real poles) left out; inf if none remain."""
    z = np.asarray(poles_z, dtype=complex)
    z = z[np.abs(z) > 1e-9]
    s = np.log(z) / dt_s
    keep = np.abs(s) > 0.1
    return float(np.min(-s[keep].real / np.abs(s[keep]))) if keep.any() else float("inf")


def metric_freqs(dt_s: float, n_freqs: int = 600) -> np.ndarray:
    """The frequency grid of the margins, rad/s: 0.1 Hz to just below the Nyquist frequency."""
    return np.logspace(np.log10(2 * np.pi * 0.1), np.log10(0.98 * np.pi / dt_s), n_freqs)


def loop_metrics(cfg: Config, pose=(0.0, 0.0), payload: float = 1.0, n_freqs: int = 600) -> LoopMetrics:
    import control as ct

    sys = linear_model(cfg, pose, payload, feedforward=False, loop_breaks=True)
    dt = sys.dt
    w = metric_freqs(dt, n_freqs)
    names, outs = sys.input_labels, sys.output_labels
    resp = lambda o, i: ct.frequency_response(sys[outs.index(o), names.index(i)], w).complex.ravel()  # noqa: E731
    S = [resp(o, i) for o, i in (("u1", "d1"), ("u4", "d4"), ("Fd1", "dF1"), ("Fd4", "dF4"))]
    T = [resp(f"s{a}", f"r{a}") for a in ("1", "4")]
    return figures(S, T, ct.poles(sys), dt)


def write_margins_report(cfg: Config, out_dir, truths=None, poses=None, workers: int = 2) -> tuple[Path, str]:
    """Loop-break margins, Ms, peak |T| and ζ_min of the linear loop (feedback alone) over the grid's poses ×
    truths (default `grid.truth_grid()`: the plant varied, the controller's model as described), to
    out_dir/margins.csv; returns the path and a one-line summary of the worst figures. Computed with the matrix
    form of the loop (fastloop; tests/python/test_tuning.py holds its figures equal to `loop_metrics`)."""
    import csv

    from .fastloop import AxisGainVector
    from .tuning import build_points, evaluate

    path = Path(out_dir) / "margins.csv"
    breaks = ("valve1", "valve4", "position1", "position4")
    gains = [AxisGainVector.from_config(cfg, a) for a in range(2)]
    rows = []
    for pm in build_points(cfg, truths, poses, workers):
        m = evaluate(pm, gains).metrics
        t = pm.truth
        truth = [t.get("payload", 1.0), t.get("bulk_modulus", 1.0), t.get("valve_gain", 1.0)]
        rows.append([pm.name, *truth, *m.pm_deg, *m.gm_db, *m.ms, m.peak_t, m.zeta_min, m.meets()])
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(
            ["pose", "payload", "bulk_modulus", "valve_gain"]
            + [f"pm_deg_{b}" for b in breaks]
            + [f"gm_db_{b}" for b in breaks]
            + [f"ms_{b}" for b in breaks]
            + ["peak_t", "zeta_min", "meets_constraints"]
        )
        w.writerows(rows)
    pm = min(min(r[4:8]) for r in rows)
    gm = min(min(r[8:12]) for r in rows)
    ms = max(max(r[12:16]) for r in rows)
    pt = max(r[16] for r in rows)
    zt = min(r[17] for r in rows)
    ok = sum(r[18] for r in rows)
    summary = (
        f"linear loop, worst over the grid: PM {pm:.1f}° (≥ 45), GM {gm:.1f} dB (≥ 6), Ms {ms:.2f} (≤ 1.7), "
        f"peak |T| {pt:.2f} (≤ 1.4), ζ_min {zt:.3f} (≥ 0.15); {ok}/{len(rows)} points meet all"
    )
    return path, summary
