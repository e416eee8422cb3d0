"""The controller runs on its own model: [truth] and Config.with_truth change the plant and never the model;
both readers refuse bad [truth] keys and values naming file:line; the binary runs a config with [truth] as the
Python Simulator does; the linear model's plant follows the truth while its feed-forwards stay the model's."""

import json
import subprocess

import control as ct
import numpy as np
import pytest

import loadersim
from loadersim.harness import linear_plant
from loadersim.harness.linear import operating_point
from test_controller_binary import good_rows, write_reference


def test_with_truth_changes_the_plant_and_not_the_model():
    cfg = loadersim.Config.default()
    heavy = cfg.with_truth(payload=1.2, bulk_modulus=0.7, valve_gain=1.1, friction=2.0)
    sim = loadersim.Simulator(heavy)
    m0 = cfg.mechanism.platform_mass_kg
    assert sim.plant.mechanism_params.platform_mass_kg == pytest.approx(1.2 * m0, rel=1e-15)
    assert sim.model.mechanism_params.platform_mass_kg == m0
    assert sim.plant.hydraulics.supply.bulk_modulus_pa == pytest.approx(0.7e9)
    assert sim.model.bulk_modulus_pa == 1.0e9
    assert sim.plant.valve_gain[0] == pytest.approx(1.1 * sim.model.axis(0).valve_gain, rel=1e-12)
    assert sim.plant.hydraulics.cylinder[1].coulomb_n == pytest.approx(2 * sim.model.axis(1).coulomb_n)
    assert cfg.truth.payload == 1.0  # the original is untouched
    # with_payload describes a heavier machine: both sides
    both = loadersim.Simulator(cfg.with_payload(1.2))
    assert both.model.mechanism_params.platform_mass_kg == pytest.approx(1.2 * m0)
    assert both.plant.mechanism_params.platform_mass_kg == pytest.approx(1.2 * m0)


def test_a_payload_mismatch_changes_the_response_and_not_the_feed_forward():
    cfg = loadersim.Config.default()
    sim = loadersim.Simulator(cfg)
    t = np.arange(3000) * sim.dt_s
    s0 = loadersim.Mechanism(cfg.mechanism).inverse(0.0, 0.0)
    r = s0 + np.outer(np.sin(2 * np.pi * 3 * t) ** 2, [0.01, 0.008])
    nominal = sim.run(t, r)
    mismatched = loadersim.Simulator(cfg.with_truth(payload=1.2)).run(t, r)
    heavier_machine = loadersim.Simulator(cfg.with_payload(1.2)).run(t, r)
    np.testing.assert_array_equal(nominal.force_ff, mismatched.force_ff)  # the model's feed-forward, unchanged
    assert np.max(np.abs(nominal.s - mismatched.s)) > 1e-6  # the plant answers differently
    assert np.max(np.abs(nominal.force - mismatched.force)) > 50.0
    assert np.max(np.abs(nominal.force_ff - heavier_machine.force_ff)) > 50.0


@pytest.mark.parametrize(
    ("kwargs", "fragment"),
    [
        ({"mass": 1.2}, "truth.mass: unknown key"),
        ({"payload": -1.0}, "truth.payload: must be in (0.2, 5], got -1"),
        ({"bulk_modulus": float("nan")}, "truth.bulk_modulus"),
        ({"supply_pressure": 1.2}, "truth.supply_pressure: must keep the true supply pressure"),
        ({"valve_gain": "high"}, 'truth.valve_gain: expected a number, got "high"'),
    ],
)
def test_with_truth_refuses_bad_keys_and_values(kwargs, fragment):
    with pytest.raises(loadersim.ConfigFileError) as e:
        loadersim.Config.default().with_truth(**kwargs)
    assert fragment in str(e.value), str(e.value)


@pytest.mark.parametrize(
    ("text", "line", "fragment"),
    [
        ("[truth]\npayload = 1.2\nmass = 3.0\n", 3, "truth.mass: unknown key"),
        ("[truth]\npayload = 0.0\n", 2, "truth.payload: must be in (0.2, 5], got 0"),
        ("[truth]\nvalve_gain = 9.0\n", 2, "truth.valve_gain: must be in [0.2, 5], got 9"),
        ("[truth]\nfriction = 'worn'\n", 2, "truth.friction"),
    ],
)
def test_bad_truth_is_refused_by_both_readers_with_file_and_line(exe, root, tmp_path, text, line, fragment):
    bad = tmp_path / "bad.toml"
    bad.write_text(text)
    with pytest.raises(loadersim.ConfigFileError) as e:
        loadersim.Config.from_toml(bad)
    assert str(e.value).startswith(f"{bad}:{line}") and fragment in str(e.value), str(e.value)
    r = subprocess.run([str(exe), "--config", str(bad), "--print-config"], capture_output=True, text=True)
    if r.returncode == 0:  # a bad value passes the form check; the simulator build refuses it
        ref = write_reference(tmp_path / "ref.csv", "t,s1,s4", good_rows("s"))
        cmd = [str(exe), "--config", str(bad), "--reference", str(ref), "--out", str(tmp_path / "log.csv")]
        r = subprocess.run(cmd, capture_output=True, text=True)
    assert r.returncode == 2
    assert r.stderr.startswith(f"{bad}:{line}:") and fragment in r.stderr, r.stderr


def test_the_binary_runs_a_truth_as_python_does(exe, root, tmp_path):
    cfg = loadersim.Config.default().with_truth(payload=1.15, bulk_modulus=0.8, valve_gain=0.93, friction=1.5)
    path = cfg.to_toml(tmp_path / "truth.toml")
    assert "[truth]" in path.read_text()
    r = subprocess.run([str(exe), "--config", str(path), "--print-config"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["truth"] == cfg.to_dict()["truth"]
    # a reference at the controller rate, written exactly, so that the binary's resampling changes nothing
    sim = loadersim.Simulator(cfg)
    t = np.arange(1000) * sim.dt_s
    s = loadersim.Mechanism(cfg.mechanism).inverse(np.radians(3) * np.sin(2 * np.pi * 2 * t), 0.02 * t)
    ref = tmp_path / "ref.csv"
    ref.write_text(
        "t,s1,s4\n"
        + "".join(f"{float(a)!r},{float(b)!r},{float(c)!r}\n" for a, b, c in zip(t, s[:, 0], s[:, 1], strict=True))
    )
    logs = {}
    for name, config in (("truth", path), ("nominal", root / "configs" / "default.toml")):
        out = tmp_path / f"{name}.csv"
        cmd = [str(exe), "--config", str(config), "--reference", str(ref), "--out", str(out)]
        run = subprocess.run(cmd, capture_output=True, text=True)
        assert run.returncode == 0, run.stderr
        logs[name] = np.loadtxt(out, delimiter=",", comments="#", skiprows=5)
    # the binary's derivatives: central differences, one-sided at the ends
    sd = np.gradient(s, sim.dt_s, axis=0, edge_order=1)
    res = sim.run(t, s, sd, np.gradient(sd, sim.dt_s, axis=0, edge_order=1))
    assert res.state_names()[-1] == "ENGAGED"
    log = logs["truth"]
    np.testing.assert_allclose(res.s, log[:, 5:7], rtol=0, atol=2e-9)  # the log holds 9 significant digits
    np.testing.assert_allclose(res.valve, log[:, 13:15], rtol=0, atol=1e-8)
    # another plant needs other valve commands for the same motion
    assert np.max(np.abs(logs["nominal"][:, 13:15] - log[:, 13:15])) > 1e-3


def test_the_linear_plant_follows_the_truth_and_the_feed_forward_the_model():
    cfg = loadersim.Config.default()

    # scaling every moving mass (and the gravity load with it) by 1.44 lowers the hydro-mechanical modes by
    # exactly 1.2 (ω² = k/m, the oil springs unchanged); the valve's modes do not move
    def modes_hz(c):
        p = ct.poles(linear_plant(c))
        return np.sort(np.abs(p[np.abs(p) > 2 * np.pi * 10]) / (2 * np.pi))

    base, heavy = modes_hz(cfg), modes_hz(cfg.with_truth(payload=1.44))
    oil = (base > 15) & (base < 100)  # the coupled oil-spring modes (the spool's are at 250 Hz)
    assert oil.sum() >= 2
    np.testing.assert_allclose(heavy[oil], base[oil] / 1.2, rtol=2e-3)
    np.testing.assert_allclose(heavy[~oil], base[~oil], rtol=1e-3)
    a, b = operating_point(cfg), operating_point(cfg.with_truth(payload=1.44, bulk_modulus=0.7))
    np.testing.assert_array_equal(a.controller.id_acceleration, b.controller.id_acceleration)
    assert not np.allclose(a.A, b.A)


def test_linearize_plant_is_the_cpp_linearisation_and_follows_finite_differences():
    # The bound C++ linearisation against central differences of the bound derivatives, at a moving state (the
    # metering law differentiated where the spool is, the whole friction law): the Python side derives nothing.
    from loadersim.harness import linearize_plant

    cfg = loadersim.Config.default().with_truth(valve_gain=1.1, bulk_modulus=0.8)
    plant = loadersim.Simulator(cfg).plant
    x = np.asarray(plant.rest_state([0.5, 0.51]))
    x[2:4] = [0.02, -0.015]
    x[8:10] = [0.15, -0.1]
    u = np.array([0.2, -0.1])
    A = np.asarray(plant.linearize(x, u, friction="full", spool_at_null=False)[0])
    steps = np.array([1e-7] * 4 + [10.0] * 4 + [1e-7] * 2 + [1e-4] * 2)
    fd = np.column_stack(
        [
            (np.asarray(plant.derivatives(x + h * e, u)) - np.asarray(plant.derivatives(x - h * e, u))) / (2 * h)
            for h, e in zip(steps, np.eye(12), strict=True)
        ]
    )
    scale = np.maximum(np.max(np.abs(fd), axis=1, keepdims=True), 1e-12)
    np.testing.assert_array_less(np.abs(A - fd) / scale, 2e-6)
    # the harness's linearize_plant is that linearisation about the rest state (spool at null, viscous friction)
    x0 = np.asarray(plant.rest_state(loadersim.Mechanism(cfg.mechanism).inverse(0.0, 0.0)))
    A0 = np.asarray(plant.linearize(x0, x0[8:10])[0])
    np.testing.assert_array_equal(linearize_plant(loadersim.Config.default(), truth=cfg.truth_dict())[0], A0)
