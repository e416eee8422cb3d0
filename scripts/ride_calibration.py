"""The body-only ride's calibration (preset "body") against the paper's measured ride (§4), as it was tabled in
docs/ride-model.md before the cab layer; the cab preset's calibration is scripts/cab_calibration.py.

Prints: the default drive's figures beside the paper's; their spread over seeds 0..N−1 (the default seed is the
one closest to the medians); the terrain variants that also reach the angle ranges, with what they cost in tyre
lift-off; the specific force at P1 split into its terms; the model's modes. With --out DIR it also writes the
spectra of ω and of the specific force at P1 (ride_spectra.png) and the time histories (ride_time.png).
Run: .venv/bin/python scripts/ride_calibration.py [--seeds 100] [--out DIR]   (about 30 s with 100 seeds)
"""

import argparse
from pathlib import Path

import numpy as np

from loadersim.ride import PAPER_RIDE, synthetic
from loadersim.ride.synthetic import BODY_PRESET_PARAMS, DEFAULT_SEEDS, RideModel

KEYS = list(PAPER_RIDE)
# Terrains that also reach the paper's two angle ranges (ensemble medians), from the steepest spectrum to plain w = 2.
VARIANTS = {
    "default: w 3, 1.5 m/s, F 14.9e-3, ρ_long 0.96": {},
    "w 2.5, 2.0 m/s, F 14.1e-3, ρ_long 0.97": dict(
        waviness=2.5, speed_mps=2.0, terrain_gd_n0_m3=14.1e-3, long_wave_correlation=0.97
    ),
    "w 2 (plain ISO), 3.0 m/s, E 6.67e-3, ρ_long 0.98": dict(
        waviness=2.0, speed_mps=3.0, terrain_class="E", terrain_gd_n0_m3=6.67e-3, long_wave_correlation=0.98
    ),
}


def figures(ride) -> list[float]:
    s = ride.summary()
    return [s[k] for k in KEYS] + [100 * max(ride.meta["tyre_lift_off_fraction"].values())]


def ensemble(n_seeds: int, rate_hz: float = 250.0, **kw) -> np.ndarray:
    return np.array([figures(synthetic(120.0, seed, preset="body", rate_hz=rate_hz, **kw)) for seed in range(n_seeds)])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=100, help="seeds in the ensemble (default 100)")
    ap.add_argument("--out", type=Path, help="folder for the spectra and time-history PNGs")
    args = ap.parse_args()

    ride = synthetic(preset="body")
    s = ride.summary()
    print(f"default drive: {ride.source}\n")
    print(f"{'figure':<24}{'model':>9}{'paper':>9}{'model/paper':>13}")
    for k in KEYS:
        print(f"{k:<24}{s[k]:>9.3f}{PAPER_RIDE[k]:>9.3f}{s[k] / PAPER_RIDE[k]:>13.3f}")
    print(f"{'tyre lift-off, % time':<24}{100 * max(ride.meta['tyre_lift_off_fraction'].values()):>9.3f}")
    print(f"{'rear axle roll range':<24}{ride.meta['rear_axle_roll_range_deg']:>9.2f} deg")

    e = ensemble(args.seeds)
    print(f"\nseeds 0..{args.seeds - 1} (250 Hz): median [10 %, 90 %]")
    for j, k in enumerate([*KEYS, "lift-off, % time"]):
        print(
            f"{k:<24}{np.median(e[:, j]):>9.3f}   [{np.percentile(e[:, j], 10):.3f}, {np.percentile(e[:, j], 90):.3f}]"
        )
    ok = np.all(np.abs(e[:, 2:4] / [PAPER_RIDE["roll_range_deg"], PAPER_RIDE["pitch_range_deg"]] - 1) <= 0.1, axis=1)
    print(f"seeds with both ranges within ±10 %: {ok.mean():.0%}; default seed {DEFAULT_SEEDS['body']}")

    print("\nterrains that reach the ranges (24 seeds each, medians):")
    print(f"{'':<50}{'roll°':>7}{'pitch°':>7}{'ωx':>7}{'ωy':>7}{'ax':>7}{'ay':>7}{'lift %':>8}")
    for name, kw in VARIANTS.items():
        m = np.median(ensemble(24, **kw), axis=0)
        print(f"{name:<50}{m[2]:>7.2f}{m[3]:>7.2f}{m[0]:>7.3f}{m[1]:>7.3f}{m[4]:>7.2f}{m[5]:>7.2f}{m[6]:>8.2f}")

    p = BODY_PRESET_PARAMS
    r = np.asarray(p.imu_point_m) - np.asarray(p.cog_m)
    w, al = ride.omega, ride.angular_acceleration()
    up = np.column_stack(
        [-np.sin(ride.pitch), np.sin(ride.roll) * np.cos(ride.pitch), np.cos(ride.roll) * np.cos(ride.pitch)]
    )
    terms = {
        "α × r (tangential)": np.cross(al, r),
        "ω × (ω × r) (centripetal)": np.cross(w, np.cross(w, r)),
        "g tilt": 9.81 * up - [0, 0, 9.81],
    }
    terms["z̈ of G (the rest)"] = ride.accel - [0, 0, 9.81] - sum(terms.values())
    lever = tuple(round(float(c), 3) for c in r)
    print(f"\nspecific force at P1 = {p.imu_point_m} m (r = P1 − G = {lever} m), max |.| x, y, z:")
    for name, a in {"total − g e_z": ride.accel - [0, 0, 9.81], **terms}.items():
        print(f"  {name:<28}" + "".join(f"{v:>8.2f}" for v in np.max(np.abs(a), axis=0)))
    print(f"  max |α| x, y: {np.max(np.abs(al[:, 0])):.1f}, {np.max(np.abs(al[:, 1])):.1f} rad/s²")

    model = RideModel(p)
    print(
        "\nmodes: "
        + ", ".join(
            f"{m} {f:.2f} Hz (ζ {model.damping_ratios()[m]:.3f})" for m, f in model.natural_frequencies_hz().items()
        )
    )

    if args.out:
        plot(ride, args.out)


def plot(ride, out: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from scipy import signal

    out.mkdir(parents=True, exist_ok=True)
    fs = ride.rate_hz
    f, pw = signal.welch(ride.omega[:, :2], fs=fs, nperseg=16384, axis=0)
    _, pa = signal.welch(ride.accel[:, :2] - ride.accel[:, :2].mean(axis=0), fs=fs, nperseg=16384, axis=0)
    fig, ax = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    for j, name in enumerate(("x (roll)", "y (pitch)")):
        ax[0].semilogy(f, pw[:, j], label=f"ω_{name}")
        ax[1].semilogy(f, pa[:, j], label=f"f_{name[0]} at P1")
    ax[0].set_ylabel("(rad/s)²/Hz")
    ax[1].set_ylabel("(m/s²)²/Hz")
    ax[1].set_xlabel("Hz")
    ax[1].set_xlim(0, 25)
    for a in ax:
        a.axvline(8.0, color="k", lw=0.8, ls="--")
        a.axvline(ride.meta["lug_frequency_hz"], color="r", lw=0.8, ls=":")
        a.legend()
        a.grid(True, which="both", alpha=0.3)
    ax[0].set_title(f"{ride.source}: dashed 8 Hz, dotted the lug line")
    fig.tight_layout()
    fig.savefig(out / "ride_spectra.png", dpi=90)
    fig, ax = plt.subplots(3, 1, figsize=(8, 7), sharex=True)
    ax[0].plot(ride.t, np.degrees(ride.roll), label="roll")
    ax[0].plot(ride.t, np.degrees(ride.pitch), label="pitch")
    ax[0].set_ylabel("deg")
    ax[1].plot(ride.t, ride.omega[:, 0], label="ω_x")
    ax[1].plot(ride.t, ride.omega[:, 1], label="ω_y")
    ax[1].set_ylabel("rad/s")
    ax[2].plot(ride.t, ride.accel[:, 0], label="f_x")
    ax[2].plot(ride.t, ride.accel[:, 1], label="f_y")
    ax[2].set_ylabel("m/s²")
    ax[2].set_xlabel("s")
    for a in ax:
        a.legend(loc="upper right")
        a.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(out / "ride_time.png", dpi=90)
    print(f"\nwrote {out / 'ride_spectra.png'} and {out / 'ride_time.png'}")


if __name__ == "__main__":
    main()
