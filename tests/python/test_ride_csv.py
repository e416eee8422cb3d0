"""loadersim.ride.read_csv: every rule of docs/ride-log.md, each with a clean log and a log with the defect."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

from loadersim.ride import Ride, read_csv
from loadersim.ride.csv_log import G0_MPS2, RideFileError, RideRepairWarning

HEADER = ["t", "omega_x", "omega_y", "omega_z", "accel_x", "accel_y", "accel_z"]
ANGLES = ["roll", "pitch"]
IMU = [1.2, 0.3, 2.1]  # m, loader frame L


# ---- helpers --------------------------------------------------------------------------------------------
def clean(n=300, rate_hz=100.0, t0=0.0, angles=False, seed=0) -> np.ndarray:
    """(n, 7) or (n, 9) a plausible ride in SI units: slow body motion, gravity on z, a little sensor noise."""
    rng = np.random.default_rng(seed)
    t = t0 + np.arange(n) / rate_hz
    s = t - t0
    noise = lambda sigma: sigma * rng.standard_normal(n)  # noqa: E731
    cols = [
        t,
        0.40 * np.sin(2 * np.pi * 0.7 * s) + 0.15 * np.sin(2 * np.pi * 3.1 * s + 1.0) + noise(0.005),
        0.30 * np.sin(2 * np.pi * 0.5 * s + 0.4) + noise(0.005),
        0.10 * np.sin(2 * np.pi * 0.2 * s) + noise(0.005),
        0.80 * np.sin(2 * np.pi * 0.6 * s) + noise(0.03),
        0.50 * np.sin(2 * np.pi * 1.3 * s + 0.2) + noise(0.03),
        9.81 + 0.60 * np.sin(2 * np.pi * 2.3 * s) + noise(0.03),
    ]
    if angles:
        cols += [0.05 * np.sin(2 * np.pi * 0.7 * s), 0.03 * np.cos(2 * np.pi * 0.5 * s)]
    return np.column_stack(cols)


def rows_of(data) -> list[list[str]]:
    """Cells as text; repr() gives back exactly the float written."""
    return [[repr(float(v)) for v in row] for row in data]


def write(tmp_path, data, header=None, comments=(), name="log.csv", sep=","):
    """Write comment lines, a header and rows (an array, or lists of cell texts); data row i is at file line
    len(comments) + 2 + i."""
    rows = rows_of(data) if isinstance(data, np.ndarray) else data
    if header is None:
        header = HEADER + (ANGLES if len(rows[0]) == 9 else [])
    lines = [f"# {c}" for c in comments] + [sep.join(header)] + [sep.join(r) for r in rows]
    path = tmp_path / name
    path.write_text("\n".join(lines) + "\n")
    return path


def line_of(i, comments=0) -> int:
    return comments + 2 + i


def read(path, **kwargs):
    """(ride, the RideRepairWarnings emitted)."""
    kwargs.setdefault("imu_point_m", IMU)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        ride = read_csv(path, **kwargs)
    return ride, [w for w in caught if issubclass(w.category, RideRepairWarning)]


def refused(path, line, *words, **kwargs) -> str:
    """Assert read_csv refuses the file, naming it, the line (None: no line) and every word; return the message."""
    kwargs.setdefault("imu_point_m", IMU)
    with pytest.raises(RideFileError) as err:
        read_csv(path, **kwargs)
    message = str(err.value)
    where = f"{path.name}:{line}: " if line is not None else f"{path.name}: "
    assert where in message, message
    for word in words:
        assert word in message, message
    return message


def sine_log(rate_hz, f_hz=8.0, omega_amp=3.0, accel_amp=4.5, seconds=3.0, seed=1) -> np.ndarray:
    """A genuine strong motion at f_hz on every axis (the paper's peaks: 4.5 rad/s, 4.5 m/s²) with sensor noise."""
    rng = np.random.default_rng(seed)
    n = round(seconds * rate_hz)
    t = np.arange(n) / rate_hz
    w = 2 * np.pi * f_hz * t
    cols = [t]
    cols += [omega_amp * np.sin(w + k) + 0.02 * rng.standard_normal(n) for k in range(3)]
    cols += [accel_amp * np.sin(w + k) + 0.1 * rng.standard_normal(n) for k in range(2)]
    cols += [G0_MPS2 + accel_amp * np.sin(w + 2) + 0.1 * rng.standard_normal(n)]
    return np.column_stack(cols)


# ---- a clean log ----------------------------------------------------------------------------------------
def test_a_clean_log_reads_unchanged_with_no_repairs(tmp_path):
    data = clean(angles=True)
    path = write(tmp_path, data, comments=["loader YTOZL50D-11, IMU at P1", "100 Hz"])
    ride, caught = read(path, cab_point_m=[1.0, 0.0, 2.5])
    assert isinstance(ride, Ride)
    assert ride.repairs == {}
    assert ride.warnings == []
    assert caught == []
    assert ride.n == 300
    np.testing.assert_array_equal(ride.t, data[:, 0])
    np.testing.assert_array_equal(ride.omega, data[:, 1:4])
    np.testing.assert_array_equal(ride.accel, data[:, 4:7])
    np.testing.assert_array_equal(ride.roll, data[:, 7])
    np.testing.assert_array_equal(ride.pitch, data[:, 8])
    np.testing.assert_array_equal(ride.imu_point_m, IMU)
    np.testing.assert_array_equal(ride.cab_point_m, [1.0, 0.0, 2.5])
    assert ride.source == "log.csv"
    np.testing.assert_array_equal(ride.meta["file_lines"], np.arange(300) + 4)  # 2 comments, the header
    assert ride.meta["units"] == {"t": "s", "omega": "rad/s", "accel": "m/s2", "angle": "rad"}


def test_time_is_kept_as_in_the_file_not_shifted_to_zero(tmp_path):
    data = clean(t0=1234.5)
    ride, _ = read(write(tmp_path, data))
    assert ride.t[0] == 1234.5
    assert ride.meta["t0_s"] == 1234.5
    np.testing.assert_array_equal(ride.t, data[:, 0])


def test_without_angle_columns_roll_and_pitch_are_none(tmp_path):
    ride, _ = read(write(tmp_path, clean()))
    assert ride.roll is None and ride.pitch is None


def test_a_read_log_resamples_to_the_planner_rate(tmp_path):
    rows = rows_of(clean())
    del rows[100:102]  # a repaired gap goes along
    ride, _ = read(write(tmp_path, rows))
    fast = ride.resample(500.0)
    assert fast.n == int(np.floor(ride.duration_s * 500.0 + 1e-9)) + 1
    np.testing.assert_allclose(np.diff(fast.t), 1 / 500.0, rtol=1e-9)
    np.testing.assert_allclose(fast.omega[::5], ride.omega, atol=1e-12)  # 100 Hz samples fall on the 500 Hz grid
    assert fast.repairs == {"gap_samples_filled": 2}


# ---- rule: the header and the numbers -------------------------------------------------------------------
def test_a_missing_required_column_is_refused_naming_it_and_the_header_found(tmp_path):
    header = ["t", "omega_x", "gyro_y", "omega_z", "accel_x", "accel_y", "accel_z"]
    path = write(tmp_path, clean(), header=header, comments=["a comment"])
    message = refused(path, 2, "'omega_y'", "header found", "'gyro_y'")
    assert "'t', 'omega_x', 'gyro_y'" in message


def test_column_mapping_reads_other_header_names(tmp_path):
    data = clean(angles=True)
    header = ["time", "gx", "gy", "gz", "ax", "ay", "az", "phi", "theta"]
    columns = dict(zip(HEADER + ANGLES, header, strict=True))
    # the file's column order need not be the logical order
    order = [0, 4, 5, 6, 1, 2, 3, 8, 7]
    path = write(tmp_path, data[:, order], header=[header[k] for k in order])
    ride, _ = read(path, columns=columns)
    np.testing.assert_array_equal(ride.omega, data[:, 1:4])
    np.testing.assert_array_equal(ride.accel, data[:, 4:7])
    np.testing.assert_array_equal(ride.roll, data[:, 7])
    np.testing.assert_array_equal(ride.pitch, data[:, 8])
    assert ride.meta["columns"]["omega_x"] == "gx"


def test_a_partial_mapping_keeps_the_other_names_and_a_mapped_angle_is_required(tmp_path):
    data = clean()
    path = write(tmp_path, data, header=["time", *HEADER[1:]])
    ride, _ = read(path, columns={"t": "time"})
    np.testing.assert_array_equal(ride.t, data[:, 0])
    refused(path, 1, "'roll_deg'", "header found", columns={"t": "time", "roll": "roll_deg"})


def test_an_unparseable_number_is_refused_with_line_column_and_text(tmp_path):
    rows = rows_of(clean())
    rows[10][5] = "1.2.3"
    refused(write(tmp_path, rows), line_of(10), "'accel_y'", "'1.2.3'", "not a number")


def test_a_row_with_the_wrong_number_of_fields_is_refused(tmp_path):
    rows = rows_of(clean())
    rows[-1] = rows[-1][:4]  # a truncated last line
    refused(write(tmp_path, rows), line_of(299), "4 fields", "has 7")


def test_a_non_finite_time_is_refused(tmp_path):
    rows = rows_of(clean())
    rows[30][0] = "nan"
    refused(write(tmp_path, rows), line_of(30), "'t'", "finite")


def test_comment_and_blank_lines_count_in_the_line_numbers(tmp_path):
    rows = rows_of(clean())
    rows[150][1] = "abc"
    text = ["# a log", "", "t,omega_x,omega_y,omega_z,accel_x,accel_y,accel_z"]
    for k, r in enumerate(rows):
        if k == 100:
            text += ["# operator note", "   "]
        text.append(",".join(r))
    path = tmp_path / "log.csv"
    path.write_text("\r\n".join(text) + "\r\n")  # Windows line ends too
    refused(path, 3 + 150 + 1 + 2, "'abc'")


def test_tab_separated_files_are_read(tmp_path):
    data = clean()
    ride, _ = read(write(tmp_path, data, sep="\t"))
    np.testing.assert_array_equal(ride.accel, data[:, 4:7])


def test_a_missing_file_is_refused_naming_it(tmp_path):
    refused(tmp_path / "log.csv", None, "cannot read")


# ---- rule: time order -----------------------------------------------------------------------------------
def test_time_going_backwards_is_refused_naming_both_lines(tmp_path):
    data = clean()
    data[57, 0] = data[56, 0] - 0.006
    message = refused(write(tmp_path, data), line_of(57), "goes backwards", f"at line {line_of(56)}")
    assert f"t = {data[57, 0]:.6g} s goes backwards from {data[56, 0]:.6g} s" in message


# ---- rule: duplicate timestamps -------------------------------------------------------------------------
def test_identical_duplicate_rows_are_dropped_and_counted(tmp_path):
    data = clean()
    rows = rows_of(data)
    rows.insert(21, list(rows[20]))  # the copy is at file line line_of(21)
    rows.insert(90, list(rows[89]))
    ride, caught = read(write(tmp_path, rows))
    assert ride.repairs == {"duplicate_rows": 2}
    np.testing.assert_array_equal(ride.t, data[:, 0])
    np.testing.assert_array_equal(ride.omega, data[:, 1:4])
    assert ride.warnings == [caught[0].message.args[0]]
    assert ride.warnings[0].startswith("duplicate_rows: 2 ")
    assert f"log.csv:{line_of(21)}" in ride.warnings[0]


def test_identical_duplicate_rows_are_refused_without_repair(tmp_path):
    rows = rows_of(clean())
    rows.insert(21, list(rows[20]))
    refused(write(tmp_path, rows), line_of(21), "duplicate row", f"line {line_of(20)}", repair=False)


def test_the_same_time_with_different_values_is_refused(tmp_path):
    rows = rows_of(clean())
    copy = list(rows[20])
    copy[4] = "0.123"
    rows.insert(21, copy)
    refused(write(tmp_path, rows), line_of(21), f"repeats line {line_of(20)}", "accel_x", "0.123")


# ---- rule: gaps -----------------------------------------------------------------------------------------
def test_a_short_gap_is_filled_on_the_straight_line(tmp_path):
    data = clean()
    rows = rows_of(data)
    del rows[100:103]  # 3 samples missing between data rows 99 and 103
    ride, caught = read(write(tmp_path, rows))
    assert ride.repairs == {"gap_samples_filled": 3}
    assert ride.n == 300
    np.testing.assert_allclose(ride.t, data[:, 0], atol=1e-12)  # the grid is restored
    for k in range(1, 7):
        line = np.interp(ride.t[100:103], data[[99, 103], 0], data[[99, 103], k])
        np.testing.assert_allclose(ride.omega[100:103, k - 1] if k < 4 else ride.accel[100:103, k - 4], line)
    np.testing.assert_array_equal(ride.meta["file_lines"][99:104], [line_of(99), 0, 0, 0, line_of(100)])
    assert len(caught) == 1
    assert ride.warnings[0].startswith("gap_samples_filled: 3 ")
    assert f"log.csv:{line_of(100)}" in ride.warnings[0]


def test_a_gap_is_refused_without_repair(tmp_path):
    rows = rows_of(clean())
    del rows[100:101]
    refused(write(tmp_path, rows), line_of(100), "gap of 20 ms", "repair=True", repair=False)


def test_a_long_gap_is_refused_naming_the_line_and_its_length(tmp_path):
    rows = rows_of(clean())
    del rows[100:106]  # 6 missing: more than 5
    refused(write(tmp_path, rows), line_of(100), "gap of 70 ms", "about 6 sample", f"after line {line_of(99)}")


def test_the_gap_limit_is_also_50_ms_at_a_low_rate(tmp_path):
    rows = rows_of(clean(n=200, rate_hz=50.0))
    del rows[60:62]  # 2 missing at 50 Hz: 40 ms, filled
    ride, _ = read(write(tmp_path, rows))
    assert ride.repairs == {"gap_samples_filled": 2}
    rows = rows_of(clean(n=200, rate_hz=50.0))
    del rows[60:63]  # 3 missing: 60 ms, refused
    refused(write(tmp_path, rows), line_of(60), "about 3 sample", "2 samples (40 ms)")


def test_a_little_timing_jitter_is_not_a_gap(tmp_path):
    data = clean(seed=3)
    data[1:-1, 0] += np.random.default_rng(3).uniform(-0.002, 0.002, 298)  # ±20 % of the step
    ride, _ = read(write(tmp_path, data))
    assert ride.repairs == {}


# ---- rule: non-finite values ----------------------------------------------------------------------------
def test_short_runs_of_non_finite_values_are_interpolated(tmp_path):
    data = clean()
    rows = rows_of(data)
    rows[40][1] = "nan"
    rows[41][1] = ""  # an empty cell
    rows[80][6] = "inf"
    rows[200][3] = "-Infinity"
    ride, caught = read(write(tmp_path, rows))
    assert ride.repairs == {"nonfinite_repaired": 4}
    assert ride.meta["nonfinite_by_column"] == {"omega_x": 2, "omega_z": 1, "accel_z": 1}
    np.testing.assert_allclose(ride.omega[40:42, 0], np.interp(data[40:42, 0], data[[39, 42], 0], data[[39, 42], 1]))
    np.testing.assert_allclose(ride.accel[80, 2], (data[79, 6] + data[81, 6]) / 2)
    np.testing.assert_allclose(ride.omega[200, 2], (data[199, 3] + data[201, 3]) / 2)
    np.testing.assert_array_equal(ride.omega[:40, 0], data[:40, 1])  # nothing else changed
    assert len(caught) == 1 and f"log.csv:{line_of(40)}" in ride.warnings[0]


def test_a_long_run_of_non_finite_values_is_refused(tmp_path):
    rows = rows_of(clean())
    for k in range(120, 126):
        rows[k][4] = "nan"
    refused(write(tmp_path, rows), line_of(120), "accel_x", "6 consecutive", f"lines {line_of(120)}–{line_of(125)}")


def test_non_finite_values_at_the_ends_are_refused(tmp_path):
    rows = rows_of(clean())
    rows[0][2] = "nan"
    refused(write(tmp_path, rows, name="first.csv"), line_of(0), "omega_y", "first sample")
    rows = rows_of(clean())
    rows[-1][6] = ""
    refused(write(tmp_path, rows, name="last.csv"), line_of(299), "accel_z", "''", "last sample")


def test_non_finite_values_next_to_a_gap_make_one_hole(tmp_path):
    rows = rows_of(clean())
    for k in range(103, 106):
        rows[k][1] = "nan"
    del rows[100:103]  # 3 missing + 3 non-finite: a hole of 6 in omega_x
    refused(write(tmp_path, rows), line_of(100), "omega_x", "6 consecutive", "gap")


def test_non_finite_values_are_refused_without_repair(tmp_path):
    rows = rows_of(clean())
    rows[40][1] = "nan"
    refused(write(tmp_path, rows), line_of(40), "omega_x", "'nan'", "repair=True", repair=False)


# ---- rule: spikes ---------------------------------------------------------------------------------------
@pytest.mark.parametrize("rate_hz", [100.0, 200.0, 500.0])
def test_a_genuine_8_hz_motion_is_not_a_spike(tmp_path, rate_hz):
    ride, caught = read(write(tmp_path, sine_log(rate_hz)))
    assert ride.repairs == {}
    assert caught == []


def test_a_single_10x_outlier_is_a_spike_interpolated_from_its_neighbours(tmp_path):
    data = sine_log(100.0)
    data[150, 1] = 10 * 3.0  # ten times the motion's amplitude
    data[220, 6] = 10 * G0_MPS2  # ten times gravity, on accel_z
    ride, caught = read(write(tmp_path, data))
    assert ride.repairs == {"spikes_repaired": 2}
    assert ride.meta["spikes_by_column"] == {"omega_x": 1, "accel_z": 1}
    assert ride.omega[150, 0] == pytest.approx(np.interp(data[150, 0], data[[149, 151], 0], data[[149, 151], 1]))
    assert ride.accel[220, 2] == pytest.approx(np.interp(data[220, 0], data[[219, 221], 0], data[[219, 221], 6]))
    assert abs(ride.omega[150, 0] - 3.0 * np.sin(2 * np.pi * 8 * 1.5)) < 0.1  # back on the sinusoid
    np.testing.assert_array_equal(np.delete(ride.omega[:, 0], 150), np.delete(data[:, 1], 150))
    assert len(caught) == 1
    assert ride.warnings[0].startswith("spikes_repaired: 2 ")
    assert "omega_x 1, accel_z 1" in ride.warnings[0] and f"log.csv:{line_of(150)}" in ride.warnings[0]


def test_a_spike_at_the_first_sample_is_found(tmp_path):
    data = clean()
    data[0, 2] = 4.0
    ride, _ = read(write(tmp_path, data))
    assert ride.repairs == {"spikes_repaired": 1}
    assert ride.omega[0, 1] == data[1, 2]  # at an end: the nearest good sample's value


def test_a_spike_is_refused_without_repair(tmp_path):
    data = sine_log(100.0)
    data[150, 1] = 30.0
    refused(write(tmp_path, data), line_of(150), "omega_x", "spike", "repair=True", repair=False)


def test_many_spikes_are_refused_as_not_isolated(tmp_path):
    data = clean()
    data[10:300:20, 4] += 5.0  # 15 of 300 samples: 5 %
    refused(write(tmp_path, data), line_of(10), "accel_x", "15 samples", "not isolated")


def test_a_spike_next_to_non_finite_values_makes_one_hole(tmp_path):
    data = clean()
    data[150, 1] = 5.0
    rows = rows_of(data)
    for k in range(151, 154):
        rows[k][1] = "nan"
    ride, _ = read(write(tmp_path, rows, name="short.csv"))  # a hole of 4: interpolated as one
    assert ride.repairs == {"spikes_repaired": 1, "nonfinite_repaired": 3}
    line = np.interp(data[150:154, 0], data[[149, 154], 0], data[[149, 154], 1])
    np.testing.assert_allclose(ride.omega[150:154, 0], line)
    for k in range(154, 156):
        rows[k][1] = "nan"
    refused(write(tmp_path, rows), line_of(150), "omega_x", "hole of 6 samples")


# ---- units ----------------------------------------------------------------------------------------------
def test_units_are_converted_to_si(tmp_path):
    data = clean(angles=True)
    fileval = data.copy()
    fileval[:, 0] *= 1000.0  # ms
    fileval[:, 1:4] = np.degrees(data[:, 1:4])  # deg/s
    fileval[:, 4:7] /= G0_MPS2  # g
    fileval[:, 7:9] = np.degrees(data[:, 7:9])  # deg
    units = {"t": "ms", "omega": "deg/s", "accel": "g", "angle": "deg"}
    ride, _ = read(write(tmp_path, fileval), units=units)
    assert ride.repairs == {}
    np.testing.assert_allclose(ride.t, data[:, 0], rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(ride.omega, data[:, 1:4], rtol=1e-12)
    np.testing.assert_allclose(ride.accel, data[:, 4:7], rtol=1e-12)
    np.testing.assert_allclose(ride.roll, data[:, 7], rtol=1e-12)
    np.testing.assert_allclose(ride.pitch, data[:, 8], rtol=1e-12)
    assert ride.meta["units"] == units


def test_units_convert_known_values(tmp_path):
    # a steady ride of round numbers: 10 ms steps, 180/-90/45 deg/s, (0.1, -0.2, 1) g, roll 30°, pitch -10°
    rows = [[str(10 * k), "180", "-90", "45", "0.1", "-0.2", "1", "30", "-10"] for k in range(250)]
    units = {"t": "ms", "omega": "deg/s", "accel": "g", "angle": "deg"}
    ride, _ = read(write(tmp_path, rows), units=units)
    assert ride.repairs == {}
    assert ride.t[1] == pytest.approx(0.010, rel=1e-15)
    assert ride.t[-1] == pytest.approx(2.490, rel=1e-15)
    np.testing.assert_allclose(ride.omega[7], [math.pi, -math.pi / 2, math.pi / 4], rtol=1e-15)
    np.testing.assert_allclose(ride.accel[7], [0.980665, -1.96133, 9.80665], rtol=1e-15)
    assert ride.roll[7] == pytest.approx(math.pi / 6, rel=1e-15)
    assert ride.pitch[7] == pytest.approx(-math.pi / 18, rel=1e-15)


def test_omega_in_degrees_declared_as_radians_is_refused(tmp_path):
    data = clean()
    data[:, 1:4] = np.degrees(data[:, 1:4])
    k = int(np.argmax(np.abs(data[:, 1:4]).max(axis=1)))
    refused(write(tmp_path, data), line_of(k), "20 rad/s", "units={'omega': 'deg/s'}")


def test_accel_in_g_declared_as_mps2_is_refused(tmp_path):
    data = clean()
    data[:, 4:7] /= G0_MPS2
    refused(write(tmp_path, data), None, "accel_x", "units={'accel': 'g'}")


def test_accel_in_mps2_declared_as_g_is_refused(tmp_path):
    refused(write(tmp_path, clean()), None, "accel_z", "units={'accel': 'm/s2'}", units={"accel": "g"})


def test_accel_without_gravity_is_refused(tmp_path):
    data = clean()
    data[:, 6] -= 9.81
    refused(write(tmp_path, data), None, "gravity")


def test_time_in_ms_declared_as_seconds_is_refused(tmp_path):
    data = clean()
    data[:, 0] *= 1000.0
    refused(write(tmp_path, data), None, "median time step 10 s", "units={'t': 'ms'}")


def test_time_in_seconds_declared_as_ms_is_refused(tmp_path):
    refused(write(tmp_path, clean()), None, "units={'t': 's'}", units={"t": "ms"})


def test_angles_in_degrees_declared_as_radians_are_refused(tmp_path):
    data = clean(angles=True)
    data[:, 7:9] = np.degrees(data[:, 7:9])
    k = int(np.argmax(np.abs(data[:, 7])))
    refused(write(tmp_path, data), line_of(k), "roll", "overturned", "units={'angle': 'deg'}")


# ---- length and rate ------------------------------------------------------------------------------------
def test_a_log_of_2_s_and_100_samples_is_long_enough(tmp_path):
    ride, _ = read(write(tmp_path, clean(n=201)))
    assert ride.duration_s == pytest.approx(2.0)


@pytest.mark.parametrize(("n", "rate_hz"), [(80, 20.0), (150, 100.0)])
def test_a_too_short_log_is_refused(tmp_path, n, rate_hz):
    refused(write(tmp_path, clean(n=n, rate_hz=rate_hz)), None, "too short", f"{n} samples", "lines 2–")


def test_a_sample_rate_below_20_hz_is_refused(tmp_path):
    refused(write(tmp_path, clean(n=100, rate_hz=10.0)), None, "(10 Hz)", "20–10000 Hz")


# ---- repairs are reported, and refused with repair=False ------------------------------------------------
def test_every_repair_is_counted_and_warned_once_per_rule(tmp_path):
    data = clean()
    data[150, 5] = 6.0  # a spike in accel_y
    rows = rows_of(data)
    rows[40][1] = "nan"
    rows.insert(61, list(rows[60]))
    del rows[201:203]
    ride, caught = read(write(tmp_path, rows))
    assert ride.repairs == {"duplicate_rows": 1, "gap_samples_filled": 2, "spikes_repaired": 1, "nonfinite_repaired": 1}
    assert [str(w.message) for w in caught] == ride.warnings
    assert [w.split(":")[0] for w in ride.warnings] == list(ride.repairs)
    assert ride.n == 300


@pytest.mark.parametrize("defect", ["duplicate", "gap", "nonfinite", "spike"])
def test_repair_false_refuses_what_would_be_repaired(tmp_path, defect):
    data = clean()
    if defect == "spike":
        data[150, 1] = 5.0
    rows = rows_of(data)
    if defect == "duplicate":
        rows.insert(151, list(rows[150]))
        line = line_of(151)
    elif defect == "gap":
        del rows[150:152]
        line = line_of(150)
    else:
        if defect == "nonfinite":
            rows[150][1] = "nan"
        line = line_of(150)
    path = write(tmp_path, rows)
    ride, _ = read(path)
    assert sum(ride.repairs.values()) >= 1
    refused(path, line, repair=False)


# ---- arguments ------------------------------------------------------------------------------------------
def test_bad_arguments_are_value_errors_not_file_errors(tmp_path):
    path = write(tmp_path, clean())
    for kwargs in ({"units": {"omega": "rpm"}}, {"units": {"speed": "m/s"}}, {"columns": {"gyro": "gx"}}):
        with pytest.raises(ValueError) as err:
            read_csv(path, imu_point_m=IMU, **kwargs)
        assert not isinstance(err.value, RideFileError)
    with pytest.raises(ValueError, match="imu_point_m"):
        read_csv(path, imu_point_m=[0.0, 1.0])
    with pytest.raises(ValueError, match="imu_point_m is required") as err:
        read_csv(path)  # the IMU's position has no default
    assert not isinstance(err.value, RideFileError)
    assert issubclass(RideFileError, ValueError)
    assert issubclass(RideRepairWarning, UserWarning)
