"""The main job's chain (job.py): plan → closed loop → cues, transfer, power unit; two formulations agree."""

import numpy as np
import pytest

from loadersim.job import run_job
from loadersim.ride import Ride


def random_ride(duration_s=40.0, fs=1000.0, rms_radps=0.05, seed=5):
    """Band-limited random body rates (0.8–12 Hz, independent roll and pitch), accelerometer at rest reading g."""
    from scipy import signal

    rng = np.random.default_rng(seed)
    t = np.arange(int(duration_s * fs) + 1) / fs
    sos = signal.butter(2, [0.8, 12.0], "bandpass", fs=fs, output="sos")
    w = signal.sosfiltfilt(sos, rng.standard_normal((t.size, 2)), axis=0)
    w *= rms_radps / w.std(axis=0)
    omega = np.column_stack([w, np.zeros(t.size)])
    return Ride(t, omega, np.tile([0.0, 0.0, 9.81], (t.size, 1)), [1.0, 0.0, 2.0], source="random ride")


@pytest.fixture(scope="module")
def job():
    return run_job(random_ride(), f_gr_hz=8.0, study_grid=(2.0, 8.0), progress=False)


def test_the_closed_loop_follows_the_plan_inside_every_limit(job):
    f = job.figures
    assert sum(f["planner_events"]["limited_samples"]) == 0  # this ride stays inside the workspace
    assert f["status"] == "ok" and f["final_state"] == "ENGAGED"
    assert max(f["tracking_rms_mm"]) < 0.3  # of a reference of several mm
    sup = f["supervisor_events"]
    assert sum(sup["clamp_velocity"]) == sum(sup["clamp_acceleration"]) == sum(sup["clamp_position"]) == 0
    assert all(a >= lo for a, lo in zip(f["stroke_min_m"], f["soft_limits_m"][0], strict=True))
    assert all(a <= hi for a, hi in zip(f["stroke_max_m"], f["soft_limits_m"][1], strict=True))
    assert max(f["peak_force_share_of_capability"]) < 1.0


def test_the_measured_transfer_agrees_with_filters_times_servo(job):
    # Two formulations of loader rate → platform rate: the run's cross-spectral estimate (nonlinear plant,
    # kinematics at every pose) and the product of the filters and the linear servo model about the middle.
    tm = job.transfer_model
    for key in ("roll", "pitch"):
        m = job.transfer_measured[key]
        band = (m["f_hz"] >= 1.0) & (m["f_hz"] <= 10.0) & (m["coherence"] > 0.9)
        assert np.count_nonzero(band) > 50
        f = m["f_hz"][band]
        model = np.interp(f, tm["f_hz"], tm[key].real) + 1j * np.interp(f, tm["f_hz"], tm[key].imag)
        db = 20 * np.log10(np.abs(m["h"][band]) / np.abs(model))
        deg = np.degrees(np.angle(m["h"][band] / model))
        # The phase tells the two apart: the filters alone miss the servo's lag by 7–10° here, filters × servo
        # agree within 3.5°. The gain agrees within the feed-forward specification (±1 dB); the servo's own gain is
        # within a few tenths of a dB of 1, and at this ride's small strokes the nonlinear loop sits up to 0.8 dB
        # below the linear model near 10 Hz (friction at small motion, docs/controller.md).
        assert np.max(np.abs(db)) < 1.0, key
        assert np.max(np.abs(deg)) < 5.0, key
        filters = np.interp(f, tm["f_hz"], tm["filter"].real) + 1j * np.interp(f, tm["f_hz"], tm["filter"].imag)
        assert np.max(np.abs(np.degrees(np.angle(m["h"][band] / filters)))) > 5.0, key


def test_the_platform_reproduces_the_loader_rates_below_the_cut_off(job):
    fid = job.fidelity
    for name in ("omega_x", "omega_y"):
        c = fid.channels[name]
        bands = dict(zip((0.5, 1, 2, 4, 8, 16), c["band_ratio"], strict=True))
        assert 0.9 < bands[1] < 1.1 and 0.9 < bands[2] < 1.1  # passed
        assert bands[16] < 0.5  # the 8 Hz low-pass takes it out
    # The correlation is set by the filters: the causal low-pass's lag and the content it cuts above 8 Hz take it
    # well below 1 for this broadband ride. The platform follows the command closely, and cannot be closer to
    # the loader than the command is.
    m = job.plan.ride_mask
    for k, name in enumerate(("omega_x", "omega_y")):
        loader, platform = job.loader_cues["omega"][:, k], job.platform_cues["omega"][:, k]
        command = job.plan.omega_filtered[m, k]
        assert np.corrcoef(command, platform)[0, 1] > 0.98
        assert 0.2 < fid.channels[name]["correlation"] <= np.corrcoef(loader, command)[0, 1] + 0.01


def test_a_park_during_the_ride_is_reported_and_tracking_is_taken_before_it():
    # A following-error bound tighter than the servo's error on this ride (0.08 mm against peaks of 0.11 mm): the
    # supervisor parks during the ride. The job says when and why, measures tracking only over the engaged part,
    # and the summary shows it first.
    from loadersim import Config
    from loadersim.report import summary_table

    cfg = Config.default()
    cfg.supervisor.following_error_m = 8e-5
    job = run_job(random_ride(duration_s=6.0), cfg, 8.0, study_grid=(7.0,), progress=False)
    f = job.figures
    assert f["final_state"] in ("PARKING", "PARKED") and "following_error" in f["faults"]
    assert f["left_engaged_at_s"] is not None and 0.0 < f["left_engaged_at_s"] < 6.0
    assert 0.0 < f["engaged_share"] < 1.0
    # before the trip the error was inside the bound (the trip sample itself may exceed it by one step of growth;
    # the supervisor judges the measured length, 2 µm noise)
    assert max(f["tracking_max_mm"]) <= 0.08 + 0.005
    assert summary_table(job).splitlines()[1].startswith("!! the supervisor left ENGAGED at t = ")


def test_the_reports_thinned_traces_keep_every_peak():
    # report._trace draws a long time history as each bin's minimum and maximum, in time order: the drawn trace
    # holds exactly every bin's extremes, keeps time monotonic, and leaves short traces alone.
    from loadersim.report import _trace

    rng = np.random.default_rng(3)
    t = np.arange(241_001) / 2000.0
    y = np.sin(2 * np.pi * 12.0 * t) * (1 + 0.3 * rng.standard_normal(t.size))
    bins = 2000
    tt, yy = _trace(t, y, bins=bins)
    k = t.size // bins
    tail = t.size - k * bins
    assert tt.size == 2 * bins + tail
    assert np.all(np.diff(tt) >= 0)
    assert yy.max() == y.max() and yy.min() == y.min()
    pairs = yy[: 2 * bins].reshape(bins, 2)
    binned = y[: k * bins].reshape(bins, k)
    assert np.array_equal(pairs.min(axis=1), binned.min(axis=1))
    assert np.array_equal(pairs.max(axis=1), binned.max(axis=1))
    assert np.array_equal(yy[2 * bins :], y[k * bins :])
    short_t, short_y = _trace(t[:5000], y[:5000], bins=bins)
    assert np.array_equal(short_t, t[:5000]) and np.array_equal(short_y, y[:5000])
