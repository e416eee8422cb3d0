#include "loadersim/live/live.hpp"

#include <algorithm>
#include <cmath>

namespace loadersim {

ConfigError LiveController::configure(const Supervisor& supervisor, const Planner& planner, const LiveParams& p) {
  // the ranges of the [live] keys (the configuration table declares the same; a gtest holds the two together)
  auto in = [](double v, double lo, double hi, bool lo_open) { return std::isfinite(v) && (lo_open ? v > lo : v >= lo) && v <= hi; };
  if (!in(p.cue_timeout_s, 0, 10, true)) return {"live.cue_timeout_s", "must be in (0, 10] s"};
  if (!in(p.playback_delay_s, 0, 0.5, false)) return {"live.playback_delay_s", "must be in [0, 0.5] s"};
  if (!in(p.extrapolation_horizon_s, 0, 0.5, false)) return {"live.extrapolation_horizon_s", "must be in [0, 0.5] s"};
  if (!in(p.fade_time_s, 0, 60, true)) return {"live.fade_time_s", "must be in (0, 60] s"};
  if (!in(p.estop_enable_delay_s, 0, 1, false)) return {"live.estop_enable_delay_s", "must be in [0, 1] s"};
  if (p.overrun_consecutive < 1 || p.overrun_consecutive > 1000) return {"live.overrun_consecutive", "must be in [1, 1000]"};
  if (!in(p.stall_limit_s, 0, 1, true)) return {"live.stall_limit_s", "must be in (0, 1] s"};
  if (!in(p.telemetry_rate_hz, 50, 100, false)) return {"live.telemetry_rate_hz", "must be in [50, 100] Hz"};
  {
    const double per = 1.0 / (planner.dt_s() * p.telemetry_rate_hz);  // loop samples per telemetry datagram
    if (std::abs(per - std::round(per)) > 1e-9 * per)
      return {"live.telemetry_rate_hz", "must divide the controller rate (a whole number of samples per datagram)"};
  }
  if (!in(p.limits.omega_max_radps, 0, 100, true)) return {"live.cue_omega_max_radps", "must be in (0, 100] rad/s"};
  if (!in(p.limits.force_max_mps2, 0, 1000, true)) return {"live.cue_force_max_mps2", "must be in (0, 1000] m/s2"};
  if (!in(p.limits.angle_max_rad, 0, 1.5, true)) return {"live.cue_angle_max_rad", "must be in (0, 1.5] rad"};
  if (std::abs(planner.dt_s() - supervisor.controller().dt_s()) > 1e-15)
    return {"controller.rate_hz", "the planner and the controller must run at the same rate"};
  supervisor_ = supervisor;
  planner_ = planner;
  params_ = p;
  return {};
}

void live_reset(const LiveController& live, LiveData& d, const Vector2& s_meas) {
  reset(live.planner(), d.planner);
  servo_reset(live.supervisor(), d.servo, MotionState::kParked, s_meas);
  d.stream = CueStream(
      CueStreamParams{live.params().playback_delay_s, live.params().extrapolation_horizon_s, live.params().limits});
  d.gain = 0.0;
  d.intensity = 1.0;
  d.paused = false;
  d.armed = false;
  d.estop_at_s = -1.0;
  d.disabled = false;
  d.late_run = 0;
  d.counters = LiveCounters{};
}

Status live_step(const LiveController& live, LiveData& d, double t_s, const IoInputs& in, const LiveCommands& cmd,
                 double last_step_duration_s, double wake_late_s, IoOutputs& out) noexcept {
  const LiveParams& p = live.params();
  const double dt = live.dt_s();
  const MotionState state = d.servo.report.state;
  const bool moving = state == MotionState::kEngaged || state == MotionState::kEngaging;
  SupervisorInputs& si = d.servo_in.supervisor;
  si = SupervisorInputs{};
  // ---- requests ----
  if (cmd.pause) d.paused = true;
  if (cmd.resume) d.paused = false;
  if (cmd.intensity >= 0) d.intensity = std::min(cmd.intensity, 1.0);
  if (cmd.engage) {
    if (in.interlocks_ok() && d.servo.report.faults == 0) si.engage = true;
    else ++d.counters.engage_refused;
  }
  si.park = cmd.park;
  si.hold = cmd.hold;
  si.reset = cmd.reset;
  const bool stopped = state == MotionState::kParked || state == MotionState::kOff;
  if (cmd.reset && stopped && !in.estop) d.estop_at_s = -1.0;  // a released e-stop, reset where it is safe
  if (state != MotionState::kEngaged) d.armed = false;           // re-armed by the first cue of the next engage
  // ---- the cue, the watchdog and the fade ----
  const bool have = d.stream.sample(t_s, d.cue, d.cue_pose);
  d.cue_age_s = d.stream.age_s(t_s);
  if (state == MotionState::kEngaged && have && !d.armed && d.cue_age_s <= p.cue_timeout_s) d.armed = true;
  std::uint32_t external = 0;
  if (d.armed && state == MotionState::kEngaged && d.cue_age_s > p.cue_timeout_s) {
    external |= kFaultCueLost;
    d.armed = false;
  }
  const bool flowing = have && d.armed && state == MotionState::kEngaged;
  const double target = flowing && !d.paused ? d.intensity : 0.0;
  const double slew = dt / p.fade_time_s;
  d.gain = std::clamp(target, d.gain - slew, d.gain + slew);
  // ---- safety inputs ----
  if (in.estop) {
    external |= kFaultEstop;
    if (d.estop_at_s < 0) d.estop_at_s = t_s;
  }
  if (!in.interlocks_ok() && moving) external |= kFaultInterlock;
  if (d.disabled) {
    if (state == MotionState::kHold || state == MotionState::kParked) si.off = true;
    else if (state != MotionState::kOff) si.hold = true;
  }
  si.external_faults = external;
  // overrun: one late step is counted, `overrun_consecutive` in a row latch the fault
  const double budget = live.supervisor().params().overrun_budget_s;
  const bool late = !(last_step_duration_s >= 0 && last_step_duration_s <= budget);  // NaN and negative are late
  d.counters.late_steps += late ? 1 : 0;
  d.late_run = late ? d.late_run + 1 : 0;
  const bool stalled = !(wake_late_s <= p.stall_limit_s);  // NaN too
  if (wake_late_s > dt) d.counters.missed_periods += static_cast<std::uint64_t>(wake_late_s / dt);
  d.counters.worst_wake_late_s = std::max(d.counters.worst_wake_late_s, wake_late_s);
  si.last_step_duration_s = d.late_run >= p.overrun_consecutive || stalled ? std::max(2.0 * budget, 1e-3) : 0.0;
  // ---- the plan ----
  const Status ps = d.cue_pose && have ? plan_pose_step(live.planner(), d.planner, d.gain * d.cue(0), d.gain * d.cue(1))
                                       : plan_step(live.planner(), d.planner, have ? Vector2(d.gain * d.cue) : Vector2::Zero());
  if (ps != Status::kOk) ++d.counters.plan_failures;  // the planner's last good sample stays the reference
  ControllerInputs& ci = d.servo_in.controller;
  ci.s_ref = d.planner.s;
  ci.s_ref_dot = d.planner.s_dot;
  ci.s_ref_ddot = d.planner.s_ddot;
  ci.s_meas = in.s_m;
  ci.p_meas = in.pressure_pa;
  si.supply_pressure_pa = in.supply_pressure_pa;
  // ---- the servo ----
  const Status st = servo_step(live.supervisor(), d.servo, d.scratch, d.servo_in, d.servo_out);
  out.valve = d.servo_out.controller.valve;
  const MotionState now = d.servo.report.state;
  const bool estop_done =
      d.estop_at_s >= 0 && (t_s - d.estop_at_s >= p.estop_enable_delay_s || now == MotionState::kParked ||
                            now == MotionState::kHold || now == MotionState::kOff);
  out.enable = !estop_done;
  if (!out.enable) out.valve.setZero();
  // With the enable dropped the valves are null: the supervisor is told so (HOLD, then OFF), where a RESET of the
  // released e-stop and an ENGAGE can start again; a park it cannot finish is not left running.
  d.disabled = estop_done;
  ++d.counters.samples;
  return st;
}

}  // namespace loadersim
