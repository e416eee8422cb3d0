#include "loadersim/planner/planner.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace loadersim {
namespace {

std::string fmt(double v) {
  std::ostringstream o;
  o.precision(6);
  o << v;
  return o.str();
}

}  // namespace

ConfigError planner_limits(const ServoModel& model, const SupervisorParams& sup, const PlanParams& plan,
                           std::array<GovernorLimits, 2>& out, int grid) {
  const Mechanism& mech = model.mechanism();
  const double roll_max = mech.params().workspace_roll_max_rad, pitch_max = mech.params().workspace_pitch_max_rad;
  MechanismData data;
  Vector2 f_static = Vector2::Zero(), m_row = Vector2::Zero();
  // numpy's linspace(-x, x, grid): start + k·step, the last one exactly x
  auto at = [grid](double x, int k) { return k == grid - 1 ? x : -x + k * ((x - -x) / (grid - 1)); };
  if (grid < 2) return {"plan", "the envelope needs a grid of at least 2 x 2 poses"};
  for (int i = 0; i < grid; ++i)
    for (int j = 0; j < grid; ++j) {  // the box as meshgrid(linspace(roll), linspace(pitch))
      const double r = at(roll_max, j), p = at(pitch_max, i);
      if (inverse(mech, data, r, p) != Status::kOk) return {"mechanism.workspace", "a pose of the workspace box is not reachable"};
      const Vector2 s = data.s;
      if (inverse_dynamics(mech, data, s, Vector2::Zero(), Vector2::Zero()) != Status::kOk)
        return {"mechanism.workspace", "the inverse dynamics fails inside the workspace box"};
      for (int a = 0; a < 2; ++a) {
        f_static(a) = std::max(f_static(a), std::abs(data.F(a)));
        m_row(a) = std::max(m_row(a), std::abs(data.M(a, 0)) + std::abs(data.M(a, 1)));
      }
    }
  const Matrix2& ws = mech.workspace_lengths();
  for (int a = 0; a < 2; ++a) {
    const ServoAxisModel& ax = model.axis(a);
    const double f0 = std::min(ax.stall_push_n, ax.stall_pull_n);
    const double c = ax.stall_push_n - model.force_capability_n(a, 1.0, 1.0);  // the loss at 1 m/s
    GovernorLimits& l = out[static_cast<std::size_t>(a)];
    l.s_min_m = std::max(ws(a, 0), sup.soft_min_m(a));
    l.s_max_m = std::min(ws(a, 1), sup.soft_max_m(a));
    l.v_max_mps = plan.velocity_fraction * sup.velocity_limit_mps(a);
    l.a_max_mps2 = plan.accel_fraction * sup.accel_limit_mps2(a);
    l.a_rest_mps2 = (plan.force_fraction * f0 - f_static(a)) / m_row(a);
    l.a_drop_mps2_per_mps2 = plan.force_fraction * c / m_row(a);
    if (!(l.a_rest_mps2 - l.a_drop_mps2_per_mps2 * l.v_max_mps * l.v_max_mps > 0))
      return {"plan.force_fraction", "= " + fmt(plan.force_fraction) +
                                         ": no force is left to accelerate the platform (the static load takes it "
                                         "all); raise it or check the hydraulics"};
  }
  return {};
}

ConfigError Planner::configure(const Mechanism& mechanism, const PlanParams& p, double rate_hz,
                               const std::array<GovernorLimits, 2>& limits) {
  if (!(std::isfinite(rate_hz) && rate_hz > 0)) return {"controller.rate_hz", "must be positive"};
  Butterworth drift, lowpass, washout;
  if (ConfigError e = design_butterworth(1, p.drift_hz, rate_hz, true, drift, "plan.drift_hz")) return e;
  if (p.f_gr_hz > 0)
    if (ConfigError e = design_butterworth(p.filter_order, p.f_gr_hz, rate_hz, false, lowpass, "plan.f_gr_hz")) return e;
  if (p.washout_hz > 0)
    if (ConfigError e = design_butterworth(1, p.washout_hz, rate_hz, true, washout, "plan.washout_hz")) return e;
  for (const GovernorLimits& l : limits)
    if (!(l.s_min_m < l.s_max_m && l.v_max_mps > 0 && l.a_max_mps2 > 0 && l.braking() > 0))
      return {"plan", "the planner's limits leave no room to move"};
  if (!(p.roll_scale > 0 && p.pitch_scale > 0)) return {"plan.roll_scale", "the scales must be positive"};
  mechanism_ = mechanism;
  params_ = p;
  limits_ = limits;
  dt_s_ = 1.0 / rate_hz;
  drift_ = drift;
  lowpass_ = lowpass;
  washout_ = washout;
  return {};
}

void reset(const Planner& planner, PlannerData& d) noexcept {
  const Vector2 s0 = planner.mechanism().neutral_lengths();
  d.drift = {};
  d.lowpass = {};
  d.washout = {};
  d.omega_prev.setZero();
  d.k1_prev.setZero();
  d.s_paper = s0;
  d.s_d_prev = s0;
  d.v_d_prev.setZero();
  d.track = {};
  d.k = 0;
  d.counters = PlannerCounters{};
}

namespace {

// The paper layer: filtered rates → s_paper by one RK4 step from the last sample (rates linear between samples).
Status paper_layer(const Planner& pl, PlannerData& d, const Vector2& w) noexcept {
  const Mechanism& m = pl.mechanism();
  const double dt = pl.dt_s();
  auto rate = [&](const Vector2& at, const Vector2& om, Vector2& out) {
    const Status st = inverse_velocity(m, d.mech, at, om, Frame::kPlatform);
    out = d.mech.s_dot;
    return st;
  };
  Vector2 x = d.s_paper;
  if (d.k > 0) {  // from the last sample to this one: the step integrate_inverse_velocity takes
    const Vector2 w0 = d.omega_prev, wm = 0.5 * (w0 + w), k1 = d.k1_prev;
    Vector2 k2, k3, k4;
    Status st = rate(x + 0.5 * dt * k1, wm, k2);
    if (st == Status::kOk) st = rate(x + 0.5 * dt * k2, wm, k3);
    if (st == Status::kOk) st = rate(x + dt * k3, w, k4);
    if (st != Status::kOk) return st;
    x += dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  Vector2 k1;
  if (const Status st = rate(x, w, k1); st != Status::kOk) return st;
  if (const Status st = forward(m, d.mech, x); st != Status::kOk) return st;
  d.s_paper = x;
  d.s_paper_dot = k1;
  d.k1_prev = k1;
  d.omega_prev = w;
  d.roll_paper_rad = d.mech.roll_rad;
  d.pitch_paper_rad = d.mech.pitch_rad;
  return Status::kOk;
}

// The workspace clamp (counted) and the inverse problem: the lengths asked of the governor.
Status clamp_and_invert(const Planner& pl, PlannerData& d, double r, double q) noexcept {
  const MechanismParams& mp = pl.mechanism().params();
  PlannerCounters& c = d.counters;
  const double rmax = mp.workspace_roll_max_rad, qmax = mp.workspace_pitch_max_rad;
  if (std::abs(r) > rmax) ++c.workspace_roll_samples;
  if (std::abs(q) > qmax) ++c.workspace_pitch_samples;
  c.workspace_clamp_max_rad[0] = std::max(c.workspace_clamp_max_rad[0], std::abs(r) - rmax);
  c.workspace_clamp_max_rad[1] = std::max(c.workspace_clamp_max_rad[1], std::abs(q) - qmax);
  d.roll_rad = std::clamp(r, -rmax, rmax);
  d.pitch_rad = std::clamp(q, -qmax, qmax);
  if (const Status st = inverse(pl.mechanism(), d.mech, d.roll_rad, d.pitch_rad); st != Status::kOk) return st;
  d.s_requested = d.mech.s;
  return Status::kOk;
}

// Washout and scaling of the paper layer's attitude, then the clamp and the inverse problem.
Status requested(const Planner& pl, PlannerData& d) noexcept {
  const PlanParams& p = pl.params();
  double r = d.roll_paper_rad, q = d.pitch_paper_rad;
  if (pl.washout_filter().sections > 0) {
    r = filter_step(pl.washout_filter(), d.washout[0], r);
    q = filter_step(pl.washout_filter(), d.washout[1], q);
  }
  return clamp_and_invert(pl, d, r * p.roll_scale, q * p.pitch_scale);
}

// ṡ, s̈ by backward differences and the pass-through governor (start_track's first-sample rule, as
// govern_sequence).
void governed(const Planner& pl, PlannerData& d) noexcept {
  const double dt = pl.dt_s();
  const Vector2 v_d = d.k > 0 ? Vector2((d.s_requested - d.s_d_prev) / dt) : Vector2::Zero();
  const Vector2 a_d = d.k > 0 ? Vector2((v_d - d.v_d_prev) / dt) : Vector2::Zero();
  PlannerCounters& c = d.counters;
  for (int i = 0; i < 2; ++i) {
    const std::size_t a = static_cast<std::size_t>(i);
    const GovernorLimits& lim = pl.limits()[a];
    TrackState& st = d.track[a];
    const int acted = d.k == 0 ? start_track(st, d.s_requested(i), v_d(i), a_d(i), lim)
                               : track_reference(st, d.s_requested(i), v_d(i), a_d(i), lim, dt);
    d.acted[a] = acted;
    d.s(i) = st.s, d.s_dot(i) = st.v, d.s_ddot(i) = st.a;
    if (acted & kGovernedPosition) ++c.position[a];
    if (acted & kGovernedVelocity) ++c.velocity[a];
    if (acted & kGovernedAcceleration) ++c.acceleration[a];
    if (acted & kGovernedJump) ++c.jump[a];
    if (acted) ++c.limited[a];
    c.max_deviation_m[a] = std::max(c.max_deviation_m[a], std::abs(st.s - d.s_requested(i)));
  }
  d.s_d_prev = d.s_requested;
  d.v_d_prev = v_d;
}

}  // namespace

Status plan_step(const Planner& pl, PlannerData& d, const Vector2& omega_xy) noexcept {
  if (!omega_xy.allFinite()) return Status::kNonFiniteInput;
  Vector2 w;
  for (int i = 0; i < 2; ++i) {
    const std::size_t a = static_cast<std::size_t>(i);
    double x = filter_step(pl.drift_filter(), d.drift[a], omega_xy(i));
    if (pl.lowpass_filter().sections > 0) x = filter_step(pl.lowpass_filter(), d.lowpass[a], x);
    w(i) = x;
  }
  d.omega_filtered = w;
  if (const Status st = paper_layer(pl, d, w); st != Status::kOk) return st;
  if (const Status st = requested(pl, d); st != Status::kOk) return st;
  governed(pl, d);
  ++d.k;
  ++d.counters.samples;
  return Status::kOk;
}

Status plan_pose_step(const Planner& pl, PlannerData& d, double roll_rad, double pitch_rad) noexcept {
  if (!(std::isfinite(roll_rad) && std::isfinite(pitch_rad))) return Status::kNonFiniteInput;
  if (const Status st = clamp_and_invert(pl, d, roll_rad, pitch_rad); st != Status::kOk) return st;
  governed(pl, d);
  ++d.k;
  ++d.counters.samples;
  return Status::kOk;
}

Status plan_sequence(const Planner& pl, PlannerData& d, int n, const double* omega_xy, const PlanOutputs& out,
                     int* failed_at) noexcept {
  if (failed_at) *failed_at = -1;
  auto put = [](double* p, int k, const Vector2& v) {
    if (p) p[2 * k] = v(0), p[2 * k + 1] = v(1);
  };
  for (int k = 0; k < n; ++k) {
    const Status st = plan_step(pl, d, Vector2(omega_xy[2 * k], omega_xy[2 * k + 1]));
    if (st != Status::kOk) {
      if (failed_at) *failed_at = k;
      return st;
    }
    put(out.s, k, d.s);
    put(out.s_dot, k, d.s_dot);
    put(out.s_ddot, k, d.s_ddot);
    put(out.s_requested, k, d.s_requested);
    put(out.s_paper, k, d.s_paper);
    put(out.s_paper_dot, k, d.s_paper_dot);
    put(out.omega_filtered, k, d.omega_filtered);
    if (out.roll_paper_rad) out.roll_paper_rad[k] = d.roll_paper_rad;
    if (out.pitch_paper_rad) out.pitch_paper_rad[k] = d.pitch_paper_rad;
    if (out.acted) out.acted[2 * k] = d.acted[0], out.acted[2 * k + 1] = d.acted[1];
  }
  return Status::kOk;
}

}  // namespace loadersim
