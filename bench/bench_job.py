"""Timings of the main job's stages on the default 120 s drive (median of --repeat runs each).

    .venv/bin/python bench/bench_job.py [--repeat 3]

Measured, never asserted in a test: the issue's budget is the whole `loadersim demo` within 2 minutes on 2 cores.
"""

from __future__ import annotations

import argparse
import os
import statistics
import time


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()

    import loadersim
    from loadersim.job import run_job

    cfg = loadersim.Config.default()
    ride = loadersim.ride.synthetic()
    sim = loadersim.Simulator(cfg)
    p = loadersim.plan(ride, 8.0, cfg)
    stages = {
        "synthetic ride, cab preset, 120 s at 1 kHz": lambda: loadersim.ride.synthetic(),
        "synthetic ride, body preset": lambda: loadersim.ride.synthetic(preset="body"),
        "plan, 121 s at 2 kHz (both layers)": lambda: loadersim.plan(ride, 8.0, cfg),
        "closed loop, 121 s at 2 kHz": lambda: sim.run(p.t, p.reference.s, p.reference.s_dot, p.reference.s_ddot),
        "study, 15 cut-offs + none": lambda: loadersim.study(ride, cfg=cfg),
        "whole job (no report)": lambda: run_job(ride, cfg, 8.0, progress=False),
    }
    print(f"{'stage':<44}{'median s':>10}{'min s':>9}")
    medians = {}
    for name, fn in stages.items():
        times = []
        for _ in range(args.repeat):
            t0 = time.perf_counter()
            fn()
            times.append(time.perf_counter() - t0)
        medians[name] = statistics.median(times)
        print(f"{name:<44}{medians[name]:>10.3f}{min(times):>9.3f}")
    ratio = medians["study, 15 cut-offs + none"] / medians["plan, 121 s at 2 kHz (both layers)"]
    print(f"the study takes {ratio:.1f} × one plan() (16 plans on {os.cpu_count()} cores)")


if __name__ == "__main__":
    main()
