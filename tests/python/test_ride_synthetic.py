"""The synthetic ride model (loadersim.ride.synthetic; docs/ride-model.md): calibration against the paper's
measured ride (§4), spectrum, determinism, rest, rigid-body kinematics, the textbook modes, the ISO 8608 profile
generator, and argument checking."""

import math

import numpy as np
import pytest
from scipy import signal, special

from loadersim.ride import synthetic
from loadersim.ride.synthetic import (
    BODY_PRESET_PARAMS,
    DEFAULT_SEED,
    G_MPS2,
    ISO8608_GD_N0_M3,
    ISO8608_N0_CPM,
    RideModel,
    RideModelParams,
    ground_under_tyres,
    iso8608_psd,
    iso8608_tracks,
    isotropic_coherence,
)

# The paper's measured ride, §4: ranges of roll and pitch, maxima of the body rates, maxima of the accelerations.
PAPER_ROLL_RANGE_DEG = 12.6
PAPER_PITCH_RANGE_DEG = 10.6
PAPER_MAX_OMEGA_X_RADPS = 4.5
PAPER_MAX_OMEGA_Y_RADPS = 3.0


@pytest.fixture(scope="module")
def default_ride():
    return synthetic()


# ---- calibration ---------------------------------------------------------------------------------------------------
def test_default_drive_reproduces_the_papers_angle_ranges(default_ride):
    # Paper §4: roll range 12.6°, pitch range 10.6°; the default drive (120 s, default seed) is calibrated to both.
    s = default_ride.summary()
    assert s["duration_s"] == pytest.approx(120.0)
    assert s["roll_range_deg"] == pytest.approx(PAPER_ROLL_RANGE_DEG, rel=0.10)
    assert s["pitch_range_deg"] == pytest.approx(PAPER_PITCH_RANGE_DEG, rel=0.10)
    assert default_ride.meta["seed"] == DEFAULT_SEED


def test_the_papers_rates_are_beyond_a_rigid_loader_on_its_tyres(default_ride):
    # Rates follow the angles through the body's modes: a swing of half-range A at frequency f has the rate 2π·f·A.
    # The paper's rates over its half-ranges (4.5 rad/s over 6.3°, 3.0 over 5.3°) need 6.5 and 5.2 Hz, more than
    # twice the highest body mode; the model's own rates stay within what its modes allow, and so stay far below
    # the paper's (docs/ride-model.md, "The angular rates").
    f = RideModel().natural_frequencies_hz()
    f_body = max(f["bounce"], f["pitch"], f["roll"])
    assert f_body < 3.0
    assert PAPER_MAX_OMEGA_X_RADPS / math.radians(PAPER_ROLL_RANGE_DEG / 2) > 2 * (2 * math.pi * f_body)
    assert PAPER_MAX_OMEGA_Y_RADPS / math.radians(PAPER_PITCH_RANGE_DEG / 2) > 1.5 * (2 * math.pi * f_body)
    s = default_ride.summary()
    assert s["max_abs_omega_x_radps"] <= 2 * math.pi * f["roll"] * math.radians(s["roll_range_deg"] / 2)
    assert s["max_abs_omega_y_radps"] <= 2 * math.pi * f_body * math.radians(s["pitch_range_deg"] / 2)
    assert s["max_abs_omega_x_radps"] < PAPER_MAX_OMEGA_X_RADPS / 4
    assert s["max_abs_omega_y_radps"] < PAPER_MAX_OMEGA_Y_RADPS / 4


def test_the_default_drive_keeps_its_tyres_on_the_ground_and_a_rough_fast_one_warns(default_ride):
    # The linear tyre can pull; the calibrated drive must (almost) never need it, a rough fast one does.
    assert max(default_ride.meta["tyre_lift_off_fraction"].values()) < 0.01
    assert default_ride.warnings == []
    rough = synthetic(20.0, 1, terrain_class="G", waviness=2.0, speed_mps=3.0, rate_hz=250.0)
    assert max(rough.meta["tyre_lift_off_fraction"].values()) > 0.05
    assert any("front left tyre would pull" in w for w in rough.warnings)


# ---- spectrum ------------------------------------------------------------------------------------------------------
def test_the_body_rides_rate_power_lies_below_8_hz():
    # The body on its tyres alone (preset "body", the point contact and the band cut at n_max·v = 4.2 Hz): its modes
    # are below 3 Hz, and above only the lug lines remain, filtered by the body. 99 % (not 90 %): at 90 % the check
    # would pass even with a rate spectrum ten times too rich above 8 Hz. The cab on its mounts is what brings the
    # paper's content up to 8 Hz and beyond (test_ride_cab.py).
    ride = synthetic(preset="body")
    f, p = signal.welch(ride.omega[:, :2], fs=ride.rate_hz, nperseg=16384, axis=0)
    below = p[f <= 8.0].sum(axis=0) / p.sum(axis=0)
    assert np.all(below >= 0.99), below


@pytest.mark.parametrize("speed_mps", [1.5, 2.5])
def test_the_lug_line_sits_at_speed_over_lug_pitch(speed_mps):
    # the body's own rates (preset "body": above its terrain band only the lugs excite it)
    ride = synthetic(40.0, 3, speed_mps=speed_mps, rate_hz=500.0, preset="body")
    p = BODY_PRESET_PARAMS
    f_lug = speed_mps / p.lug_pitch_m
    assert ride.meta["lug_frequency_hz"] == pytest.approx(f_lug)
    f, psd = signal.welch(ride.omega[:, 1], fs=ride.rate_hz, nperseg=8192)
    df = f[1] - f[0]
    above = (f > p.n_max_cpm * speed_mps + 0.5) & (f < 40.0)  # above the terrain's band: lugs only
    assert abs(f[above][np.argmax(psd[above])] - f_lug) <= df
    line = psd[np.argmin(np.abs(f - f_lug))]
    near = (np.abs(f - f_lug) < 1.5) & (np.abs(f - f_lug) > 0.3)
    assert line > 100 * np.median(psd[near])


# ---- determinism, rest ----------------------------------------------------------------------------------------------
def test_same_seed_same_ride_other_seed_other_ride():
    a, b, c = synthetic(20.0, 5, rate_hz=250.0), synthetic(20.0, 5, rate_hz=250.0), synthetic(20.0, 6, rate_hz=250.0)
    for name in ("omega", "accel", "roll", "pitch"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name
    assert not np.allclose(a.roll, c.roll)
    assert np.max(np.abs(a.omega - c.omega)) > 0.01


def test_the_terrain_does_not_depend_on_the_sample_rate():
    fine = synthetic(30.0, 4).resample(200.0)
    coarse = synthetic(30.0, 4, rate_hz=200.0)
    assert np.max(np.abs(fine.roll - coarse.roll)) < 1e-4
    assert np.max(np.abs(fine.pitch - coarse.pitch)) < 1e-4
    assert np.max(np.abs(fine.omega - coarse.omega)) < 0.01 * np.max(np.abs(coarse.omega))


@pytest.mark.parametrize(
    "kw",
    [
        {"speed_mps": 0.0},  # standing still
        {"terrain_class": "A", "terrain_gd_n0_m3": 0.0, "lug_amplitude_m": 0.0},  # driving on flat ground
    ],
)
def test_at_rest_the_imu_reads_g_up_and_no_rotation(kw):
    ride = synthetic(5.0, 2, rate_hz=200.0, **kw)
    assert np.max(np.abs(ride.omega)) < 1e-12
    assert np.max(np.abs(ride.accel - [0.0, 0.0, G_MPS2])) < 1e-9
    assert np.max(np.abs(ride.roll)) < 1e-12
    assert np.max(np.abs(ride.pitch)) < 1e-12


# ---- physics ------------------------------------------------------------------------------------------------------
def test_undamped_modes_match_the_textbook_formulas():
    p = RideModelParams()
    f = RideModel(p).natural_frequencies_hz()
    k, h = p.tyre_stiffness_npm, p.track_m / 2
    a, b = p.wheelbase_m - p.cog_m[0], p.cog_m[0]
    # Roll: the rear axle's pin passes no roll moment, so only the two front tyres resist the body's roll.
    assert f["roll"] == pytest.approx(math.sqrt(2 * k * h**2 / p.roll_inertia_kgm2) / (2 * math.pi), rel=1e-9)
    assert f["rear axle roll"] == pytest.approx(
        math.sqrt(2 * k * h**2 / p.rear_axle_roll_inertia_kgm2) / (2 * math.pi), rel=1e-9
    )
    # Bounce and pitch: the two-axle half-vehicle, k_z = 4k, k_θ = 2k(a² + b²), coupling 2k(b − a).
    m, i = p.mass_kg, p.pitch_inertia_kgm2
    kz, kt, kc = 4 * k, 2 * k * (a**2 + b**2), 2 * k * (b - a)
    lam = np.roots([m * i, -(m * kt + i * kz), kz * kt - kc**2])
    assert sorted([f["pitch"], f["bounce"]]) == pytest.approx(sorted(np.sqrt(lam) / (2 * math.pi)), rel=1e-9)


def test_three_point_support_one_raised_wheel_tilts_the_body_without_moving_load():
    # A loader stands on its two front wheels and the rear axle's pin. Raising the front-left ground by h tilts the
    # front axle by h/track, lifts its centre by h/2 and so pitches the body nose-up by h/(2·wheelbase); no tyre's
    # load changes. Raising the rear-left ground only swings the rear axle: no body roll or pitch.
    p = RideModelParams()
    model = RideModel(p)
    h = 0.01
    for u, expect in (
        ([h, 0, 0, 0], [h / 2 * p.cog_m[0] / p.wheelbase_m, -h / 2 / p.wheelbase_m, h / p.track_m, 0.0]),
        ([0, 0, h, 0], [h / 2 * (1 - p.cog_m[0] / p.wheelbase_m), h / 2 / p.wheelbase_m, 0.0, h / p.track_m]),
    ):
        q = np.linalg.solve(model.K, model.k * model.J.T @ np.array(u, float))
        assert q == pytest.approx(expect, abs=1e-12)
        if u[0]:
            assert model.k * (np.array(u) - model.J @ q) == pytest.approx(np.zeros(4), abs=1e-6)
    assert model.static_tyre_loads_n().sum() == pytest.approx(p.mass_kg * G_MPS2)


def test_omega_integrates_to_the_returned_attitude(default_ride):
    # Z-Y-X Euler rates from the body rates (yaw-free), integrated by the trapezoid rule.
    r = default_ride
    roll, pitch = r.roll, r.pitch
    wx, wy, wz = r.omega.T
    droll = wx + np.tan(pitch) * (wy * np.sin(roll) + wz * np.cos(roll))
    dpitch = wy * np.cos(roll) - wz * np.sin(roll)
    dt = np.diff(r.t)
    roll_i = roll[0] + np.concatenate([[0.0], np.cumsum(dt * (droll[1:] + droll[:-1]) / 2)])
    pitch_i = pitch[0] + np.concatenate([[0.0], np.cumsum(dt * (dpitch[1:] + dpitch[:-1]) / 2)])
    assert np.max(np.abs(roll_i - roll)) < 1e-5
    assert np.max(np.abs(pitch_i - pitch)) < 1e-5
    # The Ride's own integrator (forward Euler, from level) agrees to its first-order accuracy, once the start
    # attitude, which it cannot know, is put in.
    roll_e, pitch_e = type(r)(t=r.t, omega=r.omega, accel=r.accel, imu_point_m=r.imu_point_m).attitude()
    assert np.max(np.abs(roll_e + roll[0] - roll)) < 2e-3
    assert np.max(np.abs(pitch_e + pitch[0] - pitch)) < 2e-3


@pytest.mark.parametrize("preset", ["cab", "body"])
def test_specific_force_is_that_of_one_rigid_body(preset):
    # The ride at P1 carried to the cab point by the rigid-body rule (Ride.accel_at) is the ride computed there: P1
    # and the cab point are points of one rigid body, the cab (preset "cab") or the loader's body ("body").
    p = RideModelParams()
    at_p1 = synthetic(30.0, 7, preset=preset)
    at_cab = synthetic(30.0, 7, imu_point_m=p.cab_point_m, preset=preset)
    assert np.array_equal(at_p1.omega, at_cab.omega)
    err = at_p1.accel_at(p.cab_point_m)[5:-5] - at_cab.accel[5:-5]
    assert np.max(np.abs(err)) < 0.01 * np.max(np.abs(at_cab.accel[:, :2]))
    assert np.max(np.abs(at_cab.accel[:, :2] - at_p1.accel[:, :2])) > 0.1  # the two points do differ
    if preset == "body":  # the body turns about its mass centre: the higher point has more lever
        assert np.max(np.abs(at_cab.accel[:, :2])) > 1.5 * np.max(np.abs(at_p1.accel[:, :2]))


def test_slow_specific_force_is_the_tilted_gravity(default_ride):
    # Below the body modes, the lateral and longitudinal readings are gravity seen from the tilted body:
    # f_y = g·sin(roll)·cos(pitch), f_x = −g·sin(pitch); and the vertical reading averages to g.
    r = default_ride
    sos = signal.butter(4, 0.15, fs=r.rate_hz, output="sos")
    keep = slice(int(15 * r.rate_hz), -int(15 * r.rate_hz))  # away from the filter's start and end transients

    def lp(x):
        return signal.sosfiltfilt(sos, x)[keep]

    fy_tilt = lp(G_MPS2 * np.sin(r.roll) * np.cos(r.pitch))
    fx_tilt = lp(-G_MPS2 * np.sin(r.pitch))
    assert np.max(np.abs(lp(r.accel[:, 1]) - fy_tilt)) < 0.05 * np.max(np.abs(fy_tilt))
    assert np.max(np.abs(lp(r.accel[:, 0]) - fx_tilt)) < 0.05 * np.max(np.abs(fx_tilt))
    assert np.mean(r.accel[:, 2]) == pytest.approx(G_MPS2, rel=0.01)


def test_every_parameter_seed_and_class_is_in_meta(default_ride):
    m = default_ride.meta
    for name in RideModelParams.__dataclass_fields__:
        assert name in m, name
    assert m["terrain_class"] == "F" and m["seed"] == DEFAULT_SEED
    assert default_ride.source == f"synthetic(seed={DEFAULT_SEED}, class=F, 1.5 m/s, 120 s)"
    assert np.array_equal(default_ride.imu_point_m, RideModelParams().imu_point_m)
    assert np.array_equal(default_ride.cab_point_m, RideModelParams().cab_point_m)


def test_the_rear_wheels_follow_the_front_ones_a_wheelbase_later():
    p = RideModelParams(lug_amplitude_m=0.0, tyre_enveloping=False)  # point contact: the very same heights
    t = np.linspace(0.0, 20.0, 4001)
    delay = p.wheelbase_m / p.speed_mps
    u, du = ground_under_tyres(np.concatenate([t, t + delay]), p, seed=2)
    n = t.size
    assert np.max(np.abs(u[n:, 2:] - u[:n, :2])) < 1e-12  # rear (left, right) then = front (left, right) now
    assert np.max(np.abs(du[n:, 2:] - du[:n, :2])) < 1e-12
    assert np.std(u[:n, 0] - u[:n, 1]) > 0.1 * np.std(u[:n, 0])  # the two tracks differ
    # The rates are the heights' time derivatives (splines of exact slopes).
    assert np.max(np.abs(np.gradient(u[:n, 0], t) - du[:n, 0])[1:-1]) < 1e-2 * np.max(np.abs(du[:n, 0]))
    # With lugs, each tyre adds the same periodic profile at its own phase.
    lugs = RideModelParams(terrain_class="A", terrain_gd_n0_m3=0.0)
    per = 40  # samples per lug period
    u, _ = ground_under_tyres(np.arange(2000) / lugs.lug_frequency_hz / per, lugs, seed=2)
    assert np.max(np.abs(u[per:] - u[:-per])) < 1e-12
    assert np.max(np.abs(u)) == pytest.approx(lugs.lug_amplitude_m * 1.75, rel=0.05)  # 1 + 1/2 + 1/4 at best
    assert not np.allclose(u[:, 0], u[:, 1])


# ---- the ISO 8608 profile ------------------------------------------------------------------------------------------
def test_iso8608_class_values():
    # ISO 8608 geometric means of Gd(n0), n0 = 0.1 cycles/m: A 16e-6 m³, ×4 per class up to H.
    expect = dict(zip("ABCDEFGH", [16e-6, 64e-6, 256e-6, 1024e-6, 4096e-6, 16384e-6, 65536e-6, 262144e-6], strict=True))
    assert ISO8608_GD_N0_M3 == pytest.approx(expect, rel=1e-12)
    assert iso8608_psd(ISO8608_N0_CPM, "D") == pytest.approx(1024e-6)
    assert iso8608_psd(2 * ISO8608_N0_CPM, "D", waviness=3.0) == pytest.approx(1024e-6 / 8)


@pytest.mark.parametrize("terrain_class", ["C", "E"])
def test_the_profile_has_the_class_psd_at_n0(terrain_class):
    # Welch estimate over 13 km (63 half-overlapping 205 m segments), averaged over the 15 bins in 0.07–0.14
    # cycles/m after removing the n^−2 slope: about ±3 % (1σ) statistically; the tolerance is 10 %.
    dx = 0.05
    z = iso8608_tracks(2**18, dx, terrain_class, np.random.default_rng(3), track_correlation=0.0)
    f, p = signal.welch(z, fs=1.0 / dx, nperseg=4096, axis=-1)
    band = (f >= 0.07) & (f <= 0.14)
    for track in p:
        gd_n0 = np.mean(track[band] * (f[band] / ISO8608_N0_CPM) ** 2.0)
        assert gd_n0 == pytest.approx(ISO8608_GD_N0_M3[terrain_class], rel=0.10)


def test_left_and_right_tracks_are_correlated_as_asked():
    dx = 0.05
    rng = np.random.default_rng(8)
    z = iso8608_tracks(2**18, dx, "D", rng, track_correlation=0.6)
    assert np.corrcoef(z)[0, 1] == pytest.approx(0.6, abs=0.05)
    # Isotropic surface, w = 2: the cross-spectrum over the auto-spectrum is x·K₁(x), x = 2π·n·track.
    z = iso8608_tracks(2**18, dx, "D", np.random.default_rng(9), track_m=2.25)
    f, pxy = signal.csd(z[0], z[1], fs=1.0 / dx, nperseg=4096)
    _, pxx = signal.welch(z[0], fs=1.0 / dx, nperseg=4096)
    for n_lo, n_hi in ((0.05, 0.09), (0.12, 0.17), (0.3, 0.5)):
        band = (f >= n_lo) & (f <= n_hi)
        x = 2 * math.pi * f[band] * 2.25
        assert np.mean(pxy[band].real / pxx[band]) == pytest.approx(np.mean(x * special.k1(x)), abs=0.05)
    assert isotropic_coherence(1e-6, 2.25) == pytest.approx(1.0, abs=1e-6)
    # w = 3 has the closed form (1 + x)·e^−x.
    x = 1.3
    assert isotropic_coherence(x / (2 * math.pi * 2.0), 2.0, 3.0) == pytest.approx((1 + x) * math.exp(-x), rel=1e-9)


# ---- arguments ---------------------------------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("kw", "name", "value"),
    [
        ({"duration_s": -1.0}, "duration_s", "-1.0"),
        ({"duration_s": float("nan")}, "duration_s", "nan"),
        ({"terrain_class": "Z"}, "terrain_class", "'Z'"),
        ({"terrain_class": "e"}, "terrain_class", "'e'"),
        ({"speed_mps": float("nan")}, "speed_mps", "nan"),
        ({"speed_mps": float("inf")}, "speed_mps", "inf"),
        ({"speed_mps": -2.0}, "speed_mps", "-2.0"),
        ({"rate_hz": 0.0}, "rate_hz", "0.0"),
        ({"seed": -3}, "seed", "-3"),
        ({"terrain_gd_n0_m3": 1.0}, "terrain_gd_n0_m3", "1.0"),
        ({"imu_point_m": (1.0, 2.0)}, "imu_point_m", "(1.0, 2.0)"),
        ({"tyre_stiffness_npm": 0.0}, "tyre_stiffness_npm", "0.0"),
        ({"track_correlation": 1.5}, "track_correlation", "1.5"),
        ({"lug_harmonics": 0}, "lug_harmonics", "0"),
    ],
)
def test_bad_arguments_name_themselves(kw, name, value):
    with pytest.raises(ValueError) as e:
        synthetic(**kw)
    assert name in str(e.value) and value in str(e.value)


def test_unknown_keyword_and_bad_class_in_helpers():
    with pytest.raises(TypeError, match="speed_kmh"):
        synthetic(10.0, speed_kmh=5.0)
    with pytest.raises(ValueError, match=r"terrain_class.*'Q'"):
        iso8608_psd(0.1, "Q")
    with pytest.raises(ValueError, match=r"dx_m.*-0\.1"):
        iso8608_tracks(1024, -0.1, "C", np.random.default_rng(0))
