"""How much damping the servo loop can give the stiffest hydraulic mode, per plant variant (docs/hydraulics.md).

For each variant (valve −90° frequency, controller rate, dead volume per chamber), a grid of force gains K_F and
derivative times Td = Kd/Kp (outer PI held at the shipped values) is swept. The figure is the best, over that
grid, of the least closed-loop damping ratio over the middle and the four corners at payload 0.8 / 1.2 and
βe 0.7 / 1.4 GPa (linear loop, loadersim.harness.fastloop). Run: .venv/bin/python scripts/valve_damping_study.py
(about 2 minutes).
"""

from dataclasses import replace

import numpy as np

import loadersim
from loadersim.harness.fastloop import AxisGainVector, closed_loop
from loadersim.harness.margins import least_damping
from loadersim.harness.tuning import build_points, operating_poses

VARIANTS = [  # valve f(−90°) Hz, rate Hz, dead volume per chamber m³
    (120.0, 2000.0, 5e-5),
    (120.0, 4000.0, 5e-5),
    (120.0, 2000.0, 2e-4),
    (250.0, 2000.0, 5e-5),
    (250.0, 4000.0, 5e-5),
]


def variant(vbw: float, rate: float, dead: float) -> loadersim.Config:
    c = loadersim.Config.default()
    v, cy = list(c.hydraulics.valve), list(c.hydraulics.cylinder)
    for i in range(2):
        v[i].bandwidth_hz = vbw
        cy[i].dead_volume_cap_m3 = dead
        cy[i].dead_volume_rod_m3 = dead
    c.hydraulics.valve, c.hydraulics.cylinder = v, cy
    c.controller.rate_hz = rate
    return c


def main() -> None:
    print(f"{'valve Hz':>9}{'rate Hz':>9}{'dead cm3':>9}{'best worst-case zeta':>22}{'at K_F 1/N':>12}{'Td s':>8}")
    for vbw, rate, dead in VARIANTS:
        c = variant(vbw, rate, dead)
        poses = [p for p in operating_poses(c) if p[0] == "middle" or p[0].startswith("corner")]
        plants = [{"payload": m, "bulk_modulus": b} for m in (0.8, 1.2) for b in (0.7, 1.4)]
        pts = build_points(c, plants, poses)
        g0 = [AxisGainVector.from_config(c, a) for a in range(2)]
        best = (-np.inf, 0.0, 0.0)
        for kf in np.logspace(-6.5, -4.3, 14):
            for td in (0.0, 1e-3, 3e-3):
                g = [replace(x, force_gain_per_n=kf, kd=x.kp * td) for x in g0]
                z = min(least_damping(np.linalg.eigvals(closed_loop(p, g)[0]), p.dt_s) for p in pts)
                best = max(best, (z, kf, td))
        print(f"{vbw:>9.0f}{rate:>9.0f}{dead * 1e6:>9.0f}{best[0]:>22.3f}{best[1]:>12.2e}{best[2]:>8.0e}")


if __name__ == "__main__":
    main()
