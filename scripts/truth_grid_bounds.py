"""Why the truth grid's targets cannot all be met by fixed gains (docs/controller.md, "Robustness over the truth").

    .venv/bin/python scripts/truth_grid_bounds.py [--fev 400] [--restarts 6]

1. The force loop's window. The inner loop's gain at the valve input scales with the product of the valve gain and
   the oil stiffness, kv·βe: over the grid (kv 0.9 … 1.1, βe 0.7 … 1.4) that product spans 0.63 … 1.54, a factor 2.4
   (7.8 dB). Ms ≤ 1.7 binds where the product is largest (light platform, stiff oil, strong valve); ζ ≥ 0.15 of
   the oil-spring modes binds where it is smallest (soft oil, weak valve). The script minimises, over all ten
   loop gains, the worst normalised violation of PM, GM, Ms, peak |T| and ζ at those two plants (all 9 poses),
   from the shipped gains with random restarts. A best value above 0 means no gains meet both plants.
2. The feed-forward's spread. With the controller's model nominal, the 8 Hz response with feed-forward moves with
   the plant as T ≈ 1 + S·ΔP/P: it prints the 8 Hz gain with feed-forward at every plant of the grid, for the
   configuration's gains, at the pose where the spread is largest.
"""

from __future__ import annotations

import argparse
from concurrent.futures import ThreadPoolExecutor

import numpy as np

import loadersim
from loadersim.harness import tuning as T
from loadersim.harness.fastloop import AxisGainVector
from loadersim.harness.grid import operating_poses, truth_grid, truth_label

STIFF = {"payload": 0.8, "bulk_modulus": 1.4, "valve_gain": 1.1}
SOFT = {"payload": 0.8, "bulk_modulus": 0.7, "valve_gain": 0.9}


def force_loop_window(cfg, fev: int, restarts: int) -> None:
    from scipy.optimize import minimize

    pts = T.build_points(cfg, [STIFF, SOFT])
    g0 = [AxisGainVector.from_config(cfg, a) for a in range(2)]
    vg = T._reference_velocity_gain(pts)
    ff = [(g.flow_ff_gain, g.id_ff_gain) for g in g0]
    b = T._bounds(False)
    lo, hi = np.array([v[0] for v in b]), np.array([v[1] for v in b])
    c = T.Constraints()
    pool = ThreadPoolExecutor(2)

    def worst(x):
        gains = T._decode(np.clip(x, lo, hi), ff, vg)
        terms = []
        for m in pool.map(lambda pm: T.evaluate(pm, gains, 150).metrics, pts):
            terms += [
                (max(m.ms) - c.ms) / c.ms,
                (c.zeta - m.zeta_min) / c.zeta,
                (c.pm_deg - min(m.pm_deg)) / c.pm_deg,
                (c.gm_db - min(m.gm_db)) / c.gm_db,
                (m.peak_t - c.peak_t) / c.peak_t,
            ]
        return max(terms)

    x0 = T._encode(g0, vg)
    best = (worst(x0), x0)
    print(f"1. force-loop window, plants {truth_label(STIFF)} and {truth_label(SOFT)}, 9 poses each")
    print(f"   shipped gains: worst normalised violation {best[0]:+.4f}")
    rng = np.random.default_rng(0)
    for k in range(restarts):
        x = best[1] if k == 0 else np.clip(best[1] + rng.normal(0.0, 0.15, x0.size), lo, hi)
        r = minimize(
            worst,
            x,
            method="Nelder-Mead",
            options={
                "maxfev": fev,
                "xatol": 1e-5,
                "fatol": 1e-7,
                "initial_simplex": np.vstack([x, x + 0.05 * np.eye(x.size)]),
            },
        )
        if r.fun < best[0]:
            best = (float(r.fun), np.clip(r.x, lo, hi))
        print(f"   search {k + 1}/{restarts}: {r.fun:+.4f} (best {best[0]:+.4f})")
    print(f"   best worst-case violation {best[0]:+.4f}: {'no gains meet both' if best[0] > 0 else 'feasible'}")
    pool.shutdown()


def feedforward_spread(cfg) -> None:
    g = [AxisGainVector.from_config(cfg, a) for a in range(2)]
    poses = operating_poses(cfg)
    rows = []
    for t in truth_grid():
        for pm in T.build_points(cfg, [t], poses):
            db = 20 * np.log10(np.abs(T._ff_response(pm, g, [8.0])[0]))
            rows.append((pm.name, truth_label(t), db))
    spread = {}
    for name, _, db in rows:
        for a in range(2):
            lo, hi = spread.get((name, a), (np.inf, -np.inf))
            spread[(name, a)] = (min(lo, db[a]), max(hi, db[a]))
    (name, axis), (lo, hi) = max(spread.items(), key=lambda kv: kv[1][1] - kv[1][0])
    print(f"2. 8 Hz gain with feed-forward over the {len(truth_grid())} plants, the configuration's gains:")
    print(f"   widest at {name}, actuator {'14'[axis]}: {lo:+.2f} … {hi:+.2f} dB ({hi - lo:.2f} dB; ±1.5 dB allows 3)")
    for pose, label, db in rows:
        if pose == name:
            print(f"     {label:<18} {db[axis]:+.2f} dB")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--fev", type=int, default=400, help="evaluations per local search")
    ap.add_argument("--restarts", type=int, default=6)
    args = ap.parse_args()
    cfg = loadersim.Config.default()
    force_loop_window(cfg, args.fev, args.restarts)
    feedforward_spread(cfg)


if __name__ == "__main__":
    main()
