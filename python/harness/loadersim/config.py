"""Reading loadersim TOML files.

The file's ``[mechanism]`` table maps onto the C++ ``MechanismParams``; this module checks the *form* of
what is written (known keys, numbers, vector lengths) and the C++ ``Mechanism::configure`` checks the
*meaning* (planarity, lengths, masses, inertias, the three sets). Errors name the file, the line where the
field is written, and the field in dotted form, e.g.::

    configs/my.toml:14: mechanism.platform.inertia_kgm2: is not positive definite (...)

Keys that are absent keep their default (docs/kinematics.md lists them). One exception: a
``[mechanism.points]`` table, if present, must give all eight points, because a geometry half-default is
almost never what was meant.
"""

from __future__ import annotations

import math
import re
import tomllib
from collections.abc import Callable
from os import PathLike
from pathlib import Path

from . import _core

__all__ = ["ConfigFileError", "mechanism_params_from_dict", "mechanism_params_from_toml", "mechanism_params_to_dict"]

_POINTS = ("A1", "B1", "A2", "A3", "B2", "B3", "C4", "A4")
_ROCKERS = ("rocker2", "rocker3")
_ROD_BODIES = ("cylinder1", "piston1", "cylinder4", "piston4")


class ConfigFileError(ValueError):
    """A loadersim TOML file that cannot be used; the message names file, line and field."""


def _number(value, field: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ConfigFileError(f"{field}: expected a number, got {value!r}")
    x = float(value)
    if not math.isfinite(x):
        raise ConfigFileError(f"{field}: must be finite, got {value!r}")
    return x


def _vector(value, n: int, field: str) -> list[float]:
    if not isinstance(value, list) or len(value) != n:
        raise ConfigFileError(f"{field}: expected a list of {n} numbers, got {value!r}")
    return [_number(v, f"{field}[{i}]") for i, v in enumerate(value)]


def _inertia(value, field: str) -> list[list[float]]:
    """3x3 nested list, or [Ixx, Iyy, Izz] for principal axes along the frame's."""
    if isinstance(value, list) and len(value) == 3 and all(not isinstance(v, list) for v in value):
        d = _vector(value, 3, field)
        return [[d[0], 0.0, 0.0], [0.0, d[1], 0.0], [0.0, 0.0, d[2]]]
    if not isinstance(value, list) or len(value) != 3:
        raise ConfigFileError(f"{field}: expected a 3x3 matrix or [Ixx, Iyy, Izz], got {value!r}")
    return [_vector(row, 3, f"{field}[{i}]") for i, row in enumerate(value)]


def _table(parent: dict, key: str, field: str, allowed: tuple[str, ...]) -> dict:
    t = parent.get(key, {})
    if not isinstance(t, dict):
        raise ConfigFileError(f"{field}: expected a table, got {t!r}")
    unknown = sorted(set(t) - set(allowed))
    if unknown:
        raise ConfigFileError(f"{field}.{unknown[0]}: unknown key (known: {', '.join(allowed)})")
    return t


def mechanism_params_from_dict(mech: dict, prefix: str = "mechanism") -> _core.MechanismParams:
    """Build MechanismParams from the parsed ``[mechanism]`` table; form errors raise ConfigFileError."""
    p = _core.MechanismParams.defaults()
    sections = ("gravity_mps2", "points", "platform", "workspace", "actuators", *_ROCKERS, *_ROD_BODIES)
    top = _table({"m": mech}, "m", prefix, sections)
    if "gravity_mps2" in top:
        p.gravity_mps2 = _number(top["gravity_mps2"], f"{prefix}.gravity_mps2")

    if "points" in top:
        pts = _table(top, "points", f"{prefix}.points", _POINTS)
        missing = [k for k in _POINTS if k not in pts]
        if missing:
            raise ConfigFileError(
                f"{prefix}.points.{missing[0]}: missing; a [mechanism.points] table must give all of "
                f"{', '.join(_POINTS)}"
            )
        for k in _POINTS:
            setattr(p, k, _vector(pts[k], 3, f"{prefix}.points.{k}"))

    plat = _table(top, "platform", f"{prefix}.platform", ("mass_kg", "com_m", "inertia_kgm2"))
    if "mass_kg" in plat:
        p.platform_mass_kg = _number(plat["mass_kg"], f"{prefix}.platform.mass_kg")
    if "com_m" in plat:
        p.platform_com_m = _vector(plat["com_m"], 3, f"{prefix}.platform.com_m")
    if "inertia_kgm2" in plat:
        p.platform_inertia_kgm2 = _inertia(plat["inertia_kgm2"], f"{prefix}.platform.inertia_kgm2")

    for name in _ROCKERS:
        t = _table(top, name, f"{prefix}.{name}", ("mass_kg", "com_m", "inertia_kgm2"))
        if t.get("mass_kg", 0) and "com_m" not in t:
            raise ConfigFileError(f"{prefix}.{name}.com_m: required when mass_kg is given (no default fits a rocker)")
        body = getattr(p, name)
        if "mass_kg" in t:
            body.mass_kg = _number(t["mass_kg"], f"{prefix}.{name}.mass_kg")
        if "com_m" in t:
            body.com_m = _vector(t["com_m"], 3, f"{prefix}.{name}.com_m")
        if "inertia_kgm2" in t:
            body.inertia_kgm2 = _inertia(t["inertia_kgm2"], f"{prefix}.{name}.inertia_kgm2")
        setattr(p, name, body)

    for name in _ROD_BODIES:
        keys = ("mass_kg", "com_offset_m", "transverse_inertia_kgm2")
        t = _table(top, name, f"{prefix}.{name}", keys)
        if t.get("mass_kg", 0) and "com_offset_m" not in t:
            raise ConfigFileError(f"{prefix}.{name}.com_offset_m: required when mass_kg is given")
        body = getattr(p, name)
        for k in keys:
            if k in t:
                setattr(body, k, _number(t[k], f"{prefix}.{name}.{k}"))
        setattr(p, name, body)

    ws = _table(top, "workspace", f"{prefix}.workspace", ("roll_max_deg", "pitch_max_deg"))
    if "roll_max_deg" in ws:
        p.workspace_roll_max_rad = math.radians(_number(ws["roll_max_deg"], f"{prefix}.workspace.roll_max_deg"))
    if "pitch_max_deg" in ws:
        p.workspace_pitch_max_rad = math.radians(_number(ws["pitch_max_deg"], f"{prefix}.workspace.pitch_max_deg"))

    act = _table(top, "actuators", f"{prefix}.actuators", ("s1_end_stops_m", "s4_end_stops_m"))
    lo, hi = list(p.end_stop_min_m), list(p.end_stop_max_m)
    for i, k in enumerate(("s1_end_stops_m", "s4_end_stops_m")):
        if k in act:
            lo[i], hi[i] = _vector(act[k], 2, f"{prefix}.actuators.{k}")
    p.end_stop_min_m, p.end_stop_max_m = lo, hi
    return p


def mechanism_params_to_dict(p: _core.MechanismParams) -> dict:
    """The ``[mechanism]`` table for MechanismParams, every key written (inverse of mechanism_params_from_dict)."""

    def vec(v):
        return [float(x) for x in v]

    def mat(m):
        return [[float(x) for x in row] for row in m]

    out = {
        "gravity_mps2": p.gravity_mps2,
        "points": {k: vec(getattr(p, k)) for k in _POINTS},
        "platform": {
            "mass_kg": p.platform_mass_kg,
            "com_m": vec(p.platform_com_m),
            "inertia_kgm2": mat(p.platform_inertia_kgm2),
        },
        "workspace": {
            "roll_max_deg": math.degrees(p.workspace_roll_max_rad),
            "pitch_max_deg": math.degrees(p.workspace_pitch_max_rad),
        },
        "actuators": {
            "s1_end_stops_m": [p.end_stop_min_m[0], p.end_stop_max_m[0]],
            "s4_end_stops_m": [p.end_stop_min_m[1], p.end_stop_max_m[1]],
        },
    }
    for name in _ROCKERS:
        b = getattr(p, name)
        if b.mass_kg > 0:
            out[name] = {"mass_kg": b.mass_kg, "com_m": vec(b.com_m), "inertia_kgm2": mat(b.inertia_kgm2)}
    for name in _ROD_BODIES:
        b = getattr(p, name)
        if b.mass_kg > 0:
            out[name] = {
                "mass_kg": b.mass_kg,
                "com_offset_m": b.com_offset_m,
                "transverse_inertia_kgm2": b.transverse_inertia_kgm2,
            }
    return out


# ---- where a field is written -------------------------------------------------------------------------
_HEADER = re.compile(r"^\s*\[\s*([^\[\]]+?)\s*\]\s*(#.*)?$")
_PART = r"""(?:[A-Za-z0-9_\-]+|"[^"]*"|'[^']*')"""  # a bare or quoted key
_KEY = re.compile(rf"^\s*({_PART}(?:\s*\.\s*{_PART})*)\s*=")
_INLINE = re.compile(r"([A-Za-z0-9_\-]+)\s*=")


def _dotted(key: str) -> str:
    return ".".join(part.strip().strip("\"'") for part in key.split("."))


def _field_lines(text: str) -> dict[str, int]:
    """Map of dotted field → 1-based line number: tables, keys (bare, quoted or dotted) and the keys of inline
    tables written on one line."""
    lines: dict[str, int] = {}
    table = ""
    for n, line in enumerate(text.splitlines(), start=1):
        if m := _HEADER.match(line):
            table = _dotted(m.group(1))
            lines.setdefault(table, n)
        elif m := _KEY.match(line):
            key = f"{table}.{_dotted(m.group(1))}" if table else _dotted(m.group(1))
            lines.setdefault(key, n)
            rest = line[m.end() :]
            if rest.lstrip().startswith("{"):
                for k in _INLINE.findall(rest):
                    lines.setdefault(f"{key}.{k}", n)
    return lines


def _written(doc: dict, parts: list[str]) -> bool:
    node = doc
    for part in parts:
        if not isinstance(node, dict) or part not in node:
            return False
        node = node[part]
    return True


def _locator(path: Path, text: str, doc: dict) -> Callable[[str], str]:
    lines = _field_lines(text)

    def locate(field: str, note_default: bool = True) -> str:
        parts = re.sub(r"\[\d+\]", "", field).split(".")
        line = next((lines[k] for k in (".".join(parts[:i]) for i in range(len(parts), 0, -1)) if k in lines), None)
        where = f"{path}:{line}" if line is not None else str(path)
        if _written(doc, parts) or not note_default:
            return where
        return f"{where} (field not written in the file: default used)"

    return locate


def read_toml(path: str | PathLike) -> tuple[dict, Callable[[str], str]]:
    """Parse a TOML file; returns the document and a function naming the file and line of a field."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as e:
        raise ConfigFileError(f"{path}: cannot read: {e.strerror}") from None
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise ConfigFileError(f"{path}: not valid TOML: {e}") from None
    return doc, _locator(path, text, doc)


def mechanism_params_from_toml(path: str | PathLike) -> tuple[_core.MechanismParams, Callable[[str], str]]:
    """Parameters from the ``[mechanism]`` table of ``path``, and the locator for later (semantic) errors."""
    doc, locate = read_toml(path)
    if "mechanism" not in doc:
        raise ConfigFileError(f"{path}: no [mechanism] table")
    try:
        return mechanism_params_from_dict(doc["mechanism"]), locate
    except ConfigFileError as e:
        field = str(e).split(":", 1)[0]
        raise ConfigFileError(f"{locate(field, note_default=False)}: {e}") from None
