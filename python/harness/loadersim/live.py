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


def cue_lines(ride: Ride, rate_hz: float = 100.0, stop_at_s: float | None = None) -> list[bytes]:
    """The ride as cue datagrams at `rate_hz`, seq and t_s from 0 (a sender that starts again at 0 is recognised
    as restarted), up to `stop_at_s` (default: the whole ride)."""
    if not (np.isfinite(rate_hz) and 1.0 <= rate_hz <= 2000.0):
        raise ValueError(f"--rate-hz must be in [1, 2000], got {rate_hz}")
    r = ride.resample(rate_hz)
    n = r.n if stop_at_s is None else min(r.n, int(np.floor(stop_at_s * rate_hz)) + 1)
    t = np.arange(n) / rate_hz
    w, f = r.omega[:n], r.accel[:n]
    return [(f"{k + 1},{t[k]:.6f}," + ",".join(f"{x:.9g}" for x in (*w[k], *f[k]))).encode() for k in range(n)]


def send(
    lines: list[bytes],
    to: tuple[str, int],
    rate_hz: float,
    *,
    realtime: bool = True,
    commands_before: tuple[str, ...] = (),
) -> int:
    """Sends `lines` to `to`, one every 1/rate_hz s against absolute deadlines (``realtime``), or as fast as the
    socket takes them with a short pause every 50 (a lockstep replay). Returns the datagrams sent."""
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
                delay = t0 + (k + 1) / rate_hz - time.monotonic()
                if delay > 0:
                    time.sleep(delay)
            elif k % 50 == 49:
                time.sleep(0.002)  # let a lockstep receiver drain its socket buffer
    return sent
