// Hydraulic plant: two servo valves and asymmetric cylinders on the cab platform. See plant.hpp for the
// equations and docs/hydraulics.md for the sizing.
#include "loadersim/plant/plant.hpp"

#include "laws.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <utility>

namespace loadersim {
namespace {

constexpr double kPi = 3.141592653589793;

using laws::sqrt_reg;

}  // namespace

Plant::Plant() {
  const ConfigError e = configure(Mechanism(), HydraulicParams{});
  (void)e;  // the defaults are valid (tests/cpp/test_plant.cpp checks it)
}

ConfigError Plant::configure(const Mechanism& mechanism, const HydraulicParams& p) {
  if (ConfigError e = validate(p, mechanism.params())) return e;
  DynamicsMap map;
  if (ConfigError e = map.configure(mechanism)) return e;
  Vector2 a1, a2, stroke, s_ret, kv;
  for (int i = 0; i < 2; ++i) {
    const CylinderParams& c = p.cylinder[static_cast<std::size_t>(i)];
    a1(i) = hydraulics::cap_area_m2(c);
    a2(i) = hydraulics::rod_area_m2(c);
    s_ret(i) = mechanism.params().end_stop_min_m(i);
    stroke(i) = mechanism.params().end_stop_max_m(i) - s_ret(i);
    kv(i) = hydraulics::valve_gain(p.valve[static_cast<std::size_t>(i)]);
  }
  for (int i = 0; i < 2; ++i) {
    const double wv = 2.0 * kPi * p.valve[i].bandwidth_hz;
    axis_[i].wv_sq = wv * wv;
    axis_[i].two_zeta_wv = 2.0 * p.valve[i].damping * wv;
    axis_[i].inv_stribeck_velocity = 1.0 / p.cylinder[i].stribeck_velocity_mps;
    axis_[i].inv_friction_smoothing = 1.0 / p.cylinder[i].friction_smoothing_mps;
  }
  mechanism_ = mechanism;
  map_ = std::move(map);
  params_ = p;
  a1_ = a1;
  a2_ = a2;
  stroke_ = stroke;
  s_retracted_ = s_ret;
  kv_ = kv;
  return {};
}

Eigen::Vector2d Plant::volumes(int i, double s) const noexcept {
  return hydraulics::chamber_volumes_m3(params_.cylinder[i].dead_volume_cap_m3, params_.cylinder[i].dead_volume_rod_m3,
                                        a1_(i), a2_(i), stroke_(i), s - s_retracted_(i));
}

double Plant::natural_frequency_rad(int i, double s, double mass_kg) const noexcept {
  const Eigen::Vector2d V = volumes(i, s);
  return hydraulics::natural_frequency_rad(params_.supply.bulk_modulus_pa, a1_(i), a2_(i), V.x(), V.y(), mass_kg);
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
void hydraulic_rates(const Plant& plant, PlantData& data, const PlantState& x, const PlantInputs& in, PlantState& xd,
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
    const Eigen::Vector2d vol = hydraulics::chamber_volumes_m3(C.dead_volume_cap_m3, C.dead_volume_rod_m3, A1, A2, L, xp);
    const double vol1 = vol.x(), vol2 = vol.y();
    double dp1 = beta / vol1 * (q1 - A1 * v - q_il - rv1);
    double dp2 = beta / vol2 * (q2 + A2 * v + q_il - rv2);
    if (p1 <= p_vap && dp1 < 0) dp1 = 0;  // cavitation: the chamber does not go below vapour pressure
    if (p2 <= p_vap && dp2 < 0) dp2 = 0;
    xd(state::kP + 2 * i) = dp1;
    xd(state::kP + 2 * i + 1) = dp2;
    if (bookkeeping) p_comp += (p1 * vol1 * dp1 + p2 * vol2 * dp2) / beta;
    // forces on the piston rod
    const double f_hyd = A1 * p1 - A2 * p2;
    const double f_fric = laws::friction_force(C, k.inv_stribeck_velocity, k.inv_friction_smoothing, v);
    const double f_stop = laws::end_stop_force(C, xp, L, v);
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
  hydraulic_rates(plant, data, x, in, xd, F, true);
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
  // A state that overflowed inside a step spreads to its end; it is refused there (bookkeeping, the step's last
  // evaluation), not at every stage.
  if (bookkeeping && !x.allFinite()) return Status::kNonFiniteResult;
  hydraulic_rates(plant, data, x, in, xd, F, bookkeeping);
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
    const Eigen::Vector2d vol = hydraulics::chamber_volumes_m3(C.dead_volume_cap_m3, C.dead_volume_rod_m3, A1, A2, L, xp);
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

namespace {
// exp(F·τ) of the spool, F = [[0, 1], [−ω², −2ζω]]: with σ = ζω and Δ = σ² − ω²,
//   exp(F·τ) = e^{−στ}·[[c + σ·q, q], [−ω²·q, c − σ·q]],
// c = cos(√−Δ·τ), q = sin(√−Δ·τ)/√−Δ (Δ < 0); cosh and sinh of √Δ·τ (Δ > 0); c = 1, q = τ (Δ = 0).
Matrix2 spool_transition(double wv_sq, double two_zeta_wv, double tau) noexcept {
  const double sigma = 0.5 * two_zeta_wv, disc = sigma * sigma - wv_sq;
  double c = 1.0, q = tau;
  if (disc < 0) {
    const double w = std::sqrt(-disc);
    c = std::cos(w * tau), q = std::sin(w * tau) / w;
  } else if (disc > 0) {
    const double w = std::sqrt(disc);
    c = std::cosh(w * tau), q = std::sinh(w * tau) / w;
  }
  const double e = std::exp(-sigma * tau);
  Matrix2 m;
  m << e * (c + sigma * q), e * q, -e * wv_sq * q, e * (c - sigma * q);
  return m;
}

// The spool of every axis moved exactly over τ by the transition Φ, its command u held: the state relaxes to
// (u, 0) as y(τ) = (u, 0) + Φ·(y0 − (u, 0)).
void move_spools(const Plant& plant, const Matrix2 (&phi)[2], const PlantInputs& in, const PlantState& from,
                 PlantState& to) noexcept {
  (void)plant;
  for (int i = 0; i < 2; ++i) {
    const double u = std::clamp(in.valve(i), -1.0, 1.0);
    const Vector2 y(from(state::kSpool + i) - u, from(state::kSpoolRate + i));
    const Vector2 n = phi[i] * y;
    to(state::kSpool + i) = u + n.x();
    to(state::kSpoolRate + i) = n.y();
  }
}
}  // namespace

namespace {
// The last step ended by evaluating the hydraulics at exactly this state: everything but the spool's response
// to the new command and the (newly frozen) mechanics carries over into the first slope of this one.
bool first_slope_from_cache(const Plant& plant, const PlantData& data, const PlantState& x, const PlantInputs& in,
                            const FrozenMechanics& frozen, PlantState& k1) noexcept {
  if (!(data.cache.valid && data.cache.supply_on == in.supply_on && data.cache.x == x)) return false;
  k1 = data.cache.x_dot;
  for (int i = 0; i < 2; ++i) {
    const Plant::AxisConstants& k = plant.axis_constants(i);
    k1(state::kSpoolRate + i) = k.wv_sq * (std::clamp(in.valve(i), -1.0, 1.0) - x(state::kSpool + i)) -
                                k.two_zeta_wv * x(state::kSpoolRate + i);
  }
  k1.segment<2>(state::kSDot) = frozen.M_inv * (data.cache.force - frozen.bias);
  return true;
}

void finish_step(PlantData& data, const PlantState& x, const PlantState& x_dot, const Vector2& F, const PlantInputs& in,
                 bool cacheable) noexcept {
  data.s_ddot = x_dot.segment<2>(state::kSDot);
  data.cache.valid = cacheable;
  data.cache.x = x;
  data.cache.x_dot = x_dot;
  data.cache.force = F;
  data.cache.supply_on = in.supply_on;
}

// Error tolerances of the third-order rule's step control, per state: the Bogacki–Shampine embedded estimate
// of each sub-step's local error must stay within these (lengths, rates, pressures; the spools are exact).
constexpr double kTolS = 1e-9, kTolV = 1e-6, kTolP = 5e2;  // m, m/s, Pa

// Ralston's third-order rule, which is also Bogacki and Shampine's 3(2) pair: its last slope is the next
// sub-step's first (the end-of-step evaluation the bookkeeping needs anyway), so the embedded second-order
// estimate e = h·(−5/72·k1 + 1/12·k2 + 1/9·k3 − 1/8·k4) costs nothing. A step whose estimate breaks the
// tolerances is taken again from its start with twice the sub-steps (up to kMaxSubsteps): rare in normal
// running, it is what keeps a violently excited oil-spring mode (a valve slammed open) as accurate as RK4.
template <class Slope>
Status step_rk3(const Plant& plant, PlantData& data, PlantState& x, const PlantInputs& in, double dt_s, int n_sub,
                bool frozen_mechanics, const FrozenMechanics& frozen, Slope&& f, Vector2& F) noexcept {
  bool cached_slope = frozen_mechanics;
  const int n_first = n_sub;
  const double p_vap = plant.params().supply.vapour_pressure_pa;
  const PlantState x0 = x;
  PlantState k1, k2, k3, k4, xt;
  for (;;) {
    const double h = dt_s / n_sub;
    if (data.spool.h != h) {  // a new sub-step length: the spool's transitions for it
      for (int i = 0; i < 2; ++i) {
        const Plant::AxisConstants& k = plant.axis_constants(i);
        data.spool.half[i] = spool_transition(k.wv_sq, k.two_zeta_wv, 0.5 * h);
        data.spool.three_quarters[i] = spool_transition(k.wv_sq, k.two_zeta_wv, 0.75 * h);
        data.spool.full[i] = spool_transition(k.wv_sq, k.two_zeta_wv, h);
      }
      data.spool.h = h;
    }
    x = x0;
    Status st = Status::kOk;
    if (!(cached_slope && first_slope_from_cache(plant, data, x, in, frozen, k1)) && (st = f(x, k1)) != Status::kOk)
      return st;
    double err = 0.0;
    for (int n = 0; n < n_sub; ++n) {
      xt = x + 0.5 * h * k1;
      move_spools(plant, data.spool.half, in, x, xt);
      if ((st = f(xt, k2)) != Status::kOk) return st;
      xt = x + 0.75 * h * k2;
      move_spools(plant, data.spool.three_quarters, in, x, xt);
      if ((st = f(xt, k3)) != Status::kOk) return st;
      xt = x + h * ((2.0 / 9.0) * k1 + (1.0 / 3.0) * k2 + (4.0 / 9.0) * k3);
      move_spools(plant, data.spool.full, in, x, xt);
      x = xt;
      x.segment<4>(state::kP) = x.segment<4>(state::kP).cwiseMax(p_vap);
      if ((st = f(x, k4, n + 1 == n_sub)) != Status::kOk) return st;
      // the embedded estimate of the lengths, rates and pressures (the spools are exact), each over its tolerance
      for (int j = 0; j < state::kSpool; ++j) {
        const double e = h * ((-5.0 / 72.0) * k1(j) + (1.0 / 12.0) * k2(j) + (1.0 / 9.0) * k3(j) - 0.125 * k4(j));
        err = std::max(err, std::abs(e) * (j < state::kSDot ? 1.0 / kTolS : j < state::kP ? 1.0 / kTolV : 1.0 / kTolP));
      }
      k1 = k4;
    }
    data.step_error = err;
    if (err <= 1.0 || n_sub >= kMaxSubsteps) break;
    if (n_sub == n_first) ++data.retried_steps;
    n_sub = std::min(2 * n_sub, kMaxSubsteps);
    cached_slope = false;  // the retry starts from x0 with its own first slope
  }
  finish_step(data, x, k4, F, in, frozen_mechanics);
  return Status::kOk;
}
}  // namespace

Status step(const Plant& plant, PlantData& data, PlantState& x, const PlantInputs& in, double dt_s, int substeps,
            MechanismUpdate update, Integrator integrator) noexcept {
  if (!(dt_s > 0) || !std::isfinite(dt_s) || substeps < 1) return Status::kNonFiniteInput;
  if (!x.allFinite() || !in.valve.allFinite()) return Status::kNonFiniteInput;
  // RK4 is stable for λ·h up to ≈ 2.8 on the real axis. Where the pressure states are stiff (a wide-open land
  // whose drop is in the laminar region, an open relief valve) take as many sub-steps as keep λ·h ≤ 2. The
  // third-order rule is stable to λ·h ≈ 2.5: the same bound serves it.
  const double lam = pressure_stiffness(plant, x, in);
  const int n_sub = std::min(std::max(substeps, static_cast<int>(std::ceil(lam * dt_s / 2.0))), kMaxSubsteps);
  const double h = dt_s / n_sub;
  const double p_vap = plant.params().supply.vapour_pressure_pa;
  PlantState k1, k2, k3, k4, xt;
  FrozenMechanics frozen{Matrix2::Identity(), Vector2::Zero()};
  if (update == MechanismUpdate::kEveryStep) {
    // M and bias at the predicted mid-point of the step (s + ṡ·dt/2, ṡ + s̈·dt/2 with the last known s̈), so that
    // holding them over the step costs second-order, not first-order, error.
    const Vector2 sd = x.segment<2>(state::kSDot);
    const Vector2 s_mid = x.segment<2>(state::kS) + 0.5 * dt_s * sd;
    const Vector2 sd_mid = sd + 0.5 * dt_s * data.s_ddot;
    Vector2 F0;
    Matrix2 M;
    const Status st = map_inverse_dynamics(plant.mechanism(), plant.dynamics_map(), data.mech, s_mid, sd_mid,
                                           Vector2::Zero(), F0, M, frozen.bias);
    if (st != Status::kOk) return st;
    const double det = M.determinant();
    if (!(det > 0)) return Status::kSingular;
    frozen.M_inv = M.inverse();
  }
  Vector2 F;
  auto f = [&](const PlantState& xs, PlantState& out, bool bookkeeping = false) {
    return update == MechanismUpdate::kEveryStage ? derivatives(plant, data, xs, in, out)
                                                  : derivatives_frozen(plant, data, frozen, xs, in, out, bookkeeping, F);
  };
  if (integrator == Integrator::kRk3ExactSpool)
    return step_rk3(plant, data, x, in, dt_s, n_sub, update == MechanismUpdate::kEveryStep, frozen, f, F);
  for (int n = 0; n < n_sub; ++n) {
    Status st = Status::kOk;
    if (n == 0 && update == MechanismUpdate::kEveryStep && first_slope_from_cache(plant, data, x, in, frozen, k1)) {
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
  finish_step(data, x, k1, F, in, st == Status::kOk && update == MechanismUpdate::kEveryStep);
  return st;
}

}  // namespace loadersim
