// The plant's nonlinear laws of one actuator, each beside its derivative, shared by the simulation (plant.cpp)
// and the linearisation (linearize.cpp) so that the two cannot drift apart. Private to cpp/plant.
#pragma once

#include <algorithm>
#include <cmath>

#include "loadersim/hydraulics/params.hpp"

namespace loadersim::laws {

// Signed square root of the orifice law, turned laminar below dp_lam: Δp/(Δp² + Δp_lam²)^¼ (≈ sign·√|Δp| far
// above Δp_lam, linear through zero below it).
inline double sqrt_reg(double dp, double dp_lam) noexcept { return dp / std::sqrt(std::sqrt(dp * dp + dp_lam * dp_lam)); }
// d sqrt_reg / dΔp = (Δp²/2 + Δp_lam²)/(Δp² + Δp_lam²)^(5/4).
inline double sqrt_reg_slope(double dp, double dp_lam) noexcept {
  const double r = dp * dp + dp_lam * dp_lam;
  return (0.5 * dp * dp + dp_lam * dp_lam) / (r * std::sqrt(std::sqrt(r)));
}

// Mean of the one-sided derivatives of max(z, 0): 1 above, 0 below, ½ at the kink (the describing gain of a
// small symmetric signal there).
inline double ramp_slope(double z) noexcept { return z > 0 ? 1.0 : (z < 0 ? 0.0 : 0.5); }
// The same for clamp(z, lo, hi).
inline double clamp_slope(double z, double lo, double hi) noexcept {
  return (z > lo && z < hi) ? 1.0 : ((z == lo || z == hi) ? 0.5 : 0.0);
}

// Friction F_f = [F_C + (F_S − F_C)·exp(−(v/v_S)²)]·tanh(v/ε) + b·v, N (opposing motion). exp(−36) and 1 − tanh(20)
// are below double precision: the calls are skipped where they cannot matter.
inline double friction_force(const CylinderParams& c, double inv_vs, double inv_eps, double v) noexcept {
  const double vs = v * inv_vs, ve = v * inv_eps;
  const double stribeck = std::abs(vs) < 6.0 ? (c.static_n - c.coulomb_n) * std::exp(-vs * vs) : 0.0;
  const double sgn = std::abs(ve) < 20.0 ? std::tanh(ve) : (ve > 0 ? 1.0 : -1.0);
  return (c.coulomb_n + stribeck) * sgn + c.viscous_nspm * v;
}
// dF_f/dv, N·s/m, with the same cut-offs.
inline double friction_slope(const CylinderParams& c, double inv_vs, double inv_eps, double v) noexcept {
  const double vs = v * inv_vs, ve = v * inv_eps;
  const double e = std::abs(vs) < 6.0 ? std::exp(-vs * vs) : 0.0;
  const double stribeck = (c.static_n - c.coulomb_n) * e;
  const double th = std::abs(ve) < 20.0 ? std::tanh(ve) : (ve > 0 ? 1.0 : -1.0);
  const double sech2 = std::abs(ve) < 20.0 ? 1.0 - th * th : 0.0;
  return (c.coulomb_n + stribeck) * sech2 * inv_eps - 2.0 * vs * inv_vs * stribeck * th + c.viscous_nspm;
}

// End stops (a spring-damper past either end of the stroke, pushing only) and cushions (damping within ℓc of
// each end, on motion towards it, fading to 0 at ℓc): the force on the rod, N, at piston position x (from full
// retraction, stroke L) and velocity v.
inline double end_stop_force(const CylinderParams& c, double x, double L, double v) noexcept {
  const double lc = c.cushion_length_m;
  double f = 0;
  if (x < 0) f = std::max(0.0, -c.end_stop_stiffness_npm * x - c.end_stop_damping_nspm * v);
  if (x > L) f = std::min(0.0, -c.end_stop_stiffness_npm * (x - L) - c.end_stop_damping_nspm * v);
  if (lc > 0 && x < lc && v < 0) f += -c.cushion_damping_nspm * (1.0 - std::max(x, 0.0) / lc) * v;
  if (lc > 0 && x > L - lc && v > 0) f += -c.cushion_damping_nspm * (1.0 - std::max(L - x, 0.0) / lc) * v;
  return f;
}
// (∂/∂x, ∂/∂v) of end_stop_force: N/m, N·s/m (one-sided means at the switching points).
struct StopSlope {
  double dx = 0, dv = 0;
};
inline StopSlope end_stop_slope(const CylinderParams& c, double x, double L, double v) noexcept {
  const double k = c.end_stop_stiffness_npm, d = c.end_stop_damping_nspm, lc = c.cushion_length_m;
  const double cd = c.cushion_damping_nspm;
  StopSlope s;
  if (x < 0) {
    const double g = ramp_slope(-k * x - d * v);
    s.dx += -k * g, s.dv += -d * g;
  }
  if (x > L) {
    const double g = ramp_slope(k * (x - L) + d * v);
    s.dx += -k * g, s.dv += -d * g;
  }
  if (lc > 0 && x < lc) {  // −cd·(1 − max(x, 0)/ℓc)·min(v, 0)
    const double w = 1.0 - std::max(x, 0.0) / lc;
    s.dv += -cd * w * ramp_slope(-v);
    if (x > 0) s.dx += cd / lc * std::min(v, 0.0);
  }
  if (lc > 0 && x > L - lc) {  // −cd·(1 − max(L − x, 0)/ℓc)·max(v, 0)
    const double w = 1.0 - std::max(L - x, 0.0) / lc;
    s.dv += -cd * w * ramp_slope(v);
    if (x < L) s.dx += -cd / lc * std::max(v, 0.0);
  }
  return s;
}

}  // namespace loadersim::laws
