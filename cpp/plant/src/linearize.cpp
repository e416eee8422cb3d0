// Linearisation of the plant (linearize.hpp). Each derivative is of the law in laws.hpp / plant.cpp that it
// stands beside; tests/cpp/test_linearize.cpp checks every entry against finite differences of derivatives().
#include "loadersim/plant/linearize.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "laws.hpp"

namespace loadersim {

Status linearize(const Plant& plant, const PlantState& x, const PlantInputs& in, const LinearizeOptions& opt,
                 PlantLinearization& out) noexcept {
  using laws::ramp_slope;
  if (!x.allFinite() || !in.valve.allFinite() || !(opt.mechanics_step > 0)) return Status::kNonFiniteInput;
  out = PlantLinearization{};
  const HydraulicParams& P = plant.params();
  const double PT = P.supply.tank_pressure_pa;
  const double PS = in.supply_on ? P.supply.supply_pressure_pa : PT;
  const double beta = P.supply.bulk_modulus_pa, p_vap = P.supply.vapour_pressure_pa;
  const double p_rv = P.supply.relief_pressure_pa, k_rv = P.supply.relief_gain_m3ps_pa;
  Eigen::Matrix<double, 2, 12> dF = Eigen::Matrix<double, 2, 12>::Zero();  // ∂F/∂x, F the force on the rods
  Vector2 F;
  for (int i = 0; i < 2; ++i) {
    const std::size_t ui = static_cast<std::size_t>(i);
    const ValveParams& V = P.valve[ui];
    const CylinderParams& C = P.cylinder[ui];
    const Plant::AxisConstants& k = plant.axis_constants(i);
    const int is = state::kS + i, iv = state::kSDot + i, ip1 = state::kP + 2 * i, ip2 = ip1 + 1;
    const int ix = state::kSpool + i, ixd = state::kSpoolRate + i;
    const double s = x(is), v = x(iv), p1 = x(ip1), p2 = x(ip2), xv = x(ix);
    const double xs = opt.spool_at_null ? 0.0 : xv;  // where the metering law is differentiated
    // spool: ẍv = ωv²·(sat(u) − xv) − 2ζv·ωv·ẋv
    out.A(ix, ixd) = 1.0;
    out.A(ixd, ix) = -k.wv_sq;
    out.A(ixd, ixd) = -k.two_zeta_wv;
    out.B(ixd, i) = k.wv_sq * laws::clamp_slope(in.valve(i), -1.0, 1.0);
    // metering: o = clamp(xv, ±1); lands P→A, B→T open by max(o − lap, 0), P→B, A→T by max(−o − lap, 0).
    // The slopes at xs, the flows themselves at the state's xv.
    const double os = std::clamp(xs, -1.0, 1.0), do_dx = laws::clamp_slope(xs, -1.0, 1.0);
    const double s_pa = std::max(os - V.lap, 0.0), s_pb = std::max(-os - V.lap, 0.0);
    const double g_pa = ramp_slope(os - V.lap), g_pb = ramp_slope(-os - V.lap);  // d o_pa/do, −d o_pb/do
    const double o = std::clamp(xv, -1.0, 1.0);
    const double o_pa = std::max(o - V.lap, 0.0), o_pb = std::max(-o - V.lap, 0.0);
    const double kv = plant.valve_gain()(i), lam = V.laminar_drop_pa, kc = V.null_leakage_m3ps_pa;
    const double r_ps1 = laws::sqrt_reg(PS - p1, lam), r_t1 = laws::sqrt_reg(p1 - PT, lam);
    const double r_ps2 = laws::sqrt_reg(PS - p2, lam), r_t2 = laws::sqrt_reg(p2 - PT, lam);
    // q1 = Kv·(o_pa·√(PS − p1) − o_pb·√(p1 − PT)) + Kc0·(PS − p1) − Kc0·(p1 − PT), q2 likewise with the lands swapped
    const double dq1_dx = kv * do_dx * (g_pa * r_ps1 + g_pb * r_t1);
    const double dq2_dx = -kv * do_dx * (g_pb * r_ps2 + g_pa * r_t2);
    const double dq1_dp1 = -kv * (s_pa * laws::sqrt_reg_slope(PS - p1, lam) + s_pb * laws::sqrt_reg_slope(p1 - PT, lam)) -
                           2.0 * kc;
    const double dq2_dp2 = -kv * (s_pb * laws::sqrt_reg_slope(PS - p2, lam) + s_pa * laws::sqrt_reg_slope(p2 - PT, lam)) -
                           2.0 * kc;
    const double q1 = kv * (o_pa * r_ps1 - o_pb * r_t1) + kc * (PS - p1) - kc * (p1 - PT);
    const double q2 = kv * (o_pb * r_ps2 - o_pa * r_t2) + kc * (PS - p2) - kc * (p2 - PT);
    const double cil = C.internal_leakage_m3ps_pa;
    const double rv1 = k_rv * std::max(p1 - p_rv, 0.0), rv2 = k_rv * std::max(p2 - p_rv, 0.0);
    const double drv1 = k_rv * ramp_slope(p1 - p_rv), drv2 = k_rv * ramp_slope(p2 - p_rv);
    const double A1 = plant.area_cap_m2()(i), A2 = plant.area_rod_m2()(i);
    const double xp = s - plant.retracted_length_m()(i), L = plant.stroke_m()(i);
    const Eigen::Vector2d vol = hydraulics::chamber_volumes_m3(C.dead_volume_cap_m3, C.dead_volume_rod_m3, A1, A2, L, xp);
    // dV/ds where the volume is not at its floor (half the dead volume)
    const double dV1 = A1 * ramp_slope(C.dead_volume_cap_m3 + A1 * xp - 0.5 * C.dead_volume_cap_m3);
    const double dV2 = -A2 * ramp_slope(C.dead_volume_rod_m3 + A2 * (L - xp) - 0.5 * C.dead_volume_rod_m3);
    const double n1 = q1 - A1 * v - cil * (p1 - p2) - rv1, n2 = q2 + A2 * v + cil * (p1 - p2) - rv2;
    const double e1 = beta / vol.x(), e2 = beta / vol.y();
    // ṗ1 = βe/V1·n1; at the cavitation floor a falling pressure is held (its row is zero)
    if (!(p1 <= p_vap && n1 < 0)) {
      out.A(ip1, ip1) = e1 * (dq1_dp1 - cil - drv1);
      out.A(ip1, ip2) = e1 * cil;
      out.A(ip1, iv) = -e1 * A1;
      out.A(ip1, ix) = e1 * dq1_dx;
      out.A(ip1, is) = -e1 * n1 * dV1 / vol.x();
    }
    if (!(p2 <= p_vap && n2 < 0)) {
      out.A(ip2, ip2) = e2 * (dq2_dp2 - cil - drv2);
      out.A(ip2, ip1) = e2 * cil;
      out.A(ip2, iv) = e2 * A2;
      out.A(ip2, ix) = e2 * dq2_dx;
      out.A(ip2, is) = -e2 * n2 * dV2 / vol.y();
    }
    // force on the rod: A1·p1 − A2·p2 − F_f(v) + F_stop(x, v)
    const double f_slope = opt.friction == FrictionModel::kFull
                               ? laws::friction_slope(C, k.inv_stribeck_velocity, k.inv_friction_smoothing, v)
                               : C.viscous_nspm;
    const laws::StopSlope st = laws::end_stop_slope(C, xp, L, v);
    dF(i, ip1) = A1;
    dF(i, ip2) = -A2;
    dF(i, iv) = -f_slope + st.dv;
    dF(i, is) = st.dx;
    F(i) = A1 * p1 - A2 * p2 - laws::friction_force(C, k.inv_stribeck_velocity, k.inv_friction_smoothing, v) +
           laws::end_stop_force(C, xp, L, v);
    out.A(is, iv) = 1.0;
    out.C(i, is) = 1.0;
    out.C(2 + i, ip1) = A1;
    out.C(2 + i, ip2) = -A2;
  }
  // mechanics: s̈ = FD(s, ṡ, F(x)); ∂s̈/∂x = M⁻¹·∂F/∂x + ∂FD/∂(s, ṡ) at fixed F
  MechanismData md;
  const Vector2 s = x.segment<2>(state::kS), sd = x.segment<2>(state::kSDot);
  Status st = forward_dynamics(plant.mechanism(), md, s, sd, F);
  if (st != Status::kOk) return st;
  const Matrix2 M_inv = md.M.inverse();
  Eigen::Matrix<double, 2, 12> acc = M_inv * dF;
  const double h = opt.mechanics_step;
  for (int j = 0; j < 4; ++j) {  // s1, s4, ṡ1, ṡ4
    Vector2 sp = s, sm = s, vp = sd, vm = sd;
    if (j < 2) sp(j) += h, sm(j) -= h;
    else vp(j - 2) += h, vm(j - 2) -= h;
    if ((st = forward_dynamics(plant.mechanism(), md, sp, vp, F)) != Status::kOk) return st;
    const Vector2 ap = md.s_ddot;
    if ((st = forward_dynamics(plant.mechanism(), md, sm, vm, F)) != Status::kOk) return st;
    acc.col(j) += (ap - md.s_ddot) / (2.0 * h);  // columns 0..3 of the state are s, ṡ
  }
  out.A.block<2, 12>(state::kSDot, 0) = acc;
  return out.A.allFinite() && out.B.allFinite() ? Status::kOk : Status::kNonFiniteResult;
}

}  // namespace loadersim
