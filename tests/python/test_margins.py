"""Robustness figures of the linear loop: a textbook loop with known margins, and the textbook inequalities
between Ms and the margins on the real model."""

import numpy as np
import pytest

import loadersim
from loadersim.harness import loop_metrics
from loadersim.harness.margins import _margins


def test_margins_of_a_textbook_loop():
    # L(s) = 4/(s+1)³: phase crossover at ω = √3 with |L| = 1/2 → GM = 6.02 dB; gain crossover where
    # (ω²+1)^{3/2} = 4 → ω = 1.2328, ∠L = −3·atan(1.2328) → PM = 27.14°.
    w = np.logspace(-2, 2, 20000)
    L = 4 / (1j * w + 1) ** 3
    pm, gm = _margins(L)
    assert gm == pytest.approx(20 * np.log10(2), abs=0.01)
    assert pm == pytest.approx(180 - 3 * np.degrees(np.arctan(np.sqrt(4 ** (2 / 3) - 1))), abs=0.05)
    assert _margins(0.5 / (1j * w + 1)) == (np.inf, np.inf)  # never crosses either


def test_metrics_of_the_model_obey_the_sensitivity_bounds():
    # For any loop, GM ≥ Ms/(Ms − 1) and PM ≥ 2·asin(1/(2·Ms)): the figures, read independently from the same
    # S, must be consistent with each other.
    m = loop_metrics(loadersim.Config.default())
    for pm, gm, ms in zip(m.pm_deg, m.gm_db, m.ms, strict=True):
        assert ms > 1.0
        assert gm >= 20 * np.log10(ms / (ms - 1)) - 0.05
        assert pm >= np.degrees(2 * np.arcsin(1 / (2 * ms))) - 0.1
    assert np.isfinite(m.zeta_min) and m.zeta_min > 0  # the closed loop is stable
    assert m.peak_t >= 1.0


def test_a_detuned_force_loop_loses_margin():
    cfg = loadersim.Config.default()
    hot = cfg.copy()
    axes = list(hot.controller.axis)
    axes[0].force_gain_per_n *= 2.0
    hot.controller.axis = axes
    base, more = loop_metrics(cfg), loop_metrics(hot)
    assert more.gm_db[0] < base.gm_db[0] - 3.0  # doubling the loop gain costs ≈ 6 dB at that break
