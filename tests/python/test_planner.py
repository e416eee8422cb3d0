"""Motion planning (planner.py): the paper's kinematic layer and the limited reference."""

import numpy as np
import pytest

import loadersim
from loadersim import _core
from loadersim.planner import plan, study
from loadersim.ride import Ride
from loadersim.settings import PlanSettings

ROLL_HZ = (0.07, 0.4, 2.3, 9.0)
PITCH_HZ = (0.05, 0.33, 1.9, 7.3)


def sine_ride(duration_s=20.0, fs=1000.0, roll_deg=(3.0, 1.0, 0.2, 0.05), pitch_deg=(2.5, 0.8, 0.2, 0.05), seed=3):
    """A ride whose attitude is a sum of sines (0.07 … 9 Hz): omega is its exact derivative."""
    rng = np.random.default_rng(seed)
    t = np.arange(int(duration_s * fs) + 1) / fs

    def angle_and_rate(amps, freqs):
        ph = rng.uniform(0, 2 * np.pi, len(amps))
        a = sum(np.radians(A) * np.sin(2 * np.pi * f * t + p) for A, f, p in zip(amps, freqs, ph, strict=True))
        w = sum(
            np.radians(A) * 2 * np.pi * f * np.cos(2 * np.pi * f * t + p)
            for A, f, p in zip(amps, freqs, ph, strict=True)
        )
        return a, w

    roll, wx = angle_and_rate(roll_deg, ROLL_HZ)
    pitch, wy = angle_and_rate(pitch_deg, PITCH_HZ)
    omega = np.column_stack([wx, wy, np.zeros_like(t)])
    accel = np.tile([0.0, 0.0, 9.81], (t.size, 1))
    return Ride(t, omega, accel, [1.0, 0.0, 2.0], roll=roll, pitch=pitch, source="sine ride")


@pytest.fixture(scope="module")
def ride():
    return sine_ride()


@pytest.fixture(scope="module")
def planned(ride):
    return plan(ride, 8.0)


def test_finite_differences_of_forward_kinematics_reproduce_the_filtered_rates(planned, mech):
    # The platform's angular velocity from its orientation alone: central differences of R(s(t)) along the
    # integrated lengths, ω̃ = Rᵀ·Ṙ in the platform frame, against the rates the plan was asked to follow.
    p = planned
    R = mech.forward(p.s).R
    dt = p.dt_s
    Rdot = (R[2:] - R[:-2]) / (2 * dt)
    W = np.einsum("nji,njk->nik", R[1:-1], Rdot)  # Rᵀ Ṙ = [ω]× (platform frame)
    omega_fd = np.column_stack([W[:, 2, 1], W[:, 0, 2], W[:, 1, 0]])
    target = p.omega_filtered[1:-1]
    scale = np.max(np.abs(target), axis=0)
    err = np.max(np.abs(omega_fd[:, :2] - target), axis=0)
    assert np.all(err < 2e-4 * scale), (err, scale)
    # and the third component is the ω_z the plan reports from (3.2)
    assert np.max(np.abs(omega_fd[:, 2] - p.omega_z[1:-1])) < 2e-4 * scale.max()


def test_paper_layer_velocity_of_o_k_and_forces_follow_from_the_lengths(planned, mech):
    p = planned
    # v_Ok (3.4) against the finite difference of O_k's position
    pose = mech.forward(p.s)
    ok = pose.origin + np.einsum("nij,j->ni", pose.R, mech.com)
    v_fd = (ok[2:] - ok[:-2]) / (2 * p.dt_s)
    assert np.max(np.abs(v_fd - p.v_ok[1:-1])) < 1e-4 * np.max(np.abs(p.v_ok))


def test_the_drive_power_of_the_plan_is_the_rate_of_the_platforms_energy(planned, mech):
    # Virtual power (3.6): with massless legs, N1 + N4 = F1·ṡ1 + F4·ṡ4 = dE/dt, E = ½m|v_Ok|² + ½ωᵀI_rω + m·g·z_Ok,
    # the energy computed from the motion alone (velocities and heights, no force). Integrated over the ride.
    p = planned
    m = mech.motion(p.s, p.s_dot, p.s_ddot)
    pose = mech.forward(p.s)
    inertia_base = np.einsum("nij,jk,nlk->nil", pose.R, mech.inertia, pose.R)
    w, v = m["omega"], m["v_com"]
    z_ok = (pose.origin + np.einsum("nij,j->ni", pose.R, mech.com))[:, 2]
    E = 0.5 * mech.mass * np.sum(v * v, 1) + 0.5 * np.einsum("ni,nij,nj->n", w, inertia_base, w)
    E += mech.mass * mech.params.gravity_mps2 * z_ok
    P = p.power.sum(axis=1)
    work = np.concatenate([[0.0], np.cumsum(0.5 * (P[1:] + P[:-1]) * p.dt_s)])
    assert np.max(np.abs(E - E[0])) > 5.0  # J: the ride moves the cab
    assert np.max(np.abs((E - E[0]) - work)) < 1e-4 * np.max(np.abs(E - E[0]))


def test_no_low_pass_keeps_the_loader_rates_but_for_the_slow_drift(ride):
    from scipy import signal

    p = plan(ride, None)
    hp = signal.butter(1, p.settings.drift_hz, "highpass", fs=p.rate_hz, output="sos")
    np.testing.assert_allclose(p.omega_filtered, signal.sosfilt(hp, p.omega_loader, axis=0), atol=1e-12)
    # drift removal only: at the ride's 2.3 Hz (roll) and 1.9 Hz (pitch) lines the rates keep amplitude and phase to
    # the first-order high-pass's own figures, H = jf/(jf + f_d): 0.5° and 0.6° of lead, |1 − H| = 8.7e-3 and
    # 1.1e-2, ten times the tolerance, so the test sees the filter. Least-squares fit of every line of the ride (and
    # a slow trend) over t > 10 s, where the start transient (τ = 8 s) has decayed to under 30 %.
    m = p.t > 10
    t = p.t[m]
    for k, freqs in enumerate((ROLL_HZ, PITCH_HZ)):
        A = np.column_stack([np.ones_like(t), t] + [g(2 * np.pi * f * t) for f in freqs for g in (np.cos, np.sin)])
        cx = np.linalg.lstsq(A, p.omega_loader[m, k], rcond=None)[0]
        cy = np.linalg.lstsq(A, p.omega_filtered[m, k], rcond=None)[0]
        for j, f in ((2, freqs[2]),):
            zx = cx[2 + 2 * j] - 1j * cx[3 + 2 * j]
            zy = cy[2 + 2 * j] - 1j * cy[3 + 2 * j]
            H = 1j * f / (1j * f + p.settings.drift_hz)
            assert abs(zy / zx - H) < 1e-3, (f, zy / zx, H)
            assert abs(zy / zx - 1.0) > 5e-3  # and it is not the identity


def test_causal_filter_lags_and_zero_phase_does_not(ride):
    cfg = loadersim.Config.default()
    causal = plan(ride, 4.0, cfg)
    cfg.plan.zero_phase = True
    offline = plan(ride, 4.0, cfg)
    m = causal.ride_mask
    x = causal.omega_loader[m, 0]

    def lag(y):
        c = np.correlate(y - y.mean(), x - x.mean(), mode="full")[x.size - 1 : x.size - 1 + 200]
        return int(np.argmax(c))

    # The 2nd-order Butterworth's group delay at low frequency is √2/(2π·f_c) = 56 ms at 4 Hz; the cross-correlation
    # peak of this ride (dominated by its 2.3 Hz line) sits near the delay at that frequency.
    assert lag(offline.omega_filtered[m, 0]) == 0
    assert 0.04 < lag(causal.omega_filtered[m, 0]) * causal.dt_s < 0.1


def test_a_gentle_reference_passes_the_governor_untouched(planned):
    ref = planned.reference
    assert sum(ref.events["limited_samples"]) == 0
    assert ref.events["workspace_roll_samples"] == ref.events["workspace_pitch_samples"] == 0
    np.testing.assert_array_equal(ref.s, ref.s_requested)


def test_limits_are_respected_and_every_limiting_event_is_counted(ride):
    cfg = loadersim.Config.default()
    cfg.plan.roll_scale = 2.0  # twice the roll: beyond the workspace box
    cfg.plan.velocity_fraction = 0.05  # and a slow, sluggish platform: 0.04 / 0.03 m/s
    cfg.plan.accel_fraction = 0.02  # 0.8 / 0.6 m/s²
    p = plan(ride, None, cfg)
    ref, lim, ev = p.reference, p.reference.limits, p.reference.events
    lo, hi = np.array(lim["s_min_m"]), np.array(lim["s_max_m"])
    vmax, amax = np.array(lim["v_max_mps"]), np.array(lim["a_max_mps2"])
    assert np.all(ref.s >= lo - 1e-12) and np.all(ref.s <= hi + 1e-12)
    assert np.all(np.abs(ref.s_dot) <= vmax * (1 + 1e-9))
    assert np.all(np.abs(ref.s_ddot) <= amax * (1 + 1e-9))
    # ... and within the hydraulics' envelope at the velocity the step started from, a ≤ a_rest − a_drop·v²
    v_prev = np.vstack([ref.s_dot[:1], ref.s_dot[:-1]])
    envelope = (
        np.array(lim["a_rest_mps2"]) - np.array(lim["a_drop_mps2_per_mps2"]) * np.minimum(np.abs(v_prev), vmax) ** 2
    )
    assert np.all(np.abs(ref.s_ddot) <= np.minimum(amax, envelope) * (1 + 1e-9) + 1e-12)
    # the roll beyond the box is clamped and counted, sample by sample
    roll_max = loadersim.Mechanism.default().workspace[0]
    asked = plan(ride, None).roll  # the paper layer is not limited
    from scipy import signal

    sos = signal.butter(1, cfg.plan.washout_hz, "highpass", fs=p.rate_hz, output="sos")
    expected = int(np.count_nonzero(np.abs(2.0 * signal.sosfilt(sos, asked)) > roll_max))
    assert ev["workspace_roll_samples"] == expected > 0

    # every sample where the request breaks a limit is one the governor acted on, and counted; the request's
    # rates are the planner's backward differences (causal: what the live chain can know)
    def backward(x):
        return np.vstack([np.zeros((1, 2)), np.diff(x, axis=0) / p.dt_s])

    v_req = backward(ref.s_requested)
    for i in range(2):
        too_fast = np.abs(v_req[:, i]) > vmax[i]
        assert np.all(ref.acted[too_fast, i] != 0)
        assert ev["velocity_samples"][i] > 0 and ev["acceleration_samples"][i] > 0
        # and every sample it did not pass through is counted: where the applied reference differs from the request
        differs = np.abs(ref.s[:, i] - ref.s_requested[:, i]) > 0
        assert ev["limited_samples"][i] >= np.count_nonzero(differs) > 0
    # the reference's forces are those of the limited motion: its dynamic part is smaller than the request's
    mech = loadersim.Mechanism.default()
    a_req = backward(v_req)
    static = mech.inverse_dynamics(ref.s, 0 * ref.s, 0 * ref.s)
    dynamic_ref = ref.force - static
    dynamic_req = mech.inverse_dynamics(ref.s_requested, v_req, a_req) - mech.inverse_dynamics(
        ref.s_requested, 0 * v_req, 0 * v_req
    )
    assert np.all(np.max(np.abs(dynamic_ref), axis=0) < 0.5 * np.max(np.abs(dynamic_req), axis=0))


def test_the_governor_is_the_supervisors_function_on_a_jump():
    # A step in the request that its velocity does not explain: governed and counted as a jump, the applied
    # reference reaching the target within the limits.
    n = 4000
    s_d = np.full((n, 2), 0.5)
    s_d[2000:, 0] = 0.52
    v = np.zeros((n, 2))
    s, sv, sa, acted = _core.govern_reference(s_d, v, v, [0.45, 0.45], [0.55, 0.55], [0.5, 0.5], [20.0, 20.0], 5e-4)
    assert acted[2000, 0] & 8 and np.all(acted[:2000, 0] == 0) and np.all(acted[:, 1] == 0)
    assert np.max(np.abs(sv[:, 0])) <= 0.5 + 1e-12 and np.max(np.abs(sa[:, 0])) <= 20.0 + 1e-9
    assert abs(s[-1, 0] - 0.52) < 1e-6


def test_plan_settings_are_validated_and_read_from_the_config(tmp_path):
    f = tmp_path / "c.toml"
    f.write_text("[plan]\nf_gr_hz = 6.0\nfilter_order = 4\n")
    cfg = loadersim.Config.from_toml(f)
    assert cfg.plan.f_gr_hz == 6.0 and cfg.plan.filter_order == 4 and cfg.plan.washout_hz == PlanSettings().washout_hz
    f.write_text("[plan]\nf_gr_hz = 6.0\nvelocity_fraction = 1.5\n")
    with pytest.raises(loadersim.ConfigFileError, match=r"c.toml:3: plan.velocity_fraction: must be in \(0, 1\]"):
        loadersim.Config.from_toml(f)
    f.write_text("[plan]\nfgr = 6.0\n")
    with pytest.raises(loadersim.ConfigFileError, match=r"c.toml:2: plan.fgr: unknown key"):
        loadersim.Config.from_toml(f)


def test_bad_cut_off_is_refused(ride):
    with pytest.raises(ValueError, match="f_gr_hz must be in"):
        plan(ride, 5000.0)
    with pytest.raises(ValueError, match="f_gr_hz must be in"):
        plan(ride, -1.0)


def test_a_ride_that_tilts_further_than_the_mechanism_can_is_refused_with_its_time():
    big = sine_ride(duration_s=10.0, roll_deg=(60.0, 1.0, 0.2, 0.05))
    with pytest.raises(ValueError, match=r"sine ride: the paper's kinematic plan leaves the reachable set at t = "):
        plan(big, 8.0)


def test_study_rows_and_the_crossed_pairs(ride):
    st = study(ride, (2.0, 8.0))
    assert [r["f_gr_hz"] for r in st.rows] == [2.0, 8.0, None]
    for r in st.rows:
        # p1 pairs actuator 1 with pitch and p4 actuator 4 with roll; the crossed pairs of this ride, whose roll and
        # pitch are independent, are small
        assert r["p1"] == r["pearson"][0][1] and r["p4"] == r["pearson"][1][0]
        assert abs(r["p1"]) > 0.9 and abs(r["p4"]) > 0.9
        assert abs(r["pearson"][0][0]) < 0.2 and abs(r["pearson"][1][1]) < 0.2
    assert st.row(2.0)["eta1"] < st.row(8.0)["eta1"] < 1.0


@pytest.fixture(scope="module")
def default_drive():
    return loadersim.ride.synthetic()  # the calibrated 120 s drive (docs/ride-model.md)


def test_power_coefficient_rises_towards_one_with_the_cut_off_on_the_default_drive(default_drive):
    st = study(default_drive, (1.0, 8.0, 20.0))
    for key in ("eta1", "eta4", "ref_eta1", "ref_eta4"):
        e1, e8, e20 = st.column(key)
        assert e1 < e8 < e20 <= 1.0 + 1e-9, (key, e1, e8, e20)


def test_the_default_drive_fits_the_platform_without_a_limit(default_drive):
    # The workspace was sized to the loader's own ranges (paper §4); with the default drift removal and washout the
    # reference of the calibrated drive needs neither a workspace clamp nor the governor.
    p = plan(default_drive, 8.0)
    ev = p.reference.events
    assert ev["workspace_roll_samples"] == ev["workspace_pitch_samples"] == 0
    assert ev["limited_samples"] == [0, 0]
    assert p.notes["paper_outside_end_stops_samples"] == [0, 0]


def test_the_force_limited_acceleration_leaves_the_share_of_capability_it_promises(mech):
    # At the acceleration the planner allows, at its velocity limit, at every pose of the box, both actuators
    # accelerating together: the force the motion needs (inverse dynamics) stays within force_fraction of what the
    # actuator can give at that velocity (sizing.capability), and the bound is tight at the worst pose.
    from loadersim.planner import force_accel_envelope
    from loadersim.sizing import capability

    cfg = loadersim.Config.default()
    v_max = np.array([0.72, 0.54])
    f = 0.75
    a_rest, a_drop = force_accel_envelope(cfg, mech, f, grid=5)
    a = a_rest - a_drop * v_max**2  # the envelope at the velocity limits
    roll_max, pitch_max = mech.workspace
    r, p = np.meshgrid(np.linspace(-roll_max, roll_max, 5), np.linspace(-pitch_max, pitch_max, 5))
    s = mech.inverse(r.ravel(), p.ravel())
    worst = np.zeros(2)
    for sign in ((1, 1), (1, -1), (-1, 1), (-1, -1)):
        acc = np.tile(a * np.array(sign), (s.shape[0], 1))
        # inertial part at the velocity limit is (almost) the same as at rest for this platform: velocities enter
        # through Coriolis terms only; take them at rest and the capability at the limit velocity
        F = mech.inverse_dynamics(s, 0 * s, acc)
        for i in range(2):
            cap = np.minimum(
                capability(cfg, i, np.ones(1), np.array([v_max[i]]))[0],
                capability(cfg, i, -np.ones(1), np.array([-v_max[i]]))[0],
            )
            worst[i] = max(worst[i], np.max(np.abs(F[:, i])) / cap)
    assert np.all(worst <= f + 1e-9)
    assert np.all(worst > 0.9 * f)  # and not far below it: the bound is the binding one


def test_a_rough_fast_drive_is_limited_by_the_planner_and_never_trips_the_supervisor():
    # Class G at 3 m/s: the loader tilts beyond the workspace box and faster than the hydraulics can follow. The
    # planner clamps and governs (counted); the closed loop stays ENGAGED with no fault and no supervisor clamp.
    ride = loadersim.ride.synthetic(12.0, terrain_class="G", speed_mps=3.0)
    cfg = loadersim.Config.default()
    p = plan(ride, 8.0, cfg)
    ev = p.reference.events
    assert ev["workspace_roll_samples"] > 0 and sum(ev["acceleration_samples"]) > 0
    ref = p.reference
    res = loadersim.Simulator(cfg).run(p.t, ref.s, ref.s_dot, ref.s_ddot)
    assert res.ok and res.faults[-1] == 0 and all(s == "ENGAGED" for s in res.state_names()[-10:])
    sup = res.events
    assert sum(sup["clamp_velocity"]) == sum(sup["clamp_acceleration"]) == sum(sup["clamp_position"]) == 0
    assert np.max(np.abs(res.s - ref.s)) < 2e-3  # m: it follows what it was given


def test_the_acceleration_envelope_is_the_capability_formula_at_every_speed(mech):
    # force_accel_envelope's closed form, a(v) = a_rest − a_drop·v², against sizing.capability evaluated directly:
    # at every speed, the force of accelerating at a(v) on the worst row of the mass matrix plus the static force
    # equals force_fraction of the smaller of pushing while extending and pulling while retracting at v.
    from loadersim.planner import force_accel_envelope
    from loadersim.sizing import capability

    cfg = loadersim.Config.default()
    f = 0.75
    a_rest, a_drop = force_accel_envelope(cfg, mech, f)
    roll_max, pitch_max = mech.workspace
    r, p = np.meshgrid(np.linspace(-roll_max, roll_max, 5), np.linspace(-pitch_max, pitch_max, 5))
    s = mech.inverse(r.ravel(), p.ravel())
    m_row = np.max(np.abs(mech.mass_matrix(s)).sum(axis=2), axis=0)
    f_static = np.max(np.abs(mech.inverse_dynamics(s, 0 * s, 0 * s)), axis=0)
    for v in (0.0, 0.2, 0.5, 0.72):
        cap = np.array(
            [
                min(
                    capability(cfg, i, np.ones(1), np.array([v]))[0],
                    capability(cfg, i, -np.ones(1), np.array([-v]))[0],
                )
                for i in range(2)
            ]
        )
        np.testing.assert_allclose((a_rest - a_drop * v**2) * m_row + f_static, f * cap, rtol=1e-9)
    # it matters: at 0.72 m/s the bound is about a third of its value at rest
    assert np.all(a_drop > 0) and np.all(a_rest > 2 * (a_rest - a_drop * 0.72**2))


# ---- the C++ planner (cpp/planner), the chain the live controller runs ---------------------------------------
def _chain(planned):
    """The C++ planner run directly on the plan's own rates: what plan() used for its reference."""
    import copy

    from loadersim.planner import _LIMIT_KEYS

    cfg = loadersim.Config.default()
    settings = copy.copy(cfg.plan)
    settings.f_gr_hz = planned.f_gr_hz or 0.0
    p = _core.Planner()
    lim = {k: list(v) for k, v in planned.reference.limits.items() if k in _LIMIT_KEYS}
    p.configure(loadersim.Mechanism.default()._model, settings, planned.rate_hz, lim)
    return p.run(np.ascontiguousarray(planned.omega_loader))


def test_the_cpp_chain_filters_and_integrates_as_scipy_and_the_paper_layer_do(planned):
    # two formulations: scipy's butter/sosfilt and integrate_inverse_velocity over whole arrays (the paper layer),
    # and the C++ planner's own Butterworth designs and RK4 steps, one sample at a time
    out = _chain(planned)
    np.testing.assert_allclose(out["omega_filtered"], planned.omega_filtered, rtol=0, atol=1e-12)
    assert np.max(np.abs(out["s_paper"] - planned.s)) <= 1e-12
    np.testing.assert_allclose(out["roll_paper_rad"], planned.roll, rtol=0, atol=1e-12)
    assert np.ptp(planned.s[:, 0]) > 0.01  # and the ride moved the platform


def test_the_reference_is_washout_clamp_inverse_and_the_governor_of_the_paper_layer(planned, mech):
    # the reference layer written out in numpy and scipy, against plan()'s reference (the C++ chain)
    from scipy import signal

    settings = planned.settings
    sos = signal.butter(1, settings.washout_hz, "highpass", fs=planned.rate_hz, output="sos")
    roll_max, pitch_max = mech.workspace
    r = np.clip(settings.roll_scale * signal.sosfilt(sos, planned.roll), -roll_max, roll_max)
    p = np.clip(settings.pitch_scale * signal.sosfilt(sos, planned.pitch), -pitch_max, pitch_max)
    s_d = mech.inverse(r, p)
    v_d = np.vstack([np.zeros((1, 2)), np.diff(s_d, axis=0) * planned.rate_hz])
    a_d = np.vstack([np.zeros((1, 2)), np.diff(v_d, axis=0) * planned.rate_hz])
    lim = planned.reference.limits
    s, v, a, acted = _core.govern_reference(
        s_d, v_d, a_d, lim["s_min_m"], lim["s_max_m"], lim["v_max_mps"], lim["a_max_mps2"], planned.dt_s,
        lim["a_rest_mps2"], lim["a_drop_mps2_per_mps2"],
    )  # fmt: skip
    ref = planned.reference
    assert np.max(np.abs(ref.s_requested - s_d)) <= 1e-12
    assert np.max(np.abs(ref.s - s)) <= 1e-12
    assert np.max(np.abs(ref.s_dot - v)) <= 1e-9  # a difference of lengths 1e-12 apart, over dt
    assert np.max(np.abs(ref.s_ddot - a)) <= 1e-5  # ... and over dt again
    np.testing.assert_array_equal(ref.acted, acted)


def test_the_planners_limits_are_the_envelope_formula_written_out(mech):
    # planner_limits (C++) against the formula in numpy on the Python faces of the same objects
    from loadersim.planner import governor_limits
    from loadersim.simulator import Simulator
    from loadersim.sizing import servo_model

    cfg = loadersim.Config.default()
    lim = governor_limits(cfg)
    model, sup = servo_model(cfg), Simulator(cfg)._core.supervisor_params
    roll_max, pitch_max = mech.workspace
    r, p = np.meshgrid(np.linspace(-roll_max, roll_max, 5), np.linspace(-pitch_max, pitch_max, 5))
    s = mech.inverse(r.ravel(), p.ravel())
    f_static = np.max(np.abs(mech.inverse_dynamics(s, 0 * s, 0 * s)), axis=0)
    M = np.abs(mech.mass_matrix(s))
    ff = cfg.plan.force_fraction
    for i in range(2):
        ax = model.axis(i)
        f0 = min(ax.stall_push_n, ax.stall_pull_n)
        c = ax.stall_push_n - float(model.force_capability_n(i, np.ones(1), np.ones(1))[0])
        m_row = float(np.max(M[:, i, 0] + M[:, i, 1]))
        assert lim["a_rest_mps2"][i] == pytest.approx((ff * f0 - f_static[i]) / m_row, rel=1e-12)
        assert lim["a_drop_mps2_per_mps2"][i] == pytest.approx(ff * c / m_row, rel=1e-12)
        ws = mech.workspace_lengths()
        assert lim["s_min_m"][i] == max(ws[i, 0], sup.soft_min_m[i])
        assert lim["v_max_mps"][i] == pytest.approx(cfg.plan.velocity_fraction * sup.velocity_limit_mps[i], rel=1e-15)
