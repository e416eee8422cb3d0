"""The closed-loop simulator through Python: contract names, tracking, feed-forward, the engage sequence,
the whole configuration in TOML (round trip, errors with file:line:field)."""

import numpy as np
import pytest

import loadersim


@pytest.fixture(scope="module")
def sim():
    return loadersim.Simulator(loadersim.Config.default())


def sine(sim, n=4000, f=2.0, a=(0.02, 0.015)):
    t = np.arange(n) * sim.dt_s
    w = 2 * np.pi * f
    return t, np.column_stack([0.5 + a[0] * np.sin(w * t), 0.5 + a[1] * np.sin(w * t + 1.0)])


def test_run_returns_the_contract_arrays(sim):
    t, s = sine(sim, n=1000)
    r = sim.run(t, s)
    assert isinstance(r, loadersim.SimulationResult)
    n = t.size
    for name, shape in [
        ("s", (n, 2)),
        ("s_measured", (n, 2)),
        ("s_ref", (n, 2)),
        ("force", (n, 2)),
        ("valve", (n, 2)),
        ("pressure", (n, 4)),
        ("supply_power", (n,)),
        ("roll", (n,)),
        ("pitch", (n,)),
        ("state", (n,)),
        ("faults", (n,)),
    ]:
        assert getattr(r, name).shape == shape, name
    assert r.status == "ok"
    assert r.state_names()[-1] == "ENGAGED"
    assert np.all(np.abs(r.valve) <= 1.0)
    # the logged pose is the forward problem of the true lengths: the inverse problem (closed form, another
    # algorithm than the forward one's iteration) takes it back to those lengths
    m = loadersim.Mechanism.default()
    np.testing.assert_allclose(m.inverse(r.roll, r.pitch), r.s, rtol=0, atol=1e-12)


def test_follows_a_2hz_sine_and_feedforward_helps(sim):
    t, s = sine(sim)
    r = sim.run(t, s)
    err = np.sqrt(np.mean((r.s[2000:] - s[2000:]) ** 2, axis=0))
    assert np.all(err < 0.02 * np.array([0.02, 0.015]) / np.sqrt(2))
    cfg = loadersim.Config.default()
    cfg.controller.feedforward = False
    r_fb = loadersim.Simulator(cfg).run(t, s)
    err_fb = np.sqrt(np.mean((r_fb.s[2000:] - s[2000:]) ** 2, axis=0))
    assert np.all(err < 0.5 * err_fb)


def test_parked_start_runs_the_engage_sequence(sim):
    t, s = sine(sim, n=6000, f=0.5, a=(0.01, 0.008))
    r = sim.run(t, s, start="parked")
    names = r.state_names()
    assert names[0] in ("PARKED", "ENGAGING")
    assert "ENGAGING" in names and names[-1] == "ENGAGED"


def test_derivatives_given_or_taken_agree(sim):
    t, s = sine(sim, n=1000)
    w = 2 * np.pi * 2.0
    sd = np.column_stack([0.02 * w * np.cos(w * t), 0.015 * w * np.cos(w * t + 1.0)])
    sdd = np.column_stack([-0.02 * w * w * np.sin(w * t), -0.015 * w * w * np.sin(w * t + 1.0)])
    a, b = sim.run(t, s), sim.run(t, s, s_ref_dot=sd, s_ref_ddot=sdd)
    assert np.max(np.abs(a.s - b.s)) < 2e-5


def test_bad_time_and_shapes_are_refused(sim):
    t, s = sine(sim, n=100)
    t2 = t.copy()
    t2[50] += 1e-4
    with pytest.raises(ValueError, match=r"uniform at the controller rate .* t\[50\]"):
        sim.run(t2, s)
    with pytest.raises(ValueError, match="s_ref must have shape"):
        sim.run(t, s[:, :1])
    with pytest.raises(ValueError, match="not finite"):
        sim.run(np.r_[t[:-1], np.nan], s)


def test_open_loop_valve_moves_the_platform(sim):
    t = np.arange(400) * sim.dt_s
    u = np.zeros((t.size, 2))
    u[:, 0] = 0.05
    out = sim.run_open_loop(t, u)
    assert out.ok and out.failed_at == -1
    assert out.s.shape == (t.size, 2) and np.all(np.isfinite(out.pressure))
    assert out.s[-1, 0] > out.s[0, 0] + 1e-3  # extends with the valve open to extend
    with pytest.warns(DeprecationWarning, match=r"use \.s, not \['s'\]"):
        assert out["s"] is out.s  # the old dict form, for one release
    # a pose the plant cannot hold at rest is reported in the result, every row NaN
    bad = sim.run_open_loop(t, u, s0=[0.05, 0.05])
    assert not bad.ok and bad.failed_at == 0 and np.all(np.isnan(bad.s))


def test_the_shipped_file_equals_the_embedded_default(root):
    a = loadersim.Config.from_toml(root / "configs" / "default.toml").to_dict()
    b = loadersim.Config.default().to_dict()
    assert a.keys() == b.keys()
    for section in a:
        if section == "mechanism":
            continue  # compared field by field in test_config.py
        assert a[section] == b[section], section


def test_round_trip_through_toml(tmp_path):
    cfg = loadersim.Config.default()
    cfg.controller.rate_hz = 2500.0
    cfg.simulation.mechanism_update = "every_stage"
    h = cfg.hydraulics
    valves = list(h.valve)
    valves[1].bandwidth_hz = 150.0
    h.valve = valves
    path = cfg.to_toml(tmp_path / "c.toml")
    back = loadersim.Config.from_toml(path)
    assert back.controller.rate_hz == 2500.0
    assert back.simulation.mechanism_update == "every_stage"
    assert back.hydraulics.valve[1].bandwidth_hz == 150.0
    assert back.to_dict()["controller"] == cfg.to_dict()["controller"]


@pytest.mark.parametrize(
    ("text", "where", "fragment"),
    [
        ("[hydraulics.actuator4.cylinder]\nrod_m = 0.06\n", ":2", "hydraulics.actuator4.cylinder.rod_m"),
        ("[controller]\nrate_hz = 500.0\n", ":2", "controller.rate_hz"),
        ("[controller.actuator1]\nkp = -1.0\n", ":2", "controller.actuator1.kp: must be >= 0 N/m, got -1"),
        ('[sensors]\npressure_noise_pa = "high"\n', ":2", "sensors.pressure_noise_pa: expected a number"),
        ('[simulation]\nmechanism_update = "sometimes"\n', ":2", "mechanism_update: must be"),
        ("[supervisor]\nfollowing_error_m = 0.0\n", ":2", "supervisor.following_error_m"),
        ("[hydraulics.supply]\nsupply_presure_pa = 1.0\n", ":2", "unknown key"),
        ("[plant]\nx = 1\n", "", "unknown section"),
    ],
)
def test_config_errors_name_file_line_and_field(tmp_path, text, where, fragment):
    p = tmp_path / "bad.toml"
    p.write_text(text)
    with pytest.raises(ValueError, match=fragment) as info:
        loadersim.Simulator(loadersim.Config.from_toml(p))
    assert str(info.value).startswith(f"{p}{where}"), str(info.value)


def test_default_integrator_agrees_with_rk4_on_the_default_drive():
    # Issue 11's accuracy bound for the faster integrator (the third-order rule with the spools exact) against
    # the RK4 it replaced, on the demo's 120 s drive planned at 8 Hz: |Δs| ≤ 1 µm, |Δp| ≤ 0.5 bar everywhere.
    cfg = loadersim.Config.default()
    assert cfg.simulation.integrator == "rk3_exact_spool"
    rk4 = cfg.copy()
    rk4.simulation.integrator = "rk4"
    p = loadersim.plan(loadersim.ride.synthetic(), 8.0, cfg)
    a, b = (loadersim.Simulator(c).run(p.t, p.reference.s, p.reference.s_dot, p.reference.s_ddot) for c in (cfg, rk4))
    assert a.ok and b.ok
    assert np.ptp(b.s, axis=0).min() > 0.01  # the drive moves both cylinders by centimetres
    assert np.max(np.abs(a.s - b.s)) < 1e-6
    assert np.max(np.abs(a.pressure - b.pressure)) < 0.5e5
