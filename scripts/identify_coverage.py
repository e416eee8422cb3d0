"""How often the identification's 95 % intervals hold the truth, and how far its estimates land from it.

Draws `--n` true plants from the Monte-Carlo distributions (loadersim.harness.montecarlo.draw_truth, seeds
--seed … --seed + n − 1, run 0), logs the default 20 s excitation on each with the sensor noise on (noise seed
5000 + k), identifies it, and prints per draw the relative errors and whether each interval holds the truth, then
the worst error and the coverage per parameter. Two threads (the closed loop runs in C++ with the GIL released).

    .venv/bin/python scripts/identify_coverage.py --n 24
"""

from __future__ import annotations

import argparse
import time
from concurrent.futures import ThreadPoolExecutor

import numpy as np

import loadersim
from loadersim.harness.identify import PARAMETERS, excitation, identify
from loadersim.harness.montecarlo import draw_truth


def one(cfg, exc, seed: int, k: int) -> dict:
    truth = {p: draw_truth(seed, 0)[p] for p in PARAMETERS}
    c = cfg.with_truth(**truth)
    c.simulation.seed = 5000 + k
    res = loadersim.Simulator(c).run(exc.t, exc.s, exc.s_dot, exc.s_ddot)
    if not res.ok or res.events["faults"]:
        return {"seed": seed, "skipped": f"the excitation run stopped ({res.status}, faults {res.events['faults']})"}
    t0 = time.perf_counter()
    f = identify(res, cfg)
    row = {"seed": seed, "seconds": time.perf_counter() - t0, "evaluations": f.evaluations}
    for p in PARAMETERS:
        lo, hi = f.ci[p]
        row[p] = truth[p]
        row[p + "_error"] = getattr(f, p) / truth[p] - 1
        row[p + "_covered"] = bool(lo <= truth[p] <= hi)
        row[p + "_half_width"] = (hi - lo) / 2 / truth[p]
    return row


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=24)
    ap.add_argument("--seed", type=int, default=100)
    ap.add_argument("--threads", type=int, default=2)
    args = ap.parse_args()
    cfg = loadersim.Config.default()
    exc = excitation(cfg, 20.0)
    t0 = time.perf_counter()
    with ThreadPoolExecutor(args.threads) as pool:
        rows = list(pool.map(lambda k: one(cfg, exc, args.seed + k, k), range(args.n)))
    print(f"{'seed':>5} " + " ".join(f"{p:>22}" for p in PARAMETERS) + "   s")
    for r in rows:
        if "skipped" in r:
            print(f"{r['seed']:>5} {r['skipped']}")
            continue
        cells = [
            f"{r[p]:5.3f} {100 * r[p + '_error']:+7.3f}% {'ok' if r[p + '_covered'] else 'MISS':>4}" for p in PARAMETERS
        ]
        print(f"{r['seed']:>5} " + " ".join(f"{c:>22}" for c in cells) + f" {r['seconds']:5.1f}")
    done = [r for r in rows if "skipped" not in r]
    print(f"\n{len(done)} identified ({len(rows) - len(done)} skipped) in {time.perf_counter() - t0:.0f} s")
    for p in PARAMETERS:
        e = np.array([abs(r[p + "_error"]) for r in done])
        cov = np.mean([r[p + "_covered"] for r in done])
        hw = np.median([r[p + "_half_width"] for r in done])
        print(
            f"{p:<13} worst |error| {100 * e.max():6.3f} %, median {100 * np.median(e):6.3f} %; "
            f"95 % interval holds the truth in {100 * cov:5.1f} % (median half-width {100 * hw:.3f} %)"
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
