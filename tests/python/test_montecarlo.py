"""The Monte-Carlo sweep (loadersim.harness.montecarlo; docs/controller.md): its draws follow the documented
distributions and depend on (seed, run) alone; a batch run in C++ gives each run's figures as the Simulator's full
log gives them; the table is the same with 1 and 2 worker processes and with two batch sizes, on a LocalCluster
over loopback; bad arguments are refused by name."""

import numpy as np
import pytest

import loadersim
from loadersim.harness.montecarlo import DISTRIBUTIONS, default_reference, draw_truth, montecarlo, run_batch
from loadersim.simulator import STATES

DURATION_S = 1.0


@pytest.fixture(scope="module")
def cfg():
    return loadersim.Config.default()


@pytest.fixture(scope="module")
def reference(cfg):
    return default_reference(cfg, DURATION_S)


def test_draws_follow_the_documented_distributions_and_depend_on_seed_and_run_alone():
    draws = [draw_truth(7, i) for i in range(4000)]
    assert draw_truth(7, 123) == draws[123]  # the same (seed, run), the same draw, whatever was drawn before
    assert draw_truth(8, 123) != draws[123]
    for key in ("payload", "bulk_modulus", "friction"):
        kind, lo, hi = DISTRIBUTIONS[key]
        x = np.array([d[key] for d in draws])
        assert kind == "uniform" and x.min() >= lo and x.max() <= hi
        # mean and standard deviation of U(lo, hi), within 4 standard errors
        se = (hi - lo) / np.sqrt(12 * x.size)
        assert abs(x.mean() - (lo + hi) / 2) < 4 * se
        assert x.std() == pytest.approx((hi - lo) / np.sqrt(12), rel=0.05)
    kind, mu, sigma = DISTRIBUTIONS["valve_gain"]
    kv = np.array([d["valve_gain"] for d in draws])
    assert kind == "normal" and abs(kv.mean() - mu) < 4 * sigma / np.sqrt(kv.size)
    assert kv.std() == pytest.approx(sigma, rel=0.05)
    offsets = np.array([d["displacement_offset_m"] for d in draws])
    assert offsets.shape == (4000, 2)
    assert offsets.std(axis=0) == pytest.approx([DISTRIBUTIONS["displacement_offset_m"][2]] * 2, rel=0.05)
    assert abs(np.corrcoef(offsets.T)[0, 1]) < 0.06  # the two transducers independent
    assert len({d["noise_seed"] for d in draws}) == len(draws)


def test_a_batch_gives_each_run_the_figures_of_its_full_log(cfg, reference):
    # Two formulations: the figures reduced inside the C++ loop of the batch, and the same figures computed from the
    # Simulator's complete log of the same run (same truth, pressure offsets and noise seed). The length offsets
    # are zero here: the batch starts each run where its transducers read the reference, Simulator.run at the
    # reference itself, which is the same start only without them (the C++ test covers the offsets).
    draws = [dict(draw_truth(3, i), displacement_offset_m=[0.0, 0.0]) for i in range(3)]
    rows = run_batch(cfg.to_dict(), reference, draws)
    dt = 1.0 / cfg.controller.rate_hz
    n = reference["s"].shape[0]
    t = np.arange(n) * dt
    for d, row in zip(draws, rows, strict=True):
        c = cfg.with_truth(**{k: d[k] for k in ("payload", "bulk_modulus", "valve_gain", "friction")})
        c.truth.displacement_offset_m = d["displacement_offset_m"]
        c.sensors.pressure_offset_pa = d["pressure_offset_pa"]
        c.simulation.seed = d["noise_seed"]
        res = loadersim.Simulator(c).run(t, reference["s"], reference["s_dot"], reference["s_ddot"])
        engaged = res.state == STATES.index("ENGAGED")
        e = res.s[engaged] - reference["s"][engaged]
        assert row["tracking_rms_mm_1"] == pytest.approx(1e3 * np.sqrt(np.mean(e[:, 0] ** 2)), rel=1e-12)
        assert row["tracking_max_mm_4"] == pytest.approx(1e3 * np.max(np.abs(e[:, 1])), rel=1e-12)
        assert row["peak_pressure_mpa"] == pytest.approx(np.max(res.pressure) / 1e6, rel=1e-12)
        assert row["mean_power_kw"] == pytest.approx(np.mean(res.supply_power) / 1e3, rel=1e-9)
        assert row["final_state"] == "ENGAGED" and row["faults"] == int(res.faults[-1]) == 0
        assert row["engaged_share"] == pytest.approx(np.count_nonzero(engaged) / n)
    # without length offsets the tracking error is the loop's own
    assert [row["servo_rms_mm_1"] for row in rows] == [row["tracking_rms_mm_1"] for row in rows]
    # with them the loop's own error hardly moves (the C++ test holds the tracking error's growth by the offset on
    # whole periods of a sine), and the true lengths sit off the reference: the tracking error grows
    d = draw_truth(3, 0)
    [shifted] = run_batch(cfg.to_dict(), reference, [d])
    for axis in "14":
        assert shifted[f"servo_rms_mm_{axis}"] == pytest.approx(rows[0][f"servo_rms_mm_{axis}"], rel=0.05)
        assert shifted[f"tracking_rms_mm_{axis}"] > shifted[f"servo_rms_mm_{axis}"]


def test_the_table_does_not_depend_on_workers_or_batch_size(cfg, reference):
    from distributed import Client, LocalCluster

    n = 7
    tables = []
    with (
        LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None, host="127.0.0.1") as lc,
        Client(lc) as client,
    ):
        assert len(client.scheduler_info()["workers"]) == 2
        for size in (2, 3):
            r = montecarlo(cfg, n, DURATION_S, seed=5, client=client, batch_size=size, reference=reference)
            tables.append(r.table())
    one = montecarlo(cfg, n, DURATION_S, seed=5, workers=1, batch_size=4, reference=reference)  # its own cluster
    tables.append(one.table())
    assert [row["run"] for row in tables[0]] == list(range(n))
    assert tables[0] == tables[1] == tables[2]
    other = montecarlo(cfg, n, DURATION_S, seed=6, workers=1, reference=reference).table()
    assert other != tables[0]
    assert all(row["error"] is None and row["status"] == "ok" for row in tables[0])
    assert len({row["tracking_rms_mm_4"] for row in tables[0]}) == n  # every run is its own plant
    pct = one.percentiles()
    assert pct["servo_rms_mm_4"][50] == pytest.approx(np.median([row["servo_rms_mm_4"] for row in tables[0]]))
    worst = one.worst("tracking_rms_mm_4", 2)
    assert worst[0]["tracking_rms_mm_4"] == max(row["tracking_rms_mm_4"] for row in tables[0])


def test_the_report_files_are_written(cfg, reference, tmp_path):
    r = montecarlo(cfg, 3, DURATION_S, seed=1, workers=1, reference=reference)
    files = r.write(tmp_path)
    assert set(files) == {"montecarlo.csv", "montecarlo.json", "montecarlo.png"}
    lines = files["montecarlo.csv"].read_text().splitlines()
    assert len(lines) == 4 and lines[0].startswith("run,payload,bulk_modulus")
    import json

    doc = json.loads(files["montecarlo.json"].read_text())
    assert doc["n"] == 3 and doc["distributions"]["valve_gain"] == ["normal", 1.0, 0.05]


@pytest.mark.parametrize(
    ("kw", "name"),
    [
        ({"n": 0}, "n"),
        ({"duration_s": -1.0}, "duration_s"),
        ({"seed": -3}, "seed"),
        ({"batch_size": 0}, "batch_size"),
    ],
)
def test_bad_arguments_are_refused_by_name(cfg, kw, name):
    args = {"n": 2, "duration_s": 1.0, **kw}
    extra = {k: v for k, v in kw.items() if k in ("seed", "batch_size")}
    with pytest.raises(ValueError, match=name):
        montecarlo(cfg, args["n"], args["duration_s"], **extra)


def test_the_command_line_runs_a_sweep(tmp_path, capsys):
    from loadersim.cli import main

    rc = main(["montecarlo", "--n", "2", "--duration", "0.5", "--workers", "1", "--out", str(tmp_path)])
    assert rc == 0
    out = capsys.readouterr().out
    assert "2 true plants × 0.5 s" in out and "servo_rms_mm_4" in out
    assert (tmp_path / "montecarlo.csv").read_text().count("\n") == 3
    assert main(["montecarlo", "--n", "0", "--out", str(tmp_path)]) == 2  # refused, named
    assert "n must be a positive integer" in capsys.readouterr().err
