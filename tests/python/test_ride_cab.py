"""The cab on its mounts (loadersim.ride.cab; docs/ride-model.md §2.3): modes against the textbook, statics, the
transfer from body to cab in two formulations, the exact kinematics against finite differences of the poses, the
presets, and argument checking."""

import math
from dataclasses import replace

import numpy as np
import pytest
from scipy import signal

from loadersim.ride import synthetic
from loadersim.ride.cab import CabModel, CabParams, rotation_and_jacobian, skew
from loadersim.ride.synthetic import (
    BODY_PRESET_PARAMS,
    G_MPS2,
    RideModel,
    RideModelParams,
    ground_under_tyres,
    preset,
)


def _centred(**kw) -> CabParams:
    """A cab whose mass centre sits over the mounts' centre, at height h above their plane."""
    h = kw.pop("h", 0.0)
    c = CabParams(**kw)
    return replace(c, mount_centre_m=(c.cog_m[0], c.cog_m[1], c.cog_m[2] - h))


# ---- modes and statics -----------------------------------------------------------------------------------------
def test_decoupled_modes_match_the_textbook_formulas():
    # Mass centre in the mounts' plane, over their centre: six uncoupled modes. Four mounts at (±a, ±b), vertical
    # stiffness k_z and shear k_s each: bounce √(4k_z/m), roll √(4k_z·b²/I_xx), pitch √(4k_z·a²/I_yy), surge and
    # sway √(4k_s/m), yaw √(4k_s·(a² + b²)/I_zz), all over 2π.
    p = _centred()
    f = CabModel(p).natural_frequencies_hz()
    m, (ixx, iyy, izz), (a, b) = p.mass_kg, p.inertia_kgm2, p.mount_half_spacing_m
    kz, ks = p.mount_stiffness_npm, p.mount_shear_ratio * p.mount_stiffness_npm

    def hz(k, inertia):
        return math.sqrt(k / inertia) / (2 * math.pi)

    assert f["bounce"] == pytest.approx(hz(4 * kz, m), rel=1e-9)
    assert f["roll"] == pytest.approx(hz(4 * kz * b**2, ixx), rel=1e-9)
    assert f["pitch"] == pytest.approx(hz(4 * kz * a**2, iyy), rel=1e-9)
    assert sorted([f["surge"], f.get("sway", f.get("surge 2"))]) == pytest.approx([hz(4 * ks, m)] * 2, rel=1e-9)
    assert f["yaw"] == pytest.approx(hz(4 * ks * (a**2 + b**2), izz), rel=1e-9)


def test_mass_centre_above_the_mounts_couples_roll_with_sway():
    # Mass centre h above the mounts' plane: the mounts' shear deflection is y + h·φ, so the lateral pair has the
    # stiffness [[4k_s, 4k_s·h], [4k_s·h, 4k_s·h² + 4k_z·b²]] on diag(m, I_xx): two coupled modes, the lower one
    # below both uncoupled frequencies (a rocking about a centre below the mounts).
    h = 0.9
    p = _centred(h=h)
    f = CabModel(p).natural_frequencies_hz()
    m, ixx = p.mass_kg, p.inertia_kgm2[0]
    b = p.mount_half_spacing_m[1]
    kz, ks = p.mount_stiffness_npm, p.mount_shear_ratio * p.mount_stiffness_npm
    k = np.array([[4 * ks, 4 * ks * h], [4 * ks * h, 4 * ks * h**2 + 4 * kz * b**2]])
    lam = np.linalg.eigvals(np.linalg.solve(np.diag([m, ixx]), k))
    expect = sorted(np.sqrt(lam.real) / (2 * math.pi))
    assert sorted([f["sway"], f["roll"]]) == pytest.approx(expect, rel=1e-9)
    assert expect[0] < min(math.sqrt(4 * ks / m), math.sqrt(4 * kz * b**2 / ixx)) / (2 * math.pi)


def test_static_deflection_under_the_cabs_weight_follows_the_lever_rule():
    # Mass centre e ahead of the mounts' centre: the front pair carries m·g·(a + e)/(2a), the rear pair the rest;
    # each mount sinks by its load over k_z, and no mount is sheared (no horizontal load).
    e = 0.2
    c = CabParams()
    p = replace(c, mount_centre_m=(c.cog_m[0] - e, 0.0, c.mount_centre_m[2]))
    a = p.mount_half_spacing_m[0]
    d = CabModel(p).static_mount_deflection_m()
    front = p.mass_kg * G_MPS2 * (a + e) / (4 * a)
    rear = p.mass_kg * G_MPS2 * (a - e) / (4 * a)
    assert d[:, 2] == pytest.approx(-np.array([front, front, rear, rear]) / p.mount_stiffness_npm, rel=1e-9)
    assert np.max(np.abs(d[:, :2])) < 1e-12
    assert 4 * p.mount_stiffness_npm * -d[:, 2].mean() == pytest.approx(p.mass_kg * G_MPS2, rel=1e-9)


def test_body_to_cab_transfer_is_one_below_the_mount_modes_and_falls_above():
    model = CabModel()
    f_top = max(model.natural_frequencies_hz().values())
    for axis in ("roll", "pitch"):
        low = model.transmissibility([0.05], axis)[0]
        # At low frequency the cab follows the body, but for the sag of its tilted weight on the mounts: K⁻¹·Gq,
        # a rotation of m·g over the mounts' stiffness (below 1 % of the body's).
        col, row = {"roll": (2, 3), "pitch": (1, 4)}[axis]
        sag = np.linalg.solve(model.K, model.Gq[:, col])[row]
        assert low.real == pytest.approx(1.0 + sag, abs=2e-3)
        assert abs(sag) < 0.01
        h = np.abs(model.transmissibility(np.linspace(0.5, 3 * f_top, 400), axis))
        assert h.max() > 1.5  # the mounts' resonances amplify
        assert np.abs(model.transmissibility([3 * f_top], axis))[0] < 0.2  # and isolate above them


def test_time_history_agrees_with_the_frequency_response():
    # Two formulations: the exact discretisation of body and cab driven by a harmonic ground input, and the
    # steady-state solution of the same equations in the frequency domain.
    p = RideModelParams(tyre_enveloping=False)
    body, cab = RideModel(p), CabModel(CabParams(), body_cog_m=p.cog_m)
    rate, f_in = 1000.0, 9.0
    t = np.arange(int(30 * rate)) / rate
    w = 2 * np.pi * f_in
    amp = np.array([0.002, -0.001, 0.0005, 0.0])  # different heights under the four tyres
    u = np.outer(np.sin(w * t), amp)
    du = np.outer(w * np.cos(w * t), amp)
    q, dq, ddq = body.simulate(1 / rate, u, du)
    x, _, _ = cab.simulate(body, 1 / rate, u, du, np.hstack([q, dq]), ddq)
    # frequency domain: body q̂ from (K − ω²M + iωC) q̂ = Jᵀ(k + iωc)·û (û = amp/i for a sine), then the cab
    u_hat = amp / 1j
    q_hat = np.linalg.solve(body.K - w**2 * body.M + 1j * w * body.C, body.J.T @ ((body.k + 1j * w * body.c) * u_hat))
    x_hat = np.linalg.solve(cab.K - w**2 * cab.M + 1j * w * cab.C, cab.M @ cab.S @ q_hat * w**2 + cab.Gq @ q_hat)
    # transients gone: the slowest body mode decays at ζω ≈ 0.45 /s, e^−11 by 25 s. What is left is the hold: a
    # sine drawn as chords at 1 kHz is off by (2π·f·dt)²/8 ≈ 3·10⁻⁴ of its amplitude.
    late = t > 25.0
    expect = (np.outer(np.exp(1j * w * t[late]), x_hat)).real
    err = np.max(np.abs(x[late] - expect), axis=0)
    scale = np.max(np.abs(expect), axis=0)
    assert np.all(err <= 2e-3 * scale.max())
    assert scale[3] > 1e-5 and scale[4] > 1e-5  # the cab rolls and pitches


# ---- kinematics ---------------------------------------------------------------------------------------------------
def test_the_cabs_rate_and_specific_force_are_those_of_its_pose():
    # Manufactured motion: body attitude, bounce and the cab's relative motion as smooth functions of time. The
    # cab's world pose is R_c = R_b·exp([ρ]×) and its points move with the body's G plus R_b·(d + ξ) plus R_c·r.
    # Finite differences of that pose give ω (from R_cᵀ·Ṙ_c) and the specific force R_cᵀ·(a + g·e_z) at P1.
    model = CabModel()
    n, dt = 4001, 1e-3
    t = np.arange(n) * dt
    roll = 0.08 * np.sin(2.1 * t) + 0.02 * np.sin(17 * t)
    pitch = -0.06 * np.sin(1.3 * t + 0.4)
    z = 0.01 * np.sin(9.0 * t)
    xi = np.column_stack([0.003 * np.sin(23 * t), 0.004 * np.cos(19 * t), 0.002 * np.sin(61 * t)])
    rho = np.column_stack([0.01 * np.sin(70 * t), 0.008 * np.cos(66 * t + 1), 0.004 * np.sin(40 * t)])

    def d(x, k=1):
        for _ in range(k):
            x = np.gradient(x, dt, axis=0, edge_order=2)
        return x

    sr, cr, sp, cp = np.sin(roll), np.cos(roll), np.sin(pitch), np.cos(pitch)
    Rb = np.stack(
        [np.stack([cp, sp * sr, sp * cr], 1), np.stack([0 * cp, cr, -sr], 1), np.stack([-sp, cp * sr, cp * cr], 1)], 1
    )
    # the body's rates as synthetic() gives them (the Z-Y-X rates of this attitude)
    droll, dpitch, ddroll, ddpitch = d(roll), d(pitch), d(roll, 2), d(pitch, 2)
    omega_b = np.column_stack([droll, dpitch * cr, -dpitch * sr])
    alpha_b = np.column_stack([ddroll, ddpitch * cr - dpitch * droll * sr, -ddpitch * sr - dpitch * droll * cr])
    up_g = (G_MPS2 + d(z, 2))[:, None] * np.column_stack([-sp, sr * cp, cr * cp])
    x = np.hstack([xi, rho])
    omega, accel, cab_roll, cab_pitch = model.kinematics(
        (0.9, 0.0, 1.0), roll, pitch, omega_b, alpha_b, up_g, x, d(x), d(x, 2)
    )
    R, _ = rotation_and_jacobian(rho)
    Rc = Rb @ R
    wx = np.transpose(Rc, (0, 2, 1)) @ d(Rc)
    omega_fd = np.column_stack([wx[:, 2, 1], wx[:, 0, 2], wx[:, 1, 0]])
    r = np.array([0.9, 0.0, 1.0]) - model.cog
    pos = (
        np.column_stack([0 * t, 0 * t, z])
        + np.einsum("nij,nj->ni", Rb, model.body_to_cab_m + xi)
        + np.einsum("nij,j->ni", Rc, r)
    )
    accel_fd = np.einsum("nji,nj->ni", Rc, d(pos, 2) + np.array([0.0, 0.0, G_MPS2]))
    inner = slice(10, -10)
    assert np.max(np.abs(omega - omega_fd)[inner]) < 1e-4 * np.max(np.abs(omega))
    assert np.max(np.abs(accel - accel_fd)[inner]) < 2e-3 * np.max(np.abs(accel[:, :2]))
    assert np.max(np.abs(cab_pitch + np.arcsin(Rc[:, 2, 0]))) < 1e-12
    assert np.max(np.abs(cab_roll - np.arctan2(Rc[:, 2, 1], Rc[:, 2, 2]))) < 1e-12
    assert np.max(np.abs(skew(np.array([1.0, 2.0, 3.0])) @ [4.0, 5.0, 6.0] - np.cross([1, 2, 3], [4, 5, 6]))) == 0


# ---- the ride ---------------------------------------------------------------------------------------------------
def test_the_cab_preset_is_the_default_and_keeps_the_body_in_meta():
    cab_ride = synthetic(20.0, 3, rate_hz=500.0)
    assert cab_ride.meta["preset"] == "cab" and cab_ride.meta["cab"] is not None
    body = cab_ride.meta["body"]
    for k in ("t", "omega", "accel", "roll", "pitch"):
        assert body[k].shape[0] == cab_ride.n
    # the same body drive with no cab: meta["body"] is exactly the body-only ride of the same parameters
    p, _, _ = preset("cab")
    alone = synthetic(20.0, 3, rate_hz=500.0, preset="body", params=p)
    assert alone.meta["cab"] is None
    for k in ("omega", "accel", "roll", "pitch"):
        assert np.array_equal(getattr(alone, k), body[k])
    # and the cab moves on its mounts: its rates differ from the body's, most in the band of its modes
    assert np.max(np.abs(cab_ride.omega - body["omega"])) > 0.01
    assert "synthetic(seed=3" in cab_ride.source and "synthetic(body, seed=3" in alone.source


def test_the_body_preset_is_the_body_only_ride_as_calibrated_before():
    b = synthetic(20.0, 3, rate_hz=500.0, preset="body")
    same = synthetic(20.0, 3, rate_hz=500.0, preset="body", params=BODY_PRESET_PARAMS)
    assert np.array_equal(b.omega, same.omega) and b.meta["seed"] == 3
    assert not BODY_PRESET_PARAMS.tyre_enveloping and BODY_PRESET_PARAMS.n_max_cpm == 2.83
    assert synthetic(5.0, preset="body", rate_hz=200.0).meta["seed"] == preset("body")[2]


def test_the_cab_ride_does_not_depend_on_the_sample_rate_beyond_the_hold_of_its_inputs():
    # The discretisation is exact for inputs linear between samples; the lug lines are sinusoids, whose straight
    # chords at 500 Hz miss them by about (2π·f·dt)²/8 of their amplitude (18 Hz: 0.5 %). The terrain does not
    # depend on the rate at all (its own test). So 1000 Hz resampled to 500 Hz and 500 Hz agree to well within
    # the lug share of the rates.
    fine = synthetic(20.0, 4).resample(500.0)
    coarse = synthetic(20.0, 4, rate_hz=500.0)
    no_lugs_fine = synthetic(20.0, 4, lug_amplitude_m=0.0).resample(500.0)
    lug_share = np.max(np.abs(fine.omega - no_lugs_fine.omega))
    assert lug_share > 0.01  # the lug lines are a visible part of the cab's rates
    assert np.max(np.abs(fine.omega - coarse.omega)) < 0.02 * lug_share


def test_the_cab_adds_its_modes_band_to_the_rates():
    # The cab's rates against the body's: the same below 1 Hz, more between 8 and 16 Hz (its roll and pitch modes,
    # driven by the lug line), as the transmissibility has it.
    r = synthetic(60.0, 5)
    body = r.meta["body"]
    f, pc = signal.welch(r.omega[:, :2], fs=r.rate_hz, nperseg=8192, axis=0)
    _, pb = signal.welch(body["omega"][:, :2], fs=r.rate_hz, nperseg=8192, axis=0)
    low = (f > 0.1) & (f < 1.0)
    band = (f > 8.0) & (f < 16.0)
    assert pc[low].sum(axis=0) == pytest.approx(pb[low].sum(axis=0), rel=0.05)
    assert np.all(pc[band].sum(axis=0) > 2.0 * pb[band].sum(axis=0))


def test_the_lug_lines_drive_the_cabs_modes():
    # The cab's rates carry the lug line's harmonics (speed / lug pitch × h) where its roll and pitch modes sit.
    r = synthetic(60.0, 5)
    f_lug = r.meta["lug_frequency_hz"]
    f, psd = signal.welch(r.omega[:, 1], fs=r.rate_hz, nperseg=8192)
    band = (f > 7.0) & (f < 20.0)
    peak = f[band][np.argmax(psd[band])]
    assert min(abs(peak - h * f_lug) for h in (2, 3)) <= f[1] - f[0]


def test_enveloping_averages_the_ground_over_each_axles_contact_length():
    # With tyre_enveloping each axle's wheels see the point-contact ground averaged over their contact length
    # L = 2·√(2Rδ − δ²) (δ the static deflection); the front and rear axles, loaded differently, differ.
    p = RideModelParams(lug_amplitude_m=0.0)
    point = replace(p, tyre_enveloping=False)
    lf, lr = RideModel(p).contact_lengths_m()
    loads = RideModel(p).static_tyre_loads_n()
    delta = loads[0] / p.tyre_stiffness_npm
    assert lf == pytest.approx(2 * math.sqrt(2 * p.tyre_radius_m * delta - delta**2), rel=1e-12)
    assert lr > lf  # the rear tyres carry more (45 % of the weight is on the front axle)
    t = np.linspace(5.0, 15.0, 201)
    u_env, _ = ground_under_tyres(t, p, seed=3)
    offsets = np.linspace(-0.5, 0.5, 801)  # the moving average by quadrature over the contact
    for col, length in ((0, lf), (2, lr)):
        dt = offsets * length / p.speed_mps
        uu, _ = ground_under_tyres((t[:, None] + dt[None, :]).ravel(), point, seed=3)
        avg = np.trapezoid(uu[:, col].reshape(t.size, offsets.size), offsets, axis=1)
        assert np.max(np.abs(u_env[:, col] - avg)) < 2e-3 * np.std(u_env[:, col])


# ---- the default drive: calibration (docs/ride-model.md §5) --------------------------------------------------
@pytest.fixture(scope="module")
def default_cab_ride():
    return synthetic()


@pytest.fixture(scope="module")
def default_study(default_cab_ride):
    import loadersim

    return loadersim.study(default_cab_ride, (7.0,), reference=False).row(7.0)


def test_the_default_drive_meets_the_papers_ranges_lateral_force_and_pitch_power(default_cab_ride, default_study):
    # Paper §4: ranges 12.6° / 10.6° (±10 %), |f_y| at P1 ≈ 4.5 m/s² (±15 %); §5: η ≈ 0.5 at 7 Hz ([0.4, 0.6])
    # and |p| close to 1 (≥ 0.9); the tyres on the ground (lift-off ≤ 1 %), the mounts inside their travel.
    s = default_cab_ride.summary()
    assert s["roll_range_deg"] == pytest.approx(12.6, rel=0.10)
    assert s["pitch_range_deg"] == pytest.approx(10.6, rel=0.10)
    assert s["max_abs_accel_y_mps2"] == pytest.approx(4.5, rel=0.15)
    assert 0.4 <= default_study["eta1"] <= 0.6
    assert min(abs(default_study["p1"]), abs(default_study["p4"])) >= 0.9
    assert max(default_cab_ride.meta["tyre_lift_off_fraction"].values()) <= 0.01
    assert default_cab_ride.meta["cab"]["snubber_contact_fraction"] == 0.0
    assert default_cab_ride.warnings == []


def test_the_roll_power_target_is_beyond_the_cabs_physical_drive(default_cab_ride, default_study):
    # docs/ride-model.md §6: the lug line is the only drive of the cab above 7 Hz, and the cab's roll sees it only
    # through the body's roll from the front axle's two tyres. On the default drive η4 stays far above the paper's
    # 0.5, and doubling the lug line past its plausible top (12 mm) pushes |f_y| at P1 beyond the paper's
    # 4.5 m/s² + 15 % while η4 is still above 0.6.
    import loadersim

    assert default_study["eta4"] > 0.8
    strong = synthetic(lug_amplitude_m=0.012)
    eta4 = loadersim.study(strong, (7.0,), reference=False).row(7.0)["eta4"]
    assert strong.summary()["max_abs_accel_y_mps2"] > 4.5 * 1.15
    assert eta4 > 0.6
    assert eta4 < default_study["eta4"]  # the lug line does lower it: the trend is real, the reach is not


# ---- arguments --------------------------------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("kw", "name", "value"),
    [
        ({"mass_kg": 0.0}, "mass_kg", "0.0"),
        ({"mount_stiffness_npm": -1.0}, "mount_stiffness_npm", "-1.0"),
        ({"mount_shear_ratio": float("nan")}, "mount_shear_ratio", "nan"),
        ({"mount_damping_ratio": 1.5}, "mount_damping_ratio", "1.5"),
        ({"mount_travel_m": 0.0}, "mount_travel_m", "0.0"),
        ({"inertia_kgm2": (430.0, 480.0)}, "inertia_kgm2", "(430.0, 480.0)"),
        ({"inertia_kgm2": (100.0, 100.0, 900.0)}, "inertia_kgm2", "900.0"),
        ({"mount_half_spacing_m": (0.6, -0.5)}, "mount_half_spacing_m", "-0.5"),
        ({"cog_m": (0.9, 0.0, float("inf"))}, "cog_m", "inf"),
    ],
)
def test_bad_cab_parameters_name_themselves(kw, name, value):
    with pytest.raises(ValueError) as e:
        CabParams(**kw)
    assert name in str(e.value) and value in str(e.value)


def test_bad_preset_and_misplaced_cab_are_refused():
    with pytest.raises(ValueError, match=r"preset.*'cabin'"):
        synthetic(5.0, preset="cabin")
    with pytest.raises(ValueError, match="no cab"):
        synthetic(5.0, preset="body", cab=CabParams())
    with pytest.raises(ValueError, match="cab must be a CabParams"):
        synthetic(5.0, cab={"mass_kg": 900})
