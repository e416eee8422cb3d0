"""Property-based fuzzing of the Python readers and the _core entry points (hypothesis; docs/fuzzing.md): any
input is accepted, or refused with the package's own error naming the file and line or the field. A raw
csv.Error, UnicodeDecodeError, OverflowError, TypeError or RecursionError is a failure. The C++ readers have
libFuzzer targets (fuzz/), run by scripts/fuzz_campaign.py."""

from __future__ import annotations

import csv
import string

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import loadersim
from loadersim import _core
from loadersim.config import ConfigFileError
from loadersim.ride import RideFileError

FAST = settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
HEADER = "t,omega_x,omega_y,omega_z,accel_x,accel_y,accel_z"

# pieces a log line is made of, recombined at random: numbers good and bad, separators, quotes, control bytes
PIECES = st.sampled_from(
    ["0", "0.01", "-1.5e3", "nan", "inf", "1e400", "0x1p3", "+2", "", " ", ",", ";", "\t", '"', '""', "#", "\x00",
     "\xff", "é", "\r", "\n", "1_0", "9" * 40, "abc", HEADER]
)  # fmt: skip
LINES = st.lists(PIECES, max_size=12).map("".join)


@FAST
@given(lines=st.lists(LINES, max_size=30), raw=st.binary(max_size=64))
def test_read_csv_accepts_or_names_the_file(tmp_path, lines, raw):
    path = tmp_path / "log.csv"
    path.write_bytes((HEADER + "\n" + "\n".join(lines)).encode("utf-8", "surrogatepass") + raw)
    try:
        ride = loadersim.ride.read_csv(path, imu_point_m=(0.0, 0.0, 1.0))
    except RideFileError as e:
        assert str(e).startswith(f"{path}"), e
        return
    assert ride.t.size >= 2 and np.all(np.diff(ride.t) > 0)
    assert np.all(np.isfinite(ride.omega)) and np.all(np.isfinite(ride.accel))


def test_a_quoted_field_past_the_csv_limit_is_a_ride_file_error(tmp_path):
    path = tmp_path / "big.csv"
    big = '"' + "1" * (csv.field_size_limit() + 10) + '"'
    path.write_text(f"{HEADER}\n0,0,0,0,0,0,9.81\n0.01,{big},0,0,0,0,9.81\n")
    with pytest.raises(RideFileError, match=r"big\.csv:3: not a CSV line"):
        loadersim.ride.read_csv(path, imu_point_m=(0.0, 0.0, 1.0))


TOML_PIECES = st.sampled_from(
    ["[controller]", "[plan]", "[live]", "[mechanism.points]", "rate_hz", "f_gr_hz", "kp", " = ", "=", "2000.0",
     "1e400", "99999999999999999999999", "-1", "true", '"x"', "[", "]", "[[", "{", "}", ",", "1979-05-27", "\n", "#",
     ".", "\xff", "\x00", "nan", "inf", "[" * 60]
)  # fmt: skip


@FAST
@given(parts=st.lists(TOML_PIECES, max_size=40))
def test_config_from_toml_accepts_or_names_the_file(tmp_path, parts):
    path = tmp_path / "c.toml"
    path.write_bytes("".join(parts).encode("utf-8", "surrogatepass"))
    try:
        loadersim.Config.from_toml(path)
    except ConfigFileError as e:
        assert str(e).startswith(f"{path}"), e


@pytest.mark.parametrize(
    ("text", "fragment"),
    [
        (b"[controller]\n\xff = 1\n", ":2: not UTF-8 text"),
        (b"x = " + b"[" * 3000 + b"]" * 3000 + b"\n", "nested too deeply"),
        (b"[controller]\nrate_hz = 99999999999999999999999999\n", "an integer beyond 64 bits"),
        (b"[controller]\nrate_hz = 1e400\n", "controller.rate_hz"),
    ],
)
def test_config_holes_are_config_file_errors(tmp_path, text, fragment):
    path = tmp_path / "c.toml"
    path.write_bytes(text)
    with pytest.raises(ConfigFileError, match=None) as e:
        loadersim.Config.from_toml(path)
    assert str(e.value).startswith(str(path)) and fragment in str(e.value), e.value


def test_files_past_their_size_limit_are_refused_before_parsing(tmp_path, monkeypatch):
    import loadersim.config as config_module
    import loadersim.ride.csv_log as csv_module

    big = tmp_path / "big.toml"
    big.write_text("# " + "x" * 200 + "\n")
    monkeypatch.setattr(config_module, "MAX_CONFIG_BYTES", 100)
    with pytest.raises(ConfigFileError, match=r"big\.toml: more than 100 bytes"):
        loadersim.Config.from_toml(big)
    log = tmp_path / "big.csv"
    log.write_text(HEADER + "\n" + "0,0,0,0,0,0,9.81\n" * 20)
    monkeypatch.setattr(csv_module, "MAX_LOG_BYTES", 100)
    with pytest.raises(RideFileError, match=r"big\.csv: more than 100 bytes"):
        loadersim.ride.read_csv(log, imu_point_m=(0.0, 0.0, 1.0))


@settings(max_examples=2000, deadline=None)
@given(
    data=st.binary(max_size=128) | st.sampled_from([b"1,0.5,0,0", b"ENGAGE", b"1MSL"]).map(lambda b: b + b"\x00" * 68)
)
def test_parse_message_gives_a_kind_or_a_reason(data):
    m = _core.parse_message(data)
    assert m["kind"] in {"cue", "pose", "command", "invalid"}
    if m["kind"] == "invalid":
        assert m["reason"] in _core.drop_reasons()
    elif m["kind"] in {"cue", "pose"}:
        assert np.isfinite(m["t_s"]) and m["t_s"] >= 0 and all(np.isfinite(m["value"]))


@st.composite
def nested(draw, depth=0):
    leaf = st.one_of(
        st.integers(min_value=-(2**70), max_value=2**70), st.floats(allow_nan=True), st.booleans(),
        st.text(string.printable, max_size=8), st.none(),
    )  # fmt: skip
    if depth >= 3:
        return draw(leaf)
    keys = st.sampled_from(["controller", "rate_hz", "plan", "f_gr_hz", "live", "mechanism", "points", "x", "kp"])
    return draw(
        st.one_of(
            leaf,
            st.lists(st.deferred(lambda: nested(depth + 1)), max_size=3),
            st.dictionaries(keys, st.deferred(lambda: nested(depth + 1)), max_size=3),
        )
    )


@FAST
@given(doc=st.dictionaries(st.sampled_from(["controller", "plan", "live", "supervisor", "junk"]), nested(), max_size=3))
def test_read_config_takes_any_document_or_names_the_field(doc):
    params = _core.ConfigParams()
    try:
        _core.read_config(doc, params)
    except _core.ConfigFileError as e:
        field = str(e).split(":", 1)[0]  # "field: message", the field a dotted name from the document
        assert field and field.split(".")[0] in doc, e
