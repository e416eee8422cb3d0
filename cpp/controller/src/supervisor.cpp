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

Supervisor::Supervisor() { (void)configure(Controller(), SupervisorParams{}); }

ConfigError Supervisor::configure(const Controller& controller, const SupervisorParams& in) {
  SupervisorParams p = in;
  const Mechanism& m = controller.model().mechanism();
  const Matrix2& ws = m.workspace_lengths();
  if (!(std::isfinite(p.end_stop_overtravel_m) && p.end_stop_overtravel_m >= 0 && p.end_stop_overtravel_m <= 0.005))
    return {"supervisor.end_stop_overtravel_m", "must be in [0, 0.005] m"};
  const double over = p.end_stop_overtravel_m;
  for (int i = 0; i < 2; ++i) {
    if (p.soft_min_m(i) == 0.0) p.soft_min_m(i) = ws(i, 0) - 0.002;
    if (p.soft_max_m(i) == 0.0) p.soft_max_m(i) = ws(i, 1) + 0.002;
    const std::string f = i == 0 ? "[0]" : "[1]";
    const std::string where = over > 0 ? "no further past the end stops than end_stop_overtravel_m" : "inside the end stops";
    if (!(p.soft_min_m(i) >= m.params().end_stop_min_m(i) - over && p.soft_min_m(i) < p.soft_max_m(i)))
      return {"supervisor.soft_min_m" + f, "must lie " + where + " and below soft_max_m"};
    if (!(p.soft_max_m(i) <= m.params().end_stop_max_m(i) + over))
      return {"supervisor.soft_max_m" + f, "must lie " + where};
    if (!(p.soft_min_m(i) <= ws(i, 0))) return {"supervisor.soft_min_m" + f, "must enclose the workspace lengths"};
    if (!(p.soft_max_m(i) >= ws(i, 1))) return {"supervisor.soft_max_m" + f, "must enclose the workspace lengths"};
    if (!(p.velocity_limit_mps(i) > 0)) return {"supervisor.velocity_limit_mps" + f, "must be positive"};
    if (!(p.accel_limit_mps2(i) > 0)) return {"supervisor.accel_limit_mps2" + f, "must be positive"};
  }
  auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  if (!positive(p.park_accel_at_com_g)) return {"supervisor.park_accel_at_com_g", "must be positive"};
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
  if (p.stuck_samples < 2) return {"supervisor.stuck_samples", "must be at least 2"};
  if (!(std::isfinite(p.overrun_budget_s) && p.overrun_budget_s >= 0))
    return {"supervisor.overrun_budget_s", "must be >= 0 (0: one sample period)"};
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

}  // namespace

Status servo_step(const Supervisor& sup, ServoState& st, MechanismData& scratch, const ServoInputs& in,
                  ServoOutputs& out) noexcept {
  const SupervisorParams& p = sup.params();
  const Controller& ctl = sup.controller();
  const ServoModel& model = ctl.model();
  const double dt = ctl.dt_s();
  SupervisorReport& rep = st.report;
  const ControllerInputs& ci = in.controller;
  std::uint32_t fresh = 0;

  // ---- checks --------------------------------------------------------------------------------------------
  const bool meas_ok = ci.s_meas.allFinite() && ci.p_meas.allFinite() && std::isfinite(in.supervisor.supply_pressure_pa);
  if (!meas_ok) fresh |= kFaultInputNonFinite;
  Vector2 s_d = ci.s_ref, v_d = ci.s_ref_dot, a_d = ci.s_ref_ddot;
  if (!s_d.allFinite() || !v_d.allFinite() || !a_d.allFinite()) {
    fresh |= kFaultReferenceNonFinite;
    ++rep.reference_rejected;
    s_d = st.last_good_ref;  // never passed on: hold the last good reference
    v_d.setZero();
    a_d.setZero();
  } else {
    st.last_good_ref = s_d;
  }
  if (meas_ok) {
    const MechanismParams& mp = model.mechanism().params();
    for (int i = 0; i < 2; ++i) {
      const double s = ci.s_meas(i);
      if (s < mp.end_stop_min_m(i) - p.displacement_margin_m || s > mp.end_stop_max_m(i) + p.displacement_margin_m)
        fresh |= kFaultDisplacementRange;
      if (st.initialised && std::abs(s - st.last_meas(i)) > p.displacement_rate_max_mps * dt)
        fresh |= kFaultDisplacementRate;
      // velocity estimate: first-order filter (2 ms) of the measured differences, for bumpless parks
      if (st.initialised) st.v_est(i) += ((s - st.last_meas(i)) / dt - st.v_est(i)) * dt / (0.002 + dt);
      const bool driving = std::abs(st.last_valve(i)) > p.stuck_valve_min;
      st.same_count[i] = (st.initialised && s == st.last_meas(i) && driving) ? st.same_count[i] + 1 : 0;
      if (st.same_count[i] >= p.stuck_samples) fresh |= kFaultDisplacementStuck;
    }
    for (int j = 0; j < 4; ++j) {
      if (ci.p_meas(j) > p.pressure_max_pa || ci.p_meas(j) < p.pressure_min_pa) fresh |= kFaultPressureRange;
      else if (ci.p_meas(j) > p.pressure_limit_pa) fresh |= kFaultPressureHigh;
    }
    const bool supply_expected =
        rep.state == MotionState::kEngaged || rep.state == MotionState::kParking || rep.state == MotionState::kParked ||
        (rep.state == MotionState::kEngaging && st.time_in_state_s >= p.engage_pressure_time_s);
    if (supply_expected && in.supervisor.supply_pressure_pa < p.supply_min_pa) fresh |= kFaultSupplyLost;
    // While parking the bound is wider (the park starts from wherever the platform is, at speed).
    const double bound = rep.state == MotionState::kParking ? std::max(5.0 * p.following_error_m, 0.005)
                                                             : p.following_error_m;
    if ((rep.state == MotionState::kEngaged || rep.state == MotionState::kParking ||
         rep.state == MotionState::kEngaging) &&
        (st.ref_s - ci.s_meas).cwiseAbs().maxCoeff() > bound)
      fresh |= kFaultFollowingError;
    st.last_meas = ci.s_meas;
  }
  if (in.supervisor.last_step_duration_s > p.overrun_budget_s) fresh |= kFaultOverrun;
  if (rep.state == MotionState::kEngaging && st.time_in_state_s > p.engage_pressure_time_s + p.engage_timeout_s)
    fresh |= kFaultEngageTimeout;
  st.initialised = true;
  rep.faults |= fresh;

  // ---- transitions -----------------------------------------------------------------------------------------
  const MotionState before = rep.state;
  MotionState next = before;
  if ((fresh & kFaultsLoopLost) && before != MotionState::kOff) {
    next = MotionState::kHold;
  } else if (fresh && (before == MotionState::kEngaged || before == MotionState::kEngaging)) {
    next = MotionState::kParking;
  } else if (fresh && before == MotionState::kParking && (fresh & kFaultFollowingError)) {
    next = MotionState::kHold;  // the park itself is not followed: stop driving
  } else {
    const SupervisorInputs& c = in.supervisor;
    if (c.hold && before != MotionState::kOff) next = MotionState::kHold;
    else if (c.off && (before == MotionState::kParked || before == MotionState::kHold)) next = MotionState::kOff;
    else if (c.park && (before == MotionState::kEngaged || before == MotionState::kEngaging)) next = MotionState::kParking;
    else if (c.engage && rep.faults == 0 && (before == MotionState::kOff || before == MotionState::kParked))
      next = MotionState::kEngaging;
    if (c.reset && (before == MotionState::kParked || before == MotionState::kOff)) rep.faults = fresh;
  }
  if (next != before) {
    st.time_in_state_s = 0.0;
    if (next == MotionState::kParking && meas_ok) {
      st.ref_s = ci.s_meas;  // the park starts where the platform is, at the speed it has (estimated)
      st.ref_v = st.v_est;
      st.ref_a.setZero();
    }
    if (next == MotionState::kEngaging) {  // the ramp starts where the platform is, at rest
      st.ref_s = meas_ok ? ci.s_meas : st.ref_s;
      st.ref_v.setZero();
      st.ref_a.setZero();
      st.controller = ControllerState{};
    }
  } else {
    st.time_in_state_s += dt;
  }
  rep.state = next;

  // ---- reference for the cascade ---------------------------------------------------------------------------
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
  for (int i = 0; i < 2; ++i) {
    double s = st.ref_s(i), v = st.ref_v(i), a = 0;
    const double smin = p.soft_min_m(i), smax = p.soft_max_m(i);
    if (next == MotionState::kEngaged) {
      // Pass the reference through untouched while it is inside every limit; the governor takes over only
      // while a limit binds, and hands back once it has caught up with the reference again.
      const GovernorLimits lim{smin, smax, p.velocity_limit_mps(i), p.accel_limit_mps2(i)};
      TrackState ts{s, v, 0.0, st.tracking[i]};
      const int acted = track_reference(ts, s_d(i), v_d(i), a_d(i), lim, dt);
      if (acted & kGovernedPosition) ++rep.clamp_position[i];
      if (acted & kGovernedVelocity) ++rep.clamp_velocity[i];
      if (acted & kGovernedJump) ++rep.clamp_velocity[i];  // a jump in the reference, governed
      if (acted & kGovernedAcceleration) ++rep.clamp_acceleration[i];
      s = ts.s, v = ts.v, a = ts.a;
      st.tracking[i] = ts.tracking;
    } else if (next == MotionState::kEngaging) {
      const bool ramp = st.time_in_state_s >= p.engage_pressure_time_s;
      govern(s, v, a, ramp ? std::clamp(s_d(i), smin, smax) : s, ramp ? v_d(i) : 0.0, ramp ? a_d(i) : 0.0,
             GovernorLimits{smin, smax, p.engage_speed_mps, sup.park_accel_mps2()(i)}, dt, st.ref_a(i),
             p.park_jerk_mps3, kSlowGovernorHz);
    } else {  // PARKING, PARKED: to the park lengths, within the park acceleration, jerk and velocity
      // The park brakes at its gentle rate unless the platform is moving towards an end stop too fast to stop
      // short of its cushion (less 5 mm) at that rate: then it brakes as hard as that needs, up to the
      // acceleration limit. (A fault reaction may cross a soft limit; it must not reach the end stop.)
      const MechanismParams& mp = model.mechanism().params();
      const double guard = model.axis(i).cushion_length_m + 0.005;
      const double lo = std::min(mp.end_stop_min_m(i) + guard, sup.park_lengths()(i));
      const double hi = std::max(mp.end_stop_max_m(i) - guard, sup.park_lengths()(i));
      const double room = v > 0 ? hi - s : s - lo;
      const double needed = room > 1e-9 ? v * v / (2.0 * room) : p.accel_limit_mps2(i);
      const double amax = std::clamp(needed * 1.2, sup.park_accel_mps2()(i),
                                     std::max(sup.park_accel_mps2()(i), p.accel_limit_mps2(i)));
      const double jmax = amax > sup.park_accel_mps2()(i) ? 0.0 : p.park_jerk_mps3;  // hard braking: no jerk limit
      govern(s, v, a, sup.park_lengths()(i), 0.0, 0.0,
             GovernorLimits{lo, hi, std::max(p.park_velocity_mps, std::abs(v)), amax}, dt, st.ref_a(i), jmax,
             kSlowGovernorHz);
    }
    st.ref_s(i) = s;
    st.ref_v(i) = v;
    st.ref_a(i) = a;
    a_ref(i) = a;
  }
  // The ramp hands over once it has reached the (soft-limited) reference; the ENGAGED governor then catches up
  // with the reference's velocity within the normal limits.
  if (next == MotionState::kEngaging && st.time_in_state_s >= p.engage_pressure_time_s &&
      (st.ref_s - s_d.cwiseMax(p.soft_min_m).cwiseMin(p.soft_max_m)).cwiseAbs().maxCoeff() < 1e-4) {
    rep.state = MotionState::kEngaged;
    st.tracking = {{false, false}};  // the governor closes the last 0.1 mm, then hands over
  }
  if (next == MotionState::kParking && (st.ref_s - sup.park_lengths()).cwiseAbs().maxCoeff() < 1e-6 &&
      st.ref_v.cwiseAbs().maxCoeff() < 1e-6 && meas_ok && (ci.s_meas - sup.park_lengths()).cwiseAbs().maxCoeff() < 5e-4)
    rep.state = MotionState::kParked;
  out.s_ref_applied = st.ref_s;
  ControllerInputs c = ci;
  c.s_ref = st.ref_s;
  c.s_ref_dot = st.ref_v;
  c.s_ref_ddot = a_ref;
  const Status result = step(ctl, st.controller, scratch, c, out.controller);
  if (result != Status::kOk) {  // cannot compute a command: valves to null, and say so
    out.controller.valve.setZero();
    rep.state = MotionState::kHold;
  }
  st.last_valve = out.controller.valve;
  return result;
}

}  // namespace loadersim
