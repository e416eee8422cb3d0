"""Measured loader rides from CSV IMU logs.

:func:`read_csv` reads a log, checks it rule by rule and returns a :class:`~loadersim.ride.Ride` in SI units and
the loader frame L. A defect is either refused (:class:`RideFileError`, the message names the file, the 1-based
file line and the column or value) or repaired by a fixed rule, counted in ``Ride.repairs`` and reported in
``Ride.warnings`` and as a :class:`RideRepairWarning`. The format and every rule with its threshold:
docs/ride-log.md. The thresholds are the module constants below.
"""

from __future__ import annotations

import csv
import math
import os
import warnings
from pathlib import Path

import numpy as np
from scipy.ndimage import median_filter

from ._ride import Ride

__all__ = ["RideFileError", "RideRepairWarning", "read_csv"]


class RideFileError(ValueError):
    """A ride log that cannot be used as it is; the message reads ``file:line: what is wrong``."""


class RideRepairWarning(UserWarning):
    """A defect of a ride log that :func:`read_csv` repaired (one warning per rule that acted)."""


# ---- the format ---------------------------------------------------------------------------------------
LOGICAL_COLUMNS = ("t", "omega_x", "omega_y", "omega_z", "accel_x", "accel_y", "accel_z", "roll", "pitch")
REQUIRED_COLUMNS = LOGICAL_COLUMNS[:7]
ANGLE_COLUMNS = ("roll", "pitch")
G0_MPS2 = 9.80665  # standard gravity: 1 g in m/s²
MAX_LOG_BYTES = 1 << 30  # a ride log larger than 1 GiB is refused before it is parsed
UNITS = {  # quantity → unit name → factor to SI
    "t": {"s": 1.0, "ms": 1e-3},
    "omega": {"rad/s": 1.0, "deg/s": math.pi / 180.0},
    "accel": {"m/s2": 1.0, "g": G0_MPS2},
    "angle": {"rad": 1.0, "deg": math.pi / 180.0},
}
DEFAULT_UNITS = {"t": "s", "omega": "rad/s", "accel": "m/s2", "angle": "rad"}
SI_UNIT = {"t": "s", "omega": "rad/s", "accel": "m/s2", "angle": "rad"}

# ---- the rules' thresholds (docs/ride-log.md gives the reasons) ------------------------------------------
MIN_SAMPLES = 100  # a ride has at least this many samples (after dropping duplicate rows) ...
MIN_DURATION_S = 2.0  # ... and lasts at least this long
MIN_RATE_HZ = 20.0  # median sample rate: the ride's content goes to 8 Hz (paper §4); below 20 Hz it is aliased
MAX_RATE_HZ = 10_000.0  # above this no vehicle IMU logs; a faster "rate" is a time unit error
GAP_STEP_FACTOR = 1.5  # a time step > 1.5 × the median step is a gap
MAX_HOLE_SAMPLES = 5  # a gap or a non-finite run is filled if it is at most 5 samples ...
MAX_HOLE_S = 0.050  # ... and at most 50 ms (missing samples × median step)
SPIKE_WINDOW = 7  # centred running median the sample is compared with, samples
SPIKE_SCALE_SIDE = 51  # the robust scale of the differences over 51 before and 51 after: the larger of the two
SPIKE_K = 5.0  # a spike deviates from the running median by more than 5 × that scale ...
SPIKE_FLOOR = {"omega": 0.5, "accel": 1.0, "angle": math.radians(1.0)}  # ... and more than this, SI units
MAX_SPIKE_FRACTION = 0.01  # more spikes than 1 % of a column's samples is not a few isolated outliers
MAX_OMEGA_RADPS = 20.0  # |ω| bound: 4.4 × the 4.5 rad/s the paper measured; 1146 °/s
ACCEL_MEAN_RANGE_G = (0.5, 2.0)  # mean |specific force| of a ride, in g (it averages to about 1 g)
MAX_ANGLE_RAD = math.pi / 4  # |roll|, |pitch| bound: a loader tilted by 45° has overturned

_MAD_TO_SIGMA = 1.4826  # median absolute value × this = standard deviation, for normal data


def read_csv(
    path: str | os.PathLike,
    *,
    columns: dict[str, str] | None = None,
    units: dict[str, str] | None = None,
    imu_point_m=None,
    cab_point_m=None,
    repair: bool = True,
) -> Ride:
    """Read a loader IMU log (CSV) into a :class:`Ride`, checking and repairing it by the rules of docs/ride-log.md.

    Parameters
    ----------
    path : str or os.PathLike
        The CSV file: optional ``#`` comment lines and blank lines, one header line, then one sample a line.
        Fields are separated by commas (or tabs or semicolons, taken from the header line).
    columns : dict, optional
        Logical name → header name in the file, for the logical names ``t``, ``omega_x``, ``omega_y``,
        ``omega_z``, ``accel_x``, ``accel_y``, ``accel_z``, ``roll``, ``pitch``. A name not given is looked up
        under its own name (so a file with the header ``t,omega_x,...,accel_z`` needs no mapping). ``roll``
        and ``pitch`` are optional: read when present (and required when mapped here).
    units : dict, optional
        ``t`` ∈ {``s``, ``ms``}, ``omega`` ∈ {``rad/s``, ``deg/s``}, ``accel`` ∈ {``m/s2``, ``g``} (1 g =
        9.80665 m/s²), ``angle`` ∈ {``rad``, ``deg``}; a quantity not given is in SI (s, rad/s, m/s2, rad).
    imu_point_m : array_like, shape (3,)
        Where the IMU sits on the loader, loader frame L (x forward, y left, z up), m. Required: None (the
        default) raises ValueError, as a guessed position would silently move the cab accelerations.
    cab_point_m : array_like, shape (3,), optional
        The loader point the platform's O_k stands for; None: the IMU point.
    repair : bool
        True: repairable defects are repaired and counted. False: every defect is refused.

    Returns
    -------
    Ride
        t (s, as in the file: not shifted to 0), omega (rad/s), accel (m/s²), roll/pitch (rad) or None,
        ``repairs`` (rule → count, only rules that acted), ``warnings`` (one line per such rule), ``meta``
        (path, units, columns, ``file_lines``: the file line of every sample, 0 for an inserted one, ...).

    Raises
    ------
    RideFileError
        The log breaks a rule (``file:line: ...``).
    ValueError
        A bad argument (unknown column or unit name, no imu_point_m, a point that is not 3 finite numbers).
    """
    log = _Log(path, columns, units, imu_point_m, cab_point_m, repair)
    ride = log.read()
    for line in ride.warnings:
        warnings.warn(line, RideRepairWarning, stacklevel=2)
    return ride


# ---- argument checks ------------------------------------------------------------------------------------
def _column_map(columns) -> tuple[dict[str, str], set[str]]:
    """(logical → header name for every logical name, the logical names the caller mapped)."""
    given = dict(columns or {})
    for key, value in given.items():
        if key not in LOGICAL_COLUMNS:
            raise ValueError(f"columns: unknown logical name {key!r}; the names are {', '.join(LOGICAL_COLUMNS)}")
        if not isinstance(value, str) or not value.strip():
            raise ValueError(f"columns[{key!r}] must be a header name (a non-empty string), got {value!r}")
    mapping = {name: given.get(name, name).strip() for name in LOGICAL_COLUMNS}
    seen: dict[str, str] = {}
    for name in given:
        header = mapping[name]
        if header in seen:
            raise ValueError(f"columns: {seen[header]!r} and {name!r} both map to the header name {header!r}")
        seen[header] = name
    return mapping, set(given)


def _unit_map(units) -> dict[str, str]:
    chosen = dict(DEFAULT_UNITS)
    for key, value in dict(units or {}).items():
        if key not in UNITS:
            raise ValueError(f"units: unknown quantity {key!r}; the quantities are {', '.join(UNITS)}")
        if value not in UNITS[key]:
            raise ValueError(f"units[{key!r}] = {value!r}: must be one of {', '.join(UNITS[key])}")
        chosen[key] = value
    return chosen


def _point(value, name: str) -> np.ndarray:
    p = np.asarray(value, dtype=float)
    if p.shape != (3,) or not np.all(np.isfinite(p)):
        raise ValueError(f"{name} must be 3 finite numbers (loader frame L, m), got {value!r}")
    return p


def _quantity(logical: str) -> str:
    return "t" if logical == "t" else "angle" if logical in ANGLE_COLUMNS else logical.split("_")[0]


def _runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """(first, last) index of every run of True in a 1-D boolean array."""
    edges = np.diff(np.concatenate([[0], mask.astype(np.int8), [0]]))
    return list(zip(np.flatnonzero(edges == 1).tolist(), (np.flatnonzero(edges == -1) - 1).tolist(), strict=True))


def _difference_scale(x: np.ndarray) -> np.ndarray:
    """(N,) robust scale (σ for normal data) of the sample-to-sample differences near each sample of x (N,).

    The median |Δx| over the SPIKE_SCALE_SIDE differences before the sample and over those after it, times
    1.4826; the larger of the two, so that a sample at the onset of a strong motion is judged by that motion.
    """
    d = np.abs(np.diff(x))  # d[i] between samples i and i + 1
    side = min(SPIKE_SCALE_SIDE, d.size)
    side -= 1 - side % 2  # odd
    h = side // 2
    m = median_filter(d, size=side, mode="mirror")  # m[i]: median of d[i - h ... i + h]
    k = np.arange(x.size)
    before = m[np.clip(k - h - 1, 0, d.size - 1)]  # d[k - side ... k - 1]
    after = m[np.clip(k + h, 0, d.size - 1)]  # d[k ... k + side - 1]
    return _MAD_TO_SIGMA * np.maximum(before, after)


def _num(v: float) -> str:
    return f"{float(v):.6g}"


# ---- the reader -----------------------------------------------------------------------------------------
class _Log:
    """One read: the samples as they go through the rules, with the file line of each."""

    def __init__(self, path, columns, units, imu_point_m, cab_point_m, repair):
        self.path = Path(os.fspath(path))
        self.name = os.fspath(path)  # as the caller gave it: messages read "<name>:<line>: ..."
        self.mapping, self.mapped = _column_map(columns)
        self.units = _unit_map(units)
        if imu_point_m is None:
            raise ValueError(
                "imu_point_m is required: the IMU's position on the loader, loader frame L (x forward, y left, z up), m"
            )
        self.imu_point_m = _point(imu_point_m, "imu_point_m")
        self.cab_point_m = None if cab_point_m is None else _point(cab_point_m, "cab_point_m")
        self.repair = bool(repair)
        self.repairs: dict[str, int] = {}
        self.notes: list[str] = []
        self.meta: dict = {}

    # -- messages
    def fail(self, line: int | None, message: str) -> RideFileError:
        return RideFileError(f"{self.name}:{line}: {message}" if line else f"{self.name}: {message}")

    def value(self, c: int, v_si: float) -> str:
        """A value of value column c as the file has it, with its unit (and in SI when the unit is not SI)."""
        q = _quantity(self.cols[c])
        unit = self.units[q]
        if unit == SI_UNIT[q]:
            return f"{_num(v_si)} {unit}"
        return f"{_num(v_si / UNITS[q][unit])} {unit} ({_num(v_si)} {SI_UNIT[q]})"

    def cell(self, row: int, c: int) -> str:
        """The file's text of a non-finite cell."""
        return repr(self.nonfinite_text.get((int(self.line[row]), c), "nan"))

    def column(self, c: int) -> str:
        logical = self.cols[c]
        header = self.mapping[logical]
        return logical if header == logical else f"{logical} (column '{header}')"

    def note(self, rule: str, count: int, text: str) -> None:
        self.repairs[rule] = self.repairs.get(rule, 0) + count
        self.notes.append(f"{rule}: {count} {text}")

    def note_per_column(self, rule: str, counts: dict[str, int], what: str, first_line) -> None:
        """One note for a rule that counted repairs per column: the total, the columns, the first line."""
        if counts:
            per = ", ".join(f"{c} {m}" for c, m in counts.items())
            self.note(rule, sum(counts.values()), f"{what} ({per}; first at {self.name}:{first_line})")

    # -- the pipeline
    def read(self) -> Ride:
        header_line, header, records = self.read_lines()
        self.resolve_columns(header_line, header)
        self.parse(header_line, header, records)
        self.check_order()
        self.check_rate_and_length()
        self.fill_gaps()
        self.check_nonfinite()
        self.despike()
        self.interpolate_nonfinite()
        self.check_plausible_units()
        return self.ride()

    def read_lines(self):
        try:
            with open(self.path, "rb") as f:  # no more than the limit is read
                raw = f.read(MAX_LOG_BYTES + 1)
        except OSError as e:
            raise RideFileError(f"{self.name}: cannot read the file: {e.strerror or e}") from e
        if len(raw) > MAX_LOG_BYTES:
            raise self.fail(None, f"more than {MAX_LOG_BYTES} bytes (1 GiB); cut the log into parts")
        try:
            text = raw.decode("utf-8-sig")
        except UnicodeDecodeError as e:
            line = raw.count(b"\n", 0, e.start) + 1
            raise self.fail(line, f"not UTF-8 text (byte {e.start})") from e
        header = None
        records = []
        for number, line in enumerate(text.replace("\r\n", "\n").replace("\r", "\n").split("\n"), start=1):
            stripped = line.strip()
            if not stripped or stripped.startswith("#"):
                continue
            if header is None:
                header = (number, line)
            else:
                records.append((number, line))
        if header is None:
            raise self.fail(None, "no header line (the file is empty or has only comments)")
        self.delimiter = next((d for d in (",", "\t", ";") if d in header[1]), ",")
        return header[0], [f.strip() for f in self.split(header[1], header[0])], records

    def split(self, line: str, number: int) -> list[str]:
        if '"' in line:
            try:
                return next(csv.reader([line], delimiter=self.delimiter))
            except csv.Error as e:  # a quoted field past the csv module's limit (128 KiB), or a stray quote
                raise self.fail(number, f"not a CSV line: {e}") from None
        return line.split(self.delimiter)

    def resolve_columns(self, header_line: int, header: list[str]) -> None:
        found = ", ".join(repr(h) for h in header)
        self.index: dict[str, int] = {}
        for logical in LOGICAL_COLUMNS:
            name = self.mapping[logical]
            hits = [k for k, h in enumerate(header) if h == name]
            required = logical in REQUIRED_COLUMNS or logical in self.mapped
            if not hits:
                if required:
                    how = (
                        f"columns maps {logical!r} to it"
                        if logical in self.mapped
                        else f"pass columns={{{logical!r}: <header name>}} if the file names it differently"
                    )
                    raise self.fail(
                        header_line,
                        f"missing column {name!r} ({how}); header found: {found}"
                        " (the first line that is not a comment is the header)",
                    )
                continue
            if len(hits) > 1:
                raise self.fail(header_line, f"column {name!r} ({logical}) appears {len(hits)} times in the header")
            self.index[logical] = hits[0]
        self.cols = [c for c in LOGICAL_COLUMNS[1:] if c in self.index]  # the value columns, in this order
        self.meta["columns"] = {c: self.mapping[c] for c in ("t", *self.cols)}

    def parse(self, header_line: int, header: list[str], records) -> None:
        nfield = len(header)
        n = len(records)
        t = np.empty(n)
        values = np.empty((n, len(self.cols)))
        line = np.empty(n, dtype=np.int64)
        nonfinite_text: dict[tuple[int, int], str] = {}
        order = [("t", self.index["t"])] + [(c, self.index[c]) for c in self.cols]
        for row, (number, text) in enumerate(records):
            fields = self.split(text, number)
            if len(fields) != nfield:
                raise self.fail(number, f"{len(fields)} fields, the header (line {header_line}) has {nfield}")
            line[row] = number
            for j, (logical, k) in enumerate(order):
                cell = fields[k].strip()
                try:
                    v = float(cell) if cell else math.nan
                except ValueError:
                    raise self.fail(number, f"{self.describe(logical)} = {cell!r} is not a number") from None
                if not math.isfinite(v):
                    if j == 0:
                        raise self.fail(number, f"{self.describe('t')} = {cell!r}: the time must be a finite number")
                    nonfinite_text[(number, j - 1)] = cell
                if j == 0:
                    t[row] = v
                else:
                    values[row, j - 1] = v
        self.t_file = t  # time in the file's unit, for messages
        self.t = t * UNITS["t"][self.units["t"]]
        self.factor = np.array([UNITS[_quantity(c)][self.units[_quantity(c)]] for c in self.cols])
        self.v = values * self.factor
        self.line = line
        self.inserted = np.zeros(n, dtype=bool)
        self.nonfinite_text = nonfinite_text

    def describe(self, logical: str) -> str:
        header = self.mapping[logical]
        return f"column {header!r}" if header == logical else f"column {header!r} ({logical})"

    def check_order(self) -> None:
        """Time going backwards: refused. Repeated times: identical rows dropped, different ones refused."""
        unit = self.units["t"]
        t, tf, line = self.t, self.t_file, self.line
        dt = np.diff(t)
        back = np.flatnonzero(dt < 0)
        if back.size:
            k = int(back[0])
            raise self.fail(
                line[k + 1],
                f"t = {_num(tf[k + 1])} {unit} goes backwards from {_num(tf[k])} {unit} at line {line[k]}",
            )
        same_t = np.flatnonzero(dt == 0)
        if not same_t.size:
            return
        a, b = self.v[same_t], self.v[same_t + 1]
        equal = (a == b) | (np.isnan(a) & np.isnan(b))
        identical = np.all(equal, axis=1)
        if not np.all(identical):
            k = int(same_t[~identical][0])
            c = int(np.flatnonzero(~equal[np.flatnonzero(same_t == k)[0]])[0])
            raise self.fail(
                line[k + 1],
                f"t = {_num(tf[k + 1])} {unit} repeats line {line[k]} with a different {self.column(c)}: "
                f"{self.value(c, self.v[k + 1, c])} here, {self.value(c, self.v[k, c])} there; "
                "two readings at one instant: the log does not say which is right",
            )
        k = int(same_t[0])
        if not self.repair:
            raise self.fail(
                line[k + 1], f"duplicate row: same t and values as line {line[k]} (repair=True drops such rows)"
            )
        keep = np.ones(t.size, dtype=bool)
        keep[same_t + 1] = False
        self.note(
            "duplicate_rows",
            int(same_t.size),
            f"row(s) dropped: same time and values as the row before (first at {self.name}:{line[k + 1]})",
        )
        self.t, self.t_file, self.v, self.line = t[keep], tf[keep], self.v[keep], line[keep]
        self.inserted = self.inserted[keep]

    def check_rate_and_length(self) -> None:
        n = self.t.size
        span = f"lines {self.line[0]}–{self.line[-1]}" if n else "no data lines"
        if n >= 2:
            step = float(np.median(np.diff(self.t)))
            rate = 1.0 / step
            if not (MIN_RATE_HZ * (1 - 1e-9) <= rate <= MAX_RATE_HZ * (1 + 1e-9)):
                declared = self.units["t"]
                message = (
                    f"t: median time step {_num(step)} s ({_num(rate)} Hz) with units['t'] = {declared!r} ({span}): "
                    f"the sample rate must be {_num(MIN_RATE_HZ)}–{_num(MAX_RATE_HZ)} Hz"
                )
                for alt, factor in UNITS["t"].items():
                    alt_rate = rate * UNITS["t"][declared] / factor
                    if alt != declared and MIN_RATE_HZ <= alt_rate <= MAX_RATE_HZ:
                        message += f"; the times look like {alt} ({_num(alt_rate)} Hz): pass units={{'t': '{alt}'}}"
                raise self.fail(None, message)
            self.step_s = step
        duration = float(self.t[-1] - self.t[0]) if n >= 2 else 0.0
        if n < MIN_SAMPLES or duration < MIN_DURATION_S:
            raise self.fail(
                None,
                f"too short: {n} samples over {_num(duration)} s ({span}); a ride needs at least "
                f"{MIN_SAMPLES} samples and {_num(MIN_DURATION_S)} s",
            )
        self.max_hole = min(MAX_HOLE_SAMPLES, math.floor(MAX_HOLE_S / self.step_s + 1e-9))

    def fill_gaps(self) -> None:
        """A short gap in t gets rows of NaN at evenly spaced times (interpolated with the non-finite values)."""
        t, line, step = self.t, self.line, self.step_s
        dt = np.diff(t)
        gaps = np.flatnonzero(dt > GAP_STEP_FACTOR * step)
        if not gaps.size:
            return
        missing = np.rint(dt[gaps] / step).astype(int) - 1
        hole = f"{self.max_hole} samples ({_num(self.max_hole * step * 1e3)} ms)"
        for k, m in zip(gaps.tolist(), missing.tolist(), strict=True):
            if m > self.max_hole or not self.repair:
                what = (
                    f"a gap of {_num(dt[k] * 1e3)} ms in t after line {line[k]} (t = {_num(self.t_file[k])} "
                    f"{self.units['t']}): about {m} sample(s) missing at the median step {_num(step * 1e3)} ms"
                )
                if not self.repair:
                    raise self.fail(line[k + 1], f"{what} (repair=True fills gaps of up to {hole})")
                raise self.fail(
                    line[k + 1], f"{what}; only gaps of up to {hole} are filled: the planner needs a continuous ride"
                )
        where = np.repeat(gaps + 1, missing)
        new_t = np.concatenate(
            [t[k] + dt[k] * np.arange(1, m + 1) / (m + 1) for k, m in zip(gaps, missing, strict=True)]
        )
        self.t = np.insert(t, where, new_t)
        self.t_file = np.insert(self.t_file, where, new_t / UNITS["t"][self.units["t"]])
        self.v = np.insert(self.v, where, np.nan, axis=0)
        self.line = np.insert(line, where, 0)
        self.inserted = np.insert(self.inserted, where, True)
        self.note(
            "gap_samples_filled",
            int(missing.sum()),
            f"sample(s) inserted by linear interpolation in {gaps.size} gap(s) (first at {self.name}:"
            f"{line[gaps[0] + 1]}, after line {line[gaps[0]]})",
        )

    def check_nonfinite(self) -> None:
        """Runs of non-finite values (and the rows a gap inserted): short inner runs are kept for interpolation."""
        n = self.t.size
        problems: list[tuple[int, str]] = []
        self.nonfinite_count: dict[str, int] = {}
        first_line = None
        for c, name in enumerate(self.cols):
            bad = ~np.isfinite(self.v[:, c])
            for a, b in _runs(bad):
                original = np.flatnonzero(~self.inserted[a : b + 1]) + a
                if not original.size:
                    continue  # a gap's rows alone: checked by fill_gaps
                r = int(original[0])
                length = b - a + 1
                lo, hi = int(self.line[original[0]]), int(self.line[original[-1]])
                lines = f"line {lo}" if lo == hi else f"lines {lo}–{hi}"
                head = f"{self.column(c)} = {self.cell(r, c)} is not finite"
                if a == 0 or b == n - 1:
                    end = "first" if a == 0 else "last"
                    problems.append(
                        (
                            int(self.line[r]),
                            f"{head} ({lines}, at the {end} sample): values at an end of the log cannot be "
                            "interpolated; "
                            "delete the line(s) so the ride starts later or ends earlier",
                        )
                    )
                elif length > self.max_hole:
                    gap = " together with the samples missing in a gap" if original.size < length else ""
                    problems.append(
                        (
                            int(self.line[r]),
                            f"{head} on {length} consecutive samples ({lines}){gap}; only runs of up to "
                            f"{self.max_hole} samples ({_num(self.max_hole * self.step_s * 1e3)} ms) are interpolated",
                        )
                    )
                elif not self.repair:
                    problems.append(
                        (int(self.line[r]), f"{head} (repair=True interpolates runs of up to {self.max_hole} samples)")
                    )
                self.nonfinite_count[name] = self.nonfinite_count.get(name, 0) + int(original.size)
                first_line = int(self.line[r]) if first_line is None else min(first_line, int(self.line[r]))
        if problems:
            line, message = min(problems)
            raise self.fail(line, message)
        self.nonfinite_first_line = first_line

    def despike(self) -> None:
        """Find isolated outliers against the centred running median; they become holes, interpolated like the
        non-finite values (docs/ride-log.md, rule "spikes")."""
        n = self.t.size
        self.spike_count: dict[str, int] = {}
        problems: list[tuple[int, str]] = []
        first_line = None
        repaired = self.v.copy()
        for c, name in enumerate(self.cols):
            x = self.v[:, c].copy()
            finite = np.isfinite(x)
            x[~finite] = np.interp(self.t[~finite], self.t[finite], x[finite])  # provisional, for the medians
            median = median_filter(x, size=SPIKE_WINDOW, mode="mirror")
            threshold = np.maximum(SPIKE_FLOOR[_quantity(name)], SPIKE_K * _difference_scale(x))
            deviation = np.abs(x - median)
            is_spike = (deviation > threshold) & finite
            spikes = np.flatnonzero(is_spike)
            if not spikes.size:
                continue
            k = int(spikes[0])
            what = (
                f"{self.column(c)} = {self.value(c, x[k])} is a spike: {_num(deviation[k])} {SI_UNIT[_quantity(name)]}"
                f" from the running median of {SPIKE_WINDOW} samples ({self.value(c, median[k])}), threshold "
                f"{_num(threshold[k])} {SI_UNIT[_quantity(name)]}"
            )
            if spikes.size > MAX_SPIKE_FRACTION * n:
                problems.append(
                    (
                        int(self.line[k]),
                        f"{what}; {spikes.size} samples of {name} are spikes, more than {MAX_SPIKE_FRACTION:.0%} of "
                        f"{n}: not isolated outliers (a noisy or wrongly scaled signal?)",
                    )
                )
            elif not self.repair:
                problems.append((int(self.line[k]), f"{what} (repair=True interpolates it from its neighbours)"))
            repaired[spikes, c] = np.nan
            for a, b in _runs(~np.isfinite(repaired[:, c])):  # spikes next to non-finite values: one hole
                if b - a + 1 > self.max_hole and is_spike[a : b + 1].any():
                    lines = self.line[a : b + 1][self.line[a : b + 1] > 0]
                    problems.append(
                        (
                            int(lines[0]),
                            f"{self.column(c)}: spikes and non-finite values make a hole of {b - a + 1} samples "
                            f"(lines {lines[0]}–{lines[-1]}); only holes of up to {self.max_hole} samples are "
                            "interpolated",
                        )
                    )
            self.spike_count[name] = int(spikes.size)
            first_line = int(self.line[k]) if first_line is None else min(first_line, int(self.line[k]))
        if problems:
            line, message = min(problems)
            raise self.fail(line, message)
        self.v = repaired
        self.note_per_column(
            "spikes_repaired",
            self.spike_count,
            "spike(s) replaced by linear interpolation from the neighbours",
            first_line,
        )

    def interpolate_nonfinite(self) -> None:
        for c in range(len(self.cols)):
            x = self.v[:, c]
            bad = ~np.isfinite(x)
            if bad.any():
                x[bad] = np.interp(self.t[bad], self.t[~bad], x[~bad])
        self.note_per_column(
            "nonfinite_repaired",
            self.nonfinite_count,
            "non-finite value(s) interpolated linearly in time",
            self.nonfinite_first_line,
        )

    def check_plausible_units(self) -> None:
        """Magnitudes that only a unit error explains: refused with the unit that fits."""
        cols = self.cols
        omega = [cols.index(c) for c in ("omega_x", "omega_y", "omega_z")]
        accel = [cols.index(c) for c in ("accel_x", "accel_y", "accel_z")]
        declared = self.units["omega"]
        w = np.abs(self.v[:, omega])
        r, j = np.unravel_index(int(np.argmax(w)), w.shape)
        peak = float(w[r, j])
        if peak > MAX_OMEGA_RADPS:
            c = omega[j]
            message = (
                f"{self.column(c)} = {self.value(c, self.v[r, c])}: |ω| above {_num(MAX_OMEGA_RADPS)} rad/s "
                f"({_num(math.degrees(MAX_OMEGA_RADPS))} °/s), which no loader body turns at"
            )
            if declared == "rad/s" and math.radians(peak) <= MAX_OMEGA_RADPS:
                message += "; the values look like deg/s: pass units={'omega': 'deg/s'}"
            raise self.fail(self.line[r] or None, message)

        g = float(np.mean(np.linalg.norm(self.v[:, accel], axis=1))) / G0_MPS2
        low, high = ACCEL_MEAN_RANGE_G
        if not (low <= g <= high):
            declared = self.units["accel"]
            names = ", ".join(self.column(c) for c in accel)
            message = (
                f"{names} (lines {self.line[0]}–{self.line[-1]}): the mean magnitude of the acceleration is "
                f"{_num(g * G0_MPS2)} m/s2 ({_num(g)} g) with units['accel'] = {declared!r}; the specific force of a "
                f"ride (the accelerometer reading, gravity included) averages about 1 g ({_num(low)}–{_num(high)} g "
                "accepted)"
            )
            factor = UNITS["accel"][declared]
            for alt, alt_factor in UNITS["accel"].items():
                if alt != declared and low <= g * alt_factor / factor <= high:
                    message += f"; the values look like {alt}: pass units={{'accel': '{alt}'}}"
            if g < low:
                message += " (or gravity was removed from the log: the ride needs it in)"
            raise self.fail(None, message)

        angles = [cols.index(c) for c in ANGLE_COLUMNS if c in cols]
        if angles:
            a = np.abs(self.v[:, angles])
            r, j = np.unravel_index(int(np.argmax(a)), a.shape)
            if a[r, j] > MAX_ANGLE_RAD:
                c = angles[j]
                message = (
                    f"{self.column(c)} = {self.value(c, self.v[r, c])}: a tilt beyond "
                    f"{_num(math.degrees(MAX_ANGLE_RAD))}° means the loader has overturned"
                )
                if self.units["angle"] == "rad" and math.radians(float(a[r, j])) <= MAX_ANGLE_RAD:
                    message += "; the values look like degrees: pass units={'angle': 'deg'}"
                raise self.fail(self.line[r] or None, message)

    def ride(self) -> Ride:
        v = self.v
        cols = self.cols
        pick = lambda names: v[:, [cols.index(c) for c in names]]  # noqa: E731
        self.meta.update(
            path=str(self.path),
            units=dict(self.units),
            t0_s=float(self.t[0]),
            median_step_s=self.step_s,
            file_lines=self.line.copy(),
            nonfinite_by_column=dict(self.nonfinite_count),
            spikes_by_column=dict(self.spike_count),
        )
        return Ride(
            t=self.t,
            omega=pick(("omega_x", "omega_y", "omega_z")),
            accel=pick(("accel_x", "accel_y", "accel_z")),
            imu_point_m=self.imu_point_m,
            roll=v[:, cols.index("roll")].copy() if "roll" in cols else None,
            pitch=v[:, cols.index("pitch")].copy() if "pitch" in cols else None,
            cab_point_m=self.cab_point_m,
            source=self.path.name,
            repairs=dict(self.repairs),
            warnings=list(self.notes),
            meta=self.meta,
        )
