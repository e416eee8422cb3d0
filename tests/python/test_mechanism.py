"""The Python API of the mechanism: contract names and shapes, agreement with the C++ figures, finite
differences through the bindings, batch = loop, error paths, and the GIL released in long calls."""

import math
import threading
import time

import numpy as np
import pytest

import loadersim

DEG = math.pi / 180

# Reference lengths from the default geometry (issue 2; also checked in tests/cpp/test_kinematics.cpp).
REFERENCE = [
    (6.3, 5.3, 0.55755, 0.53492),
    (-6.3, -5.3, 0.47773, 0.46378),
    (6.3, -5.3, 0.47773, 0.53492),
    (3.0, 0.0, 0.50406, 0.51692),
    (0.0, 3.0, 0.52355, 0.50000),
]


def test_contract_attributes(mech):
    pts = mech.points
    assert sorted(pts) == ["A1", "A2", "A3", "A4", "B1", "B2", "B3", "C4"]
    assert all(v.shape == (3,) for v in pts.values())
    np.testing.assert_allclose(pts["C4"], [0, 0.0922, 0.6297], atol=5e-5)
    np.testing.assert_allclose(pts["A4"] - pts["C4"], [0, 0.5, 0], atol=1e-15)
    assert mech.mass == 300.0
    np.testing.assert_array_equal(mech.com, [0, 0, 0.45])
    np.testing.assert_array_equal(mech.inertia, np.diag([45.0, 40.0, 35.0]))
    np.testing.assert_allclose(mech.neutral_lengths(), [0.5, 0.5], atol=1e-15)
    assert loadersim.Mechanism.default().mass == 300.0
    assert isinstance(loadersim.__version__, str)


@pytest.mark.parametrize(("roll", "pitch", "s1", "s4"), REFERENCE)
def test_inverse_reference_values(mech, roll, pitch, s1, s4):
    np.testing.assert_allclose(mech.inverse(roll * DEG, pitch * DEG), [s1, s4], atol=5e-6)


def test_forward_single_and_batch_shapes(mech):
    p = mech.forward([0.55755, 0.53492])
    assert isinstance(p, loadersim.Pose)
    assert isinstance(p.roll, float)
    assert p.R.shape == (3, 3)
    assert p.origin.shape == (3,)
    assert p.roll == pytest.approx(6.3 * DEG, abs=2e-5)
    assert p.pitch == pytest.approx(5.3 * DEG, abs=2e-5)
    s = mech.inverse(np.array([0.0, 0.05, -0.1]), np.array([0.0, -0.02, 0.08]))
    assert s.shape == (3, 2)
    pb = mech.forward(s)
    assert pb.roll.shape == (3,)
    assert pb.pitch.shape == (3,)
    assert pb.R.shape == (3, 3, 3)
    assert pb.origin.shape == (3, 3)
    np.testing.assert_allclose(pb.roll, [0.0, 0.05, -0.1], atol=1e-13)
    np.testing.assert_allclose(pb.pitch, [0.0, -0.02, 0.08], atol=1e-13)
    # R = Rx(roll) Ry(pitch)
    r, q = 0.05, -0.02
    Rx = np.array([[1, 0, 0], [0, math.cos(r), -math.sin(r)], [0, math.sin(r), math.cos(r)]])
    Ry = np.array([[math.cos(q), 0, math.sin(q)], [0, 1, 0], [-math.sin(q), 0, math.cos(q)]])
    np.testing.assert_allclose(pb.R[1], Rx @ Ry, atol=1e-14)


def test_batch_equals_loop_of_single_calls(mech):
    rng = np.random.default_rng(7)
    q = rng.uniform(-1, 1, size=(50, 2)) * [6.3 * DEG, 5.3 * DEG]
    s = mech.inverse(q[:, 0], q[:, 1])
    sd = rng.normal(size=(50, 2)) * 0.3
    sdd = rng.normal(size=(50, 2)) * 3.0
    F = mech.inverse_dynamics(s, sd, sdd)
    J = mech.angular_jacobian(s)
    Jp = mech.point_jacobian(s, [0.1, 0.2, 0.3])
    for i in range(0, 50, 7):
        np.testing.assert_array_equal(mech.inverse(q[i, 0], q[i, 1]), s[i])
        np.testing.assert_array_equal(mech.inverse_dynamics(s[i], sd[i], sdd[i]), F[i])
        np.testing.assert_array_equal(mech.angular_jacobian(s[i]), J[i])
        np.testing.assert_array_equal(mech.point_jacobian(s[i], [0.1, 0.2, 0.3]), Jp[i])


def _axial(W):
    return 0.5 * np.array([W[2, 1] - W[1, 2], W[0, 2] - W[2, 0], W[1, 0] - W[0, 1]])


@pytest.mark.parametrize("q", [(0.0, 0.0), (6.3, -5.3), (-4.0, 5.0)])
def test_jacobians_through_the_bindings_match_finite_differences(mech, q):
    s = mech.inverse(q[0] * DEG, q[1] * DEG)
    h = 1e-6
    J = mech.angular_jacobian(s)
    Jp = mech.angular_jacobian(s, frame="platform")
    r_p = np.array([0.2, -0.3, 0.8])
    Jv = mech.point_jacobian(s, r_p)
    R = mech.forward(s).R
    for i in range(2):
        e = np.zeros(2)
        e[i] = h
        a, b = mech.forward(s - e), mech.forward(s + e)
        w = _axial((b.R - a.R) / (2 * h) @ R.T)
        np.testing.assert_allclose(J[:, i], w, atol=1e-8)
        np.testing.assert_allclose(Jp[:, i], R.T @ w, atol=1e-8)
        v = ((b.origin + b.R @ r_p) - (a.origin + a.R @ r_p)) / (2 * h)
        np.testing.assert_allclose(Jv[:, i], v, atol=1e-8)
    # ṡ1 alone turns the platform about y_p
    assert np.linalg.norm(np.cross(J[:, 0], R[:, 1])) < 1e-12 * np.linalg.norm(J[:, 0])


def test_middle_position_figures(mech):
    J = mech.angular_jacobian(mech.neutral_lengths())
    assert 1 / J[1, 0] == pytest.approx(0.45, abs=1e-12)  # ds1/dpitch, m/rad
    assert 1 / J[0, 1] == pytest.approx(0.3267, abs=5e-5)  # ds4/droll
    assert abs(J[0, 0]) < 1e-12 and abs(J[1, 1]) < 1e-12
    np.testing.assert_allclose(mech.mass_matrix(mech.neutral_lengths()), np.diag([497.5, 802.7]), atol=0.05)
    np.testing.assert_allclose(mech.inverse_dynamics([0.5, 0.5], [0, 0], [0, 0]), [0, 0], atol=1e-9)
    M = mech.mass_matrix(mech.inverse(6.3 * DEG, -5.3 * DEG))
    np.testing.assert_allclose(M, [[552.6, -605.5], [-605.5, 1571.1]], atol=0.05)


def test_inverse_velocity_in_both_frames(mech):
    s = mech.inverse(3 * DEG, -2 * DEG)
    sd = np.array([0.2, -0.1])
    for frame in ("base", "platform"):
        w = mech.angular_jacobian(s, frame=frame) @ sd
        np.testing.assert_allclose(mech.inverse_velocity(s, w[:2], frame=frame), sd, atol=1e-13)
    many = np.tile(s, (4, 1))
    w = np.tile((mech.angular_jacobian(s) @ sd)[:2], (4, 1))
    np.testing.assert_allclose(mech.inverse_velocity(many, w), np.tile(sd, (4, 1)), atol=1e-13)


def test_forward_of_inverse_dynamics_and_motion(mech):
    s = mech.inverse(5 * DEG, 4 * DEG)
    sd, sdd = np.array([0.3, -0.2]), np.array([2.0, -3.0])
    F = mech.inverse_dynamics(s, sd, sdd)
    np.testing.assert_allclose(mech.forward_dynamics(s, sd, F), sdd, rtol=1e-10)
    m = mech.motion(s, sd, sdd)
    assert set(m) == {"omega", "epsilon", "v_origin", "a_origin", "v_com", "a_com"}
    np.testing.assert_allclose(m["omega"], mech.angular_jacobian(s) @ sd, atol=1e-13)
    np.testing.assert_allclose(m["v_com"], mech.point_jacobian(s, mech.com) @ sd, atol=1e-13)


@pytest.mark.parametrize(
    ("call", "match"),
    [
        (lambda m: m.forward([np.nan, 0.5]), "non-finite"),
        (lambda m: m.forward([0.5, 0.5, 0.5]), r"shape \(2,\) or \(N, 2\)"),
        (lambda m: m.forward(np.zeros((3, 3))), r"shape \(2,\) or \(N, 2\)"),
        (lambda m: m.forward([0.5, 0.9]), "s4 cannot be assembled"),
        (lambda m: m.forward([[0.5, 0.5], [3.0, 0.5]]), r"sample 1 .*s1 cannot be assembled"),
        (lambda m: m.inverse(120 * DEG, 0.0), "four-bar cannot take this roll"),
        (lambda m: m.inverse(80 * DEG, 0.0), "actuator 4 would have to pass its dead point"),
        (lambda m: m.forward([1.0, 0.254]), "four-bar A2-B2-B3-A3 does not close"),
        (lambda m: m.forward([0.5, -0.5]), "s4 cannot be assembled"),
        (lambda m: m.inverse_dynamics([0.5, 0.5], [1e160, 1e160], [0.0, 0.0]), "overflowed"),
        (lambda m: m.inverse_dynamics([0.5, 0.5], [0.0, 0.0], [np.inf, 0.0]), "s_ddot: sample 0 is not finite"),
        (lambda m: m.inverse_velocity([0.5, 0.5], [np.nan, 0.0]), "omega_xy: sample 0 is not finite"),
        (lambda m: m.inverse([0.0, 0.1], [0.0]), "roll and pitch"),
        (lambda m: m.inverse(np.inf, 0.0), "non-finite"),
        (lambda m: m.angular_jacobian([0.5, 0.5], frame="cab"), "frame must be"),
        (lambda m: m.point_jacobian([0.5, 0.5], [1.0, 2.0]), r"r_p must have shape \(3,\)"),
        (lambda m: m.point_jacobian([0.5, 0.5], [1.0, np.nan, 2.0]), "r_p must be finite"),
        (lambda m: m.inverse_velocity([0.5, 0.5], [0.1, 0.2, 0.3]), "omega_xy must have shape"),
        (lambda m: m.inverse_dynamics([0.5, 0.5], [0.0, np.nan], [0.0, 0.0]), "s_dot: sample 0 is not finite"),
        (lambda m: m.inverse_dynamics(np.zeros((2, 2)) + 0.5, [0.0, 0.0], [0.0, 0.0]), "s_dot must have shape"),
        (lambda m: m.forward_dynamics([0.5, 0.5], [0.0, 0.0], [np.nan, 0.0]), "F: sample 0 is not finite"),
    ],
)
def test_every_error_path_raises_value_error_saying_which(mech, call, match):
    with pytest.raises(ValueError, match=match):
        call(mech)


def test_long_batch_calls_release_the_gil(mech):
    """While C++ runs a long batch, another Python thread keeps running (it could not if the GIL were held)."""
    n = 400_000
    rng = np.random.default_rng(1)
    q = rng.uniform(-1, 1, size=(n, 2)) * [6.3 * DEG, 5.3 * DEG]
    s = mech.inverse(q[:, 0], q[:, 1])
    zeros = np.zeros_like(s)
    ticks: list[float] = []
    stop = threading.Event()

    def ticker():
        while not stop.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    th = threading.Thread(target=ticker)
    th.start()
    time.sleep(0.02)
    spans = []
    for _ in range(3):
        t0 = time.perf_counter()
        mech.inverse_dynamics(s, zeros, zeros)
        spans.append((t0, time.perf_counter()))
    stop.set()
    th.join()
    inside = sum(1 for t in ticks for a, b in spans if a + 0.002 < t < b - 0.002)
    longest = max(b - a for a, b in spans)
    if longest < 0.02:
        pytest.skip(f"batch too quick ({longest * 1e3:.1f} ms) to observe another thread")
    assert inside > 0


def test_concurrent_calls_from_threads_agree(mech):
    s = mech.inverse(np.linspace(-0.1, 0.1, 20000), np.linspace(0.09, -0.09, 20000))
    expected = mech.forward(s).roll
    results = [None] * 4

    def work(k):
        results[k] = mech.forward(s).roll

    threads = [threading.Thread(target=work, args=(k,)) for k in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for r in results:
        np.testing.assert_array_equal(r, expected)
