"""The fuzzing campaign (docs/fuzzing.md): every libFuzzer target under ASan and UBSan, on a copy of its
checked-in corpus, for a number of executions or seconds; reports executions, coverage and crashes, and keeps
each crashing input as a regression (fuzz/regressions/<target>/, which ctest then replays in every build).

    .venv/bin/python scripts/fuzz_campaign.py                      # 10 million executions in all (SHARE)
    .venv/bin/python scripts/fuzz_campaign.py --seconds 30         # what the test command runs: 30 s a target
    .venv/bin/python scripts/fuzz_campaign.py --runs 2000000 --target cue

Builds build/fuzz with clang++-14 first (Debian: clang-14, libclang-rt-14-dev). Exits 1 on any crash, leak,
sanitizer report or timeout, 2 when the fuzzers cannot be built. ASAN_OPTIONS, when set, is passed on (for
example detect_leaks=0 where LeakSanitizer cannot run).
"""

from __future__ import annotations

import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
BUILD = ROOT / "build" / "fuzz"
TARGETS = ("cue", "reference", "config")
# how the campaign's executions are shared: by the targets' speed (about 22k, 17k and 3k per second under the
# sanitizers here), so that each gets minutes, not the slowest most of the time
SHARE = {"cue": 0.5, "reference": 0.4, "config": 0.1}
MAX_LEN = {"cue": 4096, "reference": 4096, "config": 16384}  # the default configuration seed is 8.6 kB


def build() -> None:
    cxx = shutil.which("clang++-14") or shutil.which("clang++")
    if cxx is None:
        print(
            "fuzz_campaign: clang++-14 not found (Debian: apt-get install clang-14 libclang-rt-14-dev)", file=sys.stderr
        )
        raise SystemExit(2)
    cmd = ["cmake", "-S", str(ROOT), "-B", str(BUILD), "-G", "Ninja", "-DCMAKE_BUILD_TYPE=RelWithDebInfo"]
    cmd += ["-DLOADERSIM_WARNINGS_AS_ERRORS=OFF"]  # clang's warnings are not the gate: GCC's -Werror build is
    cmd += [f"-DCMAKE_CXX_COMPILER={cxx}", f"-DPython_EXECUTABLE={sys.executable}", "-DLOADERSIM_FUZZ=ON"]
    cmd += ["-DLOADERSIM_SANITIZE=address,undefined", "-DLOADERSIM_BUILD_CLI=OFF"]
    for c in (
        cmd,
        ["cmake", "--build", str(BUILD), "-j", str(os.cpu_count() or 1)]
        + [x for t in TARGETS for x in ("--target", f"fuzz_{t}")],
    ):
        r = subprocess.run(c, capture_output=True, text=True)
        if r.returncode != 0:
            sys.stderr.write(r.stdout[-4000:] + r.stderr[-4000:])
            raise SystemExit(2)


def run_target(target: str, runs: int | None, seconds: float | None, seed: int) -> dict:
    exe = BUILD / "fuzz" / f"fuzz_{target}"
    corpus = ROOT / "fuzz" / "corpus" / target
    crashes = ROOT / "fuzz" / "regressions" / target
    crashes.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory() as work:
        artifacts = Path(work) / "artifacts"
        artifacts.mkdir()
        # new inputs go to the scratch folder; the checked-in corpus and the regressions are read-only seeds
        cmd = [str(exe), f"{work}/", str(corpus), str(crashes), f"-seed={seed}", f"-artifact_prefix={artifacts}/"]
        cmd += ["-print_final_stats=1", "-timeout=10", "-rss_limit_mb=2048", f"-max_len={MAX_LEN[target]}"]
        cmd += [f"-runs={runs}"] if runs is not None else [f"-max_total_time={int(seconds)}"]
        t0 = time.monotonic()
        env = {**os.environ, "ASAN_OPTIONS": os.environ.get("ASAN_OPTIONS", "detect_leaks=1")}
        r = subprocess.run(cmd, capture_output=True, text=True, errors="replace", env=env)
        wall = time.monotonic() - t0
        log = r.stderr
        found = sorted(artifacts.iterdir())
        for f in found:  # a crash or a leak becomes a regression input (a slow one or an out-of-memory is reported)
            if f.name.startswith(("crash-", "leak-")):
                shutil.copy(f, crashes / f.name)
    execs = re.findall(r"stat::number_of_executed_units:\s*(\d+)", log)
    cov = re.findall(r"cov: (\d+) ft: (\d+)", log)
    reports = len(re.findall(r"ERROR: (AddressSanitizer|LeakSanitizer|UndefinedBehaviorSanitizer|libFuzzer)", log))
    reports += len(re.findall(r"runtime error:", log))
    return {
        "target": target,
        "executions": int(execs[-1]) if execs else 0,
        "coverage": int(cov[-1][0]) if cov else 0,
        "features": int(cov[-1][1]) if cov else 0,
        "crashes": len(found),
        "sanitizer_reports": reports,
        "exit_code": r.returncode,
        "seconds": round(wall, 1),
        "tail": log.strip().splitlines()[-3:] if r.returncode else [],
    }


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, help="executions per target (default: 10 million in all, by SHARE)")
    ap.add_argument("--seconds", type=float, help="seconds per target instead of a number of executions")
    ap.add_argument("--target", action="append", choices=TARGETS, help="only these targets")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--parallel", type=int, default=os.cpu_count() or 1, help="targets at once (default: cores)")
    ap.add_argument("--json", help="write the results here")
    args = ap.parse_args()
    if args.seconds is not None and not args.seconds > 0:
        ap.error(f"--seconds must be positive, got {args.seconds}")
    if args.runs is not None and args.runs < 1:
        ap.error(f"--runs must be at least 1, got {args.runs}")
    targets = args.target or list(TARGETS)
    share = sum(SHARE[t] for t in targets)

    def runs(t: str) -> int | None:
        return None if args.seconds else (args.runs or int(10_000_000 * SHARE[t] / share))

    build()
    from concurrent.futures import ThreadPoolExecutor  # each target is its own process

    with ThreadPoolExecutor(max_workers=max(1, args.parallel)) as pool:
        rows = list(pool.map(lambda t: run_target(t, runs(t), args.seconds, args.seed), targets))
    print("| target | executions | coverage (edges) | features | crashes | sanitizer reports | time, s |")
    print("|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['target']} | {r['executions']:,} | {r['coverage']} | {r['features']} | {r['crashes']} | "
              f"{r['sanitizer_reports']} | {r['seconds']} |")  # fmt: skip
    total = sum(r["executions"] for r in rows)
    bad = [r for r in rows if r["crashes"] or r["sanitizer_reports"] or r["exit_code"]]
    print(f"{total:,} executions, {sum(r['seconds'] for r in rows):.0f} s of fuzzing; {len(bad)} target(s) failed")
    for r in bad:
        print(f"{r['target']}: exit {r['exit_code']}; " + " / ".join(r["tail"]))
    if args.json:
        Path(args.json).write_text(json.dumps(rows, indent=2) + "\n")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
