// The [plan] section: how the loader's motion becomes the platform's reference (docs/planning.md). Plain data,
// like the other parameter structs; the ranges of its fields are declared in the configuration table
// (loadersim/config/schema.hpp), which checks them: config::validate(const PlanParams&).
//
// The C++ planner (planner.hpp) runs its chain from these, offline for Python's plan() and live.
#pragma once

namespace loadersim {

struct PlanParams {
  double f_gr_hz = 8.0;            // low-pass cut-off on ω_x, ω_y (paper §5), Hz; 0 = no low-pass
  int filter_order = 2;            // Butterworth order of that low-pass
  bool zero_phase = false;         // offline only: forward-backward filtering (no lag, not causal)
  double drift_hz = 0.02;          // first-order high-pass on the rates before integration (slow drift only), Hz
  double washout_hz = 0.005;       // reference layer: first-order washout of roll and pitch to the middle, Hz; 0 = off
  double roll_scale = 1.0;         // reference layer: motion scaling of roll about the middle
  double pitch_scale = 1.0;        // ... and of pitch
  double velocity_fraction = 0.9;  // planner's velocity limit, fraction of supervisor.velocity_limit_mps
  double accel_fraction = 0.9;     // planner's acceleration limit, fraction of supervisor.accel_limit_mps2 ...
  double force_fraction = 0.75;    // ... and no more than leaves this share of the actuator's force for the motion
  double lead_in_s = 1.0;          // the servo holds the middle this long before the ride starts, s
};

}  // namespace loadersim
