"""The linear closed loop (python-control) against the nonlinear C++ simulation at small amplitude."""

import control as ct
import numpy as np
import pytest

import loadersim
from loadersim.harness import linear_model, linear_plant, measure_frequency_response, reference_response


def _feedback_alone():
    c = loadersim.Config.default()
    c.controller.feedforward = False
    c.sensors.displacement_noise_m = 0.0
    c.sensors.pressure_noise_pa = 0.0
    return c


def _min_jerk(t, t0, T):
    x = np.clip((t - t0) / T, 0, 1)
    return 10 * x**3 - 15 * x**4 + 6 * x**5


def test_time_domain_agreement_at_small_amplitude():
    # 1.5 mm and −1 mm minimum-jerk steps (50 ms), one per axis at different times, so the coupling shows.
    # Tolerance 0.15 mm (8 % of the 1.8 mm peak): the linear model leaves out Coulomb/Stribeck friction
    # (150–200 N, a few % of the loop's force at this amplitude) and averages the metering slope across the
    # valve null; measured 0.10 / 0.07 mm with the tuned gains.
    c = _feedback_alone()
    sim = loadersim.Simulator(c)
    t = np.arange(1200) * sim.dt_s
    s0 = loadersim.Mechanism(c.mechanism).inverse(0.0, 0.0)
    r = np.column_stack([1.5e-3 * _min_jerk(t, 0.02, 0.05), -1.0e-3 * _min_jerk(t, 0.2, 0.05)])
    ds = sim.run(t, s0 + r).s - s0
    y = np.asarray(ct.forced_response(linear_model(c), timepts=t, inputs=r.T).outputs)
    assert np.max(np.abs(ds[:, 0])) > 1.6e-3  # the step overshoots: the loop is not trivially stiff
    for a in (0, 1):
        assert np.max(np.abs(ds[:, a] - y[a])) < 0.15e-3, a


def test_frequency_response_agreement_up_to_12hz_in_the_middle():
    # Issue 4: linear prediction and nonlinear measurement within 1 dB and 5° up to 12 Hz.
    cfg = loadersim.Config.default()
    sys = linear_model(_feedback_alone())
    f = np.array([1.0, 2.0, 4.0, 8.0, 12.0])
    for a in (0, 1):
        h = ct.frequency_response(sys[a, a], 2 * np.pi * f).complex.ravel()
        _, g, ph = measure_frequency_response(cfg, a, f, 0.0015, feedforward=False)
        np.testing.assert_array_less(np.abs(20 * np.log10(np.abs(h)) - 20 * np.log10(g)), 1.0)
        np.testing.assert_array_less(np.abs(np.degrees(np.angle(h)) - ph), 5.0)


def test_frequency_response_agreement_with_feedforward_up_to_12hz():
    # Both feed-forwards in the model (inputs r, ṙ, r̈ combined for a sine); same 1 dB / 5° requirement,
    # middle and the corner with the lowest coupled mode.
    cfg = loadersim.Config.default()
    f = np.array([1.0, 2.0, 4.0, 8.0, 12.0])
    for pose in ((0.0, 0.0), (np.radians(6.3), np.radians(-5.3))):
        sys = linear_model(cfg, pose, 1.0, feedforward=True)
        assert sys.input_labels == ["r1", "r4", "rd1", "rd4", "rdd1", "rdd4"]
        for a in (0, 1):
            h = reference_response(sys, a, f)
            _, g, ph = measure_frequency_response(cfg, a, f, 0.0015, pose=pose, feedforward=True)
            np.testing.assert_array_less(np.abs(20 * np.log10(np.abs(h)) - 20 * np.log10(g)), 1.0)
            np.testing.assert_array_less(np.abs(np.degrees(np.angle(h)) - ph), 5.0)
    # and the feed-forward model differs from feedback alone where it should: at 8 Hz it has far less lag
    h_fb = reference_response(linear_model(cfg, feedforward=False), 0, [8.0])
    h_ff = reference_response(linear_model(cfg, feedforward=True), 0, [8.0])
    assert np.degrees(np.angle(h_fb[0])) < -60 and abs(np.degrees(np.angle(h_ff[0]))) < 15


def test_plant_model_oil_spring_modes_match_the_textbook_formula():
    # In the middle the mass matrix is diagonal, so the plant's two lightly damped modes are the oil-spring
    # frequencies fh = √(βe·(A1²/V1 + A2²/V2)/m) / 2π of docs/hydraulics.md (sizing.natural_frequency_hz), an
    # independent formula; the valve pair sits at its 120 Hz.
    from loadersim import sizing

    cfg = loadersim.Config.default()
    mech = loadersim.Mechanism(cfg.mechanism)
    s0 = mech.inverse(0.0, 0.0)
    M = mech.mass_matrix(s0)
    poles = ct.poles(linear_plant(cfg))
    w = np.abs(poles[poles.imag > 0])
    light = np.sort(w[np.abs(poles[poles.imag > 0].real) / w < 0.2]) / (2 * np.pi)
    expected = np.sort([sizing.natural_frequency_hz(cfg, i, s0[i], M[i, i]) for i in range(2)])
    np.testing.assert_allclose(light, expected, rtol=0.01)
    valve = np.sort(w)[-2:] / (2 * np.pi)
    np.testing.assert_allclose(valve, [cfg.hydraulics.valve[0].bandwidth_hz] * 2, rtol=1e-9)


def test_linear_model_signals_are_named():
    sys = linear_model(_feedback_alone())
    assert sys.input_labels == ["r1", "r4"]
    assert sys.output_labels == ["s1", "s4", "u1", "u4", "Fd1", "Fd4"]
    assert sys.dt == pytest.approx(loadersim.Simulator(loadersim.Config.default()).dt_s)
