"""The README's first command: `loadersim demo` prints the workspace table and writes its files."""

import csv
import json
import subprocess
import sys

import pytest

from loadersim.cli import main


def test_demo_writes_table_and_drawing(tmp_path, capsys):
    assert main(["demo", "--out", str(tmp_path)]) == 0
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
