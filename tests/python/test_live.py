"""loadersim-controller --live on real loopback sockets, started and stopped by each test: the lockstep replay
against the same C++ planner and the simulator, the wall-clock replay against lockstep, a lost cue stream,
garbage, signals, the e-stop and the interlocks (docs/live.md)."""

from __future__ import annotations

import json
import os
import signal
import socket
import subprocess
import time

import numpy as np
import pytest

import loadersim
from loadersim import _core
from loadersim.live import cue_lines, send

RATE_HZ = 100.0
LEAD_IN_S = 2.0  # cues at rest before the ride: the engage (about 0.6 s) and the fade-in happen on them


def _free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _start(exe, root, out, *extra, config=None):
    port = _free_port()
    cmd = [str(exe), "--live", "--config", str(config or root / "configs" / "default.toml"), "--out", str(out)]
    cmd += ["--listen", f"127.0.0.1:{port}", "--no-realtime", *extra]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    time.sleep(0.3)  # the socket is bound before the loop starts; give the process the time to get there
    assert proc.poll() is None, proc.communicate()
    return proc, ("127.0.0.1", port)


def _finish(proc, timeout=60):
    out, err = proc.communicate(timeout=timeout)
    summary = json.loads(next(line for line in out.splitlines() if line.startswith('{"summary"')))["summary"]
    return proc.returncode, summary, out, err


def _log(path):
    with open(path) as f:
        lines = [line for line in f if not line.startswith("#")]
    header = lines[0].strip().split(",")
    data = np.loadtxt(lines[1:], delimiter=",", ndmin=2)
    return {name: data[:, i] for i, name in enumerate(header)}


@pytest.fixture(scope="module")
def shared_machine(tmp_path_factory):
    """A configuration for wall-clock runs on a shared test machine without real-time priority: a stall up to
    0.25 s and a sender pause up to 0.5 s are counted (missed periods, cue age), not stops. The assertions stay on
    what must hold; the tests that are about the watchdog keep the default."""
    path = tmp_path_factory.mktemp("cfg") / "shared.toml"
    path.write_text("[live]\nstall_limit_s = 0.25\ncue_timeout_s = 0.5\n")
    return path


@pytest.fixture(scope="module")
def stall_tolerant(tmp_path_factory):
    """As shared_machine, with the default watchdog: for the test of the watchdog itself."""
    path = tmp_path_factory.mktemp("cfg") / "stall.toml"
    path.write_text("[live]\nstall_limit_s = 0.25\n")
    return path


@pytest.fixture(scope="module")
def ride():
    return loadersim.ride.synthetic(20.0)


def _cues(ride, stop_at_s=None):
    """LEAD_IN_S at rest, then the ride (up to stop_at_s of it), as cue datagrams at RATE_HZ."""
    return cue_lines(ride, RATE_HZ, stop_at_s, lead_in_s=LEAD_IN_S)


@pytest.fixture(scope="module")
def lockstep(exe, root, ride, tmp_path_factory):
    out = tmp_path_factory.mktemp("lockstep") / "live.csv"
    proc, to = _start(exe, root, out, "--lockstep", "--engage")
    lines = _cues(ride)
    sent = send(lines, to, RATE_HZ, realtime=False)
    code, summary, _, err = _finish(proc)
    return {"code": code, "summary": summary, "log": _log(out), "sent": sent, "err": err}


def test_a_lockstep_replay_engages_tracks_and_logs_every_sample(lockstep):
    s, log = lockstep["summary"], lockstep["log"]
    assert lockstep["code"] == 0, lockstep["err"]
    assert s["state"] == "PARKED" and s["faults"] == []  # the stream's end parks it, with nothing latched
    assert s["datagrams"] == lockstep["sent"] == s["valid"] and sum(s["dropped"].values()) == 0
    assert s["log_rows"] == s["samples"] == log["t_s"].size and s["log_drops"] == 0
    np.testing.assert_allclose(log["t_s"], np.arange(log["t_s"].size) / 2000.0, atol=1e-9)  # t_s = k / rate
    # ENGAGED from the end of the engage until the stream ended
    t, state = log["t_s"], log["state"]
    ride_part = (t >= 1.0) & (t <= LEAD_IN_S + 19.9)
    assert np.all(state[ride_part] == 2)


def test_lockstep_equals_the_same_planner_and_simulator_offline(lockstep):
    # the planner's input is the logged cue times its gain; the same C++ planner and the closed loop run offline on
    # it, with the same seed, start (PARKED, engage at 0) and configuration, must give the same lengths
    log = lockstep["log"]
    cfg = loadersim.Config.default()
    sim = loadersim.Simulator(cfg)
    omega = np.column_stack([log["cue_x"] * log["cue_gain"], log["cue_y"] * log["cue_gain"]])
    from loadersim.planner import _LIMIT_KEYS, governor_limits

    planner = _core.Planner()
    lim = {k: list(v) for k, v in governor_limits(cfg).items() if k in _LIMIT_KEYS}
    planner.configure(loadersim.Mechanism.default()._model, cfg.plan, 2000.0, lim)
    out = planner.run(np.ascontiguousarray(omega))
    ref = np.column_stack([log["s1_ref_m"], log["s4_ref_m"]])
    assert np.max(np.abs(out["s"] - ref)) <= 1e-9
    res = sim.run(log["t_s"], out["s"], out["s_dot"], out["s_ddot"], start="parked")
    stop = int(np.argmax(log["state"] == 3)) if np.any(log["state"] == 3) else log["t_s"].size  # up to the park
    s_live = np.column_stack([log["s1_m"], log["s4_m"]])[:stop]
    assert np.max(np.abs(res.s[:stop] - s_live)) <= 1e-9


def test_lockstep_follows_the_offline_plan_of_the_ride(lockstep, ride):
    # against plan() of the ride itself, with plan()'s lead-in as long as the sender's: plan() resamples the 1 kHz
    # ride (cubic) to 2 kHz, the stream interpolates the 100 Hz cues linearly, and both start the ride with a step
    # from rest (the sender marks it: loadersim.live.cue_lines)
    from loadersim.planner import plan

    cfg = loadersim.Config.default()
    cfg.plan.lead_in_s = LEAD_IN_S
    p = plan(ride, cfg=cfg)
    log = lockstep["log"]
    n = min(p.t.size, log["t_s"].size)
    np.testing.assert_allclose(p.t[:n] + LEAD_IN_S, log["t_s"][:n], atol=1e-9)  # the same time base
    m = (log["t_s"][:n] >= 1.0) & (p.t[:n] <= p.t[-1] - 0.5)  # engaged, before the stream's end
    ref_live = np.column_stack([log["s1_ref_m"], log["s4_ref_m"]])[:n][m]
    rms = np.sqrt(np.mean((ref_live - p.reference.s[:n][m]) ** 2, axis=0))
    assert np.all(rms <= 0.05e-3), rms
    print(f"lockstep against plan() of the ride: RMS {1e3 * rms} mm")


def test_the_senders_lead_in_starts_the_ride_as_plan_does(ride):
    # offline, no socket: the cue lines as a Ride, interpolated linearly to the loop rate as the stream does,
    # planned with no lead-in of its own (the lines carry it), against plan() of the ride with LEAD_IN_S
    from loadersim.planner import plan
    from loadersim.ride import Ride

    lines = _cues(ride)
    rows = np.array([[float(x) for x in line.decode().split(",")] for line in lines])
    n_rest = int(LEAD_IN_S * RATE_HZ)
    assert np.array_equal(rows[:, 0], np.arange(rows.shape[0]))  # seq from 0
    assert rows[n_rest, 1] == pytest.approx(LEAD_IN_S - 1e-5, abs=1e-9) and np.all(rows[: n_rest + 1, 2:5] == 0)
    np.testing.assert_allclose(rows[n_rest + 1 :, 1], LEAD_IN_S + np.arange(rows.shape[0] - n_rest - 1) / RATE_HZ)
    cfg = loadersim.Config.default()
    cfg.plan.lead_in_s = LEAD_IN_S
    ref = plan(ride, cfg=cfg).reference.s
    cfg.plan.lead_in_s = 0.0

    def rms_against_plan(r):
        sent = Ride(r[:, 1], r[:, 2:5], r[:, 5:8], ride.imu_point_m, source="the cues sent")
        s = plan(sent.resample(2000.0, method="linear"), cfg=cfg).reference.s
        n = min(s.shape[0], ref.shape[0]) - 1000  # up to 0.5 s before the end
        return np.sqrt(np.mean((s[:n] - ref[:n]) ** 2, axis=0))

    marked, ramped = rms_against_plan(rows), rms_against_plan(np.delete(rows, n_rest, axis=0))
    assert np.all(marked <= 0.005e-3), marked  # the same start: what is left is interpolation
    assert np.all(ramped >= 0.02e-3), ramped  # the 10 ms ramp into the ride shifts the attitude for seconds
    print(f"against plan() of the ride: {1e3 * marked} mm RMS with the step marked, {1e3 * ramped} mm without")


def test_a_wall_clock_replay_stays_engaged_and_matches_lockstep(exe, root, ride, lockstep, tmp_path, shared_machine):
    out = tmp_path / "live.csv"
    proc, to = _start(exe, root, out, "--engage", config=shared_machine)
    lines = _cues(ride)
    sent = send(lines, to, RATE_HZ, realtime=True)
    time.sleep(0.05)
    proc.send_signal(signal.SIGINT)  # park, flush, exit
    code, s, _, err = _finish(proc)
    assert code == 0, err
    assert sent == s["valid"] + sum(s["dropped"].values()) + s["kernel_drops"] + s["ring_drops"] + s["unread_at_exit"]
    assert s["log_drops"] == 0 and s["log_rows"] == s["samples"]
    log = _log(out)
    t, state = log["t_s"], log["state"]
    first_arrival = t[int(np.argmax(log["cue_age_s"] >= 0))]
    ride_part = (t >= 1.0) & (t <= first_arrival + LEAD_IN_S + 19.5)
    assert np.all(state[ride_part] == 2)
    # tracking against the lockstep run: the wall-clock one plays each cue playback_delay_s after it arrived, and
    # the first arrived (cue_age_s from −1 to ≥ 0) some time after the loop started
    ls = lockstep["log"]
    delay = loadersim.Config.default().live.playback_delay_s
    first = t[int(np.argmax(log["cue_age_s"] >= 0))]
    m = (ls["t_s"] >= LEAD_IN_S) & (ls["t_s"] <= LEAD_IN_S + 19.0)
    for key in ("s1_m", "s4_m"):
        wall = np.interp(ls["t_s"][m] + first + delay, t, log[key])
        lock = ls[key][m]
        assert np.sqrt(np.mean((wall - lock) ** 2)) <= 0.02 * np.std(lock), key
    print(f"wall-clock replay: jitter p50/p99/p99.9/max {s['jitter_us']} us, late steps {s['late_steps']}")


def test_a_lost_stream_parks_within_the_timeout_and_latches_cue_lost(exe, root, ride, tmp_path, stall_tolerant):
    out = tmp_path / "live.csv"
    proc, to = _start(exe, root, out, "--engage", "--duration", "16", config=stall_tolerant)
    lines = _cues(ride, stop_at_s=8.0)  # the stream stops at t = 10 s
    send(lines, to, RATE_HZ, realtime=True)
    t_last = time.monotonic()
    code, s, _, err = _finish(proc)
    assert code == 1 and "cue_lost" in s["faults"] and s["state"] == "PARKED", err
    log = _log(out)
    t, state, age = log["t_s"], log["state"], log["cue_age_s"]
    k_park = int(np.argmax(state == 3))
    timeout = loadersim.Config.default().live.cue_timeout_s
    # from the log: the park starts within the timeout plus one sample of the last cue's arrival
    assert age[k_park] <= timeout + 1.0 / 2000 + 1e-9 and age[k_park] > timeout
    # by the wall clock (CLOCK_MONOTONIC in both processes): the last cue left at t_last; the park began, at loop
    # time t[k_park] after the loop's time zero, within the timeout plus 100 ms
    assert s["t0_monotonic_s"] + t[k_park] - t_last <= timeout + 0.1
    # the park is gentle: |a(O_k)| ≤ 0.3 g, from the logged lengths
    mech = loadersim.Mechanism.default()
    parked = int(np.argmax((state == 4) & (t > t[k_park])))
    s_log = np.column_stack([log["s1_m"], log["s4_m"]])[k_park:parked]
    dt = 1.0 / 2000
    sd = np.gradient(s_log, dt, axis=0)
    sdd = np.gradient(sd, dt, axis=0)
    a = mech.motion(s_log, sd, sdd)["a_com"]
    from scipy.signal import butter, sosfiltfilt

    a = sosfiltfilt(butter(2, 50, fs=2000, output="sos"), a, axis=0)  # differentiated sensor-free lengths, 50 Hz
    assert np.max(np.linalg.norm(a, axis=1)) <= 0.3 * 9.81


def test_garbage_is_counted_and_never_crashes(exe, root, tmp_path, shared_machine):
    out = tmp_path / "live.csv"
    proc, to = _start(exe, root, out, "--engage", "--duration", "7", config=shared_machine)
    rng = np.random.default_rng(5)
    n = 0
    t_end = time.monotonic() + 5.0
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as sock:
        while time.monotonic() < t_end:
            size = int(rng.integers(0, 700))
            sock.sendto(rng.bytes(size), to)
            n += 1
    code, s, _, err = _finish(proc)
    assert code == 0, err  # parked at the end, no fault: garbage is never a cue
    assert s["valid"] == 0 and s["datagrams"] + s["kernel_drops"] + s["ring_drops"] >= 0.9 * n
    assert s["datagrams"] == sum(s["dropped"].values())  # every datagram read is counted by reason
    assert s["state"] == "PARKED"


def test_two_signals_hold_and_one_parks_with_a_complete_log(exe, root, ride, tmp_path, shared_machine):
    out = tmp_path / "hold.csv"
    proc, to = _start(exe, root, out, "--engage", config=shared_machine)
    send(_cues(ride)[:300], to, RATE_HZ, realtime=True)
    proc.send_signal(signal.SIGINT)
    time.sleep(0.2)  # two signals at once may arrive as one (a standard signal is not queued)
    proc.send_signal(signal.SIGINT)
    code, s, _, err = _finish(proc)
    assert s["state"] == "HOLD" and code == 1, err  # not parked: the documented code for a stop that is not a park
    log = _log(out)
    assert log["t_s"].size == s["samples"] == s["log_rows"]


def test_the_estop_parks_and_drops_the_enable_within_a_second(exe, root, ride, tmp_path):
    out = tmp_path / "estop.csv"
    proc, to = _start(exe, root, out, "--engage", "--lockstep", "--sim-estop-at", "3.0")
    send(_cues(ride)[:600], to, RATE_HZ, realtime=False)
    code, s, _, err = _finish(proc)
    assert code == 1 and "estop" in s["faults"], err
    log = _log(out)
    t, state, enable = log["t_s"], log["state"], log["enable"]
    k = int(np.argmax(t >= 3.0))
    assert state[k] == 3  # parking from the e-stop's sample
    off = int(np.argmax(enable == 0))
    assert 0 < t[off] - 3.0 <= 1.0
    assert np.all(log["valve1"][off + 1 :] == 0) and np.all(log["valve4"][off + 1 :] == 0)


def test_an_open_door_parks_a_moving_platform(exe, root, ride, tmp_path):
    out = tmp_path / "door.csv"
    proc, to = _start(exe, root, out, "--engage", "--lockstep", "--sim-door-open-at", "3.0")
    send(_cues(ride)[:600], to, RATE_HZ, realtime=False)
    code, s, _, err = _finish(proc)
    assert code == 1 and "interlock" in s["faults"] and s["state"] == "PARKED", err


@pytest.mark.skipif(os.environ.get("LOADERSIM_SKIP_SLOW") == "1", reason="slow")
def test_the_sender_command_line(exe, root, tmp_path):
    out = tmp_path / "send.csv"
    proc, to = _start(exe, root, out, "--lockstep")
    from loadersim.cli import main

    assert main(["send", "--to", f"{to[0]}:{to[1]}", "--duration", "3", "--lockstep"]) == 0
    code, s, _, _ = _finish(proc)
    assert s["valid"] == 301 and s["state"] == "PARKED" and code == 0  # never engaged: no ENGAGE was sent


def test_the_log_rotates_by_size_and_loses_no_row(exe, root, ride, tmp_path):
    out = tmp_path / "rot.csv"
    proc, to = _start(exe, root, out, "--engage", "--lockstep", "--rotate-mb", "0.5")
    send(_cues(ride)[:500], to, RATE_HZ, realtime=False)
    code, s, _, err = _finish(proc)
    assert code == 0, err
    files = [out, *sorted(tmp_path.glob("rot.csv.*"), key=lambda p: int(p.suffix[1:]))]
    assert len(files) == s["log_files"] >= 5
    t = np.concatenate([_log(f)["t_s"] for f in files])  # each file has the header
    assert t.size == s["samples"] and np.allclose(np.diff(t), 5e-4)


def test_a_full_disk_exits_3_naming_the_log(exe, root, ride):
    proc, to = _start(exe, root, "/dev/full", "--engage", "--lockstep")
    send(_cues(ride)[:100], to, RATE_HZ, realtime=False)
    stdout, err = proc.communicate(timeout=60)
    assert proc.returncode == 3 and "/dev/full" in err, err
    assert '"log_drops": 0' in stdout  # the rows were not dropped: their write failed, and that is the error


def test_pose_cues_bypass_the_chain(exe, root, tmp_path):
    out = tmp_path / "pose.csv"
    proc, to = _start(exe, root, out, "--engage", "--lockstep")
    n = 400  # 4 s at 100 Hz: at rest for 2 s, then a 2° roll
    lines = [f"{k + 1},{k / RATE_HZ:.6f},{np.radians(2.0) if k >= 200 else 0.0:.9g},0".encode() for k in range(n)]
    send(lines, to, RATE_HZ, realtime=False)
    code, s, _, err = _finish(proc)
    assert code == 0 and s["valid"] == n, err
    log = _log(out)
    at = (log["t_s"] > 3.6) & (log["t_s"] < 3.95)
    assert np.allclose(log["roll_rad"][at], np.radians(2.0), atol=np.radians(0.05))


def test_a_long_lockstep_replay_waits_for_the_log_and_loses_no_row(exe, root, tmp_path):
    # lockstep runs faster than real time: it waits for the log writer instead of dropping rows
    out = tmp_path / "long.csv"
    proc, to = _start(exe, root, out, "--lockstep", "--engage")
    from loadersim.cli import main

    assert main(["send", "--to", f"{to[0]}:{to[1]}", "--duration", "60", "--lockstep"]) == 0
    code, s, _, err = _finish(proc, timeout=300)
    assert code == 0 and s["log_drops"] == 0 and s["log_rows"] == s["samples"] > 120_000, err


def test_a_refused_cue_does_not_move_lockstep_time(exe, root, tmp_path):
    out = tmp_path / "dup.csv"
    proc, to = _start(exe, root, out, "--lockstep", "--engage")
    lines = [f"{k},{k / RATE_HZ:.6f},0,0,0,0,0,9.81".encode() for k in range(300)]
    lines.insert(150, b"149,20.0,0,0,0,0,0,9.81")  # a duplicate seq with a time far ahead: dropped, and ignored
    send(lines, to, RATE_HZ, realtime=False)
    code, s, _, err = _finish(proc)
    assert code == 0 and s["dropped"]["duplicate"] == 1, err
    assert s["samples"] < 2000 * 5.0  # 3 s of cues and the park, not 20 s


# ---- issue 15: the binary packet, impairments, telemetry and the monitor ----------------------------------------


def _documented_telemetry_keys(root) -> set[str]:
    """The keys of docs/live.md's telemetry table: each backticked name in its first column."""
    import re

    text = (root / "docs" / "live.md").read_text()
    table = text[text.index("## Telemetry") :].split("\n\n")[2]  # the paragraph after the section's first
    keys = set()
    for row in table.splitlines()[2:]:
        keys |= set(re.findall(r"`([a-z_0-9<>]+)`", row.split("|")[1]))
    return {k for k in keys if "<" not in k} | {f"dropped_{r}" for r in _core.drop_reasons()}


STATES = {"OFF", "ENGAGING", "ENGAGED", "PARKING", "PARKED", "HOLD"}


def test_the_binary_packet_is_the_documented_layout_with_zlibs_crc():
    import struct
    import zlib

    values = [0.1, -0.2, 0.03, 0.5, -0.4, 9.81]
    b = _core.binary_packet(7, 12.5, values)
    # the layout written out independently of the C++ encoder: little-endian, packed, CRC over the bytes before it
    body = struct.pack("<IHHId6d", 0x4C534D31, 1, 0, 7, 12.5, *values)
    assert b == body + struct.pack("<I", zlib.crc32(body)) and len(b) == _core.BINARY_PACKET_SIZE == 72
    assert _core.crc32(b"123456789") == zlib.crc32(b"123456789") == 0xCBF43926
    m = _core.parse_message(b)
    assert m == {"kind": "cue", "seq": 7, "t_s": 12.5, "value": values}
    pose = _core.parse_message(_core.binary_packet(8, 1.0, [0.02, -0.01, 0, 0, 0, 0], pose=True))
    assert pose == {"kind": "pose", "seq": 8, "t_s": 1.0, "value": [0.02, -0.01]}
    assert _core.parse_message(b[:-1])["reason"] == "bad_length"
    assert _core.parse_message(b"\xff" + b[1:])["reason"] == "bad_magic"
    assert _core.parse_message(b[:4] + b"\x02" + b[5:])["reason"] == "bad_version"
    assert _core.parse_message(b[:20] + bytes([b[20] ^ 1]) + b[21:])["reason"] == "bad_crc"


def test_text_and_binary_cues_carry_the_same_values(ride):
    from loadersim.live import cue_datagrams

    text = cue_datagrams(ride, RATE_HZ, 2.0, lead_in_s=1.0)
    binary = cue_datagrams(ride, RATE_HZ, 2.0, lead_in_s=1.0, format="binary")
    assert len(text) == len(binary)
    for a, b in zip(text, binary, strict=True):
        ma, mb = _core.parse_message(a), _core.parse_message(b)
        assert ma["seq"] == mb["seq"] and ma["t_s"] == mb["t_s"]
        np.testing.assert_allclose(ma["value"], mb["value"], rtol=1e-8, atol=1e-12)  # text has 9 digits


def test_impairments_are_deterministic_and_accounted():
    from loadersim.live import impair

    data = [f"{k},{k / 100:.6f},0,0".encode() for k in range(5000)]
    out, what = impair(data, 0.05, 0.02, 0.01, seed=3)
    again, same = impair(data, 0.05, 0.02, 0.01, seed=3)
    assert out == again and what == same
    assert len(out) == what.sent == 5000 - what.lost + what.duplicated
    assert 150 < what.lost < 350 and 40 < what.reordered < 160 and 20 < what.duplicated < 80  # 5 %, 2 %, 1 %
    # what a receiver that orders by seq sees: exactly `reordered` late ones and `duplicated` repeats
    last, late, dup = -1, 0, 0
    for d in out:
        seq = int(d.split(b",")[0])
        if seq == last:
            dup += 1
        elif seq < last:
            late += 1
        else:
            last = seq
    assert (late, dup) == (what.reordered, what.duplicated)
    with pytest.raises(ValueError, match="--loss"):
        impair(data, 1.0)


class _TelemetryListener:
    """A UDP socket on a free port, read by a thread into a list, until stop()."""

    def __init__(self):
        import threading

        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4 << 20)
        self.sock.bind(("127.0.0.1", 0))
        self.sock.settimeout(0.2)
        self.address = f"127.0.0.1:{self.sock.getsockname()[1]}"
        self.datagrams: list[bytes] = []
        self._stop = False
        self._thread = threading.Thread(target=self._run, daemon=True)
        self._thread.start()

    def _run(self):
        while not self._stop:
            try:
                self.datagrams.append(self.sock.recv(65536))
            except TimeoutError:
                continue

    def stop(self):
        time.sleep(0.3)
        self._stop = True
        self._thread.join()
        self.sock.close()
        return self.datagrams


@pytest.fixture(scope="module")
def binary_replay(exe, root, ride, tmp_path_factory, shared_machine):
    from loadersim.live import cue_datagrams, impair

    out = tmp_path_factory.mktemp("binary") / "live.csv"
    tel = _TelemetryListener()
    proc, to = _start(exe, root, out, "--engage", "--telemetry", tel.address, config=shared_machine)
    cues = cue_datagrams(ride, RATE_HZ, lead_in_s=LEAD_IN_S, format="binary")
    datagrams, what = impair(cues, loss=0.05, reorder=0.02, duplicate=0.01, seed=15)
    sent = send(datagrams, to, RATE_HZ, realtime=True)
    time.sleep(0.05)
    proc.send_signal(signal.SIGINT)
    code, summary, _, err = _finish(proc)
    telemetry = tel.stop()
    record = out.with_suffix(".jsonl")
    record.write_text("".join(d.decode() + "\n" for d in telemetry))
    return {"code": code, "summary": summary, "log": _log(out), "sent": sent, "what": what, "err": err,
            "telemetry": telemetry, "record": record}  # fmt: skip


def test_a_binary_replay_with_loss_reorder_and_duplicates_is_counted_and_tracks(binary_replay, lockstep):
    r, s, what = binary_replay, binary_replay["summary"], binary_replay["what"]
    assert r["code"] == 0 and s["faults"] == [], r["err"]
    assert r["sent"] == what.sent
    lost_here = s["kernel_drops"] + s["ring_drops"] + s["unread_at_exit"]
    assert s["datagrams"] + lost_here == what.sent
    assert s["sequence_resets"] == 0
    if lost_here == 0:  # every datagram the sender sent was read: the counters are exact
        assert s["valid"] == what.given - what.lost - what.reordered
        assert s["dropped"]["out_of_order"] == what.reordered and s["dropped"]["duplicate"] == what.duplicated
        assert sum(s["dropped"].values()) == what.reordered + what.duplicated
    else:  # datagrams lost on this side: each can remove one valid cue or one drop, and no more
        expected_valid = what.given - what.lost - what.reordered
        assert expected_valid - lost_here <= s["valid"] <= expected_valid + lost_here
        assert what.reordered + what.duplicated - lost_here <= sum(s["dropped"].values())
        assert sum(s["dropped"].values()) <= what.reordered + what.duplicated + lost_here
        print(f"binary replay: {lost_here} datagrams lost on the receiving side (counted)")
    log = r["log"]
    t, state = log["t_s"], log["state"]
    first = t[int(np.argmax(log["cue_age_s"] >= 0))]
    assert np.all(state[(t >= 1.0) & (t <= first + LEAD_IN_S + 19.5)] == 2)  # ENGAGED throughout
    ls = lockstep["log"]
    delay = loadersim.Config.default().live.playback_delay_s
    m = (ls["t_s"] >= LEAD_IN_S) & (ls["t_s"] <= LEAD_IN_S + 19.0)
    for key in ("s1_m", "s4_m"):
        wall = np.interp(ls["t_s"][m] + first + delay, t, log[key])
        lock = ls[key][m]
        rms = np.sqrt(np.mean((wall - lock) ** 2))
        assert rms <= 0.02 * np.std(lock), key
        print(f"binary replay with 5/2/1 % loss/reorder/duplicates, {key}: {100 * rms / np.std(lock):.2f} % of std")


def test_corrupted_packets_are_counted_per_reason(exe, root, ride, tmp_path):
    from loadersim.live import cue_datagrams

    out = tmp_path / "corrupt.csv"
    proc, to = _start(exe, root, out, "--engage", "--lockstep")
    good = cue_datagrams(ride, RATE_HZ, 3.0, lead_in_s=LEAD_IN_S, format="binary")
    rng = np.random.default_rng(4)
    bad = {"bad_crc": 0, "bad_length": 0, "bad_magic": 0, "bad_version": 0}
    stream = []
    for k, b in enumerate(good):
        stream.append(b)
        kind = ("bad_crc", "bad_length", "bad_magic", "bad_version", None)[k % 5]
        if kind == "bad_crc":  # one bit flipped anywhere after the header
            i = int(rng.integers(8, 72))
            stream.append(b[:i] + bytes([b[i] ^ 1 << int(rng.integers(0, 8))]) + b[i + 1 :])
        elif kind == "bad_length":  # cut short, or one byte too many
            stream.append(b[: int(rng.integers(6, 72))] if k % 2 else b + b"\x00")
        elif kind == "bad_magic":
            stream.append(bytes([b[0] ^ 0x80]) + b[1:])
        elif kind == "bad_version":
            stream.append(b[:4] + b"\x02\x00" + b[6:])
        if kind:
            bad[kind] += 1
    send(stream, to, RATE_HZ, realtime=False)
    code, s, _, err = _finish(proc)
    assert code == 0 and s["valid"] == len(good), err
    assert {k: s["dropped"][k] for k in bad} == bad
    assert sum(s["dropped"].values()) == sum(bad.values())


def test_telemetry_parses_carries_the_documented_keys_and_ends_with_the_summary(binary_replay, root):
    s = binary_replay["summary"]
    keys = _documented_telemetry_keys(root)
    assert {"t_s", "state", "faults", "s", "s_ref", "valve", "roll_rad", "jitter_us", "intensity"} <= keys
    msgs = [json.loads(d) for d in binary_replay["telemetry"]]  # every datagram is one JSON object
    assert all(isinstance(m, dict) and set(m) == keys for m in msgs), set(msgs[0]) ^ keys
    # flat: no nested objects; arrays of numbers (PlotJuggler's s[0]) and the faults' names
    assert all(not isinstance(v, dict) for m in msgs for v in m.values())
    assert all(len(d) <= 1472 for d in binary_replay["telemetry"])  # one Ethernet frame each
    assert all(m["state"] in STATES and set(m["faults"]) <= set(_core.fault_names()) for m in msgs)
    t = np.array([m["t_s"] for m in msgs[:-1]])  # the final one is the end's, off the grid
    np.testing.assert_allclose(np.diff(t), 0.02, atol=1e-9)  # 50 Hz of loop time, none lost on loopback
    run_s = s["samples"] / 2000.0
    assert len(msgs) >= 0.9 * run_s * 50 and len(msgs) == s["telemetry_sent"]  # every one sent was received
    final = msgs[-1]
    assert final["final"] and sum(m["final"] for m in msgs) == 1
    assert final["state"] == s["state"] and final["faults"] == s["faults"]
    for key in ("datagrams", "valid", "sequence_resets", "kernel_drops", "ring_drops", "unread_at_exit", "late_steps",
                "missed_periods", "log_drops", "commands", "extrapolated", "held", "engage_refused",
                "governed_samples"):  # fmt: skip
        assert final[key] == s[key], key
    assert {k[8:]: v for k, v in final.items() if k.startswith("dropped_")} == s["dropped"]
    # the same figures: the summary prints them to the µs, the telemetry to 7 digits
    np.testing.assert_allclose(final["jitter_us"], s["jitter_us"], atol=0.5 + 1e-6, rtol=1e-6)
    np.testing.assert_allclose(final["latency_us"], s["latency_us"], atol=0.5 + 1e-6, rtol=1e-6)
    assert s["latency_cues"] > 0.8 * s["valid"]  # the cues after the engage reached the valves, and were timed
    engaged = [m for m in msgs if m["state"] == "ENGAGED"]
    assert engaged and all(m["enable"] and abs(m["roll_rad"]) < 0.2 for m in engaged)


def test_the_monitor_renders_a_recorded_stream_without_a_terminal(binary_replay):
    import io

    from loadersim.monitor import replay

    buf = io.StringIO()
    assert replay(binary_replay["record"], every_s=5.0, out=buf) == 0
    frames = buf.getvalue().split("\n\n")
    s = binary_replay["summary"]
    assert len(frames) >= 4  # one per 5 s of telemetry time, and the last
    last = frames[-2] if not frames[-1].strip() else frames[-1]
    assert f"state {s['state']}" in last and "(final)" in last and "faults    none" in last
    assert f"{s['datagrams']} datagrams, {s['valid']} valid" in last
    assert f"out_of_order {s['dropped']['out_of_order']}" in last
    engaged = next(f for f in frames if "state ENGAGED" in f)
    for name in ("s1", "s4"):
        plot = next(line for line in engaged.splitlines() if line.startswith(f"{name} plot"))
        assert sum(c in "▁▂▃▄▅▆▇█" for c in plot) >= 10  # a moving plot of the length
    # from the command line too, and a file that is no telemetry is refused naming it
    from loadersim.cli import main

    bogus = binary_replay["record"].with_name("bogus.jsonl")
    bogus.write_text("not json\n")
    assert main(["monitor", "--replay", str(bogus)]) == 2


def test_the_monitor_listens_records_and_stops_at_the_final_datagram(binary_replay, tmp_path):
    import io
    import threading

    from loadersim.monitor import listen

    port = _free_port()
    record, buf = tmp_path / "rec.jsonl", io.StringIO()
    done = {}
    th = threading.Thread(
        target=lambda: done.update(code=listen(("127.0.0.1", port), record=record, duration_s=30, out=buf))
    )
    th.start()
    time.sleep(0.3)
    sent = binary_replay["telemetry"][-60:]  # the last 1.2 s of a run, ending with its final datagram
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as sock:
        sock.sendto(b"{not telemetry", ("127.0.0.1", port))
        for d in sent:
            sock.sendto(d, ("127.0.0.1", port))
            time.sleep(0.002)
    th.join(timeout=10)
    assert not th.is_alive() and done["code"] == 0  # it stopped at the final datagram, long before 30 s
    assert record.read_text().splitlines() == [d.decode() for d in sent]  # recorded as received, the bad one not
    text = buf.getvalue()
    assert "(final)" in text and "(1 datagrams were not telemetry)" in text
    assert f"127.0.0.1:{port}, newest" in text  # the age of the newest datagram is shown
