#include "loadersim/controller/supervisor.hpp"

#include "loadersim/controller/governor.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace loadersim {

const char* to_string(MotionState s) noexcept {
  switch (s) {
    case MotionState::kOff: return "OFF";
    case MotionState::kEngaging: return "ENGAGING";
    case MotionState::kEngaged: return "ENGAGED";
    case MotionState::kParking: return "PARKING";
    case MotionState::kParked: return "PARKED";
    case MotionState::kHold: return "HOLD";
  }
  return "?";
}

const char* fault_name(int bit) noexcept {
  static const char* const names[kFaultBits] = {
      "input_non_finite", "reference_non_finite", "displacement_range", "displacement_rate", "displacement_stuck",
      "pressure_range",   "supply_lost",          "following_error",    "overrun",           "pressure_high",
      "engage_timeout",   "cue_lost",             "estop",              "interlock"};
  return bit >= 0 && bit < kFaultBits ? names[bit] : "?";
}

Supervisor::Supervisor() { (void)configure(Controller(), SupervisorParams{}); }

ConfigError Supervisor::configure(const Controller& controller, const SupervisorParams& in) {
  SupervisorParams p = in;
  const Mechanism& m = controller.model().mechanism();
  const Matrix2& ws = m.workspace_lengths();
  if (!(std::isfinite(p.end_stop_overtravel_m) && p.end_stop_overtravel_m >= 0 && p.end_stop_overtravel_m <= 0.005))
    return {"supervisor.end_stop_overtravel_m", "must be in [0, 0.005] m"};
  const double over = p.end_stop_overtravel_m;
  if (!(std::isfinite(p.soft_margin_m) && p.soft_margin_m >= 0 && p.soft_margin_m <= 0.02))
    return {"supervisor.soft_margin_m", "must be in [0, 0.02] m"};
  if (p.soft_limits == SoftLimits::kWorkspace) {
    for (int i = 0; i < 2; ++i) {
      const std::string f = i == 0 ? "[0]" : "[1]";
      const char* given = "is given while supervisor.soft_limits is \"workspace\" (set it to \"explicit\" to use it)";
      if (p.soft_min_m(i) != 0.0) return {"supervisor.soft_min_m" + f, given};
      if (p.soft_max_m(i) != 0.0) return {"supervisor.soft_max_m" + f, given};
      p.soft_min_m(i) = ws(i, 0) - p.soft_margin_m;
      p.soft_max_m(i) = ws(i, 1) + p.soft_margin_m;
    }
    p.soft_limits = SoftLimits::kExplicit;  // what params() reports: the numbers in use
  } else if (p.soft_limits != SoftLimits::kExplicit) {
    return {"supervisor.soft_limits", "must be \"workspace\" or \"explicit\""};
  }
  for (int i = 0; i < 2; ++i) {
    const std::string f = i == 0 ? "[0]" : "[1]";
    const std::string where = over > 0 ? "no further past the end stops than end_stop_overtravel_m" : "inside the end stops";
    if (!(p.soft_min_m(i) >= m.params().end_stop_min_m(i) - over && p.soft_min_m(i) < p.soft_max_m(i)))
      return {"supervisor.soft_min_m" + f, "must lie " + where + " and below soft_max_m"};
    if (!(p.soft_max_m(i) <= m.params().end_stop_max_m(i) + over))
      return {"supervisor.soft_max_m" + f, "must lie " + where};
    if (!(p.soft_min_m(i) <= ws(i, 0))) return {"supervisor.soft_min_m" + f, "must enclose the workspace lengths"};
    if (!(p.soft_max_m(i) >= ws(i, 1))) return {"supervisor.soft_max_m" + f, "must enclose the workspace lengths"};
    if (!(std::isfinite(p.velocity_limit_mps(i)) && p.velocity_limit_mps(i) > 0))
      return {"supervisor.velocity_limit_mps" + f, "must be finite and positive"};
    if (!(std::isfinite(p.accel_limit_mps2(i)) && p.accel_limit_mps2(i) > 0))
      return {"supervisor.accel_limit_mps2" + f, "must be finite and positive"};
  }
  auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  if (!(positive(p.park_accel_at_com_g) && p.park_accel_at_com_g <= 1.0))  // beyond 1 g a park is not gentle
    return {"supervisor.park_accel_at_com_g", "must be in (0, 1] g"};
  if (!positive(p.park_velocity_mps)) return {"supervisor.park_velocity_mps", "must be positive"};
  if (!positive(p.park_jerk_mps3)) return {"supervisor.park_jerk_mps3", "must be positive"};
  if (!(std::isfinite(p.engage_pressure_time_s) && p.engage_pressure_time_s >= 0))
    return {"supervisor.engage_pressure_time_s", "must be >= 0"};
  if (!positive(p.engage_speed_mps)) return {"supervisor.engage_speed_mps", "must be positive"};
  if (!positive(p.following_error_m)) return {"supervisor.following_error_m", "must be positive"};
  if (!(std::isfinite(p.pressure_limit_pa) && p.pressure_limit_pa > 0))
    return {"supervisor.pressure_limit_pa", "must be positive"};
  if (!(p.pressure_max_pa > p.pressure_limit_pa && p.pressure_max_pa > controller.model().supply_pressure_pa()))
    return {"supervisor.pressure_max_pa", "must be above the working limit and the supply pressure"};
  if (!positive(p.displacement_rate_max_mps)) return {"supervisor.displacement_rate_max_mps", "must be positive"};
  // Upper bound: 20000 samples is 10 s at 2 kHz; a longer window leaves a frozen transducer undetected.
  if (p.stuck_samples < 2 || p.stuck_samples > 20000) return {"supervisor.stuck_samples", "must be in [2, 20000]"};
  // Upper bound: 10 ms is 20 samples at 2 kHz; a larger budget would let the loop stall unnoticed.
  if (!(std::isfinite(p.overrun_budget_s) && p.overrun_budget_s >= 0 && p.overrun_budget_s <= 0.01))
    return {"supervisor.overrun_budget_s", "must be in [0, 0.01] s (0: one sample period)"};
  if (!(std::isfinite(p.displacement_margin_m) && p.displacement_margin_m >= 0))
    return {"supervisor.displacement_margin_m", "must be >= 0"};
  if (!(std::isfinite(p.supply_min_pa) && p.supply_min_pa > 0)) return {"supervisor.supply_min_pa", "must be positive"};
  if (!(std::isfinite(p.stuck_valve_min) && p.stuck_valve_min >= 0 && p.stuck_valve_min < 1))
    return {"supervisor.stuck_valve_min", "must be in [0, 1)"};
  if (!(std::isfinite(p.pressure_min_pa) && p.pressure_min_pa < p.pressure_limit_pa))
    return {"supervisor.pressure_min_pa", "must be below the working limit"};
  if (!positive(p.engage_timeout_s)) return {"supervisor.engage_timeout_s", "must be positive"};
  if (p.overrun_budget_s == 0.0) p.overrun_budget_s = controller.dt_s();
  // Park accelerations: each axis may use half of the 0.3 g budget at O_k, through the largest |∂O_k/∂s_i|
  // over the workspace (so that both axes braking together stay within the bound).
  double jmax[2] = {0, 0};
  MechanismData d;
  const double rmax = m.params().workspace_roll_max_rad, pmax = m.params().workspace_pitch_max_rad;
  for (int a = -4; a <= 4; ++a)
    for (int b = -4; b <= 4; ++b) {
      if (inverse(m, d, rmax * a / 4.0, pmax * b / 4.0) != Status::kOk) continue;
      const Vector2 s = d.s;
      if (jacobians(m, d, s) != Status::kOk) continue;
      for (int i = 0; i < 2; ++i) jmax[i] = std::max(jmax[i], d.J_com.col(i).norm());
    }
  const double a_budget = p.park_accel_at_com_g * m.params().gravity_mps2;
  controller_ = controller;
  params_ = p;
  park_ = m.neutral_lengths();
  park_accel_ = Vector2(0.5 * a_budget / jmax[0], 0.5 * a_budget / jmax[1]);
  return {};
}

void servo_reset(const Supervisor& sup, ServoState& st, MotionState state, const Vector2& s) {
  st = ServoState{};
  st.report.state = state;
  const Vector2 at = (state == MotionState::kEngaged || state == MotionState::kHold) ? s : sup.park_lengths();
  st.ref_s = at;
  st.last_good_ref = at;
  st.last_meas = s;
  st.tracking = {{state == MotionState::kEngaged, state == MotionState::kEngaged}};
}

namespace {

// Parks and engage ramps are slow, smooth moves: a gentle governor, so that its jerk limit never fights it.
constexpr double kSlowGovernorHz = 3.0;
// Velocity estimate of the measured lengths for bumpless parks: a first-order filter of the sample differences
// with this time constant (4 samples at 2 kHz: the transducers' 2 µm noise becomes about 1 mm/s).
constexpr double kVelocityFilterTau_s = 0.002;
// While parking, the following-error bound is this many times the configured one, and at least the floor: a park
// starts from wherever the platform is, at speed, with the governor's catch-up error.
constexpr double kParkFollowingFactor = 5.0;
constexpr double kParkFollowingFloor_m = 0.005;
// A park stops short of the cushion by this much more (the model's cushion length is the described one).
constexpr double kCushionGuard_m = 0.005;
// Braking towards the cushion is asked 20 % harder than the room needs, so the governor's tracking lag and the
// sample delay still stop it short.
constexpr double kBrakingMargin = 1.2;
// Hand-overs: the engage ramp hands to ENGAGED within 0.1 mm of the (soft-limited) reference; PARKING ends in
// PARKED once the governed reference is at the park lengths (1 µm, 1 µm/s) and the readings within 0.5 mm.
constexpr double kEngageHandover_m = 1e-4;
constexpr double kParkedReference_m = 1e-6;
constexpr double kParkedReference_mps = 1e-6;
constexpr double kParkedReading_m = 5e-4;

bool loop_state(MotionState s) noexcept {
  return s == MotionState::kEngaged || s == MotionState::kParking || s == MotionState::kEngaging;
}

// The reference as given, checked: a non-finite one is refused (counted) and the last good one held, at rest.
std::uint32_t check_reference(ServoState& st, const ControllerInputs& ci, Vector2& s_d, Vector2& v_d,
                              Vector2& a_d) noexcept {
  s_d = ci.s_ref, v_d = ci.s_ref_dot, a_d = ci.s_ref_ddot;
  if (!s_d.allFinite() || !v_d.allFinite() || !a_d.allFinite()) {
    ++st.report.reference_rejected;
    s_d = st.last_good_ref;  // never passed on: hold the last good reference
    v_d.setZero();
    a_d.setZero();
    return kFaultReferenceNonFinite;
  }
  st.last_good_ref = s_d;
  return 0;
}

// The length readings: range, rate, stuck; the velocity estimate.
std::uint32_t check_lengths(const Supervisor& sup, ServoState& st, const Vector2& s_meas, double dt) noexcept {
  const SupervisorParams& p = sup.params();
  const MechanismParams& mp = sup.controller().model().mechanism().params();
  std::uint32_t fresh = 0;
  for (int i = 0; i < 2; ++i) {
    const double s = s_meas(i);
    if (s < mp.end_stop_min_m(i) - p.displacement_margin_m || s > mp.end_stop_max_m(i) + p.displacement_margin_m)
      fresh |= kFaultDisplacementRange;
    if (st.initialised && std::abs(s - st.last_meas(i)) > p.displacement_rate_max_mps * dt)
      fresh |= kFaultDisplacementRate;
    if (st.initialised)
      st.v_est(i) += ((s - st.last_meas(i)) / dt - st.v_est(i)) * dt / (kVelocityFilterTau_s + dt);
    const bool driving = std::abs(st.last_valve(i)) > p.stuck_valve_min;
    st.same_count[i] = (st.initialised && s == st.last_meas(i) && driving) ? st.same_count[i] + 1 : 0;
    if (st.same_count[i] >= p.stuck_samples) fresh |= kFaultDisplacementStuck;
  }
  return fresh;
}

// The pressures, the supply, and the following error.
std::uint32_t check_pressures_and_following(const Supervisor& sup, const ServoState& st, const ControllerInputs& ci,
                                            double supply_pressure_pa) noexcept {
  const SupervisorParams& p = sup.params();
  const SupervisorReport& rep = st.report;
  std::uint32_t fresh = 0;
  for (int j = 0; j < 4; ++j) {
    if (ci.p_meas(j) > p.pressure_max_pa || ci.p_meas(j) < p.pressure_min_pa) fresh |= kFaultPressureRange;
    else if (ci.p_meas(j) > p.pressure_limit_pa) fresh |= kFaultPressureHigh;
  }
  const bool supply_expected =
      rep.state == MotionState::kEngaged || rep.state == MotionState::kParking || rep.state == MotionState::kParked ||
      (rep.state == MotionState::kEngaging && st.time_in_state_s >= p.engage_pressure_time_s);
  if (supply_expected && supply_pressure_pa < p.supply_min_pa) fresh |= kFaultSupplyLost;
  const double bound = rep.state == MotionState::kParking
                           ? std::max(kParkFollowingFactor * p.following_error_m, kParkFollowingFloor_m)
                           : p.following_error_m;
  if (loop_state(rep.state) && (st.ref_s - ci.s_meas).cwiseAbs().maxCoeff() > bound) fresh |= kFaultFollowingError;
  return fresh;
}

// Every check of one sample; the new faults (also latched into the report).
std::uint32_t run_checks(const Supervisor& sup, ServoState& st, const ServoInputs& in, double dt, bool meas_ok,
                         Vector2& s_d, Vector2& v_d, Vector2& a_d) noexcept {
  const SupervisorParams& p = sup.params();
  const ControllerInputs& ci = in.controller;
  std::uint32_t fresh = meas_ok ? 0u : static_cast<std::uint32_t>(kFaultInputNonFinite);
  fresh |= check_reference(st, ci, s_d, v_d, a_d);
  if (meas_ok) {
    fresh |= check_lengths(sup, st, ci.s_meas, dt);
    fresh |= check_pressures_and_following(sup, st, ci, in.supervisor.supply_pressure_pa);
    st.last_meas = ci.s_meas;
  }
  if (in.supervisor.last_step_duration_s > p.overrun_budget_s) fresh |= kFaultOverrun;
  fresh |= in.supervisor.external_faults & (kFaultCueLost | kFaultEstop | kFaultInterlock);
  if (st.report.state == MotionState::kEngaging &&
      st.time_in_state_s > p.engage_pressure_time_s + p.engage_timeout_s)
    fresh |= kFaultEngageTimeout;
  st.initialised = true;
  st.report.faults |= fresh;
  return fresh;
}

// The state after this sample's faults and requests (a reset while PARKED or OFF clears the latched word).
MotionState next_state(ServoState& st, const SupervisorInputs& c, std::uint32_t fresh) noexcept {
  SupervisorReport& rep = st.report;
  const MotionState before = rep.state;
  if ((fresh & kFaultsLoopLost) && before != MotionState::kOff) return MotionState::kHold;
  if (fresh && (before == MotionState::kEngaged || before == MotionState::kEngaging)) return MotionState::kParking;
  if (fresh && before == MotionState::kParking && (fresh & kFaultFollowingError))
    return MotionState::kHold;  // the park itself is not followed: stop driving
  MotionState next = before;
  if (c.hold && before != MotionState::kOff) next = MotionState::kHold;
  else if (c.off && (before == MotionState::kParked || before == MotionState::kHold)) next = MotionState::kOff;
  else if (c.park && (before == MotionState::kEngaged || before == MotionState::kEngaging)) next = MotionState::kParking;
  else if (c.engage && rep.faults == 0 && (before == MotionState::kOff || before == MotionState::kParked))
    next = MotionState::kEngaging;
  if (c.reset && (before == MotionState::kParked || before == MotionState::kOff)) rep.faults = fresh;
  return next;
}

// Entering a state: the park starts where the platform is, at the speed it has (estimated); the engage ramp
// where it is, at rest, with a fresh controller.
void enter(ServoState& st, MotionState next, const Vector2& s_meas, bool meas_ok) noexcept {
  st.time_in_state_s = 0.0;
  if (next == MotionState::kParking && meas_ok) {
    st.ref_s = s_meas;
    st.ref_v = st.v_est;
    st.ref_a.setZero();
  }
  if (next == MotionState::kEngaging) {
    st.ref_s = meas_ok ? s_meas : st.ref_s;
    st.ref_v.setZero();
    st.ref_a.setZero();
    st.controller = ControllerState{};
  }
}

// ENGAGED, one axis: the reference passed through while it is inside every limit; the governor takes over only
// while a limit binds, and hands back once it has caught up with the reference again. Counts what acted.
void engaged_reference(const SupervisorParams& p, ServoState& st, int i, double s_d, double v_d, double a_d, double dt,
                       double& s, double& v, double& a) noexcept {
  SupervisorReport& rep = st.report;
  const GovernorLimits lim{p.soft_min_m(i), p.soft_max_m(i), p.velocity_limit_mps(i), p.accel_limit_mps2(i)};
  TrackState ts{s, v, 0.0, st.tracking[i]};
  const int acted = track_reference(ts, s_d, v_d, a_d, lim, dt);
  if (acted & kGovernedPosition) ++rep.clamp_position[i];
  if (acted & kGovernedVelocity) ++rep.clamp_velocity[i];
  if (acted & kGovernedJump) ++rep.clamp_velocity[i];  // a jump in the reference, governed
  if (acted & kGovernedAcceleration) ++rep.clamp_acceleration[i];
  s = ts.s, v = ts.v, a = ts.a;
  st.tracking[i] = ts.tracking;
}

// PARKING, PARKED, one axis: to the park lengths, within the park acceleration, jerk and velocity. The park brakes
// at its gentle rate unless the platform is moving towards an end stop too fast to stop short of its cushion
// (less kCushionGuard_m) at that rate: then it brakes as hard as that needs, up to the acceleration limit. (A
// fault reaction may cross a soft limit; it must not reach the end stop.)
void park_reference(const Supervisor& sup, const ServoState& st, int i, double dt, double& s, double& v,
                    double& a) noexcept {
  const SupervisorParams& p = sup.params();
  const ServoModel& model = sup.controller().model();
  const MechanismParams& mp = model.mechanism().params();
  const double park = sup.park_lengths()(i), gentle = sup.park_accel_mps2()(i);
  const double guard = model.axis(i).cushion_length_m + kCushionGuard_m;
  const double lo = std::min(mp.end_stop_min_m(i) + guard, park);
  const double hi = std::max(mp.end_stop_max_m(i) - guard, park);
  const double room = v > 0 ? hi - s : s - lo;
  const double needed = room > 1e-9 ? v * v / (2.0 * room) : p.accel_limit_mps2(i);
  const double amax = std::clamp(needed * kBrakingMargin, gentle, std::max(gentle, p.accel_limit_mps2(i)));
  const double jmax = amax > gentle ? 0.0 : p.park_jerk_mps3;  // hard braking: no jerk limit
  govern(s, v, a, park, 0.0, 0.0, GovernorLimits{lo, hi, std::max(p.park_velocity_mps, std::abs(v)), amax}, dt,
         st.ref_a(i), jmax, kSlowGovernorHz);
}

// The governed reference of every axis for the state `next` (ENGAGED, ENGAGING, PARKING or PARKED); its
// acceleration into a_ref.
void governed_reference(const Supervisor& sup, ServoState& st, MotionState next, const Vector2& s_d,
                        const Vector2& v_d, const Vector2& a_d, double dt, Vector2& a_ref) noexcept {
  const SupervisorParams& p = sup.params();
  for (int i = 0; i < 2; ++i) {
    double s = st.ref_s(i), v = st.ref_v(i), a = 0;
    const double smin = p.soft_min_m(i), smax = p.soft_max_m(i);
    if (next == MotionState::kEngaged) {
      engaged_reference(p, st, i, s_d(i), v_d(i), a_d(i), dt, s, v, a);
    } else if (next == MotionState::kEngaging) {
      const bool ramp = st.time_in_state_s >= p.engage_pressure_time_s;
      govern(s, v, a, ramp ? std::clamp(s_d(i), smin, smax) : s, ramp ? v_d(i) : 0.0, ramp ? a_d(i) : 0.0,
             GovernorLimits{smin, smax, p.engage_speed_mps, sup.park_accel_mps2()(i)}, dt, st.ref_a(i),
             p.park_jerk_mps3, kSlowGovernorHz);
    } else {
      park_reference(sup, st, i, dt, s, v, a);
    }
    st.ref_s(i) = s;
    st.ref_v(i) = v;
    st.ref_a(i) = a;
    a_ref(i) = a;
  }
}

// The hand-overs at the end of a sample: the ramp to ENGAGED once it has reached the (soft-limited) reference
// (the ENGAGED governor then closes the last 0.1 mm and catches up with its velocity), PARKING to PARKED.
void hand_over(const Supervisor& sup, ServoState& st, MotionState next, const Vector2& s_d, const Vector2& s_meas,
               bool meas_ok) noexcept {
  const SupervisorParams& p = sup.params();
  if (next == MotionState::kEngaging && st.time_in_state_s >= p.engage_pressure_time_s &&
      (st.ref_s - s_d.cwiseMax(p.soft_min_m).cwiseMin(p.soft_max_m)).cwiseAbs().maxCoeff() < kEngageHandover_m) {
    st.report.state = MotionState::kEngaged;
    st.tracking = {{false, false}};
  }
  if (next == MotionState::kParking && (st.ref_s - sup.park_lengths()).cwiseAbs().maxCoeff() < kParkedReference_m &&
      st.ref_v.cwiseAbs().maxCoeff() < kParkedReference_mps && meas_ok &&
      (s_meas - sup.park_lengths()).cwiseAbs().maxCoeff() < kParkedReading_m)
    st.report.state = MotionState::kParked;
}

}  // namespace

Status servo_step(const Supervisor& sup, ServoState& st, MechanismData& scratch, const ServoInputs& in,
                  ServoOutputs& out) noexcept {
  const Controller& ctl = sup.controller();
  const double dt = ctl.dt_s();
  const ControllerInputs& ci = in.controller;
  const bool meas_ok = ci.s_meas.allFinite() && ci.p_meas.allFinite() && std::isfinite(in.supervisor.supply_pressure_pa);
  Vector2 s_d, v_d, a_d;
  const std::uint32_t fresh = run_checks(sup, st, in, dt, meas_ok, s_d, v_d, a_d);

  const MotionState next = next_state(st, in.supervisor, fresh);
  if (next != st.report.state) enter(st, next, ci.s_meas, meas_ok);
  else st.time_in_state_s += dt;
  st.report.state = next;

  if (next == MotionState::kOff || next == MotionState::kHold) {
    out.controller = ControllerOutputs{};
    out.controller.valve.setZero();  // valves to null: the platform holds on trapped oil
    st.last_valve.setZero();
    st.controller = ControllerState{};
    st.ref_s = meas_ok ? ci.s_meas : st.ref_s;
    st.ref_v.setZero();
    st.ref_a.setZero();
    out.s_ref_applied = st.ref_s;
    return Status::kOk;
  }
  Vector2 a_ref;
  governed_reference(sup, st, next, s_d, v_d, a_d, dt, a_ref);
  hand_over(sup, st, next, s_d, ci.s_meas, meas_ok);
  out.s_ref_applied = st.ref_s;
  ControllerInputs c = ci;
  c.s_ref = st.ref_s;
  c.s_ref_dot = st.ref_v;
  c.s_ref_ddot = a_ref;
  const Status result = step(ctl, st.controller, scratch, c, out.controller);
  if (result != Status::kOk) {  // cannot compute a command: valves to null, and say so
    out.controller.valve.setZero();
    st.report.state = MotionState::kHold;
  }
  st.last_valve = out.controller.valve;
  return result;
}

}  // namespace loadersim
