"""The live controller's published figures (issue 15), measured on this machine, never asserted.

    .venv/bin/python bench/bench_live.py [--seconds 60] [--skip-jitter] [--skip-phase] [--json FILE]

1. Wake-up jitter p50 / p99 / p99.9 / max over `--seconds` of a 100 Hz cue stream (the default synthetic ride),
   with SCHED_FIFO and mlockall, then without (`--no-realtime`); the CPU use of the binary in each run (user +
   system time of all its threads over the wall time), with the telemetry on at 50 Hz to a local socket.
2. Latency from a cue's arrival (the kernel's receive time) to the first valve command it enters, p50 / p99 /
   max: from the same runs, and from a run with `playback_delay_s = 0`. With the default 20 ms playback delay a
   100 Hz cue enters the interpolation as its upper point 20 − 10 = 10 ms after it arrived, by design; with no
   delay the stream extrapolates from the newest cue, which enters the next sample.
3. Latency from a cue to the measured motion: pose cues, roll and pitch sinusoids at 1, 2, 4 and 8 Hz, sent at
   100 Hz against absolute deadlines; the attitude from the measured lengths; the delay is the phase of the
   response against the cue at the cue's frequency (least squares), in ms, with the amplitude ratio.

Runs the binary built by scripts/test.sh (build/cpp/cpp/cli/loadersim-controller, or $LOADERSIM_CPP_BUILD).
"""

from __future__ import annotations

import argparse
import json
import os
import signal
import socket
import subprocess
import tempfile
import threading
import time
from pathlib import Path

import numpy as np

import loadersim
from loadersim import _core
from loadersim.live import cue_datagrams, send

ROOT = Path(__file__).resolve().parents[1]
EXE = Path(os.environ.get("LOADERSIM_CPP_BUILD", ROOT / "build" / "cpp")) / "cpp" / "cli" / "loadersim-controller"
CONFIG = ROOT / "configs" / "default.toml"
RATE_HZ = 100.0


def _free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _run(datagrams_or_fn, *, realtime: bool, config: Path = CONFIG, out: Path) -> dict:
    port = _free_port()
    tel = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)  # the telemetry goes somewhere real, and is drained
    tel.bind(("127.0.0.1", 0))
    tel.settimeout(0.2)
    received = [0]
    stop = threading.Event()

    def drain():
        while not stop.is_set():
            try:
                tel.recv(65536)
                received[0] += 1
            except TimeoutError:
                pass

    th = threading.Thread(target=drain, daemon=True)
    th.start()
    cmd = [str(EXE), "--live", "--config", str(config), "--out", str(out), "--listen", f"127.0.0.1:{port}", "--engage"]
    cmd += ["--telemetry", f"127.0.0.1:{tel.getsockname()[1]}"]
    if not realtime:
        cmd.append("--no-realtime")
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    time.sleep(0.3)
    sender_t0 = datagrams_or_fn(("127.0.0.1", port))
    time.sleep(0.05)
    proc.send_signal(signal.SIGINT)
    stdout, stderr = proc.communicate(timeout=120)
    time.sleep(0.3)
    stop.set()
    th.join()
    tel.close()
    line = next(x for x in stdout.splitlines() if x.startswith('{"summary"'))
    summary = json.loads(line)["summary"]
    summary["stderr"] = stderr.strip()
    summary["sender_t0"] = sender_t0
    summary["telemetry_received"] = received[0]
    summary["realtime_refused"] = "SCHED_FIFO not permitted" in stderr
    return summary


def jitter_runs(seconds: float, tmp: Path) -> list[dict]:
    ride = loadersim.ride.synthetic(seconds)
    cues = cue_datagrams(ride, RATE_HZ, lead_in_s=1.0)
    rows = []
    zero_delay = tmp / "zero_delay.toml"
    zero_delay.write_text("[live]\nplayback_delay_s = 0.0\n")
    for label, realtime, config in (
        ("SCHED_FIFO + mlockall", True, CONFIG),
        ("normal priority (--no-realtime)", False, CONFIG),
        ("SCHED_FIFO, playback_delay_s = 0", True, zero_delay),
    ):
        s = _run(lambda to: send(cues, to, RATE_HZ) and None, realtime=realtime, config=config, out=tmp / "j.csv")
        if realtime and s["realtime_refused"]:
            label += " (refused: ran at normal priority)"
        rows.append(
            {
                "run": label,
                "telemetry_sent_received": [s["telemetry_sent"], s["telemetry_received"]],
                "wall_s": s["wall_s"],
                "jitter_us": s["jitter_us"],
                "latency_us": s["latency_us"],
                "cpu_percent": 100.0 * s["cpu_s"] / s["wall_s"],
                "late_steps": s["late_steps"],
                "missed_periods": s["missed_periods"],
                "faults": s["faults"],
                "stderr": s["stderr"],
            }
        )
        print(json.dumps(rows[-1]))
    return rows


def _pose_sender(f_hz: float, amp_rad: float, lead_s: float, seconds: float):
    n = int((lead_s + seconds) * RATE_HZ)

    def go(to):
        with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
            t0 = time.monotonic()
            for k in range(n):
                t = k / RATE_HZ
                w = 2 * np.pi * f_hz * (t - lead_s)
                roll, pitch = (amp_rad * np.sin(w), amp_rad * np.sin(w)) if t >= lead_s else (0.0, 0.0)
                s.sendto(_core.binary_packet(k, t, [roll, pitch, 0, 0, 0, 0], pose=True), to)
                delay = t0 + (k + 1) / RATE_HZ - time.monotonic()
                if delay > 0:
                    time.sleep(delay)
        return t0

    return go


def _phase(t, y, f_hz):
    """Amplitude and phase of y at f_hz: y ≈ a·sin(ωt + φ) + c, least squares."""
    w = 2 * np.pi * f_hz
    a = np.column_stack([np.sin(w * t), np.cos(w * t), np.ones_like(t)])
    (p, q, _), *_ = np.linalg.lstsq(a, y, rcond=None)
    return float(np.hypot(p, q)), float(np.arctan2(q, p))


def phase_runs(tmp: Path, realtime: bool) -> list[dict]:
    mech = loadersim.Mechanism.default()
    rows = []
    lead_s, seconds = 2.0, 4.0
    for f_hz, amp_deg in ((1.0, 1.0), (2.0, 0.5), (4.0, 0.25), (8.0, 0.12)):
        amp = np.radians(amp_deg)
        out = tmp / f"phase{f_hz:g}.csv"
        s = _run(_pose_sender(f_hz, amp, lead_s, seconds), realtime=realtime, out=out)
        with open(out) as fh:
            lines = [x for x in fh if not x.startswith("#")]
        head = lines[0].strip().split(",")
        data = np.loadtxt(lines[1:], delimiter=",")
        col = {k: data[:, i] for i, k in enumerate(head)}
        pose = mech.forward(np.column_stack([col["s1_measured_m"], col["s4_measured_m"]]))
        # the cue's own time: the sender's clock started at sender_t0 (CLOCK_MONOTONIC, as the loop's t0)
        t_cue = col["t_s"] + s["t0_monotonic_s"] - s["sender_t0"] - lead_s  # s since the sinusoid began, per sample
        m = (t_cue >= 1.0) & (t_cue <= seconds - 0.2)  # steady state, before the stream ends
        row = {"f_hz": f_hz, "amplitude_deg": amp_deg, "governed_samples": s["governed_samples"], "faults": s["faults"]}
        for name, y in (("roll", pose.roll), ("pitch", pose.pitch)):
            a, phi = _phase(t_cue[m], y[m], f_hz)  # the cue is amp·sin(ω t_cue): phase 0
            lag = (-phi) % (2 * np.pi)
            row[f"{name}_delay_ms"] = 1e3 * lag / (2 * np.pi * f_hz)
            row[f"{name}_gain"] = a / amp
        rows.append(row)
        print(json.dumps(row))
    return rows


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=60.0)
    ap.add_argument("--skip-jitter", action="store_true")
    ap.add_argument("--skip-phase", action="store_true")
    ap.add_argument("--json", help="write the figures here")
    args = ap.parse_args()
    if not EXE.exists():
        raise SystemExit(f"{EXE}: not built (run ./scripts/test.sh)")
    res = {"date": time.strftime("%Y-%m-%d"), "cpus": os.cpu_count()}
    with tempfile.TemporaryDirectory() as d:
        tmp = Path(d)
        if not args.skip_jitter:
            res["jitter"] = jitter_runs(args.seconds, tmp)
        if not args.skip_phase:
            res["phase"] = phase_runs(tmp, realtime=True)
    if args.json:
        Path(args.json).write_text(json.dumps(res, indent=2) + "\n")


if __name__ == "__main__":
    main()
