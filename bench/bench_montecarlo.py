"""The Monte-Carlo sweep's speed (issue: 1000 runs × 30 s in ≤ 90 s on 2 cores), measured, never asserted.

    .venv/bin/python bench/bench_montecarlo.py [--n 1000] [--duration 30] [--workers 2] [--batch-size B]

Prints the time to plan the reference, start the LocalCluster, run the batches and gather, and the runs per
second; the sweep's own figures (percentiles) come with it.
"""

import argparse
import time

import loadersim
from loadersim.harness.montecarlo import default_reference, montecarlo


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=1000)
    ap.add_argument("--duration", type=float, default=30.0)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--batch-size", type=int, default=None)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    cfg = loadersim.Config.default()
    t0 = time.perf_counter()
    ref = default_reference(cfg, args.duration)
    t_ref = time.perf_counter() - t0
    t1 = time.perf_counter()
    r = montecarlo(
        cfg, args.n, args.duration, seed=args.seed, workers=args.workers, batch_size=args.batch_size, reference=ref
    )
    total = time.perf_counter() - t1
    sim_s = args.n * args.duration
    print(f"{args.n} runs × {args.duration:g} s on {args.workers} workers (batch size {args.batch_size or 'auto'})")
    print(f"  reference (ride + plan): {t_ref:.2f} s")
    print(
        f"  montecarlo(): {total:.2f} s, of it the batches {r.timings['runs_s']:.2f} s "
        f"(cluster start and close: {total - r.timings['runs_s']:.2f} s)"
    )
    print(f"  {args.n / r.timings['runs_s']:.1f} runs/s; {sim_s / r.timings['runs_s']:.0f}× real time over the workers")
    print(f"  runs with a fault or not ENGAGED at the end: {len(r.faulted())}")
    for k, v in r.percentiles().items():
        print(f"  {k:<20}" + "  ".join(f"p{p} {x:.4g}" for p, x in v.items()))


if __name__ == "__main__":
    main()
