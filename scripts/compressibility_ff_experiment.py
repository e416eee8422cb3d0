"""Linear-model experiment: what a compressibility (jerk) term would do to the feed-forward response at 8 Hz.

The shipped flow feed-forward supplies the flow that moves the piston, A·ṡ. It does not supply the flow that
compresses the oil to build the accelerating force, (Vt/4βe)·ṗ_L with ṗ_L ≈ M·s⃛/A. This script adds that term,
u_c = c·(flow scale/A)·(Vt/4βe)·(M_ii/A)·s⃛ (Vt at mid-stroke, A the mean area), to the linear loop's response
with feed-forward, through the valve-input channel. It prints the 8 Hz gain range over 9 poses × 3 payloads for
c = 0, 0.5, 1 and 1.5 (docs/controller.md). This is not in the C++ controller.
Run: .venv/bin/python scripts/compressibility_ff_experiment.py (about 20 s).
"""

import numpy as np

import loadersim
from loadersim.harness import tuning
from loadersim.harness.fastloop import AxisGainVector, closed_loop, frequency_response
from loadersim.sizing import _areas


def main() -> None:
    cfg = loadersim.Config.default()
    points = tuning.build_points(cfg, (0.8, 1.0, 1.2), (1.0e9,))
    gains = [AxisGainVector.from_config(cfg, a) for a in range(2)]
    w = 2 * np.pi * np.array([8.0])
    lo, hi = np.asarray(cfg.mechanism.end_stop_min_m), np.asarray(cfg.mechanism.end_stop_max_m)
    for c in (0.0, 0.5, 1.0, 1.5):
        db, lag = [], []
        for pm in points:
            H = frequency_response(closed_loop(pm, gains, True), w, pm.dt_s)
            for a in range(2):
                r = H[:, a, a] + 1j * w * H[:, a, 2 + a] - w**2 * H[:, a, 4 + a]
                A1, A2 = _areas(cfg, a)
                A = 0.5 * (A1 + A2)
                cy = cfg.hydraulics.cylinder[a]
                vt = cy.dead_volume_cap_m3 + cy.dead_volume_rod_m3 + 0.5 * (A1 + A2) * (hi[a] - lo[a])
                k = c * pm.flow_scale[a] / A * vt / (4 * pm.bulk_modulus_pa) * pm.M[a, a] / A
                r = r + k * (1j * w) ** 3 * H[:, a, 6 + a]
                db.append((a, 20 * np.log10(abs(r[0]))))
                lag.append(-np.degrees(np.angle(r[0])))
        d1 = [v for a, v in db if a == 0]
        d4 = [v for a, v in db if a == 1]
        print(
            f"c = {c:.1f}: 8 Hz gain actuator 1 {min(d1):+.2f} … {max(d1):+.2f} dB, actuator 4 {min(d4):+.2f} … "
            f"{max(d4):+.2f} dB; largest lag {max(lag):.1f}°"
        )


if __name__ == "__main__":
    main()
