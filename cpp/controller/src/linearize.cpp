// The controller's linear form (linearize.hpp). tests/cpp/test_linearize.cpp checks it against small-signal
// runs of the controller's own step().
#include "loadersim/controller/linearize.hpp"

#include <algorithm>
#include <cmath>

namespace loadersim {

Status linearize(const Controller& c, const Vector2& s, const Eigen::Vector4d& p_meas, ControllerLinearization& out,
                 double h) noexcept {
  if (!s.allFinite() || !p_meas.allFinite() || !(h > 0)) return Status::kNonFiniteInput;
  const ControllerParams& p = c.params();
  const ServoModel& model = c.model();
  out = ControllerLinearization{};
  out.dt_s = c.dt_s();
  for (int i = 0; i < 2; ++i) {
    out.pid[static_cast<std::size_t>(i)] = pid_linear(c.position_gains()[static_cast<std::size_t>(i)], out.dt_s);
    out.force_gain_per_n(i) = p.axis[static_cast<std::size_t>(i)].force_gain_per_n;
  }
  if (p.feedforward && p.id_feedforward) {
    MechanismData d;
    const Vector2 zero = Vector2::Zero();
    Status st = inverse_dynamics(model.mechanism(), d, s, zero, zero);
    if (st != Status::kOk) return st;
    const Matrix2 M = d.M;
    Matrix2 P, V;
    for (int j = 0; j < 2; ++j) {
      const Vector2 e = Vector2::Unit(j) * h;
      if ((st = inverse_dynamics(model.mechanism(), d, s + e, zero, zero)) != Status::kOk) return st;
      const Vector2 fp = d.F;
      if ((st = inverse_dynamics(model.mechanism(), d, s - e, zero, zero)) != Status::kOk) return st;
      P.col(j) = (fp - d.F) / (2.0 * h);
      if ((st = inverse_dynamics(model.mechanism(), d, s, e, zero)) != Status::kOk) return st;
      const Vector2 gp = d.F;
      if ((st = inverse_dynamics(model.mechanism(), d, s, -e, zero)) != Status::kOk) return st;
      V.col(j) = (gp - d.F) / (2.0 * h);
    }
    const Matrix2 kid = Vector2(p.axis[0].id_ff_gain, p.axis[1].id_ff_gain).asDiagonal();
    out.id_position = kid * P;
    out.id_velocity = kid * V;
    out.id_acceleration = kid * M;
  }
  if (p.feedforward && p.flow_feedforward) {
    const double PS = model.supply_pressure_pa(), PT = model.tank_pressure_pa();
    for (int i = 0; i < 2; ++i) {
      const ServoAxisModel& a = model.axis(i);
      const double A1 = a.area_cap_m2, A2 = a.area_rod_m2, kv = a.valve_gain, k = p.axis[static_cast<std::size_t>(i)].flow_ff_gain;
      const double p1 = p_meas(2 * i), p2 = p_meas(2 * i + 1);
      const Eigen::Vector2d Vol = model.volumes(i, s(i));
      auto root = [&](double d) { return std::sqrt(std::max(d, p.min_valve_drop_pa)); };
      // the land drops for ṡ_ref ≥ 0 (P→A, B→T) and for ṡ_ref < 0 (A→T, P→B), as step() takes them
      const double r[2][2] = {{root(PS - p1), root(p2 - PT)}, {root(p1 - PT), root(PS - p2)}};
      double gv = 0, gf = 0;
      for (const auto& rr : r) {
        gv += 0.5 * (A1 * A1 + A2 * A2) / (kv * (A1 * rr[0] + A2 * rr[1]));
        gf += 0.5 / (model.bulk_modulus_pa() * kv * (A1 * rr[0] / Vol.x() + A2 * rr[1] / Vol.y()));
      }
      out.flow_velocity(i) = k * gv;
      out.flow_force_rate(i) = k * gf;
    }
  }
  return Status::kOk;
}

}  // namespace loadersim
