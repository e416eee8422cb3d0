// Plant: two valve-controlled asymmetric hydraulic cylinders driving the cab platform (cpp/kinematics).
//
// Per actuator i (0 = actuator 1, 1 = actuator 4):
//   servo valve   ẍv = ωv²·(sat(u) − xv) − 2ζv·ωv·ẋv,   ωv = 2π·f(−90°),  u saturated at ±1 before the spool
//   metering      Q = Kv·o·√Δp per land (Kv = QN/√ΔpN, o the land opening after the lap), √ regularised below
//                 Δp_lam as Δp/(Δp² + Δp_lam²)^¼; null leakage Kc0 from P→chamber and chamber→T
//   chambers      ṗ1 = βe/V1·(q1 − A1·v − q_il − q_rv1),  ṗ2 = βe/V2·(q2 + A2·v + q_il − q_rv2)
//                 V1 = V01 + A1·x, V2 = V02 + A2·(L − x), x = s − s_retracted; q_il = C_il·(p1 − p2)
//                 relief q_rv = K_rv·max(p − p_relief, 0) to tank; cavitation: p held at p_vap
//   friction      F_f = [F_C + (F_S − F_C)·exp(−(v/v_S)²)]·tanh(v/ε) + b·v
//   end stops     stiff spring-damper past both ends (pushing only), cushion damping within ℓc of each end
//   mechanics     s̈ = forward_dynamics(mechanism, s, ṡ, F),  F = A1·p1 − A2·p2 − F_f + F_stop
// Integrated with fixed RK4 sub-steps. Model/Data as in cpp/kinematics: `configure()` validates (not real-time),
// `step()` is noexcept, allocation-free and returns a Status. docs/hydraulics.md gives the sizing.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>

#include "loadersim/hydraulics/params.hpp"
#include "loadersim/kinematics/dynamics_map.hpp"
#include "loadersim/kinematics/mechanism.hpp"

namespace loadersim {

/// State (12): lengths s (2), rates ṡ (2), chamber pressures (4: p1 cap, p1 rod, p4 cap, p4 rod), spool
/// positions xv (2, normalised) and spool rates (2, 1/s).
using PlantState = Eigen::Matrix<double, 12, 1>;
namespace state {
constexpr int kS = 0, kSDot = 2, kP = 4, kSpool = 8, kSpoolRate = 10;
}

struct PlantInputs {
  Vector2 valve = Vector2::Zero();  // valve commands (2), −1..1 (saturated inside)
  bool supply_on = true;            // false: the pump is lost, supply pressure falls to tank pressure
};

/// Everything the last evaluation computed (per actuator where shaped (2)).
struct PlantData {
  MechanismData mech;
  Vector2 s_ddot = Vector2::Zero();           // actuator accelerations at the end of the last step (2), m/s²
  Vector2 force_hydraulic = Vector2::Zero();  // A1·p1 − A2·p2 (2), N
  Vector2 force_friction = Vector2::Zero();   // (2), N, opposing motion
  Vector2 force_end_stop = Vector2::Zero();   // end stops and cushions (2), N
  Vector2 force_total = Vector2::Zero();      // on the mechanism (2), N
  Eigen::Vector4d flow_valve = Eigen::Vector4d::Zero();   // into each chamber from the valve (4), m³/s
  Eigen::Vector4d flow_relief = Eigen::Vector4d::Zero();  // out of each chamber through relief (4), m³/s
  double supply_flow_m3ps = 0.0;   // drawn from the supply line by both valves
  double return_flow_m3ps = 0.0;   // returned to tank by valves and reliefs
  double supply_power_w = 0.0;     // PS·Q_P − PT·Q_T: hydraulic power the power unit delivers
  double valve_loss_w = 0.0;       // Σ q·Δp over every metering land and null-leakage path
  double leakage_loss_w = 0.0;     // internal leakage
  double relief_loss_w = 0.0;
  double friction_loss_w = 0.0;    // F_f·v
  double end_stop_power_w = 0.0;   // power the end stops and cushions take out
  double compression_power_w = 0.0;  // Σ p·V·ṗ/βe: power going into (or out of) oil compression
  // The last evaluation of a step, reused by the first stage of the next one when the state is unchanged.
  struct Cache {
    bool valid = false;
    bool supply_on = true;
    Eigen::Matrix<double, 12, 1> x = Eigen::Matrix<double, 12, 1>::Zero();
    Eigen::Matrix<double, 12, 1> x_dot = Eigen::Matrix<double, 12, 1>::Zero();
    Vector2 force = Vector2::Zero();
  } cache;
  // The spool's exact transition matrices for the sub-step h in use (half and whole), per axis: recomputed only
  // when h changes (Integrator::kRk3ExactSpool).
  struct SpoolCache {
    double h = 0.0;
    Matrix2 half[2] = {Matrix2::Identity(), Matrix2::Identity()};           // over h/2
    Matrix2 three_quarters[2] = {Matrix2::Identity(), Matrix2::Identity()}; // over 3h/4
    Matrix2 full[2] = {Matrix2::Identity(), Matrix2::Identity()};           // over h
  } spool;
  double step_error = 0.0;          // Integrator::kRk3ExactSpool: the last step's error estimate over its tolerance
  std::uint64_t retried_steps = 0;  // steps taken again with more sub-steps (counted, never silent)
  Status status = Status::kOk;
};

class Plant {
 public:
  Plant();  // default hydraulics on the default mechanism

  /// Validates and adopts (mechanism, params). Not real-time safe. The error names the TOML field.
  ConfigError configure(const Mechanism& mechanism, const HydraulicParams& params);

  const Mechanism& mechanism() const noexcept { return mechanism_; }
  /// The mechanism's dynamics tabulated (kinematics/dynamics_map.hpp): what step() holds per sample.
  const DynamicsMap& dynamics_map() const noexcept { return map_; }
  const HydraulicParams& params() const noexcept { return params_; }
  const Vector2& area_cap_m2() const noexcept { return a1_; }
  const Vector2& area_rod_m2() const noexcept { return a2_; }
  const Vector2& stroke_m() const noexcept { return stroke_; }
  const Vector2& retracted_length_m() const noexcept { return s_retracted_; }
  const Vector2& valve_gain() const noexcept { return kv_; }  // Kv (2), m³/(s·√Pa)
  /// Per-axis constants derived at configure() so the derivative only multiplies.
  struct AxisConstants {
    double wv_sq = 0, two_zeta_wv = 0;                           // spool: ωv², 2ζv·ωv
    double inv_stribeck_velocity = 0, inv_friction_smoothing = 0;  // 1/v_S, 1/ε
  };
  const AxisConstants& axis_constants(int i) const noexcept { return axis_[i]; }

  /// Chamber volumes (cap, rod) of actuator i at length s, m³ (hydraulics::chamber_volumes_m3).
  Eigen::Vector2d volumes(int i, double s) const noexcept;

  /// Hydraulic natural frequency of actuator i at length s on mass m: ωh² = βe/m·(A1²/V1 + A2²/V2), rad/s.
  double natural_frequency_rad(int i, double s, double mass_kg) const noexcept;

  /// The state at rest at lengths s: chamber pressures and spool positions such that the valves' flows
  /// balance the leakage and the cylinders hold the pose against gravity (a simulation then starts with
  /// consistent pressures). Not real-time safe (nested bisections). kSingular if the pose cannot be held.
  Status rest_state(const Vector2& s, PlantState& x) const;

 private:
  Mechanism mechanism_;
  DynamicsMap map_;
  HydraulicParams params_;
  Vector2 a1_, a2_, stroke_, s_retracted_, kv_;
  std::array<AxisConstants, 2> axis_{};
};

/// Time derivative of the state (continuous model). Real-time safe.
Status derivatives(const Plant& plant, PlantData& data, const PlantState& x, const PlantInputs& in,
                   PlantState& x_dot) noexcept;

/// How often the mechanism's mass matrix and bias forces are evaluated inside step().
enum class MechanismUpdate : std::uint8_t {
  kEveryStage = 0,  // at every RK4 stage: the full coupled model (reference; 4 evaluations per sub-step)
  kEveryStep = 1,   // once per step, held over its sub-steps (M and bias change < 0.1 % in 0.5 ms), read from
                    // the DynamicsMap; the hydraulic states are still sub-stepped. The simulator's default.
};

/// How step() integrates.
enum class Integrator : std::uint8_t {
  kRk4 = 0,                 // classical RK4 on every state: the reference (four evaluations per sub-step)
  kRk3ExactSpool = 1,  // the spool's linear second-order law solved exactly over each sub-step (its command is
                       // held, as the controller's zero-order hold does), every other state by Ralston's
                       // third-order Runge–Kutta rule (three evaluations per sub-step, one fewer than RK4). With
                       // the spool, the stiffest state of normal running, out of the explicit scheme, what
                       // remains is the oil-spring modes (ω·h ≈ 0.1 at 2 kHz). The simulator's default.
};

/// Advance the state by dt_s with at least `substeps` sub-steps — more where the pressure states are stiff
/// (a wide-open land near zero drop, an open relief valve), so that λ·h ≤ 2 (at most 64); pressures are
/// clamped to [p_vap, ∞) after each sub-step (cavitation). Fills `data` at the end state (its `mech` only with
/// kEveryStage). Real-time safe.
Status step(const Plant& plant, PlantData& data, PlantState& x, const PlantInputs& in, double dt_s, int substeps,
            MechanismUpdate update = MechanismUpdate::kEveryStage, Integrator integrator = Integrator::kRk4) noexcept;

}  // namespace loadersim
