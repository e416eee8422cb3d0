"""The live controller's side in Python: the cue sender that replays a ride over UDP to
``loadersim-controller --live`` (docs/live.md), with injected loss, reordering and duplicates for tests.

A cue is one text line, ``seq,t_s,omega_x,omega_y,omega_z,f_x,f_y,f_z`` (rad/s, m/s² at the IMU point, loader
frame), or one 72-byte binary packet, written by the C++ encoder (``_core.binary_packet``)."""

from __future__ import annotations

import socket
import time
from dataclasses import dataclass

import numpy as np

from . import _core
from .ride import Ride

__all__ = ["Impairments", "cue_datagrams", "cue_lines", "impair", "parse_address", "send"]


def parse_address(text: str, option: str = "--to") -> tuple[str, int]:
    """``HOST:PORT`` → (host, port); ValueError naming the option and the text otherwise."""
    host, sep, port = text.rpartition(":")
    if not sep or not host or not port.isdigit() or not 0 < int(port) < 65536:
        raise ValueError(f"{option} {text!r}: expected HOST:PORT")
    return host, int(port)


# A stream that opens at rest: the specific force of a level loader standing still, m/s² (loader frame, z up)
REST_SPECIFIC_FORCE_MPS2 = (0.0, 0.0, 9.81)
# The rest cue that marks the ride's start as a step, this long before the ride's first cue, s: shorter than a
# loop period at the highest controller rate the configuration accepts (20 kHz, 50 µs)
STEP_MARK_S = 1e-5


def cue_datagrams(
    ride: Ride,
    rate_hz: float = 100.0,
    stop_at_s: float | None = None,
    *,
    lead_in_s: float = 0.0,
    format: str = "text",
) -> list[bytes]:
    """The ride as cue datagrams at `rate_hz`, seq from 0 and t_s from 0 (a sender that starts again at 0 is
    recognised as restarted), up to `stop_at_s` of the ride (default: the whole ride); `format` "text" (one line
    each) or "binary" (the 72-byte packet).

    With `lead_in_s` > 0 the stream opens with that long at rest (the platform engages and the cue fades in on
    it), and the ride's first cue is at t_s = lead_in_s. The ride then starts as `plan()` starts it after its own
    lead-in: with a step from rest. One more rest cue, STEP_MARK_S before the ride's first, marks the step; the
    receiver interpolates linearly between cues, and without it would ramp into the ride over one cue period
    (a 100 Hz stream ramps over 10 ms and shifts the attitude for seconds after: docs/live.md, "Lockstep")."""
    if not (np.isfinite(rate_hz) and 1.0 <= rate_hz <= 2000.0):
        raise ValueError(f"--rate-hz must be in [1, 2000], got {rate_hz}")
    if not (np.isfinite(lead_in_s) and 0.0 <= lead_in_s <= 600.0):
        raise ValueError(f"--lead-in-s must be in [0, 600] s, got {lead_in_s}")
    if format not in ("text", "binary"):
        raise ValueError(f"--format must be 'text' or 'binary', got {format!r}")
    r = ride.resample(rate_hz)
    n = r.n if stop_at_s is None else min(r.n, int(np.floor(stop_at_s * rate_hz)) + 1)
    rest = (0.0, 0.0, 0.0, *REST_SPECIFIC_FORCE_MPS2)
    t_rest = list(np.arange(int(np.ceil(lead_in_s * rate_hz - 1e-9))) / rate_hz)
    if lead_in_s > 0 and lead_in_s - STEP_MARK_S > t_rest[-1] + 1e-9:
        t_rest.append(lead_in_s - STEP_MARK_S)
    rows = [(t, rest) for t in t_rest]
    rows += [(lead_in_s + k / rate_hz, (*r.omega[k], *r.accel[k])) for k in range(n)]
    if format == "binary":
        # the time as the text form has it (1 µs), so that both forms carry the same cue
        return [_core.binary_packet(seq, round(t, 6), [float(x) for x in v]) for seq, (t, v) in enumerate(rows)]
    return [(f"{seq},{t:.6f}," + ",".join(f"{x:.9g}" for x in v)).encode() for seq, (t, v) in enumerate(rows)]


def cue_lines(
    ride: Ride, rate_hz: float = 100.0, stop_at_s: float | None = None, *, lead_in_s: float = 0.0
) -> list[bytes]:
    """``cue_datagrams`` in the text form."""
    return cue_datagrams(ride, rate_hz, stop_at_s, lead_in_s=lead_in_s, format="text")


@dataclass
class Impairments:
    """What ``impair`` did to a stream, for a receiver's counters to be checked against."""

    given: int = 0  # datagrams before the impairments
    lost: int = 0  # not sent
    reordered: int = 0  # pairs sent swapped: the older one of each arrives late (out of order)
    duplicated: int = 0  # sent twice in a row (the second a duplicate)

    @property
    def sent(self) -> int:
        return self.given - self.lost + self.duplicated


def impair(
    datagrams: list[bytes], loss: float = 0.0, reorder: float = 0.0, duplicate: float = 0.0, seed: int = 0
) -> tuple[list[bytes], Impairments]:
    """The datagrams as a lossy network would deliver them, deterministic for a `seed`: each is lost with
    probability `loss`; of those left, each is swapped with the next with probability `reorder`, and each one
    not swapped is sent twice with probability `duplicate`. A receiver that orders by seq then counts exactly
    `reordered` datagrams out of order and `duplicated` duplicates. The first datagram is never swapped: a seq 0
    that arrives after seq 1 is a sender that restarted, to the receiver."""
    for name, p in (("--loss", loss), ("--reorder", reorder), ("--duplicate", duplicate)):
        if not (np.isfinite(p) and 0.0 <= p < 1.0):
            raise ValueError(f"{name} must be a probability in [0, 1), got {p}")
    rng = np.random.default_rng(seed)
    kept = [d for d, u in zip(datagrams, rng.random(len(datagrams)), strict=True) if u >= loss]
    what = Impairments(given=len(datagrams), lost=len(datagrams) - len(kept))
    out: list[bytes] = []
    i = 0
    while i < len(kept):
        if 0 < i < len(kept) - 1 and rng.random() < reorder:
            out += [kept[i + 1], kept[i]]
            what.reordered += 1
            i += 2
            continue
        out.append(kept[i])
        if rng.random() < duplicate:
            out.append(kept[i])
            what.duplicated += 1
        i += 1
    return out, what


def _stamp_s(datagram: bytes) -> float | None:
    """The t_s of a cue or pose datagram (text or binary, read by the C++ parser with the default cue limits),
    None for anything else (paced as a command)."""
    return _core.parse_message(datagram).get("t_s")


def send(
    lines: list[bytes],
    to: tuple[str, int],
    rate_hz: float,
    *,
    realtime: bool = True,
    commands_before: tuple[str, ...] = (),
) -> int:
    """Sends `lines` to `to` against absolute deadlines (``realtime``): a cue or pose at its own t_s from the first
    line's (a late one of a reordered pair at once), any other line 1/rate_hz after the one before it. Without
    ``realtime``, as fast as the socket takes them with a short pause every 50 (a lockstep replay). Returns the
    datagrams sent."""
    stamps = [_stamp_s(line) for line in lines]
    due, first = [], next((t for t in stamps if t is not None), 0.0)
    for t in stamps:  # s after the first line
        due.append(t - first if t is not None else (due[-1] + 1.0 / rate_hz if due else 0.0))
    due = list(np.maximum.accumulate(due)) if due else due  # never wait for an older one (reordered)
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
