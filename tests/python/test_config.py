"""TOML configuration of the mechanism: the shipped file equals the embedded defaults; partial files keep
defaults; every bad input is refused naming file, line and field."""

import re
from pathlib import Path

import numpy as np
import pytest

import loadersim
from loadersim.config import ConfigFileError


def _params_equal(a, b):
    for name in (
        "A1",
        "B1",
        "A2",
        "A3",
        "B2",
        "B3",
        "C4",
        "A4",
        "platform_com_m",
        "platform_inertia_kgm2",
        "end_stop_min_m",
        "end_stop_max_m",
    ):
        np.testing.assert_allclose(getattr(a, name), getattr(b, name), rtol=0, atol=1e-15, err_msg=name)
    for name in ("platform_mass_kg", "gravity_mps2", "workspace_roll_max_rad", "workspace_pitch_max_rad"):
        assert getattr(a, name) == pytest.approx(getattr(b, name), abs=1e-15), name


def test_shipped_default_file_equals_embedded_defaults(root):
    from_file = loadersim.Mechanism.from_toml(root / "configs" / "default.toml")
    _params_equal(from_file.params, loadersim.Mechanism.default().params)


def _write(tmp_path: Path, text: str) -> Path:
    p = tmp_path / "cfg.toml"
    p.write_text(text)
    return p


def test_partial_file_keeps_defaults_and_changes_what_it_says(tmp_path):
    p = _write(tmp_path, "[mechanism.platform]\nmass_kg = 360.0\ninertia_kgm2 = [54.0, 48.0, 42.0]\n")
    m = loadersim.Mechanism.from_toml(p)
    assert m.mass == 360.0
    np.testing.assert_array_equal(m.inertia, np.diag([54.0, 48.0, 42.0]))
    np.testing.assert_allclose(m.neutral_lengths(), [0.5, 0.5])
    # heavier cab, same geometry → mass matrix scales (mass and inertia scaled together by 1.2)
    s = loadersim.Mechanism.default().inverse(0.08, -0.06)
    M0 = loadersim.Mechanism.default().mass_matrix(s)
    np.testing.assert_allclose(m.mass_matrix(s), 1.2 * M0, rtol=1e-12, atol=1e-9)


def test_optional_moving_parts_are_read(tmp_path):
    p = _write(
        tmp_path,
        "[mechanism.rocker2]\nmass_kg = 18.0\ncom_m = [0.0, 0.29, 0.225]\ninertia_kgm2 = [0.45, 0.40, 0.08]\n"
        "[mechanism.piston1]\nmass_kg = 4.0\ncom_offset_m = 0.2\ntransverse_inertia_kgm2 = 0.03\n",
    )
    m = loadersim.Mechanism.from_toml(p)
    assert m.params.rocker2.mass_kg == 18.0
    assert m.params.piston1.com_offset_m == 0.2
    M0 = loadersim.Mechanism.default().mass_matrix([0.5, 0.5])
    assert (np.diag(m.mass_matrix([0.5, 0.5])) > np.diag(M0)).all()


BAD = [
    # (description, file text, expected line, expected field, message fragment)
    (
        "not planar",
        "[mechanism.points]\nA1 = [-0.45, 0.0, -0.50]\nB1 = [-0.45, 0.0, 0.0]\nA2 = [0.0, 0.18, 0.45]\n"
        "A3 = [0.0, -0.18, 0.45]\nB2 = [0.0, 0.40, 0.0]\nB3 = [0.0, -0.40, 0.0]\n"
        "C4 = [0.03, 0.0921579736, 0.6296768722]\nA4 = [0.0, 0.5921579736, 0.6296768722]\n",
        8,
        "mechanism.points.C4",
        "four-bar plane",
    ),
    (
        "C4 on the rocker axis",
        "[mechanism.points]\nA1 = [-0.45, 0.0, -0.50]\nB1 = [-0.45, 0.0, 0.0]\n"
        "A2 = [0.0, 0.18, 0.45]\nA3 = [0.0, -0.18, 0.45]\nB2 = [0.0, 0.40, 0.0]\nB3 = [0.0, -0.40, 0.0]\n"
        "C4 = [0.0, 0.18, 0.45]\nA4 = [0.0, 0.68, 0.45]\n",
        8,
        "mechanism.points.C4",
        "lever rigid with rocker 2",
    ),
    ("missing point", "[mechanism.points]\nA1 = [-0.45, 0.0, -0.50]\n", 1, "mechanism.points.B1", "missing"),
    ("negative mass", "[mechanism.platform]\nmass_kg = -1.0\n", 2, "mechanism.platform.mass_kg", "must be > 0 kg, got"),
    (
        "non-SPD inertia",
        "[mechanism.platform]\ninertia_kgm2 = [[45, 0, 0], [0, 40, 0], [0, 0, -35]]\n",
        2,
        "mechanism.platform.inertia_kgm2",
        "positive definite",
    ),
    (
        "asymmetric inertia",
        "[mechanism.platform]\ninertia_kgm2 = [[45, 1, 0], [0, 40, 0], [0, 0, 35]]\n",
        2,
        "mechanism.platform.inertia_kgm2",
        "not symmetric",
    ),
    (
        "text for a number",
        '[mechanism.platform]\nmass_kg = "heavy"\n',
        2,
        "mechanism.platform.mass_kg",
        "expected a number",
    ),
    ("short vector", "[mechanism.platform]\ncom_m = [0.0, 0.45]\n", 2, "mechanism.platform.com_m", "list of 3 numbers"),
    ("unknown key", "[mechanism.platform]\nmas_kg = 300.0\n", 2, "mechanism.platform.mas_kg", "unknown key"),
    ("unknown table", "[mechanism.rocker4]\nmass_kg = 1.0\n", None, "mechanism.rocker4", "unknown key"),
    (
        "end stops too short",
        "[mechanism.actuators]\ns1_end_stops_m = [0.47, 0.62]\n",
        2,
        "mechanism.actuators.s1_end_stops_m",
        "does not enclose the workspace",
    ),
    (
        "stroke into a singular border",
        "[mechanism.actuators]\ns1_end_stops_m = [0.36, 0.62]\n",
        1,
        "mechanism.actuators",
        "singular border .*combination of the s1 and s4 end stops",
    ),
    (
        "workspace too large",
        "[mechanism.workspace]\nroll_max_deg = 60.0\n",
        2,
        "mechanism.workspace.roll_max_deg",
        "not reachable",
    ),
    ("dotted key", "[mechanism]\nplatform.mass_kg = -1.0\n", 2, "mechanism.platform.mass_kg", "must be > 0 kg, got"),
    (
        "inline table",
        "[mechanism]\nplatform = { mass_kg = 0.0 }\n",
        2,
        "mechanism.platform.mass_kg",
        "must be > 0 kg, got",
    ),
    ("quoted key", '[mechanism.platform]\n"mass_kg" = 0.0\n', 2, "mechanism.platform.mass_kg", "must be > 0 kg, got"),
    (
        "rocker mass without centre",
        "[mechanism.rocker2]\nmass_kg = 50.0\n",
        1,
        "mechanism.rocker2.com_m",
        "required when mass_kg",
    ),
    (
        "inertia without mass",
        "[mechanism.rocker2]\ninertia_kgm2 = [5.0, 5.0, 5.0]\n",
        2,
        "mechanism.rocker2.inertia_kgm2",
        "zero mass",
    ),
    (
        "centre of mass in mm",
        "[mechanism.platform]\ncom_m = [0.0, 0.0, 450.0]\n",
        2,
        "mechanism.platform.com_m",
        "implausible",
    ),
    (
        "inconsistent lengths",
        "[mechanism.points]\nA1 = [-0.45, 0.0, -0.50]\nB1 = [-0.45, 0.0, 0.0]\n"
        "A2 = [0.0, 0.18, 0.45]\nA3 = [0.0, -0.18, 0.45]\nB2 = [0.0, 0.40, 0.0]\nB3 = [0.0, -0.40, 0.0]\n"
        "C4 = [0.0, 0.0921579736, 0.6296768722]\nA4 = [0.0, 0.2921579736, 0.6296768722]\n",
        None,
        "mechanism.actuators.s4_end_stops_m",
        r"does not enclose the workspace, which needs \[0.16",
    ),
    ("no mechanism table", "[hydraulics]\nx = 1\n", None, None, "no \\[mechanism\\] table"),
    ("not TOML", "[mechanism\nmass = 1\n", None, None, "not valid TOML"),
]


@pytest.mark.parametrize(("what", "text", "line", "field", "fragment"), BAD, ids=[b[0] for b in BAD])
def test_bad_files_are_refused_naming_file_line_and_field(tmp_path, what, text, line, field, fragment):
    p = _write(tmp_path, text)
    with pytest.raises(ValueError, match=fragment) as info:
        loadersim.Mechanism.from_toml(p)
    msg = str(info.value)
    assert msg.startswith(str(p)), msg
    if line is not None:
        assert re.match(rf"{re.escape(str(p))}:{line}\b", msg), msg
    if field is not None:
        assert field in msg, msg


def test_missing_file_is_reported(tmp_path):
    with pytest.raises(ConfigFileError, match="cannot read"):
        loadersim.Mechanism.from_toml(tmp_path / "nope.toml")
