"""Commissioning (loadersim.harness.identify; docs/controller.md): the excitation stays inside the planner's
limits and says which it would break; the identification recovers the plant's payload, bulk modulus, valve gain
and friction from one 20 s log with the sensor noise on, within 3 %, 10 %, 5 % and 30 %, at three Monte-Carlo
draws and at a fixed truth; the binary's CSV log read back identifies like the in-memory one; the log now carries
the measured pressures."""

import numpy as np
import pytest

import loadersim
from loadersim.harness.identify import excitation, identify, read_log
from loadersim.harness.montecarlo import draw_truth

TOLERANCE = {"payload": 0.03, "bulk_modulus": 0.10, "valve_gain": 0.05, "friction": 0.30}
TRUTHS = [{k: draw_truth(s, 0)[k] for k in TOLERANCE} for s in (11, 12, 13)] + [
    {"payload": 1.15, "bulk_modulus": 0.8, "valve_gain": 0.93, "friction": 1.5}
]


@pytest.fixture(scope="module")
def cfg():
    return loadersim.Config.default()


@pytest.fixture(scope="module")
def exc(cfg):
    return excitation(cfg, 20.0)


def _log(cfg, exc, truth, seed):
    c = cfg.with_truth(**truth)
    c.simulation.seed = seed
    res = loadersim.Simulator(c).run(exc.t, exc.s, exc.s_dot, exc.s_ddot)
    assert res.ok and res.events["faults"] == 0
    return res


def test_the_excitation_is_safe_and_broadband(cfg, exc):
    from loadersim.planner import governor_limits

    lim = governor_limits(cfg)
    assert np.all(exc.s.min(axis=0) >= lim["s_min_m"]) and np.all(exc.s.max(axis=0) <= lim["s_max_m"])
    assert np.all(exc.peak_velocity_mps <= lim["v_max_mps"]) and np.all(exc.peak_accel_mps2 <= lim["a_max_mps2"])
    assert np.allclose(exc.s[0], exc.centre_m) and np.allclose(exc.s[-1], exc.centre_m)  # starts and ends at rest
    assert exc.frequencies_hz.min() >= 0.3 and exc.frequencies_hz.max() <= 15.0
    assert np.max(np.abs(exc.s - exc.centre_m)) == pytest.approx(0.004, rel=1e-6)
    with pytest.raises(ValueError, match="peak acceleration"):
        excitation(cfg, 20.0, amplitude_m=0.02, band_hz=(0.3, 40.0))
    with pytest.raises(ValueError, match="band_hz"):
        excitation(cfg, 20.0, band_hz=(5.0, 1.0))


def test_the_log_carries_what_the_transducers_read(cfg, exc):
    c = cfg.copy()
    c.sensors.pressure_offset_pa = [1e5, -2e5, 0.0, 3e5]
    res = loadersim.Simulator(c).run(exc.t[:4000], exc.s[:4000])
    # sample k is read at its start, before the plant's step: the true pressure then is row k − 1's
    d = res.pressure_measured[1:] - res.pressure[:-1]
    assert d.mean(axis=0) == pytest.approx([1e5, -2e5, 0.0, 3e5], abs=0.01e5)
    assert d.std(axis=0) == pytest.approx([c.sensors.pressure_noise_pa] * 4, rel=0.1)
    sp = cfg.hydraulics.supply.supply_pressure_pa
    assert res.supply_pressure_measured.mean() == pytest.approx(sp, abs=0.01e5)


@pytest.fixture(scope="module")
def identified(cfg, exc):
    """The acceptance truths identified, each from its own 20 s log (noise seed 1000 + k)."""
    return [identify(_log(cfg, exc, truth, seed=1000 + k), cfg) for k, truth in enumerate(TRUTHS)]


def test_the_intervals_hold_the_truth_and_are_informative(identified):
    # 95 % intervals: over the 16 (truth, parameter) pairs about one miss is expected; scripts/identify_coverage.py
    # measures the coverage over more draws (docs/controller.md)
    held = [
        found.ci[p][0] <= truth[p] <= found.ci[p][1]
        for found, truth in zip(identified, TRUTHS, strict=True)
        for p in TOLERANCE
    ]
    assert sum(held) >= 14, held
    for found, truth in zip(identified, TRUTHS, strict=True):
        for p, tol in TOLERANCE.items():
            lo, hi = found.ci[p]
            assert (hi - lo) / 2 < tol / 3 * truth[p], p  # far narrower than the acceptance limit


@pytest.mark.parametrize("k", range(len(TRUTHS)), ids=["draw 11", "draw 12", "draw 13", "fixed"])
def test_identification_recovers_the_plant(cfg, identified, k):
    truth = TRUTHS[k]
    found = identified[k]
    for name, tol in TOLERANCE.items():
        assert getattr(found, name) == pytest.approx(truth[name], rel=tol), name
    # the identified configuration describes that plant, with [truth] nominal
    assert found.config.truth_dict() == {k2: 1.0 for k2 in found.config.truth_dict()}
    scaled = cfg.with_truth(**found.factors())
    assert found.config.mechanism.platform_mass_kg == pytest.approx(
        loadersim._core.apply_truth(scaled.truth, cfg.mechanism, cfg.hydraulics)[0].platform_mass_kg
    )
    # measured and fitted responses agree where the excitation is coherent
    band = (found.frequency_hz > 0.5) & (found.frequency_hz < 10.0) & np.all(found.coherence > 0.95, axis=1)
    assert np.count_nonzero(band) > 10
    err_db = 20 * np.log10(np.abs(found.fitted_response[band] / found.measured_response[band]))
    assert np.max(np.abs(err_db)) < 0.5


def test_a_csv_log_read_back_identifies_as_the_result_does(cfg, exc, tmp_path):
    truth = TRUTHS[3]
    res = _log(cfg, exc, truth, seed=77)
    cols = {
        "t_s": res.t,
        "s1_ref_m": res.s_ref[:, 0],
        "s4_ref_m": res.s_ref[:, 1],
        "s1_measured_m": res.s_measured[:, 0],
        "s4_measured_m": res.s_measured[:, 1],
        "valve1": res.valve[:, 0],
        "valve4": res.valve[:, 1],
        "p1_cap_measured_pa": res.pressure_measured[:, 0],
        "p1_rod_measured_pa": res.pressure_measured[:, 1],
        "p4_cap_measured_pa": res.pressure_measured[:, 2],
        "p4_rod_measured_pa": res.pressure_measured[:, 3],
    }
    path = tmp_path / "log.csv"
    np.savetxt(
        path, np.column_stack(list(cols.values())), delimiter=",", header=",".join(cols), comments="", fmt="%.12g"
    )
    log = read_log(path)
    assert np.allclose(log["pressure_measured"], res.pressure_measured, rtol=1e-10)
    # identify's misfit from the file equals the one from memory (the log holds the same data, to its 12 digits)
    from loadersim.harness import identify as ident

    idx = np.arange(1000, res.t.size, 4)
    sim = ident._simulate(cfg, truth, log)
    r_file = ident._residual(sim, log, idx)
    r_mem = ident._residual(sim, ident._log_of(res), idx)
    assert np.linalg.norm(r_file - r_mem) < 1e-6 * np.linalg.norm(r_mem)
    bad = tmp_path / "bad.csv"
    bad.write_text("t_s,s1_ref_m\n0,0.5\n")
    with pytest.raises(ValueError, match=r"bad.csv:1: the log has no column\(s\) s4_ref_m"):
        read_log(bad)
