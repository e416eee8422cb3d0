"""The sizing requirements of the plant (docs/hydraulics.md), computed from the configuration."""

import numpy as np
import pytest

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


def test_the_stall_capability_is_the_plants_blocked_force():
    # Two formulations: sizing.capability at rest (the hydraulics' closed form, through the ServoModel) and the
    # plant model's own equilibrium with the valve fully open and the piston blocked: the chamber pressures at
    # which its continuity equations give ṗ = 0 (solved here), and the force they make. They differ only by the
    # internal and null leakage the closed form leaves out (about 0.1 %).
    from scipy.optimize import fsolve

    cfg = loadersim.Config.default()
    plant = loadersim.Simulator(cfg)._core.plant
    for i, sign in ((0, 1.0), (0, -1.0), (1, 1.0), (1, -1.0)):
        x = np.array(plant.rest_state([0.5, 0.5]))
        valve = x[8:10].copy()
        valve[i] = sign  # fully open: extend (push) or retract (pull)
        x[8:10] = valve
        x[10:12] = 0.0

        def p_dot(p, x=x, i=i, valve=valve):
            y = x.copy()
            y[4 + 2 * i : 6 + 2 * i] = p * 1e5
            return np.array(plant.derivatives(y, valve))[4 + 2 * i : 6 + 2 * i] * 1e-8

        p_eq = fsolve(p_dot, x[4 + 2 * i : 6 + 2 * i] / 1e5, xtol=1e-12) * 1e5
        assert np.max(np.abs(p_dot(p_eq / 1e5))) < 1e-6
        force = plant.area_cap_m2[i] * p_eq[0] - plant.area_rod_m2[i] * p_eq[1]
        cap = sizing.capability(cfg, i, np.array([sign]), np.array([0.0]))[0]
        assert abs(force) == pytest.approx(cap, rel=2e-3), (i, sign)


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
