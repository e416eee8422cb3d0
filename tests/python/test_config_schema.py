"""One configuration table (cpp/config): the Python reader and the controller binary read with it, the docs are
generated from it, and the shipped default file writes every key of it."""

from __future__ import annotations

import re
import subprocess
import sys
import tomllib

import numpy as np
import pytest

import loadersim
from loadersim import _core
from loadersim.config import ConfigFileError


def _flat(d: dict, prefix: str = "") -> set[str]:
    keys = set()
    for k, v in d.items():
        key = f"{prefix}{k}"
        keys |= _flat(v, key + ".") if isinstance(v, dict) else {key}
    return keys


def test_the_configuration_docs_are_generated_from_the_table(root):
    r = subprocess.run(
        [sys.executable, str(root / "scripts" / "gen_config_docs.py"), "--check"], capture_output=True, text=True
    )
    assert r.returncode == 0, r.stderr  # stale docs/configuration.md: run scripts/gen_config_docs.py
    text = (root / "docs" / "configuration.md").read_text()
    for f in _core.config_fields():
        assert f"| `{f.name}` |" in text, f.key


def test_the_shipped_file_writes_every_key_of_the_table(root):
    shipped = _flat(tomllib.loads((root / "configs" / "default.toml").read_text()))
    written = _flat(loadersim.Config.default().to_dict())
    table = {f.key for f in _core.config_fields()}
    assert shipped == written
    # every key, except those of the optional bodies, which are written only when they have mass
    assert table - written == {f.key for f in _core.config_fields() if f.written_if}
    assert written <= table


BAD = [
    "[controller]\nrate_hz = 300.0\n",
    '[sensors]\npressure_noise_pa = "high"\n',
    "[supervisor]\nstuck_samples = 1000000000\n",
    "[supervisor]\noverrun_budget_s = 1.0\n",
    "[supervisor]\nvelocity_limit_mps = [0.8, inf]\n",
    "[supervisor]\nstuck_samples = 2.5\n",
    "[truth]\ndisplacement_offset_m = [0.1, 0.0]\n",
    "[mechanism.points]\nA1 = [-0.45, 0.0, -0.50]\n",
    "[mechanism.rocker3]\nmass_kg = 8.0\n",
    "[mechanism.platform]\ninertia_kgm2 = [[1, 0], [0, 1], [0, 0]]\n",
    '[simulation]\nintegrator = "euler"\n',
    "[plan]\ndrift_hz = 1.0\n",
    "[plan]\nfilter_order = 9\n",
    "[hydraulics.actuator4]\npump = 1\n",
    "[controller.actuator1]\nkp = true\n",
    "[cab]\nx = 1\n",
    '[mechanism]\n"platform.mass_kg" = -5\n',  # one quoted key, not a path
    "[mechanism.points]\n",  # a points table gives all eight or is absent
    "[controller]\nrate_hz = 1999-01-01\n",
    "\n[mechanism]\npoints.A1 = [1, 2, 3]\n",  # a dotted key: the table is located on its line
]


@pytest.mark.parametrize("text", BAD)
def test_the_binary_and_python_refuse_a_bad_file_with_the_same_field_and_message(exe, tmp_path, text):
    cfg = tmp_path / "c.toml"
    cfg.write_text(text)
    r = subprocess.run([str(exe), "--config", str(cfg), "--print-config"], capture_output=True, text=True)
    assert r.returncode == 2
    m = re.fullmatch(rf"{re.escape(str(cfg))}:(\d+):\d+: (.*)\n", r.stderr)
    assert m, r.stderr
    with pytest.raises(ConfigFileError) as info:
        loadersim.Config.from_toml(cfg)
    py = str(info.value)
    # the same "field: message"; Python names the line, the binary the line and column
    assert py == f"{cfg}:{m.group(1)}: {m.group(2)}"


def test_the_python_reader_refuses_what_a_dict_can_hold_and_a_file_cannot():
    with pytest.raises(
        ConfigFileError, match=r"^supervisor.stuck_samples: expected an integer, got an integer beyond 64"
    ):
        loadersim.Config.from_dict({"supervisor": {"stuck_samples": 10**30}})
    deep: list = [1.0]
    for _ in range(40):
        deep = [deep]
    with pytest.raises(ConfigFileError, match=r"^sensors.pressure_offset_pa(\[0\])+: nested deeper than 16 levels"):
        loadersim.Config.from_dict({"sensors": {"pressure_offset_pa": deep}})
    with pytest.raises(ConfigFileError, match=r"^controller: keys must be strings, got 1"):
        loadersim.Config.from_dict({"controller": {1: 2.0}})
    with pytest.raises(ConfigFileError, match=r"^controller.rate_hz: expected a number, got None"):
        loadersim.Config.from_dict({"controller": {"rate_hz": None}})
    with pytest.raises(ConfigFileError, match=r"^sensors.pressure_noise_pa: must be finite, got nan"):
        loadersim.Config.from_dict({"sensors": {"pressure_noise_pa": float("nan")}})


def test_numpy_values_are_read_as_numbers():
    cfg = loadersim.Config.from_dict(
        {"truth": {"displacement_offset_m": np.array([1e-4, -2e-4])}, "supervisor": {"stuck_samples": np.int64(300)}}
    )
    assert list(cfg.truth.displacement_offset_m) == [1e-4, -2e-4]
    assert cfg.supervisor.stuck_samples == 300


def test_parameters_set_from_code_are_checked_by_the_same_table():
    assert loadersim.PlanSettings(f_gr_hz=6.0, filter_order=4).filter_order == 4
    with pytest.raises(ConfigFileError, match=r"^plan.fgr: unknown key"):
        loadersim.PlanSettings(fgr=6.0)
    with pytest.raises(ConfigFileError, match=r"^plan.filter_order: must be in \[1, 8\], got 9"):
        loadersim.PlanSettings(filter_order=9)
    plan = loadersim.PlanSettings()
    plan.velocity_fraction = 1.5
    with pytest.raises(ConfigFileError, match=r"^plan.velocity_fraction: must be in \(0, 1\], got 1.5$"):
        plan.validate()
    sim = _core.SimulationParams()
    with pytest.raises(ValueError, match=r"^simulation.integrator: must be 'rk3_exact_spool' or 'rk4', got \"euler\"$"):
        sim.integrator = "euler"
    sim.integrator = "rk4"
    assert sim.integrator == "rk4"
    cfg = loadersim.Config.default()
    cfg.supervisor.stuck_samples = 10**6  # what issue 17 found: configure now refuses it too
    with pytest.raises(ValueError, match=r"supervisor.stuck_samples: must be in \[2, 20000\]"):
        loadersim.Simulator(cfg)


def test_the_table_describes_each_key():
    fields = {f.key: f for f in _core.config_fields()}
    f = fields["hydraulics.actuator1.valve.rated_flow_m3ps"]
    assert (f.type, f.unit, f.range, f.default) == ("real", "m3/s", "> 0", 0.001)
    f = fields["mechanism.workspace.roll_max_deg"]
    assert f.unit == "deg" and f.default == pytest.approx(6.3)
    f = fields["simulation.integrator"]
    assert f.choices == ["rk3_exact_spool", "rk4"] and f.default == "rk3_exact_spool"
    assert all(f.doc for f in fields.values())
