"""The python-control model of the PID against the C++ pid_update it claims to be (same inputs, same outputs)."""

import control as ct
import numpy as np
import pytest

import loadersim
from loadersim import _core
from loadersim.harness import initial_state, pid_statespace, pid_transfer_functions


def _gains(kp=8.0e5, ki=4.0e6, kd=2.0e3, tau_s=1.5e-3):
    g = _core.PidGains()
    g.kp, g.ki, g.kd, g.tau_s = kp, ki, kd, tau_s
    return g


def test_statespace_reproduces_the_cpp_update_sample_for_sample():
    rng = np.random.default_rng(7)
    dt = 5e-4
    n = 3000
    g = _gains()
    r = np.cumsum(rng.normal(0, 1e-4, n)) + 0.5
    y = r + rng.normal(0, 2e-4, n)
    ff = rng.normal(0, 50.0, n)
    _, v_cpp = _core.pid_response(g, r, y, dt, ff)
    t = np.arange(n) * dt
    resp = ct.forced_response(
        pid_statespace(g, dt), timepts=t, inputs=np.vstack([r, y, ff]), initial_state=initial_state(y[0])
    )
    v_model = np.asarray(resp.outputs).ravel()
    scale = np.max(np.abs(v_cpp))
    assert scale > 100.0  # the test drives the controller hard enough to matter
    np.testing.assert_allclose(v_model, v_cpp, rtol=0, atol=1e-9 * scale)


def test_transfer_functions_equal_the_statespace_and_the_continuous_pid_at_low_frequency():
    dt = 5e-4
    g = _gains()
    c_r, c_y = pid_transfer_functions(g, dt)
    sys = pid_statespace(g, dt)
    w = np.logspace(-1, np.log10(0.9 * np.pi / dt), 60)
    h = sys(np.exp(1j * w * dt))  # (1, 3, n)
    np.testing.assert_allclose(c_r(np.exp(1j * w * dt)), h[0, 0], rtol=1e-9)
    np.testing.assert_allclose(c_y(np.exp(1j * w * dt)), -h[0, 1], rtol=1e-9)
    # far below the sample rate the discrete law is Kp + Ki/s + Kd·s/(τs+1) (on y): compare at 1 and 8 Hz
    for f in (1.0, 8.0):
        s = 2j * np.pi * f
        cont = g.kp + g.ki / s + g.kd * s / (g.tau_s * s + 1)
        disc = complex(c_y(np.exp(s * dt)))
        assert abs(disc - cont) / abs(cont) < 2 * np.pi * f * dt * 2  # O(ωT) discretisation difference


def test_the_linear_model_stops_being_the_controller_when_the_output_clips():
    # Honest about its range: with limits that clip, the C++ output leaves the linear model's.
    dt = 5e-4
    g = _gains()
    g.u_min, g.u_max = -200.0, 200.0
    n = 400
    r = np.full(n, 0.501)
    y = np.full(n, 0.5)
    u_cpp, v_cpp = _core.pid_response(g, r, y, dt, np.zeros(n))
    assert np.max(np.abs(u_cpp)) == pytest.approx(200.0)
    t = np.arange(n) * dt
    resp = ct.forced_response(
        pid_statespace(g, dt), timepts=t, inputs=np.vstack([r, y, np.zeros(n)]), initial_state=initial_state(y[0])
    )
    # directional clamping freezes the C++ integral, the linear one keeps growing
    assert np.asarray(resp.outputs).ravel()[-1] > 1.5 * v_cpp[-1]


def test_configured_outer_loop_gains_build_a_model():
    cfg = loadersim.Config.default()
    dt = loadersim.Simulator(cfg).dt_s
    for axis in cfg.controller.axis:
        c_r, _ = pid_transfer_functions(axis.position, dt)
        assert c_r.dt == dt and np.any(np.isclose(ct.poles(c_r), 1.0))  # integral action: a pole at z = 1


def test_bad_gains_and_inputs_are_refused():
    with pytest.raises(ValueError, match="tau_s"):
        pid_statespace(_gains(tau_s=0.0), 5e-4)
    with pytest.raises(ValueError, match="dt_s"):
        pid_statespace(_gains(), -1.0)
    with pytest.raises(ValueError, match="same length"):
        _core.pid_response(_gains(), np.zeros(3), np.zeros(4), 5e-4, np.zeros(3))
    with pytest.raises(ValueError, match="sample 1"):
        _core.pid_response(_gains(), np.array([0, np.nan, 0.0]), np.zeros(3), 5e-4, np.zeros(3))
