// The hydraulic hardware of the two actuators as described by its parameters (datasheet values), and the
// formulas of its geometry. Both the plant (cpp/plant: what is true) and the controller's model
// (cpp/controller/servo_model.hpp: what the controller assumes) are built from a HydraulicParams, each its own;
// the formulas live here once so that the two agree where they should.
//
// Per actuator i (0 = actuator 1, 1 = actuator 4):
//   A1 = π/4·bore²,  A2 = A1 − π/4·rod²                    cap and rod-side piston areas, m²
//   Kv = Q_N/√Δp_N                                          valve gain per metering land, m³/(s·√Pa)
//   V1 = V01 + A1·x,  V2 = V02 + A2·(L − x)                 chamber volumes, x = s − s_retracted, L the stroke;
//                                                           each bounded below by half its dead volume (a piston
//                                                           that penetrates an end stop by millimetres)
//   F_push = A1·PS − A2·PT,  F_pull = A2·PS − A1·PT         stall forces, N
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>

#include "loadersim/kinematics/params.hpp"
#include "loadersim/kinematics/status.hpp"

namespace loadersim {

struct ValveParams {
  double rated_flow_m3ps = 60.0 / 60000.0;  // QN per metering land at rated_drop_pa (60 l/min)
  double rated_drop_pa = 35e5;              // ΔpN per land (servo-valve rating: 70 bar total)
  double bandwidth_hz = 250.0;              // frequency of −90° phase (= natural frequency of the 2nd order)
  double damping = 0.7;                     // ζv
  double lap = 0.0;                         // overlap, fraction of full opening (> 0 overlap, < 0 underlap)
  double null_leakage_m3ps_pa = 1e-12;      // Kc0: laminar P→chamber and chamber→T at null, per chamber
  double laminar_drop_pa = 1e5;             // Δp below which the orifice law turns laminar
};

struct CylinderParams {
  double bore_m = 0.050;
  double rod_m = 0.028;
  double dead_volume_cap_m3 = 0.05e-3;      // cap side at full retraction, with the line to the valve
  double dead_volume_rod_m3 = 0.05e-3;      // rod side at full extension, with the line
  double internal_leakage_m3ps_pa = 1e-13;  // C_il across the piston
  double viscous_nspm = 1500.0;             // b
  double coulomb_n = 150.0;                 // F_C
  double static_n = 200.0;                  // F_S (Stribeck peak at rest)
  double stribeck_velocity_mps = 0.005;     // v_S
  double friction_smoothing_mps = 1e-3;     // ε of tanh(v/ε)
  double end_stop_stiffness_npm = 2e7;      // past either stroke end
  double end_stop_damping_nspm = 2e4;
  double cushion_length_m = 0.010;          // cushioning zone inside each stroke end
  double cushion_damping_nspm = 2e4;        // at the stroke end, fading to 0 at cushion_length_m
};

struct SupplyParams {
  double supply_pressure_pa = 210e5;
  double tank_pressure_pa = 2e5;
  double relief_pressure_pa = 231e5;        // per-chamber relief to tank (1.1·PS)
  double relief_gain_m3ps_pa = 1e-9;        // K_rv
  double vapour_pressure_pa = 0.05e5;       // cavitation floor (absolute)
  double bulk_modulus_pa = 1.0e9;           // βe, effective
};

struct HydraulicParams {
  std::array<ValveParams, 2> valve;
  std::array<CylinderParams, 2> cylinder;
  SupplyParams supply;
};

/// Checks every field of `params` (finite, signs, orderings such as rod < bore and tank < supply < relief) and,
/// with the mechanism's end stops, that the cushions fit in the stroke. Not real-time. The error names the TOML
/// field (e.g. "hydraulics.actuator4.cylinder.rod_m").
ConfigError validate(const HydraulicParams& params, const MechanismParams& mechanism);

namespace hydraulics {

constexpr double kPi = 3.141592653589793;

/// Cap-side piston area A1 = π/4·bore², m².
inline double cap_area_m2(const CylinderParams& c) noexcept { return 0.25 * kPi * c.bore_m * c.bore_m; }
/// Rod-side (annulus) area A2 = A1 − π/4·rod², m².
inline double rod_area_m2(const CylinderParams& c) noexcept { return cap_area_m2(c) - 0.25 * kPi * c.rod_m * c.rod_m; }
/// Valve gain per metering land Kv = Q_N/√Δp_N, m³/(s·√Pa).
inline double valve_gain(const ValveParams& v) noexcept { return v.rated_flow_m3ps / std::sqrt(v.rated_drop_pa); }
/// Chamber volumes (cap, rod), m³, of a cylinder with dead volumes (v01, v02) m³ and areas (a1, a2) m², stroke
/// L m, at piston position x m from full retraction; each bounded below by half its dead volume. Real-time safe.
inline Eigen::Vector2d chamber_volumes_m3(double v01, double v02, double a1, double a2, double stroke_m,
                                          double x_m) noexcept {
  return {std::max(v01 + a1 * x_m, 0.5 * v01), std::max(v02 + a2 * (stroke_m - x_m), 0.5 * v02)};
}
/// Stall forces (push: extending, pull: retracting, both ≥ 0 for a working cylinder), N:
/// F_push = A1·PS − A2·PT, F_pull = A2·PS − A1·PT.
inline double stall_push_n(double a1, double a2, double ps, double pt) noexcept { return a1 * ps - a2 * pt; }
inline double stall_pull_n(double a1, double a2, double ps, double pt) noexcept { return a2 * ps - a1 * pt; }
/// Force the cylinder can give in the direction `force_sign` (> 0 push, < 0 pull) at velocity v (m/s) with its
/// valve fully open that way, N (a magnitude): the supply pressure less the drop its flow takes on each land,
/// Q = Kv·√Δp. Pushing while extending: A1·(PS − (A1·v/Kv)²) − A2·(PT + (A2·v/Kv)²); pulling while
/// retracting likewise with the areas swapped. Where the motion opposes the force (the load drives the
/// piston) the stall force is returned, a lower bound.
inline double force_capability_n(double a1, double a2, double kv, double ps, double pt, double force_sign,
                                 double v) noexcept {
  if (force_sign >= 0) {
    if (v < 0) return stall_push_n(a1, a2, ps, pt);
    const double q1 = a1 * v / kv, q2 = a2 * v / kv;
    return a1 * (ps - q1 * q1) - a2 * (pt + q2 * q2);
  }
  if (v > 0) return stall_pull_n(a1, a2, ps, pt);
  const double q1 = a1 * v / kv, q2 = a2 * v / kv;
  return a2 * (ps - q2 * q2) - a1 * (pt + q1 * q1);
}
/// Hydraulic natural frequency of a piston with areas (a1, a2) and chamber volumes (v1, v2) on mass m:
/// ωh² = βe/m·(A1²/V1 + A2²/V2), rad/s.
inline double natural_frequency_rad(double bulk_modulus_pa, double a1, double a2, double v1, double v2,
                                   double mass_kg) noexcept {
  return std::sqrt(bulk_modulus_pa / mass_kg * (a1 * a1 / v1 + a2 * a2 / v2));
}

}  // namespace hydraulics
}  // namespace loadersim

