#include "loadersim/controller/controller.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

namespace loadersim {

ControllerParams ControllerParams::defaults() {
  ControllerParams p;
  // Tuned on the default plant by `loadersim tune` (python/harness/loadersim/harness/tuning.py): the worst-case
  // linear bandwidth over 9 poses × payload 0.8/1/1.2 × βe 0.7/1.0/1.4 GPa, with PM ≥ 45°, GM ≥ 6 dB, Ms ≤ 1.7
  // at the valve and position loop breaks, peak |T| ≤ 1.4 and ζ ≥ 0.15 at every point. docs/controller.md has
  // the figures; configs/default.toml carries the same numbers (tests/python/test_simulator.py checks it).
  struct Tuned {
    double kp, ki, kd, tau_s, force_gain_per_n, flow_ff_gain, id_ff_gain;
  };
  constexpr Tuned tuned[2] = {
      {6796893.600491835, 121094112.49988505, 86.43176495515044, 0.01, 5.282827569799702e-06, 0.95, 1.0},
      {8081677.000406938, 64878629.665343046, 99.04184830247085, 0.007791646215821996, 4.696579099048643e-06, 0.95, 1.0}};
  for (int i = 0; i < 2; ++i) {
    AxisGains& a = p.axis[i];
    a.position.kp = tuned[i].kp;
    a.position.ki = tuned[i].ki;
    a.position.kd = tuned[i].kd;
    a.position.tau_s = tuned[i].tau_s;
    a.position.kt = 2.0 * 3.141592653589793 * 14.0;  // back-calculation, 1/s (acts only when F_d clips)
    a.force_gain_per_n = tuned[i].force_gain_per_n;
    a.flow_ff_gain = tuned[i].flow_ff_gain;
    a.id_ff_gain = tuned[i].id_ff_gain;
  }
  return p;
}

Controller::Controller() {
  const ConfigError e = configure(ServoModel(), ControllerParams::defaults());
  (void)e;
}

ConfigError Controller::configure(const ServoModel& model, const ControllerParams& p) {
  auto err = [](std::string f, std::string m) { return ConfigError{std::move(f), std::move(m)}; };
  // [1000, 20000] Hz: below, the servo loop is too slow for the 8 Hz target; above, no I/O on a motion base keeps up.
  if (!(std::isfinite(p.rate_hz) && p.rate_hz >= 1000.0 && p.rate_hz <= 20000.0))
    return err("controller.rate_hz", "must be in [1000, 20000] Hz (fixed-step servo loop)");
  if (!(std::isfinite(p.force_limit_fraction) && p.force_limit_fraction > 0 && p.force_limit_fraction <= 1))
    return err("controller.force_limit_fraction", "must be in (0, 1]");
  if (!(std::isfinite(p.min_valve_drop_pa) && p.min_valve_drop_pa > 0))
    return err("controller.min_valve_drop_pa", "must be positive");
  std::array<PidGains, 2> g;
  for (int i = 0; i < 2; ++i) {
    const std::string f = std::string("controller.actuator") + (i == 0 ? "1" : "4") + ".";
    const AxisGains& a = p.axis[i];
    const PidGains& pg = a.position;
    const std::pair<const char*, double> nonneg[] = {{"kp", pg.kp}, {"ki", pg.ki}, {"kd", pg.kd}, {"kt", pg.kt}};
    for (const auto& [key, value] : nonneg)
      if (!(std::isfinite(value) && value >= 0)) return err(f + key, "must be finite and >= 0");
    if (!(std::isfinite(pg.tau_s) && pg.tau_s > 0)) return err(f + "tau_s", "must be finite and > 0");
    if (!(std::isfinite(a.force_gain_per_n) && a.force_gain_per_n >= 0))
      return err(f + "force_gain_per_n", "must be >= 0");
    if (!(std::isfinite(a.flow_ff_gain) && a.flow_ff_gain >= 0)) return err(f + "flow_ff_gain", "must be >= 0");
    if (!(std::isfinite(a.id_ff_gain) && a.id_ff_gain >= 0)) return err(f + "id_ff_gain", "must be >= 0");
    g[i] = a.position;
    g[i].u_max = p.force_limit_fraction * model.axis(i).stall_push_n;
    g[i].u_min = -p.force_limit_fraction * model.axis(i).stall_pull_n;
  }
  model_ = model;
  params_ = p;
  pid_gains_ = g;
  return {};
}

ConfigError Controller::retune(const ControllerParams& p, ControllerState& st) {
  Controller next;
  if (ConfigError e = next.configure(model_, p)) return e;
  if (p.rate_hz != params_.rate_hz) return {"controller.rate_hz", "cannot change while running"};
  for (int i = 0; i < 2; ++i)
    pid_retune(pid_gains_[i], next.pid_gains_[i], st.pid[i], st.last_error(i), dt_s());
  params_ = p;
  pid_gains_ = next.pid_gains_;
  return {};
}

Status step(const Controller& c, ControllerState& st, MechanismData& scratch, const ControllerInputs& in,
            ControllerOutputs& out) noexcept {
  if (!in.s_ref.allFinite() || !in.s_ref_dot.allFinite() || !in.s_ref_ddot.allFinite() ||
      !in.s_meas.allFinite() || !in.p_meas.allFinite())
    return Status::kNonFiniteInput;
  const ControllerParams& p = c.params();
  const ServoModel& model = c.model();
  const double dt = c.dt_s();
  Vector2 f_ff = Vector2::Zero();
  if (p.feedforward && p.id_feedforward) {
    Matrix2 M;
    Vector2 bias;
    const Status s = map_inverse_dynamics(model.mechanism(), model.dynamics_map(), scratch, in.s_ref, in.s_ref_dot,
                                          in.s_ref_ddot, f_ff, M, bias);
    if (s != Status::kOk) return s;
  }
  const double PS = model.supply_pressure_pa(), PT = model.tank_pressure_pa();
  for (int i = 0; i < 2; ++i) {
    const AxisGains& a = p.axis[i];
    const double ff = a.id_ff_gain * f_ff(i);
    const PidOutput o = pid_update(c.position_gains()[i], st.pid[i], in.s_ref(i), in.s_meas(i), dt, ff,
                                   st.valve_saturation[i]);
    st.last_error(i) = in.s_ref(i) - in.s_meas(i);
    const ServoAxisModel& ax = model.axis(i);
    const double A1 = ax.area_cap_m2, A2 = ax.area_rod_m2;
    const double p1 = in.p_meas(2 * i), p2 = in.p_meas(2 * i + 1);
    const double f_meas = A1 * p1 - A2 * p2;
    double u_ff = 0.0;
    if (p.feedforward && p.flow_feedforward) {
      // Both lands meter: the cap land passes A1·ṡ, the rod land A2·ṡ, through drops d1, d2 that depend on the
      // flow direction. The opening that satisfies both in the least-squares sense, x = ṡ·(A1² + A2²) /
      // (Kv·(A1·√d1 + A2·√d2)), is exact in steady motion (there the pressures settle so that each land's
      // flow matches) and stays right for small motion about rest, where the pressures have not moved.
      // Building the force F_ff also takes flow: the chambers' oil is compressed. At a fixed piston, one
      // opening x changes the force at Ḟ = βe·Kv·x·(A1·√d1/V1 + A2·√d2/V2); that inverse, with Ḟ_ff from the
      // last two samples, is added.
      const double v = in.s_ref_dot(i);
      const double d1 = v >= 0 ? PS - p1 : p1 - PT;
      const double d2 = v >= 0 ? p2 - PT : PS - p2;
      const double r1 = std::sqrt(std::max(d1, p.min_valve_drop_pa)), r2 = std::sqrt(std::max(d2, p.min_valve_drop_pa));
      const double kv = ax.valve_gain;
      double x = (A1 * A1 + A2 * A2) * v / (kv * (A1 * r1 + A2 * r2));
      if (st.f_ff_valid) {
        const Eigen::Vector2d V = model.volumes(i, in.s_meas(i));  // cap, rod
        const double V1 = V(0), V2 = V(1);
        const double f_dot = (ff - st.f_ff_prev(i)) / dt;
        x += f_dot / (model.bulk_modulus_pa() * kv * (A1 * r1 / V1 + A2 * r2 / V2));
      }
      u_ff = a.flow_ff_gain * x;
    }
    st.f_ff_prev(i) = ff;
    const double u_lin = a.force_gain_per_n * (o.u - f_meas) + u_ff;
    const double u = std::clamp(u_lin, -1.0, 1.0);
    out.valve(i) = u;
    out.force_demand(i) = o.u;
    out.force_measured(i) = f_meas;
    out.force_ff(i) = ff;
    out.valve_ff(i) = u_ff;
    out.valve_saturation[i] = u_lin > 1.0 ? 1 : (u_lin < -1.0 ? -1 : 0);
    out.force_saturation[i] = o.saturated ? (o.v > o.u ? 1 : -1) : 0;
    st.valve_saturation[i] = out.valve_saturation[i];
  }
  st.f_ff_valid = true;
  return Status::kOk;
}

}  // namespace loadersim
