"""The live controller's side in Python: the cue sender that replays a ride over UDP, in the text form that
``loadersim-controller --live`` reads (docs/live.md). One datagram is one line:
``seq,t_s,omega_x,omega_y,omega_z,f_x,f_y,f_z`` (rad/s, m/s² at the IMU point, loader frame)."""

from __future__ import annotations

import socket
import time

import numpy as np

from .ride import Ride

__all__ = ["cue_lines", "parse_address", "send"]


def parse_address(text: str) -> tuple[str, int]:
    """``HOST:PORT`` → (host, port); ValueError naming the text otherwise."""
    host, sep, port = text.rpartition(":")
    if not sep or not host or not port.isdigit() or not 0 < int(port) < 65536:
        raise ValueError(f"--to {text!r}: expected HOST:PORT")
    return host, int(port)


# A stream that opens at rest: the specific force of a level loader standing still, m/s² (loader frame, z up)
REST_SPECIFIC_FORCE_MPS2 = (0.0, 0.0, 9.81)
# The rest cue that marks the ride's start as a step, this long before the ride's first cue, s: shorter than a
# loop period at the highest controller rate the configuration accepts (20 kHz, 50 µs)
STEP_MARK_S = 1e-5


def cue_lines(
    ride: Ride, rate_hz: float = 100.0, stop_at_s: float | None = None, *, lead_in_s: float = 0.0
) -> list[bytes]:
    """The ride as cue datagrams at `rate_hz`, seq from 0 and t_s from 0 (a sender that starts again at 0 is
    recognised as restarted), up to `stop_at_s` of the ride (default: the whole ride).

    With `lead_in_s` > 0 the stream opens with that long at rest (the platform engages and the cue fades in on
    it), and the ride's first cue is at t_s = lead_in_s. The ride then starts as `plan()` starts it after its own
    lead-in: with a step from rest. One more rest cue, STEP_MARK_S before the ride's first, marks the step; the
    receiver interpolates linearly between cues, and without it would ramp into the ride over one cue period
    (a 100 Hz stream ramps over 10 ms and shifts the attitude for seconds after: docs/live.md, "Lockstep")."""
    if not (np.isfinite(rate_hz) and 1.0 <= rate_hz <= 2000.0):
        raise ValueError(f"--rate-hz must be in [1, 2000], got {rate_hz}")
    if not (np.isfinite(lead_in_s) and 0.0 <= lead_in_s <= 600.0):
        raise ValueError(f"--lead-in-s must be in [0, 600] s, got {lead_in_s}")
    r = ride.resample(rate_hz)
    n = r.n if stop_at_s is None else min(r.n, int(np.floor(stop_at_s * rate_hz)) + 1)
    rest = (0.0, 0.0, 0.0, *REST_SPECIFIC_FORCE_MPS2)
    t_rest = list(np.arange(int(np.ceil(lead_in_s * rate_hz - 1e-9))) / rate_hz)
    if lead_in_s > 0 and lead_in_s - STEP_MARK_S > t_rest[-1] + 1e-9:
        t_rest.append(lead_in_s - STEP_MARK_S)
    rows = [(t, rest) for t in t_rest]
    rows += [(lead_in_s + k / rate_hz, (*r.omega[k], *r.accel[k])) for k in range(n)]
    return [(f"{seq},{t:.6f}," + ",".join(f"{x:.9g}" for x in v)).encode() for seq, (t, v) in enumerate(rows)]


def _stamp_s(line: bytes) -> float | None:
    """The t_s of a cue or pose datagram, None for a command."""
    fields = line.split(b",", 2)
    try:
        return float(fields[1]) if len(fields) == 3 else None
    except ValueError:
        return None


def send(
    lines: list[bytes],
    to: tuple[str, int],
    rate_hz: float,
    *,
    realtime: bool = True,
    commands_before: tuple[str, ...] = (),
) -> int:
    """Sends `lines` to `to` against absolute deadlines (``realtime``): a cue or pose at its own t_s from the first
    line's, any other line 1/rate_hz after the one before it. Without ``realtime``, as fast as the socket takes
    them with a short pause every 50 (a lockstep replay). Returns the datagrams sent."""
    stamps = [_stamp_s(line) for line in lines]
    due, first = [], next((t for t in stamps if t is not None), 0.0)
    for t in stamps:  # s after the first line
        due.append(t - first if t is not None else (due[-1] + 1.0 / rate_hz if due else 0.0))
    sent = 0
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        for c in commands_before:
            s.sendto(c.encode(), to)
            sent += 1
        t0 = time.monotonic()
        for k, line in enumerate(lines):
            s.sendto(line, to)
            sent += 1
            if realtime and k + 1 < len(lines):  # no wait after the last: the caller times the end
                delay = t0 + due[k + 1] - time.monotonic()
                if delay > 0:
                    time.sleep(delay)
            elif k % 50 == 49:
                time.sleep(0.002)  # let a lockstep receiver drain its socket buffer
    return sent
