"""Sensor zeroing (loadersim.harness.zeroing; docs/controller.md, "Commissioning"): the sweep is slow, starts and
ends at rest and passes each end stop by its overtravel; on the plant model with zero errors injected (beyond a
calibration already in [sensors], on a plant that differs from the description) it finds them within 20 µm, a
tenth of the Monte-Carlo's 0.2 mm spread; the zeroed configuration then tracks without the offset; a zero error
beyond the overtravel is refused by name; the [sensors] offsets are a calibration the loop does not feel, the
[truth] ones an error it does."""

import numpy as np
import pytest

import loadersim
from loadersim.config import ConfigFileError
from loadersim.harness.identify import excitation
from loadersim.harness.zeroing import estimate_zero, supervisor_for, zero_sensors, zeroing_sweep
from loadersim.planner import governor_limits
from loadersim.simulator import STATES

TOLERANCE_M = 20e-6


@pytest.fixture(scope="module")
def cfg():
    return loadersim.Config.default()


def _mean_error(cfg, exc):
    res = loadersim.Simulator(cfg).run(exc.t, exc.s, exc.s_dot, exc.s_ddot)
    assert res.ok and res.events["faults"] == 0
    engaged = (res.state == STATES.index("ENGAGED")) & (exc.t > 1.0)
    return np.mean(res.s[engaged] - exc.s[engaged], axis=0), res


def test_the_sweep_is_slow_and_passes_each_stop_by_its_overtravel(cfg):
    sw = zeroing_sweep(cfg, creep_mps=0.002, overtravel_m=0.0015, traverse_mps=0.02)
    lim = governor_limits(cfg)
    assert np.all(np.max(np.abs(sw.s_dot), axis=0) <= 0.02 * (1 + 1e-6))
    assert np.all(np.max(np.abs(sw.s_ddot), axis=0) < 0.05 * np.asarray(lim["a_max_mps2"]))
    assert np.allclose(sw.s[0], sw.centre_m) and np.allclose(sw.s[-1], sw.centre_m)
    assert np.allclose(sw.s_dot[[0, -1]], 0.0, atol=1e-9)
    ends = loadersim.Mechanism(cfg.mechanism).end_stops
    assert [(leg["axis"], leg["end"]) for leg in sw.legs] == [(0, "min"), (0, "max"), (1, "min"), (1, "max")]
    for leg in sw.legs:
        i, other = leg["axis"], 1 - leg["axis"]
        span = slice(leg["creep_from"], leg["dwell_to"])
        far = sw.s[span, i].min() if leg["end"] == "min" else sw.s[span, i].max()
        toward = -1 if leg["end"] == "min" else 1
        assert far == pytest.approx(ends[i, 0 if leg["end"] == "min" else 1] + toward * 0.0015, abs=1e-12)
        assert np.allclose(sw.s[span, other], sw.centre_m[other])  # one actuator at a time
        creep = np.abs(sw.s_dot[leg["creep_from"] : leg["creep_to"], i])
        assert creep.max() == pytest.approx(0.002, rel=1e-3)  # onto the stop at the creep speed
    with pytest.raises(ValueError, match="overtravel_m"):
        zeroing_sweep(cfg, overtravel_m=0.01)
    with pytest.raises(ValueError, match="approach_m"):
        zeroing_sweep(cfg, approach_m=0.002, overtravel_m=0.0015)


@pytest.mark.parametrize(
    ("calibration", "error", "truth"),
    [
        ([1e-4, -2e-4], [3.5e-4, -5e-4], {"payload": 1.15, "friction": 1.5}),
        ([0.0, 0.0], [-1.2e-3, 0.8e-3], {"bulk_modulus": 0.7, "valve_gain": 0.95, "friction": 0.6}),
    ],
    ids=["calibrated, heavy", "raw, soft"],
)
def test_zeroing_finds_the_injected_zero_errors(cfg, calibration, error, truth):
    described = cfg.copy()
    described.sensors.displacement_offset_m = calibration
    rig = described.with_truth(**truth, displacement_offset_m=error)
    z = zero_sensors(rig)
    true_zero = np.add(calibration, error)  # what the transducers read at the true length 0
    np.testing.assert_allclose(z.displacement_offset_m, true_zero, atol=TOLERANCE_M)
    np.testing.assert_allclose(z.found_m, error, atol=TOLERANCE_M)
    assert len(z.stops) == 4 and all(r["samples"] > 1000 for r in z.stops)
    assert np.all(np.abs(z.stroke_error_m) < 3 * TOLERANCE_M)  # the two stops agree: the gain is as described
    # the zeroed configuration: [sensors] holds the zero found, [truth] no zero error
    assert list(z.config.sensors.displacement_offset_m) == pytest.approx(list(z.displacement_offset_m), abs=0)
    assert list(z.config.truth.displacement_offset_m) == [0.0, 0.0]
    # the same rig before and after: the true lengths sat off the reference by the zero error; now they do not
    exc = excitation(cfg, 6.0, amplitude_m=0.002)
    before, _ = _mean_error(rig, exc)
    np.testing.assert_allclose(before, -np.asarray(error), atol=5e-6)
    left = true_zero - z.displacement_offset_m  # the zero error the zeroed rig still has
    after, _ = _mean_error(z.config.with_truth(**truth, displacement_offset_m=left.tolist()), exc)
    assert np.all(np.abs(after) < TOLERANCE_M)
    assert np.all(np.abs(after) < 0.05 * np.abs(before))


def test_a_zero_error_beyond_the_overtravel_is_refused(cfg):
    rig = cfg.with_truth(displacement_offset_m=[2.5e-3, 0.0])  # the reading 2.5 mm high: short of the upper stop
    with pytest.raises(ValueError, match=r"actuator 1, max end stop: no contact.*overtravel"):
        zero_sensors(rig, overtravel_m=0.0015)
    z = zero_sensors(rig, overtravel_m=0.0035, approach_m=0.006)  # with a longer reach it is found
    assert z.found_m[0] == pytest.approx(2.5e-3, abs=TOLERANCE_M)


def test_the_estimate_does_not_lean_on_the_described_stop_stiffness(cfg):
    # The stop gives about 1 mm under the dwell's contact force: corrected with a stiffness 30 % off, the zero
    # would be some 0.3 mm off. The fitted line finds the stop's stiffness itself.
    rig = cfg.with_truth(displacement_offset_m=[3e-4, -2e-4])
    z = zero_sensors(rig)
    soft = cfg.copy()
    cylinders = soft.hydraulics.cylinder
    for c in cylinders:
        c.end_stop_stiffness_npm *= 0.7
    soft.hydraulics.cylinder = cylinders
    assert soft.hydraulics.cylinder[0].end_stop_stiffness_npm == pytest.approx(0.7 * 2e7)
    z_soft = estimate_zero(z.log, soft, zeroing_sweep(cfg))
    np.testing.assert_allclose(z_soft.found_m, [3e-4, -2e-4], atol=TOLERANCE_M)
    np.testing.assert_allclose(z_soft.found_m, z.found_m, atol=1e-9)
    for r in z.stops:
        assert r["stop_stiffness_npm"] == pytest.approx(2e7, rel=0.05)  # the plant's, found
        assert abs(r["contact_force_n"]) > 5e3  # a give of 0.25 mm or more, corrected


def test_estimate_zero_refuses_a_log_of_another_run_or_a_faulted_sweep(cfg):
    sw = zeroing_sweep(cfg)
    exc = excitation(cfg, 6.0)
    res = loadersim.Simulator(cfg).run(exc.t, exc.s, exc.s_dot, exc.s_ddot)
    with pytest.raises(ValueError, match="not a log of this sweep"):
        estimate_zero(res, cfg, sw)
    z = zero_sensors(cfg)
    other = dict(z.log, s_ref=z.log["s_ref"] + 1e-5)
    with pytest.raises(ValueError, match="reference is not the zeroing sweep's"):
        estimate_zero(other, cfg, sw)
    faults = np.zeros(sw.t.size, dtype=np.int64)
    faults[30000:] = 1 << 7  # following_error from 15 s on
    with pytest.raises(ValueError, match=r"faulted at t = 15.000 s \(following_error\)"):
        estimate_zero(dict(z.log, faults=faults), cfg, sw)
    state = np.full(sw.t.size, STATES.index("ENGAGED"))
    state[40000:] = STATES.index("PARKING")
    with pytest.raises(ValueError, match=r"left ENGAGED at t = 20.000 s \(PARKING\)"):
        estimate_zero(dict(z.log, state=state), cfg, sw)
    with pytest.raises(ValueError, match="must take at least 1 s at creep_mps"):
        zeroing_sweep(cfg, creep_mps=0.005)


def test_the_overtravel_is_a_commissioning_setting(cfg):
    sw = zeroing_sweep(cfg)
    c = supervisor_for(cfg, sw)
    assert c.supervisor.end_stop_overtravel_m == pytest.approx(0.002)
    loadersim.Simulator(c)  # soft limits past the stops, allowed by the overtravel
    bad = c.copy()
    bad.supervisor.end_stop_overtravel_m = 0.0
    with pytest.raises((ValueError, ConfigFileError), match=r"supervisor.soft_min_m\[0\]: must lie inside the end"):
        loadersim.Simulator(bad)
    bad.supervisor.end_stop_overtravel_m = 0.01
    with pytest.raises((ValueError, ConfigFileError), match=r"supervisor.end_stop_overtravel_m: must be in"):
        loadersim.Simulator(bad)


def test_the_sensors_offset_is_a_calibration_and_the_truths_an_error(cfg):
    exc = excitation(cfg, 4.0, amplitude_m=0.002)
    base, r0 = _mean_error(cfg, exc)
    calibrated = cfg.copy()
    calibrated.sensors.displacement_offset_m = [4e-4, -3e-4]  # read with that zero, and subtracted
    cal, r1 = _mean_error(calibrated, exc)
    np.testing.assert_allclose(cal, base, atol=1e-6)
    # the loop sees the same readings, but for the quantisation of the raw ones
    assert np.max(np.abs(r1.s_measured - r0.s_measured)) < 5e-6
    wrong = cfg.with_truth(displacement_offset_m=[4e-4, -3e-4])
    err, _ = _mean_error(wrong, exc)
    np.testing.assert_allclose(err - base, [-4e-4, 3e-4], atol=2e-6)
    with pytest.raises(ConfigFileError, match=r"truth.displacement_offset_m\[1\]: must be in \[-0.05, 0.05\] m"):
        cfg.with_truth(displacement_offset_m=[0.0, 0.06])
