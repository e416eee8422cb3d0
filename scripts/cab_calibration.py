"""The cab ride's calibration (preset "cab") against the paper's measured ride (§4) and its power finding (§5), as
tabled in docs/ride-model.md §5.

    .venv/bin/python scripts/cab_calibration.py check [--seeds 100]      the default's medians over seeds, the
                                                                          default seed by the §5 rule
    .venv/bin/python scripts/cab_calibration.py ranges [--seeds 48]      re-solve the body's Gd(n0) and long-wave
                                                                          correlation for the angle ranges
    .venv/bin/python scripts/cab_calibration.py search [--seeds 12]      tune the cab layer's three parameters
    .venv/bin/python scripts/cab_calibration.py study [--seeds 100]      η and p over f_gr 1–20 Hz, with the spread
    .venv/bin/python scripts/cab_calibration.py frontier                 η against the peak specific force as the
                                                                          cab layer's excitation grows (§6)
    .venv/bin/python scripts/cab_calibration.py sweep                    η as the cab's other parameters span their
                                                                          ranges, and a lateral offset (§6)

Figures per seed: the angle ranges, peak |f_x|, |f_y| at P1, peak rates, η1, η4, p1, p4 at f_gr = 7 Hz (the
paper's layer, as the paper's study), tyre lift-off and snubber contact. Runs on two processes.
"""

from __future__ import annotations

import argparse
import math
from concurrent.futures import ProcessPoolExecutor
from dataclasses import replace

import numpy as np

TARGETS = {  # paper §4 and §5, with the tolerances
    "roll_range_deg": (12.6, 0.10),
    "pitch_range_deg": (10.6, 0.10),
    "max_abs_accel_x_mps2": (4.5, 0.15),
    "max_abs_accel_y_mps2": (4.5, 0.15),
}
ETA_BAND = (0.4, 0.6)
KEYS = [
    "roll_range_deg",
    "pitch_range_deg",
    "max_abs_accel_x_mps2",
    "max_abs_accel_y_mps2",
    "max_abs_omega_x_radps",
    "max_abs_omega_y_radps",
    "eta1",
    "eta4",
    "p1",
    "p4",
    "lift_off_pct",
    "snubber_pct",
]
# the cab layer's tuned parameters and their plausible ranges (docs/ride-model.md §3, fixed before tuning)
TUNED = {
    "lug_amplitude_m": (0.001, 0.006),
    "mount_offset_m": (0.0, 0.3),
    "mount_vertical_hz": (8.0, 15.0),
}


def build(tuned: dict | None = None, body: dict | None = None):
    """(RideModelParams, CabParams) of the cab preset with some tuned values replaced."""
    from loadersim.ride.synthetic import preset

    p, cab, _ = preset("cab")
    tuned = tuned or {}
    if body:
        p = replace(p, **body)
    if "lug_amplitude_m" in tuned:
        p = replace(p, lug_amplitude_m=tuned["lug_amplitude_m"])
    if "mount_offset_m" in tuned:
        c = cab.mount_centre_m
        cab = replace(cab, mount_centre_m=(cab.cog_m[0] - tuned["mount_offset_m"], c[1], c[2]))
    if "mount_lateral_offset_m" in tuned:  # the mounts' centre to the right of the cab's mass centre
        c = cab.mount_centre_m
        cab = replace(cab, mount_centre_m=(c[0], cab.cog_m[1] - tuned["mount_lateral_offset_m"], c[2]))
    if "mount_vertical_hz" in tuned:
        k = cab.mass_kg * (2 * math.pi * tuned["mount_vertical_hz"]) ** 2 / 4.0
        cab = replace(cab, mount_stiffness_npm=k)
    for name in ("mount_damping_ratio", "mount_shear_ratio"):  # CabParams fields, as they are
        if name in tuned:
            cab = replace(cab, **{name: tuned[name]})
    return p, cab


def one_seed(args) -> list[float]:
    seed, tuned, body, study = args
    import loadersim
    from loadersim.ride import synthetic

    p, cab = build(tuned, body)
    ride = synthetic(120.0, seed, params=p, cab=cab)
    s = ride.summary()
    row = [s[k] for k in KEYS[:6]]
    if study:
        st = loadersim.study(ride, (7.0,), workers=1, reference=False).row(7.0)
        row += [st["eta1"], st["eta4"], st["p1"], st["p4"]]
    else:
        row += [math.nan] * 4
    row += [100 * max(ride.meta["tyre_lift_off_fraction"].values()), 100 * ride.meta["cab"]["snubber_contact_fraction"]]
    return row


def ensemble(seeds, tuned=None, body=None, study=True, pool=None) -> np.ndarray:
    jobs = [(s, tuned, body, study) for s in seeds]
    return np.array(list(pool.map(one_seed, jobs)))


def show(e: np.ndarray, title: str) -> None:
    print(f"\n{title}: median [10 %, 90 %] over {e.shape[0]} seeds")
    for j, k in enumerate(KEYS):
        col = e[:, j]
        if np.all(np.isnan(col)):
            continue
        print(f"  {k:<24}{np.median(col):>9.3f}   [{np.percentile(col, 10):.3f}, {np.percentile(col, 90):.3f}]")


def cost(med: np.ndarray) -> float:
    """Squared relative misses: accelerations to 4.5 m/s², η to the middle of [0.4, 0.6]."""
    c = sum((med[KEYS.index(k)] / TARGETS[k][0] - 1.0) ** 2 for k in ("max_abs_accel_x_mps2", "max_abs_accel_y_mps2"))
    c += sum((med[KEYS.index(k)] / 0.5 - 1.0) ** 2 for k in ("eta1", "eta4"))
    return float(c)


def default_seed(e: np.ndarray, seeds) -> int:
    """The §5 rule: the seed whose figures (ranges, accelerations, η) lie closest to the medians, each figure
    scaled by its spread (10–90 %)."""
    cols = [
        KEYS.index(k)
        for k in ("roll_range_deg", "pitch_range_deg", "max_abs_accel_x_mps2", "max_abs_accel_y_mps2", "eta1", "eta4")
    ]
    x = e[:, cols]
    spread = np.percentile(x, 90, axis=0) - np.percentile(x, 10, axis=0)
    d = np.sqrt((((x - np.median(x, axis=0)) / spread) ** 2).sum(axis=1))
    return int(list(seeds)[int(np.argmin(d))])


def cmd_check(args, pool) -> None:
    from loadersim.ride.synthetic import DEFAULT_SEEDS

    seeds = range(args.seeds)
    e = ensemble(seeds, pool=pool)
    show(e, "the cab preset as shipped")
    med = np.median(e, axis=0)
    for k, (target, tol) in TARGETS.items():
        v = med[KEYS.index(k)]
        print(f"  {k}: {v:.3f} vs {target} ± {100 * tol:.0f} %: {'met' if abs(v / target - 1) <= tol else 'MISSED'}")
    for k in ("eta1", "eta4"):
        v = med[KEYS.index(k)]
        print(f"  {k} at 7 Hz: {v:.3f} vs {ETA_BAND}: {'met' if ETA_BAND[0] <= v <= ETA_BAND[1] else 'MISSED'}")
    print(
        f"  cost {cost(med):.4f}; default seed by the §5 rule: {default_seed(e, seeds)} (shipped "
        f"{DEFAULT_SEEDS['cab']})"
    )


def cmd_ranges(args, pool) -> None:
    """Solve Gd(n0) and the long-wave correlation so that the median ranges hit the paper's (no study)."""
    from loadersim.ride.synthetic import preset

    p, _, _ = preset("cab")
    gd, rho = p.terrain_gd_n0_m3, p.long_wave_correlation
    seeds = range(args.seeds)
    for it in range(4):
        e = ensemble(seeds, body={"terrain_gd_n0_m3": gd, "long_wave_correlation": rho}, study=False, pool=pool)
        roll, pitch = np.median(e[:, 0]), np.median(e[:, 1])
        print(f"  iteration {it}: Gd {gd:.4g}, ρ_long {rho:.4f} → roll {roll:.2f}°, pitch {pitch:.2f}°")
        # pitch follows the common part of the two tracks, roll their difference: scale Gd for pitch, then the
        # difference share (1 − ρ) for roll (range ∝ √PSD)
        gd *= (10.6 / pitch) ** 2
        rho = 1.0 - (1.0 - rho) * (12.6 / roll) ** 2 * (pitch / 10.6) ** 2
    print(f"solved: terrain_gd_n0_m3 = {gd:.4g}, long_wave_correlation = {rho:.4f}")


def cmd_search(args, pool) -> None:
    from scipy.optimize import minimize

    from loadersim.ride.synthetic import preset

    p, cab, _ = preset("cab")
    start = {
        "lug_amplitude_m": p.lug_amplitude_m,
        "mount_offset_m": cab.cog_m[0] - cab.mount_centre_m[0],
        "mount_vertical_hz": math.sqrt(4 * cab.mount_stiffness_npm / cab.mass_kg) / (2 * math.pi),
    }
    names = list(TUNED)
    lo = np.array([TUNED[n][0] for n in names])
    hi = np.array([TUNED[n][1] for n in names])
    seeds = range(args.seeds)

    def unit(x):  # the search runs on [0, 1] per parameter
        return lo + np.clip(x, 0, 1) * (hi - lo)

    def f(x):
        tuned = dict(zip(names, unit(x), strict=True))
        med = np.median(ensemble(seeds, tuned, pool=pool), axis=0)
        c = cost(med) + 10 * float(np.sum(np.clip(x, None, 0) ** 2 + np.clip(x - 1, 0, None) ** 2))
        print(
            "  "
            + ", ".join(f"{n} {v:.4g}" for n, v in tuned.items())
            + " → "
            + ", ".join(f"{k} {med[KEYS.index(k)]:.3f}" for k in KEYS[2:8])
            + f"; cost {c:.4f}",
            flush=True,
        )
        return c

    x0 = (np.array([start[n] for n in names]) - lo) / (hi - lo)
    simplex = np.vstack(
        [x0] + [x0 + 0.25 * np.eye(len(names))[i] * (1 if x0[i] < 0.5 else -1) for i in range(len(names))]
    )
    res = minimize(
        f,
        x0,
        method="Nelder-Mead",
        options={"xatol": 0.01, "fatol": 1e-3, "maxfev": args.maxfev, "initial_simplex": simplex},
    )
    best = dict(zip(names, unit(res.x), strict=True))
    print("best: " + ", ".join(f"{n} = {v:.5g}" for n, v in best.items()) + f" (cost {res.fun:.4f})")


def cmd_study(args, pool) -> None:
    """η and p over f_gr, median and 10–90 % over seeds."""
    grid = (1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 12, 14, 16, 18, 20)
    rows = list(pool.map(_study_seed, [(s, grid) for s in range(args.seeds)]))
    a = np.array(rows)  # seeds × f_gr × (eta1, eta4, p1, p4)
    print(f"\nη and p over f_gr, {a.shape[0]} seeds: median [10 %, 90 %]")
    print(f"{'f_gr Hz':>8}" + "".join(f"{k:>24}" for k in ("eta1", "eta4", "p1", "p4")))
    for i, f in enumerate(grid):
        cells = []
        for j in range(4):
            col = a[:, i, j]
            cells.append(f"{np.median(col):.3f} [{np.percentile(col, 10):.3f}, {np.percentile(col, 90):.3f}]")
        print(f"{f:>8}" + "".join(f"{c:>24}" for c in cells))


def _study_seed(args):
    import loadersim
    from loadersim.ride import synthetic

    seed, grid = args
    st = loadersim.study(synthetic(120.0, seed), grid, workers=1, reference=False)
    return [[r["eta1"], r["eta4"], r["p1"], r["p4"]] for r in st.rows if r["f_gr_hz"] is not None]


def cmd_frontier(args, pool) -> None:
    """η at 7 Hz against the peak |f_y|, |f_x| at P1 as the lug line (the cab layer's excitation) grows."""
    seeds = range(args.seeds)
    print(f"\nthe lug amplitude scaled, everything else as shipped; medians over {args.seeds} seeds")
    print(f"{'lug mm':>8}{'f_x':>8}{'f_y':>8}{'eta1':>8}{'eta4':>8}")
    for amp in (0.0, 0.002, 0.004, 0.006, 0.008, 0.012, 0.016):
        med = np.median(ensemble(seeds, {"lug_amplitude_m": amp}, pool=pool), axis=0)
        print(f"{1e3 * amp:>8.1f}" + "".join(f"{med[KEYS.index(k)]:>8.3f}" for k in KEYS[2:4] + KEYS[6:8]))


def cmd_sweep(args, pool) -> None:
    """η at 7 Hz as each of the cab layer's other parameters spans its range (§6), the lug line as shipped; and a
    lateral offset of the cab's mass centre from its mounts, which would let the body's bounce roll the cab."""
    seeds = range(args.seeds)
    cases = [("as shipped", {})]
    cases += [(f"mount_offset_m {v:g}", {"mount_offset_m": v}) for v in (0.0, 0.15, 0.3)]
    cases += [(f"mount_vertical_hz {v:g}", {"mount_vertical_hz": v}) for v in (8.0, 11.5, 15.0)]
    cases += [(f"mount_damping_ratio {v:g}", {"mount_damping_ratio": v}) for v in (0.05, 0.1)]
    cases += [(f"mount_shear_ratio {v:g}", {"mount_shear_ratio": v}) for v in (0.15, 0.4)]
    cases += [(f"mount_lateral_offset_m {v:g}", {"mount_lateral_offset_m": v}) for v in (0.05, 0.1)]
    # soft shear with the offset at its top: the most f_x for the least η1 (§6)
    for fz in (10.0, None):
        tuned = {"mount_shear_ratio": 0.15, "mount_offset_m": 0.3} | ({"mount_vertical_hz": fz} if fz else {})
        cases.append((f"shear 0.15, offset 0.3, f_z {fz or 'shipped'}", tuned))
    print(f"\nthe cab layer's parameters over their ranges; medians over {args.seeds} seeds")
    print(f"{'case':<30}" + "".join(f"{k:>8}" for k in ("f_x", "f_y", "eta1", "eta4")))
    for name, tuned in cases:
        med = np.median(ensemble(seeds, tuned, pool=pool), axis=0)
        print(f"{name:<30}" + "".join(f"{med[KEYS.index(k)]:>8.3f}" for k in KEYS[2:4] + KEYS[6:8]), flush=True)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("command", choices=("check", "ranges", "search", "study", "frontier", "sweep"))
    ap.add_argument("--seeds", type=int, default=None)
    ap.add_argument("--maxfev", type=int, default=40)
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args()
    default_seeds = {"check": 100, "ranges": 48, "search": 12, "study": 100, "frontier": 12, "sweep": 12}
    args.seeds = args.seeds or default_seeds[args.command]
    with ProcessPoolExecutor(max_workers=args.workers) as pool:
        globals()[f"cmd_{args.command}"](args, pool)


if __name__ == "__main__":
    main()
