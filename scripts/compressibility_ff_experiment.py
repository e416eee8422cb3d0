"""What the compressibility part of the flow feed-forward does to the response with feed-forward at 8 Hz.

The flow feed-forward has two parts (docs/controller.md): the flow that moves the piston, and the flow that
compresses the oil to build the inverse-dynamics force. This script evaluates the linear loop with feed-forward
(loadersim.harness.fastloop) over 9 poses × 3 payloads (the machine described lighter and heavier: model and plant
alike, `Config.with_payload`) at the nominal bulk modulus, with the second part removed
and as shipped, and prints the 8 Hz gain range per actuator and the largest lag.
Run: .venv/bin/python scripts/compressibility_ff_experiment.py (about 20 s).
"""

from dataclasses import replace

import numpy as np

import loadersim
from loadersim.harness import tuning
from loadersim.harness.fastloop import AxisGainVector


def main() -> None:
    cfg = loadersim.Config.default()
    points = [pm for pl in (0.8, 1.0, 1.2) for pm in tuning.build_points(cfg.with_payload(pl), [{}])]
    gains = [AxisGainVector.from_config(cfg, a) for a in range(2)]
    for label, strip in (("without the compressibility part", True), ("as shipped", False)):
        r = np.array(
            [
                tuning._ff_response(replace(pm, comp_scale=0 * pm.comp_scale) if strip else pm, gains, [8.0])[0]
                for pm in points
            ]
        )  # (points, 2)
        db = 20 * np.log10(np.abs(r))
        lag = -np.degrees(np.angle(r))
        print(
            f"{label}: 8 Hz gain actuator 1 {db[:, 0].min():+.2f} … {db[:, 0].max():+.2f} dB, actuator 4 "
            f"{db[:, 1].min():+.2f} … {db[:, 1].max():+.2f} dB; largest lag {lag.max():.1f}°"
        )


if __name__ == "__main__":
    main()
