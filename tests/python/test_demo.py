"""The README's first command, `loadersim demo` (the main job), and `loadersim workspace`."""

import csv
import json
import subprocess
import sys

import pytest

from loadersim.cli import main


def test_workspace_writes_table_and_drawing(tmp_path, capsys):
    assert main(["workspace", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "corner +-" in out and "workspace needs s1 in [0.4584, 0.5576] m" in out
    rows = list(csv.DictReader(open(tmp_path / "workspace.csv")))
    assert [r["name"] for r in rows][:5] == ["middle", "corner ++", "corner +-", "corner -+", "corner --"]
    corner = next(r for r in rows if r["name"] == "corner +-")
    assert float(corner["s1_m"]) == pytest.approx(0.47773, abs=5e-6)
    assert float(corner["M22_kg"]) == pytest.approx(1571.1, abs=0.05)
    doc = json.loads((tmp_path / "workspace.json").read_text())
    assert doc["end_stops_m"] == [[0.42, 0.62], [0.43, 0.57]]
    png = (tmp_path / "mechanism.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 20_000


def test_demo_reports_a_bad_config_and_exits_non_zero(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text("[mechanism.platform]\nmass_kg = 0.0\n")
    assert main(["demo", "--config", str(bad), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert f"{bad}:2: mechanism.platform.mass_kg" in err


def test_console_script_help():
    r = subprocess.run([sys.executable, "-m", "loadersim.cli", "--help"], capture_output=True, text=True)
    assert r.returncode == 0 and "demo" in r.stdout


def test_demo_runs_the_main_job_end_to_end_on_a_short_drive_and_writes_every_report_file(tmp_path, capsys):
    from loadersim.report import REPORT_FILES

    out = tmp_path / "demo"
    assert main(["demo", "--duration", "8", "--seed", "3", "--out", str(out), "--quiet"]) == 0
    table = capsys.readouterr().out
    for row in ("tracking error RMS", "peak force", "η at f_gr = 7 Hz", "feedback-alone −3 dB", "supervisor:"):
        assert row in table
    for name in REPORT_FILES:
        f = out / name
        assert f.is_file() and f.stat().st_size > 200, name
        if name.endswith(".png"):
            assert f.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", name
    doc = json.loads((out / "summary.json").read_text())
    assert doc["meta"]["seed"] == 3 and len(doc["meta"]["config_sha256_16"]) == 16
    assert doc["meta"]["version"] and doc["meta"]["f_gr_hz"] == 8.0
    assert doc["figures"]["status"] == "ok"
    page = (out / "report.html").read_text()
    for fig in (n for n in REPORT_FILES if n.endswith(".png")):
        assert f"src='{fig}'" in page
    # the time series CSV says its rate, and has one row per 20 plan samples
    with open(out / "timeseries.csv") as fh:
        assert fh.readline().startswith("# every 20th sample of the 2000 Hz plan")
        rows = list(csv.reader(fh))
    assert len(rows) - 1 == (doc["meta"]["duration_s"] + 1.0) * 100 + 1


def test_demo_runs_on_a_log(tmp_path, capsys):
    import numpy as np

    t = np.arange(0, 6.0, 0.005)
    wx = 0.3 * np.sin(2 * np.pi * 1.5 * t)
    wy = 0.2 * np.sin(2 * np.pi * 2.5 * t)
    log = tmp_path / "log.csv"
    with open(log, "w") as fh:
        fh.write("t,omega_x,omega_y,omega_z,accel_x,accel_y,accel_z\n")
        for row in zip(t, np.degrees(wx), np.degrees(wy), 0 * t, 0 * t, 0 * t, 1 + 0 * t, strict=True):
            fh.write(",".join(f"{v:.6f}" for v in row) + "\n")
    out = tmp_path / "o"
    args = ["demo", "--ride", str(log), "--units", "omega=deg/s,accel=g", "--out", str(out), "--quiet"]
    assert main([*args, "--imu-point", "0.9,0,1.0"]) == 0
    doc = json.loads((out / "summary.json").read_text())
    assert doc["meta"]["ride"].endswith("log.csv") and doc["ride"]["max_abs_omega_x_radps"] == pytest.approx(
        0.3, rel=0.01
    )
    assert main(args) == 2
    assert "--imu-point x,y,z" in capsys.readouterr().err


def test_demo_takes_the_cut_off_from_the_configuration_unless_given(tmp_path):
    cfg = tmp_path / "c.toml"
    cfg.write_text("[plan]\nf_gr_hz = 3.0\n")
    base = ["demo", "--duration", "3", "--config", str(cfg), "--quiet"]
    assert main([*base, "--out", str(tmp_path / "a")]) == 0
    assert json.loads((tmp_path / "a" / "summary.json").read_text())["meta"]["f_gr_hz"] == 3.0
    assert main([*base, "--fgr", "0", "--out", str(tmp_path / "b")]) == 0  # 0: no low-pass
    assert json.loads((tmp_path / "b" / "summary.json").read_text())["meta"]["f_gr_hz"] is None


def test_demo_selects_the_ride_preset(tmp_path):
    # --ride-preset cab (default): the cab on its mounts; body: the loader's body alone.
    base = ["demo", "--duration", "3", "--seed", "2", "--quiet"]
    assert main([*base, "--out", str(tmp_path / "cab")]) == 0
    assert main([*base, "--ride-preset", "body", "--out", str(tmp_path / "body")]) == 0
    cab = json.loads((tmp_path / "cab" / "summary.json").read_text())["ride"]
    body = json.loads((tmp_path / "body" / "summary.json").read_text())["ride"]
    assert cab["source"].startswith("synthetic(seed=2") and body["source"].startswith("synthetic(body, seed=2")
    assert cab["max_abs_omega_x_radps"] != body["max_abs_omega_x_radps"]
    with pytest.raises(SystemExit):
        main([*base, "--ride-preset", "cabin", "--out", str(tmp_path / "x")])


def test_the_commands_share_the_binarys_exit_codes(tmp_path, capsys):
    # 2 bad input (a missing input file included), 1 a run that stopped on a fault (README, "Exit codes"); 3, a
    # read or write that failed, needs a failing device (the binary's tests write to /dev/full)
    from loadersim import cli

    assert (cli.EXIT_OK, cli.EXIT_FAULT, cli.EXIT_BAD_INPUT, cli.EXIT_IO) == (0, 1, 2, 3)
    assert main(["zero", "--overtravel-mm", "9", "--out", str(tmp_path / "z")]) == 2
    assert "--overtravel-mm 9" in capsys.readouterr().err
    missing = tmp_path / "no_such_log.csv"
    assert main(["identify", str(missing), "--out", str(tmp_path / "i")]) == 2
    assert str(missing) in capsys.readouterr().err
    # a closed loop that stops on a fault: the zeroing sweep with a following-error bound it cannot keep
    bad = tmp_path / "tight.toml"
    bad.write_text("[supervisor]\nfollowing_error_m = 1e-6\n")
    assert main(["zero", "--config", str(bad), "--out", str(tmp_path / "z2")]) == 1
    assert "the zeroing sweep stopped" in capsys.readouterr().err
