// Supervisor: baseline safety inside the controller step (docs/safety.md has the table of faults and reactions).
//
// Motion states: OFF → ENGAGING (pressure up, then a ramp from park to the first reference) → ENGAGED →
// PARKING → PARKED, and HOLD (valves to null, holding on trapped oil). Beside them a latched fault word: the
// bits of every check that tripped, cleared only by a reset while PARKED or OFF.
// Every sample: finite inputs; the reference limited to the soft limits, the velocity and acceleration limits
// (clamped and counted, never passed on); sensor plausibility (range, rate, stuck); pressures within limits;
// following-error bound; step overrun. Reactions: where the loop still works, a controlled park with bounded
// acceleration; where it cannot (supply lost, a displacement sensor failed), valves to null.
// Nothing here throws, allocates or prints.
#pragma once

#include <array>
#include <cstdint>

#include "loadersim/controller/controller.hpp"

namespace loadersim {

enum class MotionState : std::uint8_t { kOff = 0, kEngaging, kEngaged, kParking, kParked, kHold };
const char* to_string(MotionState s) noexcept;

/// Fault bits (latched).
enum Fault : std::uint32_t {
  kFaultNone = 0,
  kFaultInputNonFinite = 1u << 0,       // a measurement was NaN/Inf
  kFaultReferenceNonFinite = 1u << 1,   // the reference was NaN/Inf (the last good one is held)
  kFaultDisplacementRange = 1u << 2,    // a length reading outside the stroke (± margin)
  kFaultDisplacementRate = 1u << 3,     // a length reading jumped faster than any real motion
  kFaultDisplacementStuck = 1u << 4,    // a length reading frozen while the valve drives
  kFaultPressureRange = 1u << 5,        // a pressure reading no chamber can have (transducer failed)
  kFaultSupplyLost = 1u << 6,           // supply pressure below the minimum
  kFaultFollowingError = 1u << 7,       // |s_ref − s| above the bound
  kFaultOverrun = 1u << 8,              // the previous step took longer than its budget
  kFaultPressureHigh = 1u << 9,         // a chamber pressure above the working limit (real over-pressure)
  kFaultEngageTimeout = 1u << 10,       // the engage ramp did not reach the reference in time
  // Raised outside the servo step (SupervisorInputs::external_faults), by the live controller:
  kFaultCueLost = 1u << 11,             // no valid cue for cue_timeout_s: the cue fades out and the platform parks
  kFaultEstop = 1u << 12,               // the e-stop input: park at once (category 1), then the enable drops
  kFaultInterlock = 1u << 13,           // an operator interlock opened while the platform moved
};
constexpr int kFaultBits = 14;
/// The stable name of fault bit `bit` (0 ≤ bit < kFaultBits), as in the logs and docs/safety.md; "?" otherwise.
const char* fault_name(int bit) noexcept;
/// Faults after which the servo loop cannot be trusted: valves to null (HOLD) instead of a park.
constexpr std::uint32_t kFaultsLoopLost = kFaultInputNonFinite | kFaultDisplacementRange | kFaultDisplacementRate |
                                          kFaultDisplacementStuck | kFaultSupplyLost | kFaultPressureRange;

/// Where the soft length limits come from.
enum class SoftLimits : std::uint8_t {
  kWorkspace = 0,  // the workspace lengths, less and plus soft_margin_m; soft_min_m and soft_max_m stay 0
  kExplicit,       // soft_min_m and soft_max_m as given (0 is a length like any other, and refused)
};

struct SupervisorParams {
  // The soft length limits. configure() derives them from the workspace (kWorkspace), and its params() then
  // hold the numbers it uses, as kExplicit. A number given with kWorkspace is refused, not ignored.
  SoftLimits soft_limits = SoftLimits::kWorkspace;
  double soft_margin_m = 0.002;               // kWorkspace: how far outside the workspace lengths, in [0, 0.02] m
  Vector2 soft_min_m = Vector2::Zero();       // kExplicit: the low limits (s1, s4), m
  Vector2 soft_max_m = Vector2::Zero();       // kExplicit: the high limits, m
  // Commissioning only (sensor zeroing, loadersim.harness.zeroing): the soft limits may lie this far past the
  // end stops, so that a reference can drive a cylinder onto its stop whatever its transducer's zero error.
  // 0 in service: the soft limits then lie inside the end stops. In [0, 0.005], m.
  double end_stop_overtravel_m = 0.0;
  Vector2 velocity_limit_mps{0.8, 0.6};
  Vector2 accel_limit_mps2{40.0, 30.0};
  double park_accel_at_com_g = 0.3;           // bound on the acceleration of O_k while parking
  double park_velocity_mps = 0.1;
  double park_jerk_mps3 = 60.0;               // the park (and the engage ramp) start and stop smoothly
  double engage_pressure_time_s = 0.5;        // ENGAGING, phase 1: pressure up at park
  double engage_speed_mps = 0.05;             // ENGAGING, phase 2: ramp to the first reference
  double engage_timeout_s = 10.0;             // phase 2 longer than this: fault, park
  double following_error_m = 0.010;
  double pressure_limit_pa = 225e5;           // working limit: above the supply, just below the relief (231 bar)
  double pressure_max_pa = 260e5;             // plausible range of a reading: above it, or below
  double pressure_min_pa = -1e5;              //   absolute zero, the transducer is broken
  double supply_min_pa = 150e5;
  double displacement_margin_m = 0.005;       // plausible readings: [end stop − margin, end stop + margin]
  double displacement_rate_max_mps = 3.0;     // faster than this between two samples is not motion
  int stuck_samples = 200;                    // identical readings for this many samples while the valve drives
  double stuck_valve_min = 0.05;              // "drives": |u| above this
  double overrun_budget_s = 0.0;              // 0 → one sample period
};

struct SupervisorInputs {
  bool engage = false;   // requests, each acted on in the states where it applies
  bool park = false;
  bool off = false;
  bool reset = false;
  bool hold = false;
  double supply_pressure_pa = 0.0;       // measured
  double last_step_duration_s = 0.0;     // measured by the caller's executor (0 in simulation)
  std::uint32_t external_faults = 0;     // Fault bits raised outside the servo step, latched like its own
};

/// Counters of limiting events (never silent) and the current fault word.
struct SupervisorReport {
  MotionState state = MotionState::kOff;
  std::uint32_t faults = 0;
  std::array<std::uint32_t, 2> clamp_position{{0, 0}};   // samples with the reference clipped at a soft limit
  std::array<std::uint32_t, 2> clamp_velocity{{0, 0}};
  std::array<std::uint32_t, 2> clamp_acceleration{{0, 0}};
  std::uint32_t reference_rejected = 0;                   // non-finite references replaced by the last good one
};

class Supervisor {
 public:
  Supervisor();
  /// Derives the defaults (soft limits from the workspace, park accelerations from 0.3 g at O_k) and validates.
  ConfigError configure(const Controller& controller, const SupervisorParams& params);
  const Controller& controller() const noexcept { return controller_; }
  const SupervisorParams& params() const noexcept { return params_; }
  const Vector2& park_lengths() const noexcept { return park_; }
  const Vector2& park_accel_mps2() const noexcept { return park_accel_; }

 private:
  Controller controller_;
  SupervisorParams params_;
  Vector2 park_ = Vector2::Zero();
  Vector2 park_accel_ = Vector2::Zero();
};

struct ServoState {
  ControllerState controller;
  SupervisorReport report;
  Vector2 ref_s = Vector2::Zero(), ref_v = Vector2::Zero(), ref_a = Vector2::Zero();  // the governor's state
  Vector2 last_good_ref = Vector2::Zero();
  Vector2 last_meas = Vector2::Zero();
  Vector2 last_valve = Vector2::Zero();
  Vector2 v_est = Vector2::Zero();               // measured velocity, filtered (2 ms), m/s
  std::array<int, 2> same_count{{0, 0}};
  std::array<bool, 2> tracking{{false, false}};  // the governor passes the reference through untouched
  double time_in_state_s = 0.0;
  bool initialised = false;
};

struct ServoInputs {
  ControllerInputs controller;   // reference (from the planner) and measurements
  SupervisorInputs supervisor;
};

struct ServoOutputs {
  ControllerOutputs controller;
  Vector2 s_ref_applied = Vector2::Zero();   // the limited reference the cascade followed (2), m
};

/// Starts the servo in `state` at rest at lengths s (ENGAGED: the reference governor starts there; PARKED/OFF:
/// at the park lengths). Not real-time (called once).
void servo_reset(const Supervisor& sup, ServoState& st, MotionState state, const Vector2& s);

/// One sample of supervisor + cascade. Real-time safe: noexcept, no allocation.
Status servo_step(const Supervisor& sup, ServoState& st, MechanismData& scratch, const ServoInputs& in,
                  ServoOutputs& out) noexcept;

}  // namespace loadersim
