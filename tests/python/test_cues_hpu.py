"""Cue fidelity (cues.py) and the power-unit sizing (hpu.py), against textbook results."""

import numpy as np
import pytest

import loadersim
from loadersim.cues import _band_rms, compare, measured_transfer, model_transfer, platform_cues
from loadersim.hpu import accumulator_volume, size_power_unit, usable_volume
from loadersim.ride import Ride


def test_platform_at_rest_reads_gravity_and_a_static_tilt_reads_its_components(mech):
    g = mech.params.gravity_mps2
    s0 = mech.neutral_lengths()
    z = np.zeros((1, 2))
    c = platform_cues(mech, s0.reshape(1, 2), z, z)
    np.testing.assert_allclose(c["omega"][0], 0.0, atol=1e-12)
    np.testing.assert_allclose(c["f"][0], [0.0, 0.0, g], atol=1e-9)
    # tilted and still: the accelerometer sees gravity in the platform axes, f = Rᵀ·(0, 0, g)
    s = mech.inverse(np.radians(5.0), np.radians(-4.0)).reshape(1, 2)
    R = mech.forward(s).R[0]
    c = platform_cues(mech, s, z, z)
    np.testing.assert_allclose(c["f"][0], R.T @ [0.0, 0.0, g], atol=1e-9)
    assert c["f"][0, 0] == pytest.approx(-g * np.sin(np.radians(-4.0)) * np.cos(0.0), rel=0.05)  # pitch down → +x


def test_rigid_body_transfer_of_specific_force_is_centripetal_for_a_steady_spin():
    t = np.linspace(0, 2, 2001)
    w = 2.0
    omega = np.tile([0.0, 0.0, w], (t.size, 1))
    ride = Ride(t, omega, np.tile([0.0, 0.0, 9.81], (t.size, 1)), [0.0, 0.0, 0.0])
    f = ride.accel_at([0.5, 0.0, 0.0])  # 0.5 m ahead of the spin axis: −ω²r towards the axis
    np.testing.assert_allclose(f[:, 0], -(w**2) * 0.5, atol=1e-9)
    np.testing.assert_allclose(f[:, 2], 9.81, atol=1e-12)


def test_octave_band_rms_of_a_sine_lands_in_its_band():
    fs = 2000.0
    t = np.arange(int(60 * fs)) / fs
    x = 0.3 * np.sin(2 * np.pi * 4.0 * t)
    bands, total = _band_rms(x, fs)
    assert total == pytest.approx(0.3 / np.sqrt(2), rel=1e-3)
    k = 3  # the 4 Hz band
    assert bands[k] == pytest.approx(0.3 / np.sqrt(2), rel=0.02)
    assert np.all(np.delete(bands, k) < 0.01 * bands[k])


def test_compare_gives_unit_ratio_and_correlation_for_identical_cues_and_half_for_half():
    fs = 2000.0
    t = np.arange(int(40 * fs)) / fs
    rng = np.random.default_rng(0)
    x = rng.standard_normal((t.size, 3))
    loader = {"omega": x, "f": x}
    fid = compare(t, loader, {"omega": x, "f": x, "a_kin": 0 * x}, "same")
    for c in fid.channels.values():
        assert c["correlation"] == pytest.approx(1.0) and c["rms_error"] == pytest.approx(0.0, abs=1e-12)
        np.testing.assert_allclose(c["band_ratio"], 1.0, rtol=1e-9)
    fid = compare(t, loader, {"omega": 0.5 * x, "f": 0.5 * x, "a_kin": 0 * x}, "half")
    for c in fid.channels.values():
        np.testing.assert_allclose(c["band_ratio"], 0.5, rtol=1e-9)


def test_measured_transfer_recovers_a_known_filter():
    from scipy import signal

    fs = 1000.0
    t = np.arange(int(120 * fs)) / fs
    x = np.random.default_rng(1).standard_normal(t.size)
    sos = signal.butter(2, 8.0, fs=fs, output="sos")
    y = signal.sosfilt(sos, x)
    m = measured_transfer(t, x, y)
    f = m["f_hz"]
    h_true = signal.sosfreqz(sos, worN=2 * np.pi * f / fs)[1]
    band = (f > 0.5) & (f < 20)
    assert np.max(np.abs(m["h"][band] - h_true[band])) < 0.03
    assert np.min(m["coherence"][band]) > 0.95


def test_model_transfer_is_the_filters_times_the_servo():
    cfg = loadersim.Config.default()
    f = np.array([1.0, 4.0, 8.0])
    tm = model_transfer(cfg, 8.0, f)
    # 2nd-order Butterworth at its cut-off: −3 dB; the servo with feed-forward is within 1 dB at 8 Hz
    assert 20 * np.log10(abs(tm["filter"][2])) == pytest.approx(-3.0, abs=0.1)
    for key in ("roll", "pitch"):
        servo = tm[key] / tm["filter"]
        assert abs(20 * np.log10(abs(servo[2]))) < 1.0
        assert abs(np.degrees(np.angle(servo[2]))) < 15.0


def test_usable_volume_of_a_square_wave_demand():
    # 2 s at 30 L/min then 2 s at 6 L/min, pump 18 L/min (the mean): the accumulator gives (30 − 18) L/min for 2 s
    t = np.linspace(0, 40, 400001)
    lpm = 1 / 60e3
    q = np.where((t % 4.0) < 2.0, 30 * lpm, 6 * lpm)
    dv = usable_volume(t, q, 18 * lpm)
    assert dv == pytest.approx(12 * lpm * 2.0, rel=1e-3)
    assert usable_volume(t, q, 31 * lpm) == 0.0  # a pump above the peak needs no accumulator


def test_accumulator_volume_is_boyle_for_isothermal_gas():
    p0_rule = 0.9
    p_max, p_min = 21e6, 19e6
    dv = 1e-3
    v0 = accumulator_volume(dv, p_max, p_min, n=1.0)
    p0 = p0_rule * p_min
    v_at_min, v_at_max = v0 * p0 / p_min, v0 * p0 / p_max  # gas volume at each pressure, p·V = const
    assert v_at_min - v_at_max == pytest.approx(dv, rel=1e-12)
    assert accumulator_volume(dv, p_max, p_min, n=1.4) > v0  # adiabatic gas gives less per litre


def test_power_unit_figures_from_a_run():
    t = np.linspace(0, 10, 10001)
    q = 1e-4 * (1 + np.sin(2 * np.pi * t))  # 6 L/min mean, 12 peak
    h = size_power_unit(t, q, 21e6 * q, 21e6)
    assert h.mean_flow_lpm == pytest.approx(6.0, rel=1e-3) and h.peak_flow_lpm == pytest.approx(12.0, rel=1e-6)
    assert h.mean_power_kw == pytest.approx(2.1, rel=1e-3) and h.pump_flow_lpm == pytest.approx(7.5, rel=1e-3)
    assert h.accumulator_size_l > h.accumulator_usable_l > 0
    with pytest.raises(ValueError, match="supply flow"):
        size_power_unit(t, q[:-1], q[:-1], 21e6)


def test_coherent_band_gain_sees_lag_and_content_the_loader_did_not_have():
    from scipy import signal

    from loadersim.cues import _band_coherent_gain

    fs = 1000.0
    t = np.arange(int(120 * fs)) / fs
    rng = np.random.default_rng(2)
    x = rng.standard_normal(t.size)
    g = _band_coherent_gain(x, x, fs)
    np.testing.assert_allclose(g[1:], 1.0, rtol=1e-9)  # reproduced: 1 in every band
    # half the cue plus as much unrelated motion: the RMS ratio would say ≈ 0.7, the coherent gain says 0.5
    g = _band_coherent_gain(x, 0.5 * x + 0.5 * rng.standard_normal(t.size), fs)
    np.testing.assert_allclose(g[1:], 0.5, atol=0.05)
    # a pure delay τ on a flat spectrum: the gain is Re(mean of e^{-j2πfτ}) over the band's frequencies, which falls
    # as the band's phase 2π·τ·f grows and turns negative past a quarter turn (60 ms: 15–31° at 1 Hz, 244–489° at
    # 16 Hz)
    d = 60
    y = np.concatenate([np.zeros(d), x[:-d]])
    g = _band_coherent_gain(x, y, fs)
    tau = d / fs
    for gk, fc in zip(g, (0.5, 1, 2, 4, 8, 16), strict=True):
        f = np.linspace(fc / np.sqrt(2), fc * np.sqrt(2), 2001)
        expected = np.mean(np.exp(-2j * np.pi * f * tau)).real
        assert gk == pytest.approx(expected, abs=0.05), fc
    assert g[1] > 0.85 and g[-1] < 0.5
    # a cue the loader has no content for at all is no gain, and one given the wrong way round is negative
    z = signal.sosfilt(signal.butter(4, 30.0, "highpass", fs=fs, output="sos"), rng.standard_normal(t.size))
    assert np.all(np.abs(_band_coherent_gain(x, z, fs)) < 0.05)
    np.testing.assert_allclose(_band_coherent_gain(x, -0.3 * x, fs)[1:], -0.3, rtol=1e-9)


def test_a_ride_with_a_non_finite_sample_is_refused():
    t = np.linspace(0, 2, 201)
    w = np.zeros((t.size, 3))
    w[57, 1] = np.nan
    with pytest.raises(ValueError, match="omega: sample 57 is not finite"):
        Ride(t, w, np.tile([0.0, 0.0, 9.81], (t.size, 1)), [0.0, 0.0, 0.0])


def test_resampling_a_log_keeps_an_8_hz_motion():
    # An 8 Hz rate logged at 100 Hz, put on the 2 kHz plan grid: the cubic spline keeps its amplitude to 0.1 %;
    # straight lines lose sinc²(8/100) ≈ 2 % of it (the gain of linear interpolation), which is why they are not
    # the default.
    t = np.arange(0, 10, 0.01)
    w = np.column_stack([0.5 * np.sin(2 * np.pi * 8.0 * t), 0 * t, 0 * t])
    ride = Ride(t, w, np.tile([0.0, 0.0, 9.81], (t.size, 1)), [0.0, 0.0, 0.0])
    on = ride.resample(2000.0)
    m = (on.t > 1) & (on.t < 9)
    exact = 0.5 * np.sin(2 * np.pi * 8.0 * on.t[m])
    amp = lambda x: np.sqrt(2) * np.std(x)  # noqa: E731
    assert amp(on.omega[m, 0]) == pytest.approx(0.5, rel=1e-3)
    assert np.max(np.abs(on.omega[m, 0] - exact)) < 5e-3 * 0.5
    lin = ride.resample(2000.0, method="linear")
    assert amp(lin.omega[m, 0]) == pytest.approx(0.5 * np.sinc(0.08) ** 2, rel=0.01)
    assert on.meta["resampled_by"] == "cubic" and lin.meta["resampled_by"] == "linear"
