"""The tuning harness: the matrix form of the loop equals the interconnect model (with a plant that differs from
the controller's model), tuning a small case meets its constraints (checked again by the independent
interconnect formulation), its gain file round-trips, and the shipped gains' figures over the truth grid at the
middle pose, on the linear and on the nonlinear C++ loop."""

import control as ct
import numpy as np
import pytest

import loadersim
from loadersim.harness import linear_model, loop_metrics, measure_frequency_response, reference_response
from loadersim.harness.fastloop import INPUTS, OUTPUTS, AxisGainVector, PointModel, closed_loop, frequency_response
from loadersim.harness.fastloop import reference_response as reference_response_fast
from loadersim.harness.grid import truth_grid, truth_label
from loadersim.harness.tuning import Constraints, evaluate, tune, write_tune_report

CORNER = (np.radians(-6.3), np.radians(-5.3))
STIFF = {"payload": 0.8, "bulk_modulus": 1.4, "valve_gain": 1.1}  # the truth grid's most loop gain


@pytest.mark.parametrize("feedforward", [False, True])
def test_matrix_loop_equals_the_interconnect_model(feedforward):
    # Two formulations of the same equations: every input/output pair at a corner, 0.5–900 Hz, with a plant that
    # differs from the controller's model (light, stiff oil, strong valve) so that the plant's and the model's
    # constants cannot be swapped unnoticed.
    cfg = loadersim.Config.default().with_truth(**STIFF)
    pm = PointModel.build(cfg, CORNER)
    gains = [AxisGainVector.from_config(cfg, a) for a in range(2)]
    w = 2 * np.pi * np.logspace(np.log10(0.5), np.log10(900.0), 40)
    H = frequency_response(closed_loop(pm, gains, feedforward), w, pm.dt_s)
    sys = linear_model(cfg, CORNER, feedforward=feedforward, loop_breaks=True)
    ref = ct.frequency_response(sys, w).complex
    for o in sys.output_labels:
        for i in sys.input_labels:
            a = ref[sys.output_labels.index(o), sys.input_labels.index(i)]
            b = H[:, OUTPUTS.index(o), INPUTS.index(i)]
            assert np.max(np.abs(a - b)) <= 1e-9 * max(np.max(np.abs(a)), 1e-12), (o, i)
    assert np.allclose(
        np.sort_complex(np.linalg.eigvals(closed_loop(pm, gains)[0])).round(9)[-4:],
        np.sort_complex(ct.poles(linear_model(cfg, CORNER, feedforward=False, loop_breaks=True))).round(9)[-4:],
    )


@pytest.mark.parametrize("truth", [{}, STIFF])
def test_point_figures_equal_loop_metrics(truth):
    cfg = loadersim.Config.default().with_truth(**truth)
    pm = PointModel.build(cfg, (0.0, 0.0))
    f = evaluate(pm, [AxisGainVector.from_config(cfg, a) for a in range(2)])
    m = loop_metrics(cfg)
    np.testing.assert_allclose(f.metrics.pm_deg, m.pm_deg, rtol=1e-9)
    np.testing.assert_allclose(f.metrics.gm_db, m.gm_db, rtol=1e-9)
    np.testing.assert_allclose(f.metrics.ms, m.ms, rtol=1e-9)
    assert f.metrics.zeta_min == pytest.approx(m.zeta_min, rel=1e-6)


def _detuned(cfg):
    """The default config with a force loop 3× too hot and a slow outer loop: it breaks the constraints."""
    bad = cfg.copy()
    axes = list(bad.controller.axis)
    for a in axes:
        a.force_gain_per_n *= 3.0
        pid = a.position
        pid.kp *= 0.2
        pid.ki *= 0.2
        a.position = pid
    bad.controller.axis = axes
    return bad


def test_tuning_a_small_case_meets_its_constraints(tmp_path):
    # Middle pose and one corner, the nominal plant and one with stiff oil; the search starts from gains that
    # violate the constraints. The result is checked with the interconnect model, not with the optimiser's own
    # evaluation.
    cfg = _detuned(loadersim.Config.default())
    poses = [("middle", 0.0, 0.0), ("corner --", *CORNER)]
    truths = [{"payload": 1.0, "bulk_modulus": 1.0, "valve_gain": 1.0}, {"payload": 1.0, "bulk_modulus": 1.4}]
    c = Constraints(enforce_ff=False)
    stiff = PointModel.build(cfg.with_truth(bulk_modulus=1.4), CORNER)
    before = evaluate(stiff, [AxisGainVector.from_config(cfg, a) for a in range(2)])
    assert c.violation(before.metrics) > 0
    res = tune(
        cfg,
        poses=poses,
        truths=truths,
        constraints=c,
        tune_feedforward=False,
        rounds=1,
        maxiter=10,
        popsize=6,
        polish_iter=300,
        global_search="auto",
    )
    assert len(res.points) == 4 and all(p.meets for p in res.points)
    for name, r, p in poses:
        for t in truths:
            m = loop_metrics(res.config.with_truth(**t), (r, p))
            assert m.meets(c.pm_deg, c.gm_db, c.ms, c.peak_t, c.zeta), (name, t, m)
    # the reported bandwidth is the first −3 dB crossing of the interconnect model's s/r
    mid = next(f for f in res.points if f.name == "middle" and f.nominal)
    sys = linear_model(res.config, feedforward=False)
    for a in (0, 1):
        bw = mid.bandwidth_hz[a]
        below = np.abs(reference_response(sys, a, [0.97 * bw, 1.03 * bw]))
        assert below[0] > 1 / np.sqrt(2) > below[1], (a, bw, below)
    assert res.worst_bandwidth_hz > 6.0  # a loose floor; the comparison with the start is the next line
    assert min(before.bandwidth_hz) < res.worst_bandwidth_hz

    # the gain file round-trips: Python reads back the tuned gains
    files = write_tune_report(res, tmp_path)
    assert all(p.exists() for p in files.values())
    back = loadersim.Config.default().with_gains(files["gains"])
    for a in range(2):
        g = AxisGainVector.from_config(back, a)
        for k in g.__dataclass_fields__:
            assert getattr(g, k) == pytest.approx(getattr(res.gains[a], k), rel=1e-12), (a, k)


def test_tightening_a_constraint_is_felt():
    # The constraint is a real constraint: demanding Ms ≤ 1.2 at the shipped gains fails where Ms ≤ 1.7 holds.
    cfg = loadersim.Config.default()
    f = evaluate(PointModel.build(cfg), [AxisGainVector.from_config(cfg, a) for a in range(2)])
    assert Constraints().violation(f.metrics) == 0.0
    assert Constraints(ms=1.2).violation(f.metrics) > 0.0


# ---- the shipped gains over the truth grid at the middle pose: the plant varied, the controller's model nominal
# (the full grid of 9 poses runs in `loadersim tune` / `loadersim bandwidth`, with its figures in
# docs/controller.md) --------------------------------------------------------------------------------------------

TRUTHS = truth_grid()
HEAVY_SOFT_WEAK = {"payload": 1.2, "bulk_modulus": 0.7, "valve_gain": 0.9}


@pytest.mark.parametrize("truth", TRUTHS, ids=truth_label)
def test_shipped_gains_over_the_truth_grid_in_the_middle(truth):
    # The linear loop at the middle pose: every loop constraint, the 8 Hz feedback bandwidth, and the feed-forward
    # figures (±1.5 dB and 15° at 8 Hz; ±1 dB at the nominal plant).
    cfg = loadersim.Config.default()
    pm = PointModel.build(cfg.with_truth(**truth), (0.0, 0.0))
    gains = [AxisGainVector.from_config(cfg, a) for a in (0, 1)]
    f = evaluate(pm, gains)
    assert f.meets, f.metrics
    assert min(f.bandwidth_hz) >= 8.0, f.bandwidth_hz
    r = reference_response_fast(pm, gains, [8.0], feedforward=True)[0]
    c = Constraints()
    assert c.ff_violation(r, pm.nominal) == 0.0, (20 * np.log10(np.abs(r)), np.degrees(np.angle(r)))


@pytest.mark.parametrize("truth", [TRUTHS[0], HEAVY_SOFT_WEAK, STIFF], ids=truth_label)
def test_shipped_gains_on_the_nonlinear_loop_in_the_middle(truth):
    # Measured on the C++ loop by stepped sines at 1.5 mm, the plant differing from the controller's model:
    # feedback alone stays above −3 dB up to 8 Hz (the first crossing is ≥ 8 Hz); with feed-forward the 8 Hz gain
    # is within ±1.5 dB (±1 dB at the nominal plant) and the lag ≤ 15°; the linear prediction agrees within 1 dB
    # and 5° up to 12 Hz, both settings.
    cfg = loadersim.Config.default().with_truth(**truth)
    nominal = all(v == 1.0 for v in truth.values())
    f = np.array([2.0, 4.0, 6.0, 8.0, 10.0, 12.0])
    for ff in (False, True):
        sys = linear_model(cfg, (0.0, 0.0), feedforward=ff)
        for a in (0, 1):
            _, g, ph = measure_frequency_response(cfg, a, f, 0.0015, feedforward=ff)
            db = 20 * np.log10(g)
            if not ff:
                assert np.all(db[f <= 8.0] > -3.0), (a, db)
            else:
                assert abs(db[f == 8.0][0]) <= (1.0 if nominal else 1.5), (a, db)
                assert ph[f == 8.0][0] >= -15.0, (a, ph)
            h = reference_response(sys, a, f)
            assert np.all(np.abs(20 * np.log10(np.abs(h)) - db) <= 1.0), (ff, a, 20 * np.log10(np.abs(h)) - db)
            dphi = (np.degrees(np.angle(h)) - ph + 180) % 360 - 180
            assert np.all(np.abs(dphi) <= 5.0), (ff, a, dphi)


def test_the_linear_model_agrees_at_the_worst_corner_with_a_mismatched_plant():
    # The linear model with the truth mismatched, at the grid's worst corner: within 1 dB and 5° of the nonlinear
    # loop up to 12 Hz, feedback alone and with feed-forward.
    cfg = loadersim.Config.default().with_truth(**HEAVY_SOFT_WEAK)
    pose = (np.radians(6.3), np.radians(-5.3))
    f = np.array([2.0, 6.0, 10.0, 12.0])
    for ff in (False, True):
        sys = linear_model(cfg, pose, feedforward=ff)
        for a in (0, 1):
            _, g, ph = measure_frequency_response(cfg, a, f, 0.0015, pose=pose, feedforward=ff)
            h = reference_response(sys, a, f)
            assert np.all(np.abs(20 * np.log10(np.abs(h) / g)) <= 1.0), (ff, a)
            dphi = (np.degrees(np.angle(h)) - ph + 180) % 360 - 180
            assert np.all(np.abs(dphi) <= 5.0), (ff, a, dphi)


def test_tune_command_help_and_a_bad_config(tmp_path, capsys):
    from loadersim.cli import main

    with pytest.raises(SystemExit) as e:
        main(["tune", "--help"])
    assert e.value.code == 0
    assert "--out" in capsys.readouterr().out
    bad = tmp_path / "bad.toml"
    bad.write_text("[controller.actuator1]\nkp = -1.0\n")
    assert main(["tune", "--config", str(bad), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert f"{bad}:2" in err and "controller.actuator1.kp" in err, err


def test_feedforward_at_the_coupled_corner_stays_within_1db():
    # Corner (+roll, −pitch) with the machine described 20 % heavier (model and plant alike): the strongly coupled
    # pose where the feed-forward response of actuator 4 rose to +1.73 dB at 8 Hz before the flow feed-forward
    # supplied the oil-compressibility flow (docs/controller.md). Nonlinear loop, 1.5 mm.
    cfg = loadersim.Config.default()
    pose = (np.radians(6.3), np.radians(-5.3))
    for a in (0, 1):
        _, g, ph = measure_frequency_response(cfg, a, [8.0], 0.0015, pose=pose, payload=1.2, feedforward=True)
        assert abs(20 * np.log10(g[0])) <= 1.0 and ph[0] >= -15.0, (a, g, ph)
