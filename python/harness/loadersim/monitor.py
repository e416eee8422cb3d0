"""``loadersim monitor``: a terminal view of the live controller's telemetry (``loadersim-controller --live
--telemetry HOST:PORT``, docs/live.md): the state, the latched faults, the counters, the tracking, and a small
moving plot of each length. It reads the JSON datagrams from a socket, or replays a recorded stream (one JSON
object per line); without a terminal it prints a frame per ``every_s`` of telemetry time."""

from __future__ import annotations

import json
import math
import socket
import sys
import time
from collections import deque
from pathlib import Path
from typing import TextIO

__all__ = ["Monitor", "listen", "replay"]

_BARS = "▁▂▃▄▅▆▇█"
_CLEAR = "\x1b[H\x1b[2J"


def sparkline(values, width: int) -> tuple[str, float, float]:
    """The last `width` values as a line of bar characters, with the range it spans."""
    v = [x for x in list(values)[-width:] if x is not None and math.isfinite(x)]
    if not v:
        return "", math.nan, math.nan
    lo, hi = min(v), max(v)
    span = hi - lo if hi > lo else 1.0
    return "".join(_BARS[min(int((x - lo) / span * len(_BARS)), len(_BARS) - 1)] for x in v), lo, hi


def _num(x, fmt: str, scale: float = 1.0) -> str:
    return format(x * scale, fmt) if isinstance(x, int | float) and math.isfinite(x) else "—"


class Monitor:
    """The state of the view: the newest telemetry and a history of the lengths for the plots."""

    def __init__(self, history: int = 60, plot_dt_s: float = 0.1):
        self.latest: dict = {}
        self.history = history  # points in each plot, one per plot_dt_s of telemetry time (6 s)
        self.plot_dt_s = plot_dt_s
        self._plotted_t = -math.inf
        self.s = [deque(maxlen=history), deque(maxlen=history)]
        self.err = [deque(maxlen=500), deque(maxlen=500)]  # for the RMS tracking error, the last 10 s at 50 Hz
        self.received = 0
        self.bad = 0  # datagrams that were no JSON object

    def update(self, text: str | bytes) -> dict | None:
        """Takes one datagram; returns the parsed object, or None (counted) when it is not one."""
        try:
            msg = json.loads(text)
        except (ValueError, UnicodeDecodeError):
            msg = None
        if not isinstance(msg, dict):
            self.bad += 1
            return None
        self.received += 1
        self.latest = msg
        s, ref = msg.get("s") or [None, None], msg.get("s_ref") or [None, None]
        t = msg.get("t_s")
        plot = not isinstance(t, int | float) or t >= self._plotted_t + self.plot_dt_s
        if plot and isinstance(t, int | float):
            self._plotted_t = t
        for i in range(2):
            if plot:
                self.s[i].append(s[i] if i < len(s) else None)
            ok = all(isinstance(x, int | float) for x in (s[i], ref[i]))
            if ok and msg.get("state") == "ENGAGED":
                self.err[i].append(s[i] - ref[i])
        return msg

    def render(self, source: str = "") -> str:
        m = self.latest
        if not m:
            return f"loadersim monitor — waiting for telemetry{' from ' + source if source else ''}\n"
        g = m.get
        faults = ", ".join(g("faults") or []) or "none"
        drops = {k[8:]: v for k, v in m.items() if k.startswith("dropped_") and v}
        dropped = ", ".join(f"{k} {v}" for k, v in drops.items()) or "none"
        jit = g("jitter_us") or [None] * 4
        lat = g("latency_us") or [None] * 3
        gov = g("governed_samples") or [None, None]
        p = g("pressure_pa") or [None] * 4
        s, ref, valve = g("s") or [None] * 2, g("s_ref") or [None] * 2, g("valve") or [None] * 2
        lines = [
            f"loadersim monitor{' — ' + source if source else ''}   t {_num(g('t_s'), '.2f')} s   "
            f"state {g('state', '?')}{'   (final)' if g('final') else ''}",
            f"faults    {faults}",
            f"cues      {g('datagrams', 0)} datagrams, {g('valid', 0)} valid; dropped: {dropped}; "
            f"resets {g('sequence_resets', 0)}, kernel {g('kernel_drops', 0)}, ring {g('ring_drops', 0)}, "
            f"unread at exit {g('unread_at_exit', 0)}, commands {g('commands', 0)}",
            f"loop      late steps {g('late_steps', 0)}, missed periods {g('missed_periods', 0)}; jitter p50/p99/"
            f"p99.9/max {'/'.join(_num(x, '.0f') for x in jit)} us; cue to valve p99 {_num(lat[1], '.1f', 1e-3)} ms",
            f"plan      governed {gov[0]}/{gov[1]}; intensity {_num(g('intensity'), '.2f')}, gain "
            f"{_num(g('cue_gain'), '.2f')}, {'paused' if g('paused') else 'running'}; cue age "
            f"{_num(g('cue_age_s'), '.0f', 1e3)} ms; enable {'on' if g('enable') else 'off'}",
            f"log       drops {g('log_drops', 0)}; telemetry drops {g('telemetry_drops', 0)}",
            f"pressure  1 cap/rod {_num(p[0], '.1f', 1e-5)}/{_num(p[1], '.1f', 1e-5)} bar, 4 cap/rod "
            f"{_num(p[2], '.1f', 1e-5)}/{_num(p[3], '.1f', 1e-5)} bar, supply {_num(g('supply_pa'), '.1f', 1e-5)} bar; "
            f"valves {_num(valve[0], '+.3f')} {_num(valve[1], '+.3f')}",
            f"attitude  roll {_num(g('roll_rad'), '+.2f', 180 / math.pi)}°, pitch "
            f"{_num(g('pitch_rad'), '+.2f', 180 / math.pi)}°",
        ]
        for i, name in enumerate(("s1", "s4")):
            e = self.err[i]
            rms = math.sqrt(sum(x * x for x in e) / len(e)) if e else math.nan
            engaged = g("state") == "ENGAGED" and all(isinstance(x, int | float) for x in (s[i], ref[i]))
            err = s[i] - ref[i] if engaged else math.nan  # the reference means nothing once parked
            lines.append(
                f"{name}        {_num(s[i], '.3f', 1e3)} mm, reference {_num(ref[i], '.3f', 1e3)} mm, error "
                f"{_num(err, '+.3f', 1e3)} mm; RMS error engaged {_num(rms, '.3f', 1e3)} mm"
            )
        for i, name in enumerate(("s1", "s4")):
            line, lo, hi = sparkline(self.s[i], self.history)
            lines.append(f"{name} plot   {_num(lo, '.1f', 1e3)}–{_num(hi, '.1f', 1e3)} mm {line}")
        if self.bad:
            lines.append(f"({self.bad} datagrams were not telemetry)")
        return "\n".join(lines) + "\n"


def _show(mon: Monitor, out: TextIO, source: str, tty: bool) -> None:
    out.write((_CLEAR if tty else "") + mon.render(source) + ("" if tty else "\n"))
    out.flush()


def replay(path: str | Path, *, every_s: float = 1.0, out: TextIO | None = None) -> int:
    """Shows a recorded stream (one JSON object per line): a frame per `every_s` of its t_s, and the last."""
    if not (math.isfinite(every_s) and every_s > 0):
        raise ValueError(f"--every must be a positive number of seconds, got {every_s}")
    out = out or sys.stdout
    mon, next_t = Monitor(), -math.inf
    try:
        text = Path(path).read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as e:
        raise ValueError(f"{path}: cannot read the telemetry ({e})") from e
    for line in text.splitlines():
        if not line.strip():
            continue
        msg = mon.update(line)
        t = msg.get("t_s") if msg else None
        if isinstance(t, int | float) and t >= next_t:
            _show(mon, out, str(path), False)
            next_t = t + every_s
    if mon.received == 0:
        raise ValueError(f"{path}: no telemetry in it ({mon.bad} lines that are no JSON object)")
    _show(mon, out, str(path), False)
    return 0


def listen(
    address: tuple[str, int],
    *,
    record: str | Path | None = None,
    duration_s: float | None = None,
    every_s: float = 1.0,
    out: TextIO | None = None,
) -> int:
    """Shows the telemetry arriving at `address` until the controller's final datagram, `duration_s`, or Ctrl-C.
    On a terminal it redraws ten times a second, data or not, with the age of the newest datagram (a stream that
    stopped shows as such); otherwise it prints a frame per `every_s` of telemetry time, and the last."""
    if duration_s is not None and not (math.isfinite(duration_s) and duration_s > 0):
        raise ValueError(f"--duration must be a positive number of seconds, got {duration_s}")
    if not (math.isfinite(every_s) and every_s > 0):
        raise ValueError(f"--every must be a positive number of seconds, got {every_s}")
    out = out or sys.stdout
    tty = out.isatty()
    mon, where = Monitor(), f"{address[0]}:{address[1]}"
    t_end = time.monotonic() + duration_s if duration_s else math.inf
    next_draw, next_t, last_rx = 0.0, -math.inf, None

    def source() -> str:
        age = "" if last_rx is None else f", newest {time.monotonic() - last_rx:.1f} s ago"
        return where + age

    rec = open(record, "w", encoding="utf-8") if record else None  # closed in the finally below
    try:
        with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as sock:
            sock.bind(address)
            sock.settimeout(0.1)
            _show(mon, out, source(), tty)
            while time.monotonic() < t_end:
                try:
                    data = sock.recv(65536)
                except TimeoutError:
                    data = None
                msg = mon.update(data) if data is not None else None
                if data is not None:
                    last_rx = time.monotonic()
                if rec and msg is not None:
                    rec.write(data.decode() + "\n")
                t = msg.get("t_s") if msg else None
                now = time.monotonic()
                if tty and now >= next_draw:
                    _show(mon, out, source(), tty)
                    next_draw = now + 0.1
                elif not tty and isinstance(t, int | float) and t >= next_t:
                    _show(mon, out, source(), tty)
                    next_t = t + every_s
                if msg and msg.get("final"):
                    break
    except KeyboardInterrupt:
        pass
    finally:
        if rec:
            rec.close()
    _show(mon, out, source(), tty)
    return 0
