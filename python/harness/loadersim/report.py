"""The report of a job: one HTML page with PNG figures beside it, the numbers as JSON and CSV.

Files written into the output folder (``REPORT_FILES``): report.html, summary.json, study.csv, cues.csv,
timeseries.csv (every 20th plan sample: 100 Hz at the 2 kHz plan rate, as the header says), timeseries.npz
(every array at the full plan rate), and the figures. Every figure has axes with units.
"""

from __future__ import annotations

import csv
import html
import json
from pathlib import Path

import numpy as np

from .cues import OCTAVE_CENTRES_HZ
from .drawing import draw_poses
from .mechanism import Mechanism
from .ride import PAPER_RIDE

__all__ = ["FIGURES", "REPORT_FILES", "summary_table", "write_report"]

FIGURES = (
    "ride.png",
    "ride_spectra.png",
    "ride_cab_body.png",
    "attitude.png",
    "actuators.png",
    "study_pearson.png",
    "study_power.png",
    "cues.png",
    "cue_bands.png",
    "transfer.png",
    "power_unit.png",
    "mechanism.png",
)
REPORT_FILES = ("report.html", "summary.json", "study.csv", "cues.csv", "timeseries.csv", "timeseries.npz", *FIGURES)


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _save(fig, out: Path, name: str) -> Path:
    fig.tight_layout()
    fig.savefig(out / name, dpi=90)
    _plt().close(fig)
    return out / name


def _trace(t: np.ndarray, y: np.ndarray, bins: int = 2000) -> tuple[np.ndarray, np.ndarray]:
    """A long time history thinned for drawing without losing a peak: per bin of samples its minimum and its
    maximum, in time order. At the report's 90 dpi a bin of a 2000-bin trace is a fraction of a pixel, so the
    drawing is that of every sample, and matplotlib draws 4000 points in place of 240 000."""
    t, y = np.asarray(t), np.asarray(y)
    n = y.shape[0]
    if n <= 4 * bins:
        return t, y
    k = n // bins
    m = k * bins
    tb, yb = t[:m].reshape(bins, k), y[:m].reshape(bins, k)
    lo, hi = yb.argmin(axis=1), yb.argmax(axis=1)
    first, second = np.minimum(lo, hi), np.maximum(lo, hi)
    rows = np.arange(bins)
    tt = np.column_stack([tb[rows, first], tb[rows, second]]).ravel()
    yy = np.column_stack([yb[rows, first], yb[rows, second]]).ravel()
    return np.concatenate([tt, t[m:]]), np.concatenate([yy, y[m:]])


def _psd(x: np.ndarray, fs: float):
    from scipy import signal

    nper = int(min(x.size, 2 ** int(np.floor(np.log2(8 * fs)))))
    return signal.welch(x - x.mean(), fs=fs, nperseg=nper)


# ---- figures --------------------------------------------------------------------------------------------
def _fig_ride(job, out):
    plt = _plt()
    r = job.ride
    roll, pitch = r.attitude()
    fig, ax = plt.subplots(3, 1, figsize=(11, 8), sharex=True)
    for k, lab in enumerate(("ω_x (roll rate)", "ω_y (pitch rate)", "ω_z (yaw rate)")):
        ax[0].plot(*_trace(r.t, r.omega[:, k]), lw=0.5, label=lab)
    ax[0].set_ylabel("angular velocity, rad/s")
    ax[0].legend(loc="upper right", fontsize=8)
    g = job.cfg.mechanism.gravity_mps2
    for k, lab in enumerate(("f_x", "f_y", f"f_z − {g:g}")):
        ax[1].plot(*_trace(r.t, r.accel[:, k] - (g if k == 2 else 0.0)), lw=0.5, label=lab)
    ax[1].set_ylabel("specific force at the IMU, m/s²")
    ax[1].legend(loc="upper right", fontsize=8)
    ax[2].plot(*_trace(r.t, np.degrees(roll)), label="roll")
    ax[2].plot(*_trace(r.t, np.degrees(pitch)), label="pitch")
    ax[2].set_ylabel("attitude, deg")
    ax[2].set_xlabel("time, s")
    ax[2].legend(loc="upper right", fontsize=8)
    ax[0].set_title(f"the loader's ride: {r.source}")
    return _save(fig, out, "ride.png")


def _body_of(ride):
    """The body's own motion of a synthetic cab ride (meta["body"]), or None (a body-only ride, a log)."""
    if ride.meta.get("cab") is None:
        return None
    return ride.meta.get("body")


def _fig_ride_spectra(job, out):
    plt = _plt()
    r = job.ride
    fs = r.rate_hz
    body = _body_of(r)
    fig, ax = plt.subplots(1, 2, figsize=(11, 4))

    def draw(a, x, lab, fs=fs, **kw):  # log scale where there is content (a log may hold a constant channel)
        f, p = _psd(x, fs)
        (a.semilogy if np.any(p > 0) else a.plot)(f, p, label=lab, **kw)

    where = "cab" if body is not None else "ride"
    for k, lab in enumerate(("ω_x", "ω_y")):
        draw(ax[0], r.omega[:, k], f"{lab}, {where}")
    ax[0].set_ylabel("PSD, (rad/s)²/Hz")
    for k, lab in enumerate(("f_x at P1", "f_y at P1")):
        draw(ax[1], r.accel[:, k], f"{lab}, {where}")
    ax[1].set_ylabel("PSD, (m/s²)²/Hz")
    if body is not None:
        fb = 1.0 / float(body["t"][1] - body["t"][0])
        for k, lab in enumerate(("ω_x", "ω_y")):
            draw(ax[0], body["omega"][:, k], f"{lab}, body", fs=fb, ls=":", lw=0.9)
        for k, lab in enumerate(("f_x", "f_y")):
            draw(ax[1], body["accel"][:, k], f"{lab}, body", fs=fb, ls=":", lw=0.9)
    for a in ax:
        a.axvline(8.0, color="k", ls="--", lw=0.8)
        a.set_xlim(0, 25)
        a.set_xlabel("frequency, Hz (dashed: 8 Hz)")
        a.legend(fontsize=7)
    ax[0].set_title("angular velocity (cf. paper Fig. 4)")
    ax[1].set_title("specific force at the IMU point P1 (cf. paper Fig. 5)")
    return _save(fig, out, "ride_spectra.png")


def _body_summary(ride) -> dict | None:
    """The paper's §4 figures for the body's own motion of a cab ride (None without a cab layer)."""
    body = _body_of(ride)
    if body is None:
        return None
    return {
        "max_abs_omega_x_radps": float(np.max(np.abs(body["omega"][:, 0]))),
        "max_abs_omega_y_radps": float(np.max(np.abs(body["omega"][:, 1]))),
        "roll_range_deg": float(np.degrees(np.ptp(body["roll"]))),
        "pitch_range_deg": float(np.degrees(np.ptp(body["pitch"]))),
        "max_abs_accel_x_mps2": float(np.max(np.abs(body["accel"][:, 0]))),
        "max_abs_accel_y_mps2": float(np.max(np.abs(body["accel"][:, 1]))),
    }


def _fig_ride_cab_body(job, out):
    """The cab on its mounts beside the body it rides on: 4 s of ω and f at P1, and their summary figures."""
    plt = _plt()
    r = job.ride
    body = _body_of(r)
    fig, ax = plt.subplots(2, 2, figsize=(11, 6), sharex=True)
    if body is None:
        for a in ax.flat:
            a.axis("off")
        ax[0, 0].text(
            0.0, 0.5, f"{r.source}: no cab layer (a body-only ride or a log), nothing to compare", fontsize=10
        )
        return _save(fig, out, "ride_cab_body.png")
    t0 = float(r.t[0]) + 0.5 * r.duration_s
    win = (r.t >= t0) & (r.t <= t0 + 4.0)
    bw = (body["t"] >= t0) & (body["t"] <= t0 + 4.0)
    for j, (key, unit, labs) in enumerate(
        (("omega", "rad/s", ("ω_x (roll rate)", "ω_y (pitch rate)")), ("accel", "m/s²", ("f_x at P1", "f_y at P1")))
    ):
        for k in range(2):
            a = ax[j, k]
            a.plot(body["t"][bw], body[key][bw, k], lw=0.8, label="body (no cab)")
            a.plot(r.t[win], getattr(r, key)[win, k], lw=0.8, label="cab on its mounts")
            a.set_ylabel(f"{labs[k]}, {unit}")
            a.legend(fontsize=7, loc="upper right")
            a.grid(alpha=0.3)
    for a in ax[1]:
        a.set_xlabel("time, s")
    fc = r.meta["cab"]["natural_frequencies_hz"]
    ax[0, 0].set_title("cab modes: " + ", ".join(f"{k} {v:.1f}" for k, v in fc.items()) + " Hz", fontsize=8)
    return _save(fig, out, "ride_cab_body.png")


def _fig_attitude(job, out):
    plt = _plt()
    p, res = job.plan, job.sim
    m = p.ride_mask
    roll_l, pitch_l = job.plan.ride.attitude()
    fig, ax = plt.subplots(2, 1, figsize=(11, 6), sharex=True)
    for a, name, loader, paper, ref, act in (
        (ax[0], "roll", roll_l, p.roll, p.reference.roll, res.roll),
        (ax[1], "pitch", pitch_l, p.pitch, p.reference.pitch, res.pitch),
    ):
        a.plot(*_trace(p.t[m], np.degrees(loader - loader.mean())), lw=0.6, label="loader (mean removed)")
        a.plot(*_trace(p.t, np.degrees(paper)), lw=0.6, label="planned, paper layer")
        a.plot(*_trace(p.t, np.degrees(ref)), lw=0.6, label="reference (washout, limits)")
        a.plot(*_trace(p.t, np.degrees(act)), lw=0.6, ls="--", label="achieved (closed loop)")
        a.set_ylabel(f"{name}, deg")
        a.legend(loc="upper right", fontsize=8, ncol=2)
    ax[1].set_xlabel("time, s")
    ax[0].set_title("planned vs achieved attitude")
    return _save(fig, out, "attitude.png")


def _fig_actuators(job, out):
    from .sizing import capability

    plt = _plt()
    p, res, f = job.plan, job.sim, job.figures
    fig, ax = plt.subplots(4, 2, figsize=(12, 10), sharex=True)
    for i, name in enumerate(("actuator 1", "actuator 4")):
        a = ax[0, i]
        a.plot(*_trace(p.t, p.reference.s[:, i]), lw=0.6, label="reference")
        a.plot(*_trace(p.t, res.s[:, i]), lw=0.6, ls="--", label="achieved")
        for y in f["soft_limits_m"][0][i], f["soft_limits_m"][1][i]:
            a.axhline(y, color="r", lw=0.8)
        for y in f["end_stops_m"][i]:
            a.axhline(y, color="k", lw=0.8)
        a.set_ylabel("stroke s, m")
        a.set_title(f"{name} (red: soft limits, black: end stops)")
        a.legend(fontsize=8)
        a = ax[1, i]
        a.plot(*_trace(p.t, res.s_dot[:, i]), lw=0.5)
        v = f["velocity_limit_mps"][i]
        a.axhline(v, color="r", lw=0.8)
        a.axhline(-v, color="r", lw=0.8)
        a.set_ylabel("velocity, m/s")
        a = ax[2, i]
        a.plot(*_trace(p.t, res.force[:, i] / 1e3), lw=0.5, label="hydraulic force")
        a.plot(*_trace(p.t, p.reference.force[:, i] / 1e3), lw=0.5, label="planned (3.7)")
        cap_up = capability(job.cfg, i, np.ones_like(res.s_dot[:, i]), res.s_dot[:, i])
        cap_dn = capability(job.cfg, i, -np.ones_like(res.s_dot[:, i]), res.s_dot[:, i])
        a.plot(*_trace(p.t, cap_up / 1e3), color="r", lw=0.6, label="capability at that velocity")
        a.plot(*_trace(p.t, -cap_dn / 1e3), color="r", lw=0.6)  # capability is a magnitude: pulling is negative force
        a.set_ylabel("force, kN")
        a.legend(fontsize=8)
        a = ax[3, i]
        a.plot(*_trace(p.t, res.force[:, i] * res.s_dot[:, i] / 1e3), lw=0.5)
        a.set_ylabel("power F·ṡ, kW")
        a.set_xlabel("time, s")
    return _save(fig, out, "actuators.png")


def _study_axes(job, out, keys, ylabel, title, name, paper_note, paper_mark):
    plt = _plt()
    st = job.study
    f = st.f_gr
    fig, ax = plt.subplots(figsize=(7.5, 4.5))
    for key, lab, style in keys:
        ax.plot(f, st.column(key), style, label=lab)
    paper_mark(ax)
    ax.set_xlabel("low-pass limit f_gr, Hz")
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.text(0.02, 0.02, paper_note, transform=ax.transAxes, fontsize=8)
    ax.legend(fontsize=8)
    return _save(fig, out, name)


def _fig_study(job, out):
    a = _study_axes(
        job,
        out,
        [
            ("p1", "p1 = corr(ṡ1, ω_y), paper layer", "o-"),
            ("p4", "p4 = corr(ṡ4, ω_x), paper layer", "s-"),
            ("ref_p1", "p1, limited reference", "o--"),
            ("ref_p4", "p4, limited reference", "s--"),
        ],
        "Pearson coefficient",
        "Fig. 6: actuator velocity vs platform angular velocity",
        "study_pearson.png",
        "paper: |p| close to 1",
        lambda ax: ax.axhline(1.0, color="k", ls=":", lw=1.0, label="paper: |p| ≈ 1"),
    )
    b = _study_axes(
        job,
        out,
        [
            ("eta1", "η1, paper layer", "o-"),
            ("eta4", "η4, paper layer", "s-"),
            ("ref_eta1", "η1, limited reference", "o--"),
            ("ref_eta4", "η4, limited reference", "s--"),
        ],
        "power coefficient η = median|N|(f_gr) / median|N|(no filter)",
        "Fig. 7: power coefficients",
        "study_power.png",
        "paper: ≈ 50 % less power at f_gr = 7 Hz",
        lambda ax: ax.plot([7.0], [0.5], "k*", ms=12, label="paper: η ≈ 0.5 at 7 Hz"),
    )
    return a, b


def _fig_cues(job, out):
    plt = _plt()
    t = job.plan.ride.t
    lc, pc = job.loader_cues, job.platform_cues
    t0 = t[0] + min(20.0, 0.25 * (t[-1] - t[0]))
    w = (t >= t0) & (t <= t0 + 10.0)
    fig, ax = plt.subplots(4, 1, figsize=(11, 10), sharex=True)
    rows = (("omega", 0, "ω_x, rad/s"), ("omega", 1, "ω_y, rad/s"), ("f", 0, "f_x, m/s²"), ("f", 1, "f_y, m/s²"))
    for a, (kind, k, lab) in zip(ax, rows, strict=True):
        a.plot(t[w], lc[kind][w, k], lw=0.6, label="loader")
        a.plot(t[w], pc[kind][w, k], lw=0.6, label="platform at O_k")
        if kind == "f" and k == 1:
            a.plot(t[w], pc["a_kin"][w, 1], lw=0.6, label="platform sway part (false lateral cue)")
        a.set_ylabel(lab)
        a.legend(loc="upper right", fontsize=8)
    ax[-1].set_xlabel("time, s")
    ax[0].set_title(job.fidelity.point)
    return _save(fig, out, "cues.png")


def _fig_cue_bands(job, out):
    plt = _plt()
    fid = job.fidelity
    fig, ax = plt.subplots(figsize=(9, 4.5))
    x = np.arange(len(OCTAVE_CENTRES_HZ))
    names = [n for n in ("omega_x", "omega_y", "f_x", "f_y", "f_z") if n in fid.channels]
    wdt = 0.8 / len(names)
    for k, n in enumerate(names):
        bars = ax.bar(x + k * wdt, fid.channels[n]["band_gain_coherent"], wdt, label=n)
        ax.plot(x + k * wdt, fid.channels[n]["band_ratio"], "v", color=bars.patches[0].get_facecolor(), ms=5)
    ax.axhline(1.0, color="k", lw=0.8)
    ax.set_xticks(x + 0.4 - wdt / 2, [f"{f:g}" for f in OCTAVE_CENTRES_HZ])
    ax.set_xlabel("octave band centre, Hz")
    ax.set_ylabel("in-phase gain Re ΣS_xy / ΣS_xx, 1 (▼ RMS ratio)")
    ax.set_title("cue fidelity by octave band: bars, the loader's cue reproduced in phase (1 = all of it)")
    ax.legend(fontsize=8)
    return _save(fig, out, "cue_bands.png")


def _fig_transfer(job, out):
    plt = _plt()
    tm, tq = job.transfer_model, job.transfer_measured
    fig, ax = plt.subplots(3, 1, figsize=(9, 9), sharex=True)
    f = tm["f_hz"]
    ax[0].semilogx(f, 20 * np.log10(np.abs(tm["filter"])), "k", lw=1, label="filters alone (drift, f_gr, washout)")
    for key, style in (("roll", "-"), ("pitch", "--")):
        ax[0].semilogx(f, 20 * np.log10(np.abs(tm[key])), style, label=f"{key}: filters × servo (model)")
        ax[1].semilogx(f, np.degrees(np.angle(tm[key])), style, label=f"{key}: model")
        m = tq[key]  # the run's estimate, shown where the loader's motion explains the platform's (coherence ≥ 0.5)
        keep = (m["f_hz"] >= 0.1) & (m["f_hz"] <= 30) & (m["coherence"] >= 0.5)
        ax[0].semilogx(m["f_hz"][keep], 20 * np.log10(np.abs(m["h"][keep])), ".", ms=3, label=f"{key}: measured")
        ax[1].semilogx(m["f_hz"][keep], np.degrees(np.angle(m["h"][keep])), ".", ms=3, label=f"{key}: measured")
        band = (m["f_hz"] >= 0.1) & (m["f_hz"] <= 30)
        ax[2].semilogx(m["f_hz"][band], m["coherence"][band], style, lw=0.8, label=key)
    ax[1].semilogx(f, np.degrees(np.angle(tm["filter"])), "k", lw=1, label="filters alone")
    ax[0].set_ylabel("gain, dB")
    ax[0].set_ylim(-30, 6)
    ax[1].set_ylabel("phase, deg")
    ax[1].set_ylim(-180, 180)
    ax[2].set_ylabel("coherence, 1")
    ax[2].set_xlabel("frequency, Hz")
    for a in ax:
        a.axvline(8.0, color="gray", ls=":", lw=0.8)
        a.grid(alpha=0.3, which="both")
        a.legend(fontsize=7)
    f_gr = job.meta["f_gr_hz"]
    ax[0].set_title(f"loader rate → platform rate (f_gr = {f_gr} Hz, order {job.cfg.plan.filter_order})")
    return _save(fig, out, "transfer.png")


def _fig_power_unit(job, out):
    plt = _plt()
    p, res, h = job.plan, job.sim, job.power_unit
    m = p.ride_mask
    fig, ax = plt.subplots(2, 1, figsize=(11, 6), sharex=True)
    ax[0].plot(*_trace(p.t[m], res.supply_flow[m] * 60e3), lw=0.5, label="supply flow")
    ax[0].axhline(h.pump_flow_lpm, color="r", lw=0.8, label=f"pump {h.pump_flow_lpm:.1f} L/min")
    ax[0].axhline(h.mean_flow_lpm, color="k", ls="--", lw=0.8, label="mean")
    ax[0].set_ylabel("flow, L/min")
    ax[0].legend(fontsize=8)
    ax[1].plot(*_trace(p.t[m], res.supply_power[m] / 1e3), lw=0.5)
    ax[1].set_ylabel("power unit output, kW")
    ax[1].set_xlabel("time, s")
    ax[0].set_title("what the hydraulic power unit supplies")
    return _save(fig, out, "power_unit.png")


def _fig_mechanism(job, out):
    mech = Mechanism(job.cfg.mechanism)
    res = job.sim
    m = job.plan.ride_mask
    roll, pitch = res.roll[m], res.pitch[m]
    picks = [
        ("max roll", int(np.argmax(roll))),
        ("min roll", int(np.argmin(roll))),
        ("max pitch", int(np.argmax(pitch))),
        ("min pitch", int(np.argmin(pitch))),
    ]
    t = job.plan.t[m]
    poses = [(f"{n} (t = {t[k]:.1f} s)", float(roll[k]), float(pitch[k])) for n, k in picks]
    return draw_poses(mech, poses, out / "mechanism.png", "the mechanism at the extremes of the run (achieved pose)")


# ---- tables and files ------------------------------------------------------------------------------------
def summary_table(job) -> str:
    f, st, bw, h = job.figures, job.study, job.bandwidth, job.power_unit
    r7 = st.row(7.0)
    sup = f["supervisor_events"]
    pe = f["planner_events"]
    lines = [
        f"{'figure':<44}{'actuator 1':>16}{'actuator 4':>16}  limit / paper",
        f"{'tracking error RMS (max), mm':<44}"
        + "".join(f"{a:>10.3f} ({b:.2f})" for a, b in zip(f["tracking_rms_mm"], f["tracking_max_mm"], strict=True)),
        f"{'peak velocity, m/s':<44}{f['peak_velocity_mps'][0]:>16.3f}{f['peak_velocity_mps'][1]:>16.3f}  "
        f"{f['velocity_limit_mps'][0]:g} / {f['velocity_limit_mps'][1]:g}",
        f"{'peak force, kN (share of capability)':<44}"
        + "".join(
            f"{a / 1e3:>9.2f} ({b:.2f})"
            for a, b in zip(f["peak_force_n"], f["peak_force_share_of_capability"], strict=True)
        )
        + "  capability at that velocity",
        f"{'peak / median power |F·ṡ|, W':<44}"
        + "".join(f"{a:>9.0f} / {b:<5.0f}" for a, b in zip(f["peak_power_w"], f["median_power_w"], strict=True)),
        f"{'stroke used, m':<44}"
        + "".join(f"{a:>8.4f}–{b:.4f}" for a, b in zip(f["stroke_min_m"], f["stroke_max_m"], strict=True))
        + "  soft limits "
        + ", ".join(f"{a:.4f}–{b:.4f}" for a, b in zip(*f["soft_limits_m"], strict=True)),
        f"{'p at f_gr = 7 Hz (p1, p4)':<44}{r7['p1']:>16.3f}{r7['p4']:>16.3f}  paper: |p| close to 1",
        f"{'η at f_gr = 7 Hz (η1, η4)':<44}{r7['eta1']:>16.3f}{r7['eta4']:>16.3f}  paper: ≈ 0.5",
        f"{'feedback-alone −3 dB (linear, middle), Hz':<44}{bw['actuator1']['feedback_minus3db_hz']:>16.2f}"
        f"{bw['actuator4']['feedback_minus3db_hz']:>16.2f}  ≥ 8",
        f"{'with feed-forward at 8 Hz, dB / deg':<44}"
        + "".join(
            f"{bw[a]['ff_gain_db_8hz']:>9.2f} / {bw[a]['ff_phase_deg_8hz']:<5.1f}" for a in ("actuator1", "actuator4")
        )
        + "  ±1 dB, lag ≤ 15°",
        f"{'planner: samples limited (v / a / stroke)':<44}"
        + "".join(
            f"{pe['velocity_samples'][i]:>6d}/{pe['acceleration_samples'][i]:d}/{pe['position_samples'][i]:<6d}"
            for i in range(2)
        )
        + f"  workspace clamps roll {pe['workspace_roll_samples']}, pitch {pe['workspace_pitch_samples']}",
        f"{'supervisor: samples clamped (v / a / stroke)':<44}"
        + "".join(
            f"{sup['clamp_velocity'][i]:>6d}/{sup['clamp_acceleration'][i]:d}/{sup['clamp_position'][i]:<6d}"
            for i in range(2)
        )
        + f"  final state {f['final_state']}, faults {sup['faults']:#x} {', '.join(f['faults']) or ''}",
        f"{'roll / pitch error RMS, deg':<44}{f['roll_error_rms_deg']:>16.4f}{f['pitch_error_rms_deg']:>16.4f}",
        "power unit: " + h.table().replace("\n", "\n            "),
    ]
    if f["left_engaged_at_s"] is not None:
        lines.insert(
            1,
            f"!! the supervisor left ENGAGED at t = {f['left_engaged_at_s']:.3f} s "
            f"({', '.join(f['faults']) or 'no fault'}): tracking is over the "
            f"{100 * f['engaged_share']:.1f} % of the ride before that",
        )
    return "\n".join(lines)


def _jsonable(x):
    if isinstance(x, dict):
        return {str(k): _jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_jsonable(v) for v in x]
    if isinstance(x, np.ndarray):
        return _jsonable(x.tolist())
    if isinstance(x, (np.floating, float)):  # JSON has no inf or nan: written as strings, never as missing data
        return float(x) if np.isfinite(x) else str(float(x))
    if isinstance(x, np.integer):
        return int(x)
    return x


def _write_tables(job, out: Path) -> None:
    keys = ["f_gr_hz", "p1", "p4", "eta1", "eta4", "ref_p1", "ref_p4", "ref_eta1", "ref_eta4"]
    with open(out / "study.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow([*keys, "corr_s1_wx", "corr_s4_wy", "median_power1_w", "median_power4_w"])
        for r in job.study.rows:
            w.writerow(
                ["none" if r["f_gr_hz"] is None else r["f_gr_hz"]]
                + [f"{r[k]:.6g}" for k in keys[1:]]
                + [f"{r['pearson'][0][0]:.6g}", f"{r['pearson'][1][1]:.6g}"]
                + [f"{v:.6g}" for v in r["median_power_w"]]
            )
    with open(out / "cues.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(
            ["channel", "rms_loader", "rms_platform", "rms_error", "correlation"]
            + [f"band_ratio_{f:g}hz" for f in OCTAVE_CENTRES_HZ]
            + [f"band_gain_coherent_{f:g}hz" for f in OCTAVE_CENTRES_HZ]
        )
        for n, c in job.fidelity.channels.items():
            w.writerow(
                [n]
                + [f"{c[k]:.6g}" for k in ("rms_loader", "rms_platform", "rms_error", "correlation")]
                + [f"{v:.6g}" for v in c["band_ratio"]]
                + [f"{v:.6g}" for v in c["band_gain_coherent"]]
            )
    p, res = job.plan, job.sim
    cols = {
        "t_s": p.t,
        "omega_x_filtered_radps": p.omega_filtered[:, 0],
        "omega_y_filtered_radps": p.omega_filtered[:, 1],
        "s1_plan_m": p.s[:, 0],
        "s4_plan_m": p.s[:, 1],
        "s1_ref_m": p.reference.s[:, 0],
        "s4_ref_m": p.reference.s[:, 1],
        "s1_m": res.s[:, 0],
        "s4_m": res.s[:, 1],
        "roll_deg": np.degrees(res.roll),
        "pitch_deg": np.degrees(res.pitch),
        "force1_n": res.force[:, 0],
        "force4_n": res.force[:, 1],
        "supply_flow_lpm": res.supply_flow * 60e3,
        "supply_power_w": res.supply_power,
    }
    step = max(1, round(p.rate_hz / 100.0))
    with open(out / "timeseries.csv", "w", newline="") as fh:
        fh.write(f"# every {step}th sample of the {p.rate_hz:g} Hz plan ({p.rate_hz / step:g} Hz); full rate: .npz\n")
        w = csv.writer(fh)
        w.writerow(list(cols))
        for k in range(0, p.t.size, step):
            w.writerow([f"{v[k]:.7g}" for v in cols.values()])
    # uncompressed: full-rate float64 signals with noise in them deflate by only ~15 %, for ~4 s of a demo run
    np.savez(
        out / "timeseries.npz",
        **cols,
        omega_loader_radps=p.omega_loader,
        s_dot_plan_mps=p.s_dot,
        force_plan_n=p.force,
        s_dot_ref_mps=p.reference.s_dot,
        force_ref_n=p.reference.force,
        s_dot_mps=res.s_dot,
        pressure_pa=res.pressure,
        valve=res.valve,
        governor_acted=p.reference.acted,
    )


def _ride_note(ride, summary: dict) -> str:
    """What the ride's figures mean next to the paper's (for the synthetic ride: docs/ride-model.md §5–8)."""
    fn = ride.meta.get("natural_frequencies_hz")
    if not fn:
        return f"Ride read from {ride.source}; repairs: {ride.repairs or 'none'}."
    rates = (
        f"Its rate peaks, {summary['max_abs_omega_x_radps']:.2f} and {summary['max_abs_omega_y_radps']:.2f} rad/s, "
        "stay far below the paper's 4.5 and 3.0 rad/s, which contradict the paper's own accelerations and ranges for "
        "any rigid loader on tyres and for a cab on its mounts (an erratum of the paper, docs/ride-model.md §7–8): "
        "a body rolling at 4.5 rad/s within ±6.3° would have an angular acceleration of ≈ 180 rad/s², and "
        f"≈ 80 m/s² at a point 0.45 m from its roll axis. The body's modes are at {fn['pitch']:.2f} (pitch), "
        f"{fn['roll']:.2f} (roll) and "
        f"{fn['bounce']:.2f} Hz (bounce)."
    )
    cab = ride.meta.get("cab")
    if cab is None:
        return (
            "The body-only synthetic ride is calibrated to the paper's angle ranges. " + rates + " The specific force "
            f"at P1 is max |f_x| {summary['max_abs_accel_x_mps2']:.2f} and |f_y| "
            f"{summary['max_abs_accel_y_mps2']:.2f} m/s² against the paper's ≈ 4.5."
        )
    fc = cab["natural_frequencies_hz"]
    return (
        "The synthetic ride is the cab on its elastomer mounts, riding on the loader's body over the enveloped "
        "terrain, with P1 on the cab floor; calibrated to the paper's angle ranges, its lateral acceleration and the "
        "pitch side of its power finding "
        f"(docs/ride-model.md §5). The cab's modes are at {', '.join(f'{k} {v:.1f}' for k, v in fc.items())} Hz; "
        "the lug line (speed / lug pitch and its harmonics) drives its roll and pitch modes. Max |f_x| at P1 "
        f"{summary['max_abs_accel_x_mps2']:.2f} and |f_y| {summary['max_abs_accel_y_mps2']:.2f} m/s² against the "
        "paper's ≈ 4.5. " + rates + " Neither the roll side of the paper's 50 % power saving nor its f_x can be "
        "reached with physical parameters (docs/ride-model.md §6): the lug line, the only drive in the band, reaches "
        "the cab's roll only through the body's roll on its two front tyres."
    )


def _html(job, out: Path, table: str) -> str:
    m = job.meta
    ride_sum = job.ride.summary()
    body_sum = _body_summary(job.ride)
    calib = "".join(
        f"<tr><td>{html.escape(k)}</td><td>{ride_sum[k]:.3f}</td>"
        + (f"<td>{body_sum[k]:.3f}</td>" if body_sum else "")
        + f"<td>{v:g}</td><td>{100 * (ride_sum[k] / v - 1):+.1f} %</td></tr>"
        for k, v in PAPER_RIDE.items()
    )
    calib_head = "<tr><th>figure</th><th>this ride</th>" + ("<th>body alone</th>" if body_sum else "")
    calib_head += "<th>paper</th><th>difference</th></tr>"
    fl = job.fidelity.false_lateral
    h = job.power_unit
    esc = html.escape
    sections = [
        ("The ride", ["ride.png", "ride_spectra.png", "ride_cab_body.png"]),
        ("Planned vs achieved", ["attitude.png", "actuators.png"]),
        ("The paper's study (Figs. 6 and 7)", ["study_pearson.png", "study_power.png"]),
        ("Cue fidelity", ["cues.png", "cue_bands.png"]),
        ("Loader → platform transfer (filter × servo)", ["transfer.png"]),
        ("Hydraulic power unit", ["power_unit.png"]),
        ("The mechanism at the extremes of the run", ["mechanism.png"]),
    ]
    body = [
        "<!doctype html><html><head><meta charset='utf-8'><title>loadersim report</title>",
        "<style>body{font-family:sans-serif;max-width:1200px;margin:auto}pre{background:#f4f4f4;padding:8px;"
        "overflow-x:auto}img{max-width:100%}td,th{padding:2px 8px;border-bottom:1px solid #ddd}</style></head><body>",
        "<h1>loadersim: ride → plan → closed loop</h1>",
        f"<p>loadersim {esc(str(m['version']))}; configuration {esc(str(m['config']))} "
        f"(sha256 {esc(m['config_sha256_16'])}); ride {esc(str(m['ride']))}; seed {esc(str(m['seed']))}; "
        f"f_gr {esc(str(m['f_gr_hz']))} Hz (Butterworth order {job.cfg.plan.filter_order}, "
        f"{'zero-phase' if job.cfg.plan.zero_phase else 'causal'}); {m['duration_s']:.1f} s at "
        f"{m['plan_rate_hz']:.0f} Hz; run in {m['timings']['total_s']:.1f} s.</p>",
        "<h2>Summary</h2><pre>" + esc(table) + "</pre>",
        "<h2>The ride against the paper's measured figures (§4)</h2>",
        "<table>" + calib_head + calib + "</table>",
        f"<p>{esc(_ride_note(job.ride, ride_sum))}</p>",
    ]
    for title, figs in sections:
        body.append(f"<h2>{esc(title)}</h2>")
        if title.startswith("The paper"):
            body.append("<pre>" + esc(job.study.table()) + "</pre>")
            r7 = job.study.row(7.0)
            body.append(
                f"<p>The paper: |p| close to 1 and ≈ 50 % less power at f_gr = 7 Hz. Here, at 7 Hz: p1 = "
                f"{r7['p1']:.3f}, p4 = {r7['p4']:.3f}; η1 = {r7['eta1']:.3f}, η4 = {r7['eta4']:.3f}. "
                "The geometry pairs "
                "actuator 1 with pitch (ω_y) and actuator 4 with roll (ω_x); the paper's text labels them the other "
                "way. The table's last two columns are the crossed pairs, near zero.</p>"
            )
            share = []
            for k in range(2):
                f, pxx = _psd(job.ride.omega[:, k], job.ride.rate_hz)
                share.append(100 * pxx[f > 7.0].sum() / max(pxx.sum(), 1e-300))
            body.append(
                f"<p>This ride carries {share[0]:.2f} % (ω_x) and {share[1]:.2f} % (ω_y) of its rate power above 7 Hz. "
                "The power coefficient reacts to more than that share: above 7 Hz the actuators' forces grow with "
                "the square of frequency, so a few per cent of the rate power there can hold most of the median "
                "power |F·ṡ|. The paper's ≈ 50 % saving means that much of its measured ride lay above 7 Hz.</p>"
            )
        if title == "Cue fidelity":
            body.append(f"<p>{esc(job.fidelity.point)}. Means removed.</p>")
            body.append("<pre>" + esc(job.fidelity.table()) + "</pre>")
            body.append(
                f"<p>False lateral cue: the platform's kinematic lateral acceleration at O_k (the four-bar's sway "
                f"and its roll about a centre above O_k) is "
                f"{fl['sway_rms_mps2']:.3f} m/s² RMS ({fl['sway_peak_mps2']:.2f} peak), "
                f"{100 * fl['sway_share_of_platform_f_y']:.0f} % of the platform's lateral specific force RMS "
                f"({fl['platform_f_y_rms_mps2']:.3f}); the loader's is {fl['loader_f_y_rms_mps2']:.3f} m/s² RMS. "
                f"The two lateral cues correlate at {job.fidelity.channels['f_y']['correlation']:+.2f}: a negative "
                "value means the platform pushes the operator sideways against the loader's own push. The loader "
                "rolls about an axis below the cab, and the four-bar swings the cab about a centre above it.</p>"
            )
        if title.startswith("Hydraulic"):
            body.append("<pre>" + esc(h.table()) + "</pre>")
        for fig in figs:
            body.append(f"<p><img src='{fig}' alt='{fig}'></p>")
    body.append("<h2>Events</h2><pre>" + esc(json.dumps(_jsonable(job.figures["planner_events"]), indent=1)) + "</pre>")
    body.append("<pre>" + esc(json.dumps(_jsonable(job.figures["supervisor_events"]), indent=1)) + "</pre>")
    if job.ride.warnings:
        body.append("<h2>Ride repairs</h2><pre>" + esc("\n".join(job.ride.warnings)) + "</pre>")
    body.append("</body></html>")
    return "\n".join(body)


def write_report(job, out_dir) -> dict[str, Path]:
    """Write every file of REPORT_FILES into out_dir; returns name → path."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    _fig_ride(job, out)
    _fig_ride_spectra(job, out)
    _fig_ride_cab_body(job, out)
    _fig_attitude(job, out)
    _fig_actuators(job, out)
    _fig_study(job, out)
    _fig_cues(job, out)
    _fig_cue_bands(job, out)
    _fig_transfer(job, out)
    _fig_power_unit(job, out)
    _fig_mechanism(job, out)
    _write_tables(job, out)
    table = summary_table(job)
    summary = {
        "meta": job.meta,
        "figures": job.figures,
        "bandwidth": job.bandwidth,
        "power_unit": job.power_unit.as_dict(),
        "study": job.study.rows,
        "cues": {
            "point": job.fidelity.point,
            "channels": job.fidelity.channels,
            "false_lateral": job.fidelity.false_lateral,
        },
        "ride": {**job.ride.summary(), "paper": PAPER_RIDE, "source": job.ride.source, "warnings": job.ride.warnings},
        "plan_settings": job.cfg.to_dict()["plan"],
    }
    (out / "summary.json").write_text(json.dumps(_jsonable(summary), indent=1))
    (out / "report.html").write_text(_html(job, out, table))
    return {name: out / name for name in REPORT_FILES}
