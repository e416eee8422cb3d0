"""The sizing requirements of the plant (docs/hydraulics.md), computed from the configuration."""

import numpy as np

import loadersim
from loadersim import sizing


def test_demands_match_the_issue_figures():
    cfg = loadersim.Config.default()
    d2 = sizing.demand(cfg, 6.3, 5.3, 2.0)
    np.testing.assert_allclose(np.abs(d2.force).max(axis=0), [3.6e3, 4.8e3], rtol=0.02)
    np.testing.assert_allclose(np.abs(d2.s_dot).max(axis=0), [0.63, 0.45], rtol=0.02)
    d8 = sizing.demand(cfg, 1.0, 1.0, 8.0)
    np.testing.assert_allclose(np.abs(d8.force).max(axis=0), [9.9e3, 11.6e3], rtol=0.02)


def test_capability_exceeds_the_demand_by_1_3_at_every_instant():
    cfg = loadersim.Config.default()
    for case in ((6.3, 5.3, 2.0), (1.0, 1.0, 8.0)):
        d = sizing.demand(cfg, *case)
        for i in range(2):
            f, v = d.force[:, i], d.s_dot[:, i]
            sel = np.abs(f) > 100.0
            assert np.all(sizing.capability(cfg, i, f[sel], v[sel]) >= 1.3 * np.abs(f[sel])), (case, i)


def test_capability_formula_at_rest_is_the_stall_force():
    cfg = loadersim.Config.default()
    a1 = np.pi / 4 * 0.05**2
    a2 = a1 - np.pi / 4 * 0.028**2
    assert sizing.capability(cfg, 0, np.array([1.0]), np.array([0.0]))[0] == np.float64(a1 * 210e5 - a2 * 2e5)


def test_natural_frequencies_and_valve_rule_in_the_middle():
    cfg = loadersim.Config.default()
    m = loadersim.Mechanism.default()
    M = m.mass_matrix(m.neutral_lengths())
    for i in range(2):
        fh = sizing.natural_frequency_hz(cfg, i, 0.5, M[i, i])
        assert fh >= 30.0
        assert cfg.hydraulics.valve[i].bandwidth_hz >= 3 * fh


def test_lowest_coupled_mode_is_found_at_a_heavy_corner():
    cfg = loadersim.Config.default()
    f, roll, pitch, payload = sizing.lowest_coupled_mode(cfg, grid=9)
    assert payload == 1.2
    assert abs(abs(roll) - np.radians(6.3)) < 1e-12 and abs(abs(pitch) - np.radians(5.3)) < 1e-12
    assert 15.0 < f < 30.0  # below the middle's 32 Hz: the corners are heavier and coupled
