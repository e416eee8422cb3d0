// The live controller's per-sample step: cues (parsed and streamed, cue.hpp) → the C++ planner → the supervised
// servo → the I/O outputs, with the watchdog, the fades, the e-stop and the interlocks. The binary's real-time loop
// (cpp/cli/live_loop.cpp) calls live_step once per sample between IoDriver::read and write; the threads around it
// feed it through rings. live_step is noexcept and allocates nothing.
//
// States: the controller starts PARKED. ENGAGE (a command, or --engage) engages only while the interlocks are
// closed and no fault is latched; once ENGAGED it holds the middle until the first valid cue, which arms the cue
// watchdog. The cue's gain fades in and out (pause, resume, intensity, engage, a lost cue) at 1/fade_time_s.
//   - no valid cue for cue_timeout_s: cue_lost is latched, the cue fades out, the platform parks; later cues do
//     not re-engage it: RESET (in PARKED) and then ENGAGE do;
//   - the e-stop input: estop latched, a park at once (category 1 stop), the enable output dropped
//     estop_enable_delay_s later (≤ 1 s) or when PARKED, whichever is first; the supervisor then goes to HOLD
//     and OFF. With the e-stop released, RESET (in PARKED or OFF) and ENGAGE start again. The category 0 stop
//     (power off) is hard-wired, outside this software;
//   - an interlock opened while ENGAGING or ENGAGED: interlock latched, a park;
//   - the overrun policy: see live_step.
#pragma once

#include <array>
#include <cstdint>

#include "loadersim/controller/supervisor.hpp"
#include "loadersim/live/cue.hpp"
#include "loadersim/live/io.hpp"
#include "loadersim/planner/planner.hpp"

namespace loadersim {

/// The [live] section.
struct LiveParams {
  double cue_timeout_s = 0.1;             // the watchdog: no valid cue this long and the platform parks
  double playback_delay_s = 0.02;         // cues play this long after they arrive (room to interpolate)
  double extrapolation_horizon_s = 0.05;  // beyond the newest cue, extrapolate at most this far, then hold
  double fade_time_s = 1.0;               // a fade from 0 to full cue gain takes this long
  double estop_enable_delay_s = 0.5;      // the enable drops this long after an e-stop, ≤ 1 s
  int overrun_consecutive = 5;            // this many consecutive late steps latch `overrun` (one is counted only)
  double stall_limit_s = 0.05;            // a wake-up later than this (the loop stalled) latches `overrun` at once
  double telemetry_rate_hz = 50.0;        // telemetry datagrams per second (--telemetry), a divisor of the loop rate
  CueLimits limits;
};

/// Requests of this sample (from the command datagrams and the binary's flags).
struct LiveCommands {
  bool engage = false, park = false, reset = false, hold = false, pause = false, resume = false;
  double intensity = -1.0;  // ≥ 0: set the intensity (0..1)
};

class LiveController {
 public:
  /// The supervisor (with its controller and model) and the planner the loop runs. Not real-time.
  ConfigError configure(const Supervisor& supervisor, const Planner& planner, const LiveParams& params);
  const Supervisor& supervisor() const noexcept { return supervisor_; }
  const Planner& planner() const noexcept { return planner_; }
  const LiveParams& params() const noexcept { return params_; }
  double dt_s() const noexcept { return planner_.dt_s(); }

 private:
  Supervisor supervisor_;
  Planner planner_;
  LiveParams params_;
};

struct LiveCounters {
  std::uint64_t samples = 0;
  std::uint64_t engage_refused = 0;     // ENGAGE while an interlock was open or a fault latched
  std::uint64_t late_steps = 0;         // steps longer than the overrun budget
  std::uint64_t missed_periods = 0;     // whole periods the loop woke up late by
  double worst_wake_late_s = 0.0;
  std::uint64_t plan_failures = 0;      // planner steps that failed (the last good reference held)
  std::uint64_t commands = 0;           // command datagrams taken (the caller counts them as it parses)
};

struct LiveData {
  PlannerData planner;
  ServoState servo;
  MechanismData scratch;
  CueStream stream;
  double gain = 0.0;        // the cue's gain now, 0..1 (the fade)
  double intensity = 1.0;   // what the gain goes to while cues flow
  bool paused = false;
  bool armed = false;       // the watchdog: armed at the first valid cue while engaged
  double estop_at_s = -1.0; // loop time of the e-stop, or −1 (cleared by a RESET once it is released)
  bool disabled = false;    // the enable is off (after an e-stop): the supervisor is taken to OFF
  int late_run = 0;         // consecutive late steps
  LiveCounters counters;
  // ---- the last sample, for the log ----
  Vector2 cue = Vector2::Zero();  // the stream's value (ω_x, ω_y in rad/s, or roll, pitch in rad) before the gain
  bool cue_pose = false;
  double cue_age_s = 0.0;
  ServoInputs servo_in;
  ServoOutputs servo_out;
};

/// PARKED at the measured lengths s_meas, the planner at rest, the stream empty. Not real-time (the stream's
/// parameters are copied in).
void live_reset(const LiveController& live, LiveData& data, const Vector2& s_meas);

/// One sample at loop time t_s: `in` from IoDriver::read, the commands of this sample, the measured duration of
/// the last step's computation and how late this sample woke up (0 in lockstep and simulation); `out` for
/// IoDriver::write. Returns the servo step's status (kOk, or a non-finite input the supervisor holds against).
///
/// The overrun policy: a computation longer than [supervisor] overrun_budget_s (NaN or negative too) is a late
/// step, counted; overrun_consecutive of them in a row latch `overrun`. A wake-up later than stall_limit_s (the
/// loop stalled) latches it at once. Shorter wake-up delays are counted as missed periods: the jitter of a
/// machine without real-time priority, not a fault.
Status live_step(const LiveController& live, LiveData& data, double t_s, const IoInputs& in, const LiveCommands& cmd,
                 double last_step_duration_s, double wake_late_s, IoOutputs& out) noexcept;

}  // namespace loadersim
