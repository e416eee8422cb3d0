"""loadersim-controller: a good run, each bad input ending with exit code 2 and one line naming file, line and
column, a faulted run ending with 1, a lost log or summary with 3, and the binary on PATH after `pip install`. The
binary is built by scripts/test.sh (needs libtomlplusplus-dev) before pytest runs."""

import subprocess
from pathlib import Path

import numpy as np
import pytest

import loadersim


def write_reference(path: Path, header: str, rows) -> Path:
    path.write_text(header + "\n" + "".join(",".join(str(v) for v in r) + "\n" for r in rows))
    return path


def good_rows(kind: str):
    t = np.arange(0, 1.0, 0.01)
    roll, pitch = np.radians(4) * np.sin(2 * np.pi * t), np.radians(3) * np.sin(2 * np.pi * t + 0.5)
    if kind == "rp":
        return list(zip(t, roll, pitch, strict=True))
    s = loadersim.Mechanism.default().inverse(roll, pitch)
    return list(zip(t, s[:, 0], s[:, 1], strict=True))


def run(exe, root, ref: Path, out: Path, config: Path | None = None):
    cfg = config or root / "configs" / "default.toml"
    return subprocess.run(
        [str(exe), "--config", str(cfg), "--reference", str(ref), "--out", str(out)], capture_output=True, text=True
    )


@pytest.mark.parametrize(("kind", "header"), [("s", "t,s1,s4"), ("rp", "t,roll,pitch")])
def test_good_run_writes_the_log_and_a_summary(exe, root, tmp_path, kind, header):
    ref = write_reference(tmp_path / "ref.csv", header, good_rows(kind))
    out = tmp_path / "log.csv"
    r = run(exe, root, ref, out)
    assert r.returncode == 0, r.stderr
    assert "RMS tracking error" in r.stdout and "peak hydraulic power" in r.stdout and "final state ENGAGED" in r.stdout
    lines = out.read_text().splitlines()
    assert lines[0].startswith("# loadersim-controller ")
    assert "fnv1a64" in lines[1]
    data = np.loadtxt(out, delimiter=",", comments="#", skiprows=5)
    assert data.shape[1] == 29 and data.shape[0] == 1981  # 0.99 s at 2 kHz, both ends included
    # tracking error on the logged columns
    assert np.sqrt(np.mean((data[200:, 5] - data[200:, 1]) ** 2)) < 0.5e-3


BAD = [
    ("bad header", "t,x,y", [(0, 0.5, 0.5)], ":1:1", "header must be"),
    ("too few columns", "t,s1,s4", [(0, 0.5, 0.5), (0.01, 0.5)], ":3:1", "expected 3 columns"),
    ("not a number", "t,s1,s4", [(0, 0.5, 0.5), (0.01, "abc", 0.5)], ":3:2", "column 's1' is not a decimal number"),
    ("a hex float", "t,s1,s4", [(0, 0.5, 0.5), (0.01, "0x1p-1", 0.5)], ":3:2", "is not a decimal number: '0x1p-1'"),
    ("a leading plus", "t,s1,s4", [(0, 0.5, 0.5), (0.01, "+0.5", 0.5)], ":3:2", "is not a decimal number: '+0.5'"),
    (
        "an embedded NUL",
        "t,s1,s4",
        [(0, 0.5, 0.5), (0.01, "0.5\x00junk", 0.5)],
        ":3:2",
        "a control byte (0x00) at byte 9 of the line",
    ),
    (
        "a control byte",
        "t,s1,s4",
        [(0, 0.5, 0.5), (0.01, "0.5", "\x070.5")],
        ":3:3",
        "a control byte (0x07) at byte 10 of the line",
    ),
    ("not finite", "t,s1,s4", [(0, 0.5, 0.5), (0.01, 0.5, "inf")], ":3:3", "column 's4' is not finite"),
    (
        "time not increasing",
        "t,s1,s4",
        [(0, 0.5, 0.5), (0.01, 0.5, 0.5), (0.01, 0.5, 0.5)],
        ":4:1",
        "time must increase strictly",
    ),
    ("outside the workspace", "t,roll,pitch", [(0, 0.0, 0.0), (0.01, 0.2, 0.0)], ":3:2", "outside the workspace"),
    ("lengths not assemblable", "t,s1,s4", [(0, 0.5, 0.5), (0.01, 3.0, 0.5)], ":3:2", "cannot be assembled"),
    ("trailing comma", "t,s1,s4", [(0, 0.5, 0.5), (0.01, 0.5, "0.5,")], ":3:1", "expected 3 columns"),
    ("shorter than two periods", "t,s1,s4", [(0, 0.5, 0.5), (0.0005, 0.5, 0.5)], "", "must cover at least two"),
    ("absurdly long", "t,s1,s4", [(0, 0.5, 0.5), (1e12, 0.5, 0.5)], "", "(1800 s at this rate)"),
    ("beyond a double", "t,s1,s4", [(0, 0.5, 0.5), ("1e400", 0.5, 0.5)], ":3:1", "column 't' is not finite"),
    ("one sample", "t,s1,s4", [(0, 0.5, 0.5)], ":2:1", "at least 2 samples"),
]


@pytest.mark.parametrize(("what", "header", "rows", "where", "fragment"), BAD, ids=[b[0] for b in BAD])
def test_each_bad_reference_ends_with_one_clear_line(exe, root, tmp_path, what, header, rows, where, fragment):
    ref = write_reference(tmp_path / "ref.csv", header, rows)
    r = run(exe, root, ref, tmp_path / "log.csv")
    assert r.returncode == 2
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1, r.stderr
    assert lines[0].startswith(f"{ref}{where}: ") and fragment in lines[0], lines[0]
    assert not (tmp_path / "log.csv").exists()  # nothing ran


@pytest.mark.parametrize(
    ("text", "where", "fragment"),
    [
        ("[controller]\nrate_hz = 300.0\n", ":2:", "controller.rate_hz: must be in [1000, 20000] Hz, got 300"),
        ("[hydraulics.actuator1.cylinder]\nrod_m = 0.07\n", ":2:", "hydraulics.actuator1.cylinder.rod_m"),
        ("[mechanism.platform]\nmass_kg = -3.0\n", ":2:", "mechanism.platform.mass_kg"),
        ("[simulation]\nseeds = 3\n", ":2:", "simulation.seeds: unknown key"),
        ("[mechanism\n", ":1:", "not valid TOML"),
        # a soft limit is derived or given, never both, and 0 is a length, not "the default"
        ("[supervisor]\nsoft_max_m = [0.56, 0.0]\n", ":2:", "soft_max_m[0]: is given while supervisor.soft_limits"),
        ('[supervisor]\nsoft_limits = "explicit"\n', ":1:", "soft_min_m[0]: must lie inside the end stops"),
    ],
)
def test_bad_config_ends_with_one_clear_line(exe, root, tmp_path, text, where, fragment):
    cfg = tmp_path / "c.toml"
    cfg.write_text(text)
    ref = write_reference(tmp_path / "ref.csv", "t,s1,s4", good_rows("s"))
    r = run(exe, root, ref, tmp_path / "log.csv", config=cfg)
    assert r.returncode == 2
    line = r.stderr.strip()
    assert line.startswith(f"{cfg}{where}") and fragment in line, line


def test_the_cpp_and_python_readers_agree(exe, root, tmp_path):
    """Two readers of one schema: the binary's (toml++) and Python's, on the shipped file and on a changed one."""
    import json

    changed = tmp_path / "changed.toml"
    changed.write_text(
        "[mechanism.platform]\nmass_kg = 340.0\n[hydraulics.actuator4.valve]\nbandwidth_hz = 140.0\n"
        "[controller]\nfeedforward = false\n[controller.actuator1]\nkp = 1.5e6\n[simulation]\nseed = 7\n"
        "[truth]\npayload = 1.1\nvalve_bandwidth = 0.8\ndisplacement_offset_m = [2e-4, -1e-4]\n"
        '[supervisor]\nend_stop_overtravel_m = 0.001\nsoft_limits = "explicit"\nsoft_min_m = [0.4564, 0.4618]\n'
        "soft_max_m = [0.6205, 0.5369]\n"
        "[sensors]\ndisplacement_offset_m = [1e-3, 0.0]\n"
    )
    for path in (root / "configs" / "default.toml", changed):
        r = subprocess.run([str(exe), "--config", str(path), "--print-config"], capture_output=True, text=True)
        assert r.returncode == 0, r.stderr
        cpp = json.loads(r.stdout)
        py = loadersim.Config.from_toml(path).to_dict()
        # one writer, 17 digits: every section, every key, every double exactly
        assert cpp == py


def test_a_reference_cut_off_in_a_number_is_refused(exe, root, tmp_path):
    # the last line has no newline: the file may have been cut off in the middle of a number ("0.6" of "0.61")
    ref = tmp_path / "cut.csv"
    ref.write_text("t,s1,s4\n0,0.5,0.5\n0.01,0.5,0.5\n0.02,0.5,0.6")
    r = run(exe, root, ref, tmp_path / "log.csv")
    expected = f"{ref}:4:1: no newline at the end of the file: it may be cut off (every line ends with one)"
    assert r.returncode == 2 and r.stderr.strip() == expected
    assert not (tmp_path / "log.csv").exists()


def test_out_of_memory_is_one_line_and_exit_2_not_an_abort(exe, root, tmp_path):
    # 30 min of reference, the longest accepted at 2 kHz, under a 600 MB address-space limit: the run's buffers
    # (about 0.9 GB) cannot be had, and std::bad_alloc ends at main as exit code 2 with one line
    import resource

    t = np.arange(0, 1800.0, 0.05)
    ref = tmp_path / "long.csv"
    ref.write_text("t,s1,s4\n" + "".join(f"{x:.2f},0.5,0.5\n" for x in t))

    def limit():
        resource.setrlimit(resource.RLIMIT_AS, (600 << 20, 600 << 20))

    cfg = root / "configs" / "default.toml"
    r = subprocess.run(
        [str(exe), "--config", str(cfg), "--reference", str(ref), "--out", str(tmp_path / "log.csv")],
        capture_output=True,
        text=True,
        preexec_fn=limit,
    )
    assert r.returncode == 2 and r.stderr.strip().endswith("out of memory (an input too large for this machine?)")


def test_a_reference_from_a_pipe_and_a_config_past_its_limit(exe, root, tmp_path):
    cfg = root / "configs" / "default.toml"
    text = "t,s1,s4\n" + "".join(f"{t:.2f},0.5,0.5\n" for t in np.arange(0, 0.5, 0.01))
    r = subprocess.run(
        [str(exe), "--config", str(cfg), "--reference", "/dev/stdin", "--out", str(tmp_path / "log.csv")],
        input=text, capture_output=True, text=True,
    )  # fmt: skip
    assert r.returncode == 0, r.stderr  # a pipe has no size: it is read to its end
    big = tmp_path / "big.toml"
    big.write_text("# " + "x" * (1 << 20) + "\n")
    r = subprocess.run([str(exe), "--config", str(big), "--print-config"], capture_output=True, text=True)
    assert r.returncode == 2 and r.stderr.strip().startswith(f"{big}: ") and "a configuration is at most" in r.stderr


def test_empty_reference_file(exe, root, tmp_path):
    ref = tmp_path / "empty.csv"
    ref.write_text("# only a comment\n")
    r = run(exe, root, ref, tmp_path / "log.csv")
    assert r.returncode == 2 and r.stderr.startswith(f"{ref}:") and "no header line" in r.stderr


def test_usage_and_version(exe):
    assert subprocess.run([str(exe), "--version"], capture_output=True, text=True).stdout.startswith(
        "loadersim-controller "
    )
    r = subprocess.run([str(exe)], capture_output=True, text=True)
    assert r.returncode == 2 and "usage" in r.stderr


def test_a_gain_file_round_trips_into_the_cpp_controller(exe, root, tmp_path):
    """Python writes a gain file; the binary's --gains and Python's with_gains read the same controller."""
    import json

    cfg = loadersim.Config.default()
    axes = list(cfg.controller.axis)
    axes[0].position.kp, axes[1].force_gain_per_n, axes[1].flow_ff_gain = 2.345678901234e6, 1.25e-5, 0.9
    cfg.controller.axis = axes
    # id_feedforward, not feedforward: without the feed-forward the loop lags the 1 Hz reference past the
    # following-error bound, and that run faults (exit 1)
    cfg.controller.id_feedforward = False
    gains = cfg.write_gains(tmp_path / "gains.toml")
    config = root / "configs" / "default.toml"
    r = subprocess.run(
        [str(exe), "--config", str(config), "--gains", str(gains), "--print-config"], capture_output=True, text=True
    )
    assert r.returncode == 0, r.stderr
    cpp = json.loads(r.stdout)
    py = loadersim.Config.from_toml(config).with_gains(gains).to_dict()
    assert cpp["controller"] == py["controller"] == cfg.to_dict()["controller"]
    assert cpp["controller"]["actuator1"]["kp"] == 2.345678901234e6 and cpp["controller"]["id_feedforward"] is False
    assert cpp["hydraulics"] == py["hydraulics"]  # the rest comes from the configuration, untouched
    # the run uses them: a log with the gain file equals a log with the same gains written into a full config
    ref = write_reference(tmp_path / "ref.csv", "t,s1,s4", good_rows("s"))
    full = loadersim.Config.from_toml(config).with_gains(gains).to_toml(tmp_path / "full.toml")
    a = subprocess.run(
        [
            str(exe),
            "--config",
            str(config),
            "--gains",
            str(gains),
            "--reference",
            str(ref),
            "--out",
            str(tmp_path / "a.csv"),
        ],
        capture_output=True,
        text=True,
    )
    b = run(exe, root, ref, tmp_path / "b.csv", config=full)
    assert a.returncode == 0 and b.returncode == 0, a.stderr + b.stderr
    data_a = np.loadtxt(tmp_path / "a.csv", delimiter=",", comments="#", skiprows=5)
    data_b = np.loadtxt(tmp_path / "b.csv", delimiter=",", comments="#", skiprows=5)
    np.testing.assert_array_equal(data_a, data_b)
    default_log = run(exe, root, ref, tmp_path / "c.csv")
    assert default_log.returncode == 0
    assert not np.array_equal(data_a, np.loadtxt(tmp_path / "c.csv", delimiter=",", comments="#", skiprows=5))


@pytest.mark.parametrize(
    ("text", "fragment"),
    [
        (
            "[hydraulics.supply]\nsupply_pressure_pa = 1e7\n",
            "hydraulics: a gain file holds only the [controller] section",
        ),
        ("[controller.actuator1]\nkpp = 1.0\n", "kpp"),
        ("[controller.actuator4]\nki = 'fast'\n", "controller.actuator4.ki"),
    ],
)
def test_a_bad_gain_file_is_refused_by_both_readers(exe, root, tmp_path, text, fragment):
    gains = tmp_path / "gains.toml"
    gains.write_text(text)
    config = root / "configs" / "default.toml"
    r = subprocess.run(
        [str(exe), "--config", str(config), "--gains", str(gains), "--print-config"], capture_output=True, text=True
    )
    assert r.returncode == 2 and r.stderr.startswith(f"{gains}:") and fragment in r.stderr, r.stderr
    with pytest.raises(loadersim.ConfigFileError) as e:
        loadersim.Config.default().with_gains(gains)
    assert str(e.value).startswith(f"{gains}:") and fragment in str(e.value), str(e.value)


def test_commissioning_from_the_command_line(exe, root, tmp_path):
    # loadersim excitation → loadersim-controller (the rig; here the plant with a [truth] it does not show) →
    # loadersim identify on its log → an identified configuration that loadersim tune can read.
    from loadersim.cli import main

    exc = tmp_path / "exc.csv"
    assert main(["excitation", "--duration", "20", "--out", str(exc)]) == 0
    rig = tmp_path / "rig.toml"
    text = (root / "configs" / "default.toml").read_text()
    for key, value in (("payload", 1.1), ("bulk_modulus", 0.9), ("valve_gain", 1.04), ("friction", 0.8)):
        old = f"{key} = 1.0"
        assert old in text
        text = text.replace(old, f"{key} = {value}", 1)
    rig.write_text(text)
    log = tmp_path / "log.csv"
    r = run(exe, root, exc, log, config=rig)
    assert r.returncode == 0, r.stderr
    out = tmp_path / "id"
    assert main(["identify", str(log), "--config", str(root / "configs" / "default.toml"), "--out", str(out)]) == 0
    table = np.genfromtxt(out / "identified.csv", delimiter=",", names=True, dtype=None, encoding=None)
    found = {row["parameter"]: row["factor"] for row in table}
    assert found["payload"] == pytest.approx(1.1, rel=0.03)
    assert found["bulk_modulus"] == pytest.approx(0.9, rel=0.10)
    assert found["valve_gain"] == pytest.approx(1.04, rel=0.05)
    assert found["friction"] == pytest.approx(0.8, rel=0.30)
    ident = loadersim.Config.from_toml(out / "identified.toml")
    assert ident.mechanism.platform_mass_kg == pytest.approx(
        1.1 * loadersim.Config.default().mechanism.platform_mass_kg, rel=0.03
    )
    assert (out / "identified_bode.png").stat().st_size > 10_000


def test_zeroing_from_the_command_line(exe, root, tmp_path):
    # loadersim zero writes the sweep and the configuration to run it with → loadersim-controller runs it on the
    # rig (here the plant with zero errors it does not show) → loadersim zero --log finds them and writes the
    # zeroed configuration, which the binary reads.
    from loadersim.cli import main

    out = tmp_path / "zero"
    assert main(["zero", "--out", str(out)]) == 0  # without a log: on the simulated default plant
    sweep = np.genfromtxt(out / "sweep.csv", delimiter=",", names=True)
    assert sweep.dtype.names == ("t", "s1", "s4")
    refused = run(exe, root, out / "sweep.csv", tmp_path / "no.csv")  # in service the stops are out of reach
    assert refused.returncode == 2 and "outside the workspace" in refused.stderr
    assert "end_stop_overtravel_m = 0.002" in (out / "sweep.toml").read_text()
    rig_cfg = loadersim.Config.from_toml(out / "sweep.toml")
    rig_cfg.truth.displacement_offset_m = [0.0006, -0.0003]
    rig = rig_cfg.to_toml(tmp_path / "rig.toml")
    log = tmp_path / "sweep_log.csv"
    r = run(exe, root, out / "sweep.csv", log, config=rig)
    assert r.returncode == 0, r.stderr
    zeroed_dir = tmp_path / "zeroed"
    assert main(["zero", "--log", str(log), "--out", str(zeroed_dir)]) == 0
    zeroed = loadersim.Config.from_toml(zeroed_dir / "zeroed.toml")
    assert list(zeroed.sensors.displacement_offset_m) == pytest.approx([0.0006, -0.0003], abs=20e-6)
    table = np.genfromtxt(zeroed_dir / "zeroing.csv", delimiter=",", names=True, dtype=None, encoding=None)
    assert len(table) == 4 and set(table["end"]) == {"min", "max"}
    service = run(exe, root, out / "sweep.csv", tmp_path / "z.csv", config=zeroed_dir / "zeroed.toml")
    assert service.returncode == 2 and "outside the workspace" in service.stderr  # zeroed: back in service
    assert (
        subprocess.run(
            [str(exe), "--config", str(zeroed_dir / "zeroed.toml"), "--print-config"], capture_output=True, text=True
        ).returncode
        == 0
    )


# ---- exit codes: 1 a run that ended in a fault, 3 a lost log or summary (2, bad input: the tests above)


def step_rows(step_m: float = 0.005):
    """At rest in the middle of the workspace, then a step of `step_m` on s1 at 0.2 s: more than a tight
    following-error bound lets the loop lag."""
    t = np.arange(0, 1.0, 0.01)
    s = loadersim.Mechanism.default().inverse(np.zeros_like(t), np.zeros_like(t))
    return list(zip(t, s[:, 0] + np.where(t >= 0.2, step_m, 0.0), s[:, 1], strict=True))


def test_a_run_that_ends_in_a_fault_exits_1(exe, root, tmp_path):
    ref = write_reference(tmp_path / "step.csv", "t,s1,s4", step_rows())
    good = run(exe, root, ref, tmp_path / "good.csv")  # the default bound (10 mm) follows the step
    assert good.returncode == 0 and good.stderr == "", good.stderr
    tight = tmp_path / "tight.toml"
    tight.write_text("[supervisor]\nfollowing_error_m = 0.0005\n")
    out = tmp_path / "log.csv"
    r = run(exe, root, ref, out, config=tight)
    assert r.returncode == 1, r.stdout + r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and "ended in a fault" in lines[0] and "fault word 0x80" in lines[0], r.stderr
    # the log and the summary are written whole all the same: they show what happened
    assert "fault word 0x80" in r.stdout and f"log                  {out}" in r.stdout
    data = np.loadtxt(out, delimiter=",", comments="#", skiprows=5)
    assert data.shape == (1981, 29)
    state, faults = data[:, 22].astype(int), data[:, 23].astype(int)
    assert state[0] == 2 and state[-1] != 2  # ENGAGED at the start, not at the end
    assert faults[0] == 0 and faults[-1] & 0x80  # the following error latched


@pytest.mark.skipif(not Path("/dev/full").exists(), reason="needs /dev/full (Linux)")
def test_a_full_disk_exits_3_naming_the_log_and_reports_no_success(exe, root, tmp_path):
    ref = write_reference(tmp_path / "ref.csv", "t,s1,s4", good_rows("s"))
    r = run(exe, root, ref, Path("/dev/full"))
    assert r.returncode == 3, r.stdout + r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("/dev/full: cannot write the log"), r.stderr
    assert r.stdout == ""  # no summary: nothing reads as a success


def test_an_output_that_cannot_be_opened_exits_3(exe, root, tmp_path):
    ref = write_reference(tmp_path / "ref.csv", "t,s1,s4", good_rows("s"))
    out = tmp_path / "no such folder" / "log.csv"
    r = run(exe, root, ref, out)
    assert r.returncode == 3 and r.stderr.startswith(f"{out}: cannot write") and r.stdout == "", r.stderr


@pytest.mark.skipif(not Path("/dev/full").exists(), reason="needs /dev/full (Linux)")
@pytest.mark.parametrize("what", ["run", "print-config", "version", "help"])
def test_a_lost_summary_exits_3(exe, root, tmp_path, what):
    """stdout on a full disk: the summary (or the JSON, the version, the help) is lost, and the binary says so."""
    config = root / "configs" / "default.toml"
    ref = write_reference(tmp_path / "ref.csv", "t,s1,s4", good_rows("s"))
    args = {
        "run": ["--config", str(config), "--reference", str(ref), "--out", str(tmp_path / "log.csv")],
        "print-config": ["--config", str(config), "--print-config"],
        "version": ["--version"],
        "help": ["--help"],
    }[what]
    with open("/dev/full", "w") as full:
        r = subprocess.run([str(exe), *args], stdout=full, stderr=subprocess.PIPE, text=True)
    assert r.returncode == 3 and r.stderr.startswith("loadersim-controller: cannot write to stdout"), r.stderr
    assert len(r.stderr.strip().splitlines()) == 1, r.stderr


# ---- packaging: `pip install` puts the binary on the environment's PATH


def test_pip_install_puts_the_binary_on_the_venv_path(exe, root, tmp_path):
    """A fresh venv, the build requirements taken from this environment (a .pth file, no network), the package
    built without its Python module to save time: first without toml++ (it builds, without the binary), then with
    (the binary in the venv's bin/, found on its PATH). ≈ 1 min on 2 cores."""
    import importlib.util
    import os
    import shutil
    import sys
    import sysconfig
    import venv

    missing = [r for r in ("scikit_build_core", "pybind11", "cmeel") if importlib.util.find_spec(r) is None]
    if missing:  # under the test command the build requirements are installed: their absence fails
        message = f"build requirements missing: {', '.join(missing)}"
        if os.environ.get("LOADERSIM_REQUIRE_BUILT") == "1":
            pytest.fail(message)
        pytest.skip(message)
    env_dir = tmp_path / "venv"
    venv.create(env_dir, with_pip=True)
    bindir = env_dir / ("Scripts" if os.name == "nt" else "bin")
    python = bindir / ("python.exe" if os.name == "nt" else "python")
    site = subprocess.run(
        [str(python), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
        capture_output=True,
        text=True,
        check=True,
    ).stdout.strip()
    Path(site, "this_env.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")  # scikit-build-core, cmeel, …
    environ = {
        **os.environ,
        "CMAKE_BUILD_PARALLEL_LEVEL": "2",
        "PATH": f"{bindir}{os.pathsep}{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}",
    }

    def install(toml_found: bool):
        r = subprocess.run(
            [
                str(python),
                "-m",
                "pip",
                "install",
                "-q",
                "--no-deps",
                "--no-build-isolation",
                "--force-reinstall",
                "-C",
                f"build-dir={tmp_path / 'build'}",
                "-C",
                "cmake.define.LOADERSIM_BUILD_PYTHON=OFF",
                "-C",
                f"cmake.define.CMAKE_DISABLE_FIND_PACKAGE_tomlplusplus={'OFF' if toml_found else 'ON'}",
                str(root),
            ],
            capture_output=True,
            text=True,
            env=environ,
        )
        assert r.returncode == 0, r.stdout + r.stderr

    install(toml_found=False)
    assert (bindir / "loadersim").exists()  # the package installed
    assert shutil.which("loadersim-controller", path=str(bindir)) is None
    install(toml_found=True)
    found = shutil.which("loadersim-controller", path=environ["PATH"])
    assert found is not None and Path(found).parent == bindir, found
    r = subprocess.run(["loadersim-controller", "--version"], capture_output=True, text=True, env=environ)
    assert r.returncode == 0 and r.stdout == f"loadersim-controller {loadersim.__version__}\n", r.stdout + r.stderr
