// Hydraulic plant: two servo valves and asymmetric cylinders on the cab platform. See plant.hpp for the
// equations and docs/hydraulics.md for the sizing.
#include "loadersim/plant/plant.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

namespace loadersim {
namespace {

constexpr double kPi = 3.141592653589793;

// Signed square root of the orifice law, turned laminar below dp_lam: Δp/(Δp² + Δp_lam²)^¼.
double sqrt_reg(double dp, double dp_lam) noexcept { return dp / std::sqrt(std::sqrt(dp * dp + dp_lam * dp_lam)); }

std::string num(double v) {
  std::ostringstream o;
  o.precision(6);
  o << v;
  return o.str();
}

}  // namespace

Plant::Plant() {
  const ConfigError e = configure(Mechanism(), HydraulicParams{});
  (void)e;  // the defaults are valid (tests/cpp/test_plant.cpp checks it)
}

ConfigError Plant::configure(const Mechanism& mechanism, const HydraulicParams& p) {
  auto err = [](std::string f, std::string m) { return ConfigError{std::move(f), std::move(m)}; };
  auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  const SupplyParams& sp = p.supply;
  if (!positive(sp.supply_pressure_pa)) return err("hydraulics.supply.supply_pressure_pa", "must be positive");
  if (!positive(sp.tank_pressure_pa) || !(sp.tank_pressure_pa < sp.supply_pressure_pa))
    return err("hydraulics.supply.tank_pressure_pa", "must be positive and below the supply pressure");
  if (!(std::isfinite(sp.relief_pressure_pa) && sp.relief_pressure_pa > sp.supply_pressure_pa))
    return err("hydraulics.supply.relief_pressure_pa", "must be above the supply pressure");
  if (!(std::isfinite(sp.relief_gain_m3ps_pa) && sp.relief_gain_m3ps_pa >= 0))
    return err("hydraulics.supply.relief_gain_m3ps_pa", "must be >= 0");
  if (!(std::isfinite(sp.vapour_pressure_pa) && sp.vapour_pressure_pa >= 0 &&
        sp.vapour_pressure_pa < sp.tank_pressure_pa))
    return err("hydraulics.supply.vapour_pressure_pa", "must be in [0, tank pressure)");
  if (!positive(sp.bulk_modulus_pa)) return err("hydraulics.supply.bulk_modulus_pa", "must be positive");
  Vector2 a1, a2, stroke, s_ret, kv;
  for (int i = 0; i < 2; ++i) {
    const std::string act = i == 0 ? "actuator1" : "actuator4";
    const ValveParams& v = p.valve[i];
    const CylinderParams& c = p.cylinder[i];
    const std::string fv = "hydraulics." + act + ".valve.", fc = "hydraulics." + act + ".cylinder.";
    if (!positive(v.rated_flow_m3ps)) return err(fv + "rated_flow_m3ps", "must be positive");
    if (!positive(v.rated_drop_pa)) return err(fv + "rated_drop_pa", "must be positive");
    if (!positive(v.bandwidth_hz)) return err(fv + "bandwidth_hz", "must be positive");
    if (!positive(v.damping)) return err(fv + "damping", "must be positive");
    if (!(std::isfinite(v.lap) && std::abs(v.lap) < 0.5)) return err(fv + "lap", "must be within ±0.5");
    if (!(std::isfinite(v.null_leakage_m3ps_pa) && v.null_leakage_m3ps_pa >= 0))
      return err(fv + "null_leakage_m3ps_pa", "must be >= 0");
    if (!positive(v.laminar_drop_pa)) return err(fv + "laminar_drop_pa", "must be positive");
    if (!positive(c.bore_m)) return err(fc + "bore_m", "must be positive");
    if (!(std::isfinite(c.rod_m) && c.rod_m > 0 && c.rod_m < c.bore_m))
      return err(fc + "rod_m", "must be positive and smaller than the bore (" + num(c.bore_m) + " m)");
    if (!positive(c.dead_volume_cap_m3)) return err(fc + "dead_volume_cap_m3", "must be positive");
    if (!positive(c.dead_volume_rod_m3)) return err(fc + "dead_volume_rod_m3", "must be positive");
    const std::pair<const char*, double> nonneg[] = {
        {"internal_leakage_m3ps_pa", c.internal_leakage_m3ps_pa}, {"viscous_nspm", c.viscous_nspm},
        {"coulomb_n", c.coulomb_n}, {"static_n", c.static_n}, {"end_stop_damping_nspm", c.end_stop_damping_nspm},
        {"cushion_length_m", c.cushion_length_m}, {"cushion_damping_nspm", c.cushion_damping_nspm}};
    for (const auto& [name, value] : nonneg)
      if (!(std::isfinite(value) && value >= 0)) return err(fc + name, "must be >= 0");
    if (c.static_n < c.coulomb_n) return err(fc + "static_n", "must be >= coulomb_n (Stribeck peak)");
    if (!positive(c.stribeck_velocity_mps)) return err(fc + "stribeck_velocity_mps", "must be positive");
    if (!positive(c.friction_smoothing_mps)) return err(fc + "friction_smoothing_mps", "must be positive");
    if (!positive(c.end_stop_stiffness_npm)) return err(fc + "end_stop_stiffness_npm", "must be positive");
    a1(i) = 0.25 * kPi * c.bore_m * c.bore_m;
    a2(i) = a1(i) - 0.25 * kPi * c.rod_m * c.rod_m;
    s_ret(i) = mechanism.params().end_stop_min_m(i);
    stroke(i) = mechanism.params().end_stop_max_m(i) - s_ret(i);
    if (!(c.cushion_length_m < 0.5 * stroke(i)))
      return err(fc + "cushion_length_m", "must be shorter than half the stroke (" + num(stroke(i)) + " m)");
    kv(i) = v.rated_flow_m3ps / std::sqrt(v.rated_drop_pa);
  }
  for (int i = 0; i < 2; ++i) {
    const double wv = 2.0 * kPi * p.valve[i].bandwidth_hz;
    axis_[i].wv_sq = wv * wv;
    axis_[i].two_zeta_wv = 2.0 * p.valve[i].damping * wv;
    axis_[i].inv_stribeck_velocity = 1.0 / p.cylinder[i].stribeck_velocity_mps;
    axis_[i].inv_friction_smoothing = 1.0 / p.cylinder[i].friction_smoothing_mps;
  }
  mechanism_ = mechanism;
  params_ = p;
  a1_ = a1;
  a2_ = a2;
  stroke_ = stroke;
  s_retracted_ = s_ret;
  kv_ = kv;
  return {};
}

Eigen::Vector2d Plant::volumes(int i, double s) const noexcept {
  const CylinderParams& c = params_.cylinder[i];
  const double x = s - s_retracted_(i);
  const double v1 = c.dead_volume_cap_m3 + a1_(i) * x;
  const double v2 = c.dead_volume_rod_m3 + a2_(i) * (stroke_(i) - x);
  // Past an end stop the piston penetrates the stop spring by millimetres; keep the volume physical.
  return {std::max(v1, 0.5 * c.dead_volume_cap_m3), std::max(v2, 0.5 * c.dead_volume_rod_m3)};
}

double Plant::natural_frequency_rad(int i, double s, double mass_kg) const noexcept {
  const Eigen::Vector2d V = volumes(i, s);
  return std::sqrt(params_.supply.bulk_modulus_pa / mass_kg *
                   (a1_(i) * a1_(i) / V.x() + a2_(i) * a2_(i) / V.y()));
}

namespace {
// Net flow into a chamber from the valve at spool position xv and chamber pressure p (cap: lands P→A, A→T).
double chamber_inflow(const Plant& plant, int i, bool cap, double xv, double p) {
  const HydraulicParams& P = plant.params();
  const ValveParams& V = P.valve[i];
  const double PS = P.supply.supply_pressure_pa, PT = P.supply.tank_pressure_pa;
  const double o = std::clamp(cap ? xv : -xv, -1.0, 1.0);
  const double in = std::max(o - V.lap, 0.0), out = std::max(-o - V.lap, 0.0);
  const double kv = plant.valve_gain()(i), lam = V.laminar_drop_pa, kc = V.null_leakage_m3ps_pa;
  return kv * (in * sqrt_reg(PS - p, lam) - out * sqrt_reg(p - PT, lam)) + kc * (PS - p) - kc * (p - PT);
}

// The pressure in [PT, PS] at which f (decreasing in p) is zero, by bisection.
template <class Fn>
double root_in_pressure_range(const Plant& plant, Fn&& f) {
  double lo = plant.params().supply.tank_pressure_pa, hi = plant.params().supply.supply_pressure_pa;
  if (f(lo) <= 0) return lo;
  if (f(hi) >= 0) return hi;
  for (int k = 0; k < 40; ++k) {  // 2e7 Pa / 2^40 ≈ 2e-5 Pa
    const double mid = 0.5 * (lo + hi);
    (f(mid) > 0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}
}  // namespace

Status Plant::rest_state(const Vector2& s, PlantState& x) const {
  // At rest the valve is not exactly at null: it sits where the chamber flows balance the internal leakage
  // with A1·p1 − A2·p2 equal to the force that holds the pose. Found by bisection on the spool position,
  // with the two chamber pressures solved (by bisection) for each.
  MechanismData md;
  const Status st = inverse_dynamics(mechanism_, md, s, Vector2::Zero(), Vector2::Zero());
  if (st != Status::kOk) return st;
  x = PlantState::Zero();
  x.segment<2>(state::kS) = s;
  for (int i = 0; i < 2; ++i) {
    const double c_il = params_.cylinder[i].internal_leakage_m3ps_pa;
    double p1 = 0, p2 = 0;
    auto pressures = [&](double xv) {
      p1 = p2 = 0.5 * (params_.supply.supply_pressure_pa + params_.supply.tank_pressure_pa);
      for (int it = 0; it < 4; ++it) {  // internal leakage is a small coupling: converges in a few passes
        p1 = root_in_pressure_range(*this, [&](double p) { return chamber_inflow(*this, i, true, xv, p) - c_il * (p - p2); });
        p2 = root_in_pressure_range(*this, [&](double p) { return chamber_inflow(*this, i, false, xv, p) + c_il * (p1 - p); });
      }
      return a1_(i) * p1 - a2_(i) * p2;
    };
    double lo = -0.5, hi = 0.5;
    const double F = md.F(i);
    if (pressures(lo) > F || pressures(hi) < F) return Status::kSingular;  // cannot hold this pose at rest
    for (int k = 0; k < 42; ++k) {  // spool position to ~2e-13
      const double mid = 0.5 * (lo + hi);
      (pressures(mid) < F ? lo : hi) = mid;
    }
    const double xv = 0.5 * (lo + hi);
    pressures(xv);
    x(state::kP + 2 * i) = p1;
    x(state::kP + 2 * i + 1) = p2;
    x(state::kSpool + i) = xv;
  }
  return Status::kOk;
}

namespace {
// Everything but the mechanics: valve, chambers, forces on the rods (into F), power bookkeeping.
// `bookkeeping`: also write the forces, flows and powers into `data` (only needed at the end of a step).
void hydraulics(const Plant& plant, PlantData& data, const PlantState& x, const PlantInputs& in, PlantState& xd,
                Vector2& F, bool bookkeeping) noexcept {
  const HydraulicParams& P = plant.params();
  const double PT = P.supply.tank_pressure_pa;
  const double PS = in.supply_on ? P.supply.supply_pressure_pa : PT;
  const double beta = P.supply.bulk_modulus_pa;
  const double p_vap = P.supply.vapour_pressure_pa;
  double q_supply = 0, q_return = 0, loss_valve = 0, loss_leak = 0, loss_relief = 0, loss_fric = 0, p_stop = 0;
  double p_comp = 0;
  for (int i = 0; i < 2; ++i) {
    const ValveParams& V = P.valve[i];
    const CylinderParams& C = P.cylinder[i];
    const double s = x(state::kS + i), v = x(state::kSDot + i);
    const double p1 = x(state::kP + 2 * i), p2 = x(state::kP + 2 * i + 1);
    const double xv = x(state::kSpool + i), xvd = x(state::kSpoolRate + i);
    // spool: 2nd order, command saturated first
    const double u = std::clamp(in.valve(i), -1.0, 1.0);
    const Plant::AxisConstants& k = plant.axis_constants(i);
    xd(state::kSpool + i) = xvd;
    xd(state::kSpoolRate + i) = k.wv_sq * (u - xv) - k.two_zeta_wv * xvd;
    // metering lands (spool travel ends at ±1)
    const double o = std::clamp(xv, -1.0, 1.0);
    const double o_pa = std::max(o - V.lap, 0.0), o_bt = o_pa;
    const double o_pb = std::max(-o - V.lap, 0.0), o_at = o_pb;
    const double kv = plant.valve_gain()(i), lam = V.laminar_drop_pa, kc = V.null_leakage_m3ps_pa;
    // at most two lands are open at a time: skip the closed ones (their flow is exactly 0)
    const double q_pa = o_pa > 0 ? kv * o_pa * sqrt_reg(PS - p1, lam) : 0.0;
    const double q_bt = o_bt > 0 ? kv * o_bt * sqrt_reg(p2 - PT, lam) : 0.0;
    const double q_pb = o_pb > 0 ? kv * o_pb * sqrt_reg(PS - p2, lam) : 0.0;
    const double q_at = o_at > 0 ? kv * o_at * sqrt_reg(p1 - PT, lam) : 0.0;
    const double n1p = kc * (PS - p1), n1t = kc * (p1 - PT), n2p = kc * (PS - p2), n2t = kc * (p2 - PT);
    const double q1 = q_pa - q_at + n1p - n1t, q2 = q_pb - q_bt + n2p - n2t;
    const double rv1 = P.supply.relief_gain_m3ps_pa * std::max(p1 - P.supply.relief_pressure_pa, 0.0);
    const double rv2 = P.supply.relief_gain_m3ps_pa * std::max(p2 - P.supply.relief_pressure_pa, 0.0);
    const double q_il = C.internal_leakage_m3ps_pa * (p1 - p2);
    const double A1 = plant.area_cap_m2()(i), A2 = plant.area_rod_m2()(i);
    const double xp = s - plant.retracted_length_m()(i), L = plant.stroke_m()(i);
    // chamber volumes as in Plant::volumes(), inlined
    const double vol1 = std::max(C.dead_volume_cap_m3 + A1 * xp, 0.5 * C.dead_volume_cap_m3);
    const double vol2 = std::max(C.dead_volume_rod_m3 + A2 * (L - xp), 0.5 * C.dead_volume_rod_m3);
    double dp1 = beta / vol1 * (q1 - A1 * v - q_il - rv1);
    double dp2 = beta / vol2 * (q2 + A2 * v + q_il - rv2);
    if (p1 <= p_vap && dp1 < 0) dp1 = 0;  // cavitation: the chamber does not go below vapour pressure
    if (p2 <= p_vap && dp2 < 0) dp2 = 0;
    xd(state::kP + 2 * i) = dp1;
    xd(state::kP + 2 * i + 1) = dp2;
    if (bookkeeping) p_comp += (p1 * vol1 * dp1 + p2 * vol2 * dp2) / beta;
    // forces on the piston rod
    const double f_hyd = A1 * p1 - A2 * p2;
    // exp(−36) and 1 − tanh(20) are below double precision: skip the calls where they cannot matter.
    const double vs = v * k.inv_stribeck_velocity, ve = v * k.inv_friction_smoothing;
    const double stribeck = std::abs(vs) < 6.0 ? (C.static_n - C.coulomb_n) * std::exp(-vs * vs) : 0.0;
    const double sgn = std::abs(ve) < 20.0 ? std::tanh(ve) : (ve > 0 ? 1.0 : -1.0);
    const double f_fric = (C.coulomb_n + stribeck) * sgn + C.viscous_nspm * v;
    const double lc = C.cushion_length_m;
    double f_stop = 0;
    if (xp < 0) f_stop = std::max(0.0, -C.end_stop_stiffness_npm * xp - C.end_stop_damping_nspm * v);
    if (xp > L) f_stop = std::min(0.0, -C.end_stop_stiffness_npm * (xp - L) - C.end_stop_damping_nspm * v);
    if (lc > 0 && xp < lc && v < 0) f_stop += -C.cushion_damping_nspm * (1.0 - std::max(xp, 0.0) / lc) * v;
    if (lc > 0 && xp > L - lc && v > 0) f_stop += -C.cushion_damping_nspm * (1.0 - std::max(L - xp, 0.0) / lc) * v;
    F(i) = f_hyd - f_fric + f_stop;
    if (!bookkeeping) continue;
    data.force_hydraulic(i) = f_hyd;
    data.force_friction(i) = f_fric;
    data.force_end_stop(i) = f_stop;
    data.flow_valve.segment<2>(2 * i) = Eigen::Vector2d(q1, q2);
    data.flow_relief.segment<2>(2 * i) = Eigen::Vector2d(rv1, rv2);
    // power bookkeeping
    q_supply += q_pa + q_pb + n1p + n2p;
    q_return += q_at + q_bt + n1t + n2t + rv1 + rv2;
    loss_valve += q_pa * (PS - p1) + q_at * (p1 - PT) + q_pb * (PS - p2) + q_bt * (p2 - PT) + n1p * (PS - p1) +
                  n1t * (p1 - PT) + n2p * (PS - p2) + n2t * (p2 - PT);
    loss_leak += q_il * (p1 - p2);
    loss_relief += rv1 * (p1 - PT) + rv2 * (p2 - PT);
    loss_fric += f_fric * v;
    p_stop += -f_stop * v;
  }
  if (!bookkeeping) return;
  data.force_total = F;
  data.supply_flow_m3ps = q_supply;
  data.return_flow_m3ps = q_return;
  data.supply_power_w = PS * q_supply - PT * q_return;
  data.valve_loss_w = loss_valve;
  data.leakage_loss_w = loss_leak;
  data.relief_loss_w = loss_relief;
  data.friction_loss_w = loss_fric;
  data.end_stop_power_w = p_stop;
  data.compression_power_w = p_comp;
}

// The mechanics frozen over one step: s̈ = M⁻¹·(F − bias) with M⁻¹ and bias from the start of the step.
struct FrozenMechanics {
  Matrix2 M_inv;
  Vector2 bias;
};
}  // namespace

Status derivatives(const Plant& plant, PlantData& data, const PlantState& x, const PlantInputs& in,
                   PlantState& xd) noexcept {
  if (!x.allFinite() || !in.valve.allFinite()) return Status::kNonFiniteInput;
  Vector2 F;
  hydraulics(plant, data, x, in, xd, F, true);
  const Status st = forward_dynamics(plant.mechanism(), data.mech, x.segment<2>(state::kS),
                                     x.segment<2>(state::kSDot), F);
  data.status = st;
  if (st != Status::kOk) return st;
  xd.segment<2>(state::kS) = x.segment<2>(state::kSDot);
  xd.segment<2>(state::kSDot) = data.mech.s_ddot;
  return Status::kOk;
}

namespace {
Status derivatives_frozen(const Plant& plant, PlantData& data, const FrozenMechanics& mech, const PlantState& x,
                          const PlantInputs& in, PlantState& xd, bool bookkeeping, Vector2& F) noexcept {
  if (!x.allFinite()) return Status::kNonFiniteResult;
  hydraulics(plant, data, x, in, xd, F, bookkeeping);
  xd.segment<2>(state::kS) = x.segment<2>(state::kSDot);
  xd.segment<2>(state::kSDot) = mech.M_inv * (F - mech.bias);
  return Status::kOk;
}
}  // namespace

namespace {
constexpr int kMaxSubsteps = 64;

// Upper estimate of the largest rate −∂ṗ/∂p of the chamber pressures at this state, 1/s: βe/V times the
// pressure-flow slope of the open land (Kv·o·∂√Δp/∂Δp, laminar below Δp_lam), the null leakage and, where a
// chamber is above its cracking pressure, the relief valve.
double pressure_stiffness(const Plant& plant, const PlantState& x, const PlantInputs& in) noexcept {
  const HydraulicParams& P = plant.params();
  const double PT = P.supply.tank_pressure_pa, PS = in.supply_on ? P.supply.supply_pressure_pa : PT;
  double lam = 0.0;
  for (int i = 0; i < 2; ++i) {
    const ValveParams& V = P.valve[i];
    const CylinderParams& C = P.cylinder[i];
    const double o = std::min(std::abs(x(state::kSpool + i)), 1.0);
    const double A1 = plant.area_cap_m2()(i), A2 = plant.area_rod_m2()(i);
    const double xp = x(state::kS + i) - plant.retracted_length_m()(i), L = plant.stroke_m()(i);
    const double vol[2] = {std::max(C.dead_volume_cap_m3 + A1 * xp, 0.5 * C.dead_volume_cap_m3),
                           std::max(C.dead_volume_rod_m3 + A2 * (L - xp), 0.5 * C.dead_volume_rod_m3)};
    for (int c = 0; c < 2; ++c) {
      const double p = x(state::kP + 2 * i + c);
      // d/dΔp of Δp/(Δp² + Δp_lam²)^¼ is Δp_lam^−½ at 0 and ½·Δp^−½ far above Δp_lam; Δp^−½ bounds both.
      const double dp = std::max(std::min(std::abs(PS - p), std::abs(p - PT)), V.laminar_drop_pa);
      double slope = plant.valve_gain()(i) * o / std::sqrt(dp) + 2.0 * V.null_leakage_m3ps_pa;
      if (p > P.supply.relief_pressure_pa) slope += P.supply.relief_gain_m3ps_pa;
      lam = std::max(lam, P.supply.bulk_modulus_pa / vol[c] * slope);
    }
  }
  return lam;
}
}  // namespace

Status step(const Plant& plant, PlantData& data, PlantState& x, const PlantInputs& in, double dt_s, int substeps,
            MechanismUpdate update) noexcept {
  if (!(dt_s > 0) || !std::isfinite(dt_s) || substeps < 1) return Status::kNonFiniteInput;
  if (!x.allFinite() || !in.valve.allFinite()) return Status::kNonFiniteInput;
  // RK4 is stable for λ·h up to ≈ 2.8 on the real axis. Where the pressure states are stiff (a wide-open land
  // whose drop is in the laminar region, an open relief valve) take as many sub-steps as keep λ·h ≤ 2.
  const double lam = pressure_stiffness(plant, x, in);
  const int n_sub = std::min(std::max(substeps, static_cast<int>(std::ceil(lam * dt_s / 2.0))), kMaxSubsteps);
  const double h = dt_s / n_sub;
  const double p_vap = plant.params().supply.vapour_pressure_pa;
  PlantState k1, k2, k3, k4, xt;
  FrozenMechanics frozen;
  if (update == MechanismUpdate::kEveryStep) {
    // M and bias at the predicted mid-point of the step (s + ṡ·dt/2, ṡ + s̈·dt/2 with the last known s̈), so that
    // holding them over the step costs second-order, not first-order, error.
    const Vector2 sd = x.segment<2>(state::kSDot);
    const Vector2 s_mid = x.segment<2>(state::kS) + 0.5 * dt_s * sd;
    const Vector2 sd_mid = sd + 0.5 * dt_s * data.s_ddot;
    const Status st = inverse_dynamics(plant.mechanism(), data.mech, s_mid, sd_mid, Vector2::Zero());
    if (st != Status::kOk) return st;
    frozen.bias = data.mech.F;
    const double det = data.mech.M.determinant();
    if (!(det > 0)) return Status::kSingular;
    frozen.M_inv = data.mech.M.inverse();
  }
  Vector2 F;
  auto f = [&](const PlantState& xs, PlantState& out, bool bookkeeping = false) {
    return update == MechanismUpdate::kEveryStage ? derivatives(plant, data, xs, in, out)
                                                  : derivatives_frozen(plant, data, frozen, xs, in, out, bookkeeping, F);
  };
  for (int n = 0; n < n_sub; ++n) {
    Status st = Status::kOk;
    if (n == 0 && update == MechanismUpdate::kEveryStep && data.cache.valid && data.cache.supply_on == in.supply_on &&
        data.cache.x == x) {
      // The last step ended by evaluating the hydraulics at exactly this state: everything but the spool's
      // response to the new command and the (newly frozen) mechanics carries over.
      k1 = data.cache.x_dot;
      for (int i = 0; i < 2; ++i) {
        const Plant::AxisConstants& k = plant.axis_constants(i);
        k1(state::kSpoolRate + i) = k.wv_sq * (std::clamp(in.valve(i), -1.0, 1.0) - x(state::kSpool + i)) -
                                    k.two_zeta_wv * x(state::kSpoolRate + i);
      }
      k1.segment<2>(state::kSDot) = frozen.M_inv * (data.cache.force - frozen.bias);
    } else if ((st = f(x, k1)) != Status::kOk) {
      return st;
    }
    xt = x + 0.5 * h * k1;
    if ((st = f(xt, k2)) != Status::kOk) return st;
    xt = x + 0.5 * h * k2;
    if ((st = f(xt, k3)) != Status::kOk) return st;
    xt = x + h * k3;
    if ((st = f(xt, k4)) != Status::kOk) return st;
    x += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    x.segment<4>(state::kP) = x.segment<4>(state::kP).cwiseMax(p_vap);
  }
  const Status st = f(x, k1, true);  // data at the end state
  data.s_ddot = k1.segment<2>(state::kSDot);
  data.cache.valid = st == Status::kOk && update == MechanismUpdate::kEveryStep;
  data.cache.x = x;
  data.cache.x_dot = k1;
  data.cache.force = F;
  data.cache.supply_on = in.supply_on;
  return st;
}

}  // namespace loadersim
