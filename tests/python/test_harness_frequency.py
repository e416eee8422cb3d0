"""Frequency-response measurement on the nonlinear loop, and the bandwidth read from it."""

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


def test_feedforward_flattens_the_response_at_8hz():
    cfg = loadersim.Config.default()
    _, g, p = measure_frequency_response(cfg, 1, [8.0], feedforward=True)
    assert abs(20 * np.log10(g[0])) < 2.0
    assert abs(p[0]) < 15.0


def test_arguments_are_checked():
    cfg = loadersim.Config.default()
    with pytest.raises(ValueError, match="axis"):
        measure_frequency_response(cfg, 2, [1.0])
    with pytest.raises(ValueError, match="freqs_hz"):
        measure_frequency_response(cfg, 0, [-1.0])
