"""Reading loadersim TOML files.

Python parses the file (tomllib) and the C++ configuration reader (cpp/config, bound as ``_core.read_config``)
checks and applies it: one table declares every key with its type, unit, default and range
(docs/configuration.md is generated from it), and the controller binary reads with the same table. The form
(known keys, numbers, vector lengths, ranges) is checked there; the C++ ``configure()`` calls check the
*meaning* (planarity, lengths, masses, inertias, the three sets). Errors name the file, the line where the
field is written, and the field in dotted form, e.g.::

    configs/my.toml:14: mechanism.platform.inertia_kgm2: is not positive definite (...)

Keys that are absent keep their default. One exception: a ``[mechanism.points]`` table, if present, must give
all eight points, because a geometry half-default is almost never what was meant.
"""

from __future__ import annotations

import re
import tomllib
from collections.abc import Callable
from os import PathLike
from pathlib import Path

from . import _core

__all__ = ["ConfigFileError", "mechanism_params_from_dict", "mechanism_params_from_toml", "mechanism_params_to_dict"]

ConfigFileError = _core.ConfigFileError
"""A loadersim configuration that cannot be used (a ValueError); the message names file, line and field."""


def mechanism_params_from_dict(mech: dict) -> _core.MechanismParams:
    """Build MechanismParams from the parsed ``[mechanism]`` table; form errors raise ConfigFileError."""
    p = _core.ConfigParams()
    _core.read_config({"mechanism": mech}, p)
    return p.mechanism


def mechanism_params_to_dict(p: _core.MechanismParams) -> dict:
    """The ``[mechanism]`` table for MechanismParams, every key written (inverse of mechanism_params_from_dict)."""
    c = _core.ConfigParams()
    c.mechanism = p
    return _core.write_config(c)["mechanism"]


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
            parts = key.split(".")
            for i in range(1, len(parts) + 1):  # a dotted key writes its tables on this line too
                lines.setdefault(".".join(parts[:i]), n)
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


# as the binary's limit (cpp/cli/config_file.hpp, kMaxConfigBytes): a real configuration is a few kB
MAX_CONFIG_BYTES = 1 << 20


def read_toml(path: str | PathLike) -> tuple[dict, Callable[[str], str]]:
    """Parse a TOML file; returns the document and a function naming the file and line of a field."""
    path = Path(path)
    try:
        with open(path, "rb") as f:  # no more than the limit is read
            raw = f.read(MAX_CONFIG_BYTES + 1)
    except OSError as e:
        raise ConfigFileError(f"{path}: cannot read: {e.strerror}") from None
    if len(raw) > MAX_CONFIG_BYTES:
        raise ConfigFileError(f"{path}: more than {MAX_CONFIG_BYTES} bytes; a configuration is a few kB")
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as e:
        line = raw.count(b"\n", 0, e.start) + 1
        raise ConfigFileError(f"{path}:{line}: not UTF-8 text (byte {e.start}: {raw[e.start]:#04x})") from None
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise ConfigFileError(f"{path}: not valid TOML: {e}") from None
    except RecursionError:  # tomllib parses nested arrays and inline tables recursively
        raise ConfigFileError(f"{path}: not valid TOML: arrays or tables nested too deeply") from None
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
