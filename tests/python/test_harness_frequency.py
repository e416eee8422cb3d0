"""Frequency-response measurement on the nonlinear loop, and the bandwidth read from it."""

import json

import numpy as np
import pytest

import loadersim
from loadersim.harness import first_crossing_hz, measure_frequency_response


def test_first_crossing_on_a_known_first_order_response():
    # |G| = 1/sqrt(1 + (f/fc)^2): the −3 dB point is fc (to the 3.01 dB of 1/sqrt 2, interpolation on a fine grid)
    fc = 7.3
    f = np.logspace(-1, 2, 400)
    g = 1 / np.sqrt(1 + (f / fc) ** 2)
    assert first_crossing_hz(f, g, dbdrop=-20 * np.log10(np.sqrt(2))) == pytest.approx(fc, rel=1e-3)
    assert first_crossing_hz(f, np.ones_like(f)) == float("inf")


def test_a_slow_loop_is_measured_as_slow():
    # Known answer on the real plant: with the outer loop detuned to 2 Hz (Kp, Ki scaled down by the square of
    # the frequency ratio) the feedback-alone bandwidth falls well below the default loop's.
    cfg = loadersim.Config.default()
    freqs = [0.5, 1, 2, 3, 4, 6, 8, 10, 12]
    f0, g0, _ = measure_frequency_response(cfg, 0, freqs, feedforward=False)
    slow = cfg.copy()
    axes = list(slow.controller.axis)
    pid = axes[0].position
    ratio = (2.0 / 14.0) ** 2
    pid.kp *= ratio
    pid.ki *= ratio * (2.0 / 14.0)
    axes[0].position = pid
    slow.controller.axis = axes
    f1, g1, _ = measure_frequency_response(slow, 0, freqs, feedforward=False)
    bw_default, bw_slow = first_crossing_hz(f0, g0), first_crossing_hz(f1, g1)
    assert bw_default >= 8.0  # middle pose, nominal payload: the requirement of issue 4 holds here
    assert bw_slow < 0.5 * bw_default


def test_feedforward_shrinks_the_8hz_tracking_error_in_the_middle():
    # The complex tracking error |1 − G(j·2π·8 Hz)| with feed-forward is well below feedback alone, both axes.
    # (The ±1 dB / 15° requirement itself is checked at the middle pose in test_tuning.py.)
    cfg = loadersim.Config.default()
    for axis in (0, 1):
        _, g_ff, p_ff = measure_frequency_response(cfg, axis, [8.0], 0.0015, feedforward=True)
        _, g_fb, p_fb = measure_frequency_response(cfg, axis, [8.0], 0.0015, feedforward=False)
        e_ff = abs(1 - g_ff[0] * np.exp(1j * np.radians(p_ff[0])))
        e_fb = abs(1 - g_fb[0] * np.exp(1j * np.radians(p_fb[0])))
        assert e_ff < 0.4 * e_fb, (axis, e_ff, e_fb)
        assert p_ff[0] >= -15.0  # the phase half of the requirement is met


def test_arguments_are_checked():
    cfg = loadersim.Config.default()
    with pytest.raises(ValueError, match="axis"):
        measure_frequency_response(cfg, 2, [1.0])
    with pytest.raises(ValueError, match="freqs_hz"):
        measure_frequency_response(cfg, 0, [-1.0])


def test_grid_measurement_and_report(tmp_path):
    from loadersim.harness import measure_grid, operating_poses, write_bandwidth_report

    cfg = loadersim.Config.default()
    assert len(operating_poses(cfg)) == 9
    nominal = {"payload": 1.0, "bulk_modulus": 1.0, "valve_gain": 1.0}
    points = measure_grid(
        cfg, freqs_hz=[1, 4, 8, 12, 16], truths=[nominal], feedforward=(False,), poses=operating_poses(cfg)[:2]
    )
    assert len(points) == 4  # 2 poses × 2 axes
    assert all(p.truth == {**cfg.truth_dict(), **nominal} for p in points)
    assert all(np.isfinite(p.gain_db_8hz) for p in points)
    assert all(p.linear_max_db_error_12hz is not None and p.linear_max_db_error_12hz < 1.0 for p in points)
    files = write_bandwidth_report(points, tmp_path)
    for key in ("csv", "json", "bode0", "bode1"):
        assert files[key].exists() and files[key].stat().st_size > 0
    assert files["bode0"].read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    rows = json.loads(files["json"].read_text())
    assert [r["pose"] for r in rows] == [p.pose for p in points]
    # the grid's middle point is the same measurement as a direct call at the middle pose
    f, g, _ = measure_frequency_response(cfg, 0, [1, 4, 8, 12, 16], 0.002, (0.0, 0.0), 1.0, False)
    middle = next(p for p in points if p.pose == "middle" and p.axis == 0)
    assert middle.bandwidth_hz == pytest.approx(first_crossing_hz(f, g), rel=1e-9)


def test_the_short_sweep_measures_what_the_long_one_does():
    # measure_frequency_response settles and fits for whole periods of at least 0.5 s and 1 s (2 periods each);
    # the earlier 4 + 6 periods give the same response: a fit over whole periods of a steady response.
    cfg = loadersim.Config.default().with_truth(payload=0.8, bulk_modulus=1.4, valve_gain=0.9)
    f = [0.5, 3.0, 8.0, 12.0]
    _, g1, p1 = measure_frequency_response(cfg, 1, f, 0.0015, feedforward=False)
    _, g2, p2 = measure_frequency_response(
        cfg, 1, f, 0.0015, feedforward=False, settle_periods=4, measure_periods=6, settle_s=0.0, measure_s=0.0
    )
    np.testing.assert_allclose(20 * np.log10(g1), 20 * np.log10(g2), atol=0.02)
    np.testing.assert_allclose(p1, p2, atol=0.2)
