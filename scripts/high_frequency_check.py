"""The linear loop against the nonlinear C++ loop above the bandwidth sweeps (docs/controller.md).

Stepped sines at 14–60 Hz, feedback alone, payload 0.8, in the middle and at corner (−roll, −pitch). The
amplitude at each frequency is kept under 60 % of the supervisor's acceleration limit, so the reference governor
never acts. It prints the measured minus the predicted gain (dB) and phase (deg), and the predicted gain.
Run: .venv/bin/python scripts/high_frequency_check.py (about 20 s).
"""

import numpy as np

import loadersim
from loadersim.harness import linear_model, measure_frequency_response, reference_response

FREQS_HZ = (14, 20, 30, 40, 60)


def main() -> None:
    cfg = loadersim.Config.default()
    limits = cfg.supervisor.accel_limit_mps2
    for name, pose in (("middle", (0.0, 0.0)), ("corner --", (np.radians(-6.3), np.radians(-5.3)))):
        sys = linear_model(cfg, pose, 0.8, feedforward=False)
        for axis in (0, 1):
            print(f"{name}, actuator {'14'[axis]}:")
            for f in FREQS_HZ:
                amp = min(1.5e-3, 0.6 * limits[axis] / (2 * np.pi * f) ** 2)
                _, g, ph = measure_frequency_response(cfg, axis, [f], amp, pose=pose, payload=0.8, feedforward=False)
                h = reference_response(sys, axis, [f])[0]
                ddb = 20 * np.log10(g[0]) - 20 * np.log10(abs(h))
                ddeg = (ph[0] - np.degrees(np.angle(h)) + 180) % 360 - 180
                print(
                    f"  {f:>3} Hz, {amp * 1e3:.3f} mm: measured − linear {ddb:+.2f} dB, {ddeg:+.1f}°"
                    f" (linear {20 * np.log10(abs(h)):.1f} dB)"
                )


if __name__ == "__main__":
    main()
