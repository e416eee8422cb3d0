"""Cue fidelity: what reached the operator, compared with what the loader did.

The comparison point. On the platform: the cab mass centre O_k, where the operator sits (near enough: the
seat is on the cab). On the loader: the ride's ``comparison_point_m`` — the loader point the cab mass centre
stands for (the synthetic ride sets it; for a log it defaults to the IMU point). Both are expressed as a
strapdown IMU at that point would read them: angular velocity and specific force f = a − g in body axes (the
platform frame p for the platform, the loader frame L for the loader; the two coincide in the middle position).

Signals are compared over the ride (t ≥ 0) with their means removed (the +g of f_z, a standing tilt), as RMS,
correlation, and the ratio of platform to loader RMS in octave bands from 0.5 to 16 Hz.

The false lateral cue. The four-bar's rocker swing moves O_k sideways while it rolls the cab (docs/
kinematics.md), about an instantaneous centre above O_k: the platform's whole kinematic lateral acceleration at
O_k, (R_pᵀ·a_Ok)_y (sway and the rotation about that centre; the tilt part of f_y is gravity), is a specific force
the loader's cab does not get from the same roll. It is reported beside the loader's own lateral specific force.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .mechanism import Mechanism

__all__ = ["OCTAVE_CENTRES_HZ", "CueFidelity", "compare", "measured_transfer", "model_transfer", "platform_cues"]

OCTAVE_CENTRES_HZ = (0.5, 1.0, 2.0, 4.0, 8.0, 16.0)
CHANNELS = ("omega_x", "omega_y", "omega_z", "f_x", "f_y", "f_z")
UNITS = {"omega": "rad/s", "f": "m/s²"}


def platform_cues(mech: Mechanism, s: np.ndarray, s_dot: np.ndarray, s_ddot: np.ndarray) -> dict[str, np.ndarray]:
    """What an IMU at O_k on the platform reads, platform axes: omega (N, 3) rad/s, f (N, 3) specific force m/s²,
    and a_kin (N, 3) the kinematic acceleration of O_k alone (no gravity), m/s²."""
    m = mech.motion(s, s_dot, s_ddot)
    R = mech.forward(s).R  # (N, 3, 3), columns x_p, y_p, z_p in the base frame
    g = np.array([0.0, 0.0, -mech.params.gravity_mps2])
    to_p = lambda v: np.einsum("nji,nj->ni", R, v)  # noqa: E731  Rᵀ·v
    return {"omega": to_p(m["omega"]), "f": to_p(m["a_com"] - g), "a_kin": to_p(m["a_com"])}


def _segment(n: int, fs: float) -> int:
    """Welch segment: the largest power of two up to 16 s of samples (8.2 s, 0.12 Hz bins at 2 kHz)."""
    return int(min(n, 2 ** int(np.floor(np.log2(16 * fs)))))


def _bands(f: np.ndarray):
    return [(f >= fc / np.sqrt(2)) & (f < fc * np.sqrt(2)) for fc in OCTAVE_CENTRES_HZ]


def _band_rms(x: np.ndarray, fs: float) -> tuple[np.ndarray, np.ndarray]:
    """RMS of x in each octave band (Welch PSD integrated over fc/√2 … fc·√2), and the whole-signal RMS."""
    from scipy import signal

    f, pxx = signal.welch(x - x.mean(), fs=fs, nperseg=_segment(x.size, fs))
    df = f[1] - f[0]
    return np.array([np.sqrt(np.sum(pxx[b]) * df) for b in _bands(f)]), float(np.std(x))


def _band_coherent_gain(x: np.ndarray, y: np.ndarray, fs: float) -> np.ndarray:
    """Re(Σ S_xy) / Σ S_xx over each octave band: the part of y that reproduces x in phase, per unit of x. It is 1
    where the loader's cue is reproduced; lag, loss and motion that x does not have lower it, and a cue given the
    wrong way round makes it negative."""
    from scipy import signal

    nper = _segment(x.size, fs)
    f, sxy = signal.csd(x - x.mean(), y - y.mean(), fs=fs, nperseg=nper)
    _, sxx = signal.welch(x - x.mean(), fs=fs, nperseg=nper)
    return np.array([np.sum(sxy[b]).real / np.sum(sxx[b]) if np.sum(sxx[b]) > 0 else np.nan for b in _bands(f)])


@dataclass
class CueFidelity:
    """Per channel (omega_x, omega_y, omega_z, f_x, f_y, f_z): RMS, correlation and octave-band ratios."""

    channels: dict[str, dict]  # name → rms_loader, rms_platform, rms_error, correlation, band_ratio (6),
    #                            band_gain_coherent (6)
    false_lateral: dict  # rms/peak of the platform's kinematic lateral acceleration at O_k, the loader's f_y
    point: str  # which points were compared

    def table(self) -> str:
        head = (
            f"{'channel':<9}{'unit':>7}{'loader RMS':>12}{'platform RMS':>14}{'error RMS':>11}{'corr':>7}  "
            + "".join(f"{fc:>10g}Hz" for fc in OCTAVE_CENTRES_HZ)
        )
        lines = ["octave bands: in-phase gain Re ΣS_xy / ΣS_xx (RMS ratio platform/loader in brackets)", head]
        for name, c in self.channels.items():
            unit = UNITS[name.split("_")[0]]
            bands = "".join(
                f"{g:>6.2f}({r:.2f})" if np.isfinite(r) else f"{'–':>12}"
                for g, r in zip(c["band_gain_coherent"], c["band_ratio"], strict=True)
            )
            lines.append(
                f"{name:<9}{unit:>7}{c['rms_loader']:>12.3f}{c['rms_platform']:>14.3f}{c['rms_error']:>11.3f}"
                f"{c['correlation']:>7.2f}  {bands}"
            )
        return "\n".join(lines)


def compare(t: np.ndarray, loader: dict[str, np.ndarray], platform: dict[str, np.ndarray], point: str) -> CueFidelity:
    """Compare loader and platform cues (dicts with omega and f, (N, 3) each, on the time base t)."""
    fs = 1.0 / float(t[1] - t[0])
    channels = {}
    for name in CHANNELS:
        kind, axis = name.split("_")
        k = "xyz".index(axis)
        a = loader[kind][:, k] - loader[kind][:, k].mean()
        b = platform[kind][:, k] - platform[kind][:, k].mean()
        bl, rl = _band_rms(a, fs)
        bp, rp = _band_rms(b, fs)
        with np.errstate(divide="ignore", invalid="ignore"):  # no ratio where the loader has < 1 % of its RMS
            ratio = np.where(bl > max(0.01 * rl, 1e-12), bp / bl, np.nan)
        corr = float(np.corrcoef(a, b)[0, 1]) if rl > 0 and rp > 0 else float("nan")
        gain = np.where(np.isfinite(ratio), _band_coherent_gain(a, b, fs), np.nan)
        channels[name] = {
            "rms_loader": rl,
            "rms_platform": rp,
            "rms_error": float(np.std(a - b)),
            "correlation": corr,
            "band_ratio": ratio.tolist(),
            "band_gain_coherent": gain.tolist(),
        }
    ak = platform["a_kin"][:, 1]
    false_lateral = {
        "sway_rms_mps2": float(np.std(ak)),
        "sway_peak_mps2": float(np.max(np.abs(ak - ak.mean()))),
        "loader_f_y_rms_mps2": channels["f_y"]["rms_loader"],
        "platform_f_y_rms_mps2": channels["f_y"]["rms_platform"],
        "sway_share_of_platform_f_y": float(np.std(ak) / max(channels["f_y"]["rms_platform"], 1e-12)),
    }
    return CueFidelity(channels=channels, false_lateral=false_lateral, point=point)


def model_transfer(cfg, f_gr_hz: float | None, freqs_hz) -> dict[str, np.ndarray]:
    """Loader rate → platform rate as designed, about the middle position: drift high-pass × low-pass f_gr ×
    washout × servo (the linear closed loop with feed-forward, harness/linear.py), per axis. Roll is carried by
    actuator 4 and pitch by actuator 1 (about the middle the mapping is linear and decoupled to first order)."""
    from scipy import signal

    from .harness.linear import linear_model, reference_response

    st = cfg.plan
    fs = cfg.controller.rate_hz
    f = np.asarray(freqs_hz, dtype=float)
    w = 2 * np.pi * f / fs

    def resp(sos):
        return signal.sosfreqz(sos, worN=w)[1]

    h = resp(signal.butter(1, st.drift_hz, "highpass", fs=fs, output="sos"))
    if f_gr_hz is not None:
        h = h * resp(signal.butter(st.filter_order, f_gr_hz, fs=fs, output="sos"))
    if st.washout_hz > 0:
        h = h * resp(signal.butter(1, st.washout_hz, "highpass", fs=fs, output="sos"))
    if st.zero_phase:  # forward-backward: |H|², no phase
        h = np.abs(h) ** 2
    sys = linear_model(cfg, feedforward=True)
    servo_pitch = reference_response(sys, 0, f)  # actuator 1
    servo_roll = reference_response(sys, 1, f)  # actuator 4
    return {"f_hz": f, "filter": h, "roll": h * st.roll_scale * servo_roll, "pitch": h * st.pitch_scale * servo_pitch}


def measured_transfer(t, x: np.ndarray, y: np.ndarray, nperseg_s: float = 8.0) -> dict[str, np.ndarray]:
    """H = S_xy/S_xx and the coherence from a run (Welch, Hann, 50 % overlap), x input and y output."""
    from scipy import signal

    fs = 1.0 / float(t[1] - t[0])
    nper = int(min(x.size, nperseg_s * fs))
    f, sxy = signal.csd(x, y, fs=fs, nperseg=nper)
    _, sxx = signal.welch(x, fs=fs, nperseg=nper)
    with np.errstate(divide="ignore", invalid="ignore"):  # NaN where a bin holds no power (undefined, not zero)
        _, coh = signal.coherence(x, y, fs=fs, nperseg=nper)
        h = sxy / sxx
    return {"f_hz": f, "h": h, "coherence": coh}
