"""The binding's face (issue 13): _core carries the C++ names, the per-actuator pairs write through instead of
crossing as silent copies, Eigen members refuse in-place writes rather than dropping them, and the algorithms it
exposes are the C++ libraries' (the same numbers as the C++ functions they name)."""

import numpy as np
import pytest

import loadersim
from loadersim import _core


def test_core_has_the_cpp_names():
    for name in (
        "Mechanism",
        "Simulator",
        "Plant",
        "Controller",
        "ServoModel",
        "AxisPair",
        "ValvePair",
        "CylinderPair",
    ):
        assert hasattr(_core, name), name
    for old in ("Model", "SimulatorCore"):
        assert not hasattr(_core, old), old
    assert "cpp/kinematics" in _core.Mechanism.__doc__ and "cpp/sim" in _core.Simulator.__doc__


def test_the_pairs_write_through():
    cfg = loadersim.Config.default()
    g = cfg.controller.axis[0].force_gain_per_n
    cfg.controller.axis[0].force_gain_per_n *= 2  # the example of the issue: it changes the gain
    assert cfg.controller.axis[0].force_gain_per_n == 2 * g
    cfg.hydraulics.valve[-1].bandwidth_hz = 99.0
    assert [v.bandwidth_hz for v in cfg.hydraulics.valve][1] == 99.0
    cfg.hydraulics.cylinder[0].coulomb_n = 321.0
    assert cfg.to_dict()["hydraulics"]["actuator1"]["cylinder"]["coulomb_n"] == 321.0
    assert len(cfg.controller.axis) == 2
    with pytest.raises(IndexError, match="items 0 and 1"):
        cfg.controller.axis[2]
    # a list of two still assigns (copies in), and a wrong length says so
    a0, a1 = cfg.controller.axis
    cfg.controller.axis = [a1, a0]
    assert cfg.controller.axis[1].force_gain_per_n == 2 * g
    with pytest.raises(ValueError, match=r"axis: needs exactly 2 items \(actuator 1, actuator 4\), got 1"):
        cfg.controller.axis = [a0]
    with pytest.raises(TypeError, match="valve: needs a pair or a sequence of two ValveParams items"):
        cfg.hydraulics.valve = [1.0, 2.0]
    # an item keeps its owner alive, and only as long as it lives
    import gc
    import weakref

    owner = _core.ControllerParams.defaults()
    alive = weakref.ref(owner)
    item = owner.axis[1]
    del owner
    gc.collect()
    assert alive() is not None and item.position.kp > 0
    del item
    gc.collect()
    assert alive() is None


def test_eigen_members_refuse_in_place_writes():
    cfg = loadersim.Config.default()
    with pytest.raises(ValueError, match="read-only"):
        cfg.sensors.displacement_offset_m[0] = 1e-3
    cfg.sensors.displacement_offset_m = [1e-3, 0.0]  # whole assignment is the way, and it holds
    assert list(cfg.sensors.displacement_offset_m) == [1e-3, 0.0]


def test_the_pid_response_is_the_cpp_one():
    # pid_response runs the C++ pid_response; against a hand-rolled loop over the bound pid_linear's state space in
    # the unsaturated range (the discrete equation of pid.hpp), the two formulations agree
    g = _core.PidGains()
    g.kp, g.ki, g.kd, g.tau_s = 3.0, 40.0, 0.02, 0.005
    dt = 5e-4
    rng = np.random.default_rng(3)
    r, y, ff = rng.normal(size=(3, 400))
    u, v = _core.pid_response(g, r, y, dt, ff)
    lin = _core.pid_linear(g, dt)
    z = np.array([0.0, 0.0, y[0]])  # the first sample: no derivative kick (y[k-1] = y[0])
    out = []
    for k in range(r.size):
        w = np.array([r[k], y[k], ff[k]])
        out.append(float(lin.C @ z + lin.D @ w))
        z = lin.A @ z + lin.B @ w
    np.testing.assert_allclose(v, out, rtol=1e-12, atol=1e-12)
    np.testing.assert_array_equal(u, v)  # no limits set: nothing clips
    with pytest.raises(ValueError, match="sample 7: non-finite"):
        _core.pid_response(g, np.r_[r[:7], np.nan], y[:8], dt, ff[:8])


def test_the_stubs_are_current():
    # python/harness/loadersim/_core.pyi is generated (scripts/gen_stubs.py, pybind11-stubgen pinned): stale fails
    import subprocess
    import sys
    from pathlib import Path

    script = Path(__file__).resolve().parents[2] / "scripts" / "gen_stubs.py"
    r = subprocess.run([sys.executable, str(script), "--check"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr + r.stdout
    stub = (script.parents[1] / "python" / "harness" / "loadersim" / "_core.pyi").read_text()
    for name in ("class Mechanism", "class Simulator", "def run_open_loop", "def pid_response", "class AxisPair"):
        assert name in stub, name
