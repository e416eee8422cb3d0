// Linear model of the plant about a state, for the python-control harness (python/harness/loadersim/harness):
//
//   δẋ = A·δx + B·δu,   δy = C·δx + D·δu
//
// x is the PlantState (s (2), ṡ (2), chamber pressures (4), spool positions (2), spool rates (2)), u the valve
// commands (2), y = (s1, s4, F_m1, F_m4) with F_m = A1·p1 − A2·p2 the hydraulic force each actuator's pressure
// transducers give the controller. The hydraulic rows are the analytic derivatives of the laws plant.cpp
// integrates (src/laws.hpp holds each law beside its derivative). At a kink (the valve's null with zero lap,
// the spool at its travel limit, a command at saturation, the relief's cracking pressure) the derivative is the
// mean of the two one-sided ones: at null that is the mean metering slope of the two lands that open either way,
// the describing gain of a small symmetric signal. The mechanics rows, s̈ = M(s)⁻¹·(F − bias(s, ṡ)), take
// ∂s̈/∂F = M⁻¹ exactly and ∂s̈/∂s, ∂s̈/∂ṡ at fixed F by central differences of forward_dynamics.
//
// The valve: with `spool_at_null` (the default for loop design) the metering law is differentiated at the
// spool's null whatever the state's spool position, so its slope is the mean of the two lands'. At rest the
// spool sits a fraction of a percent off null (it balances the leakage while the cylinder holds the load), far
// inside the excursion of any small-signal test, which therefore straddles null and sees the mean slope, not
// the one-sided slope of the land that happens to be cracked open. Without it (`false`) the law is
// differentiated at the state's own spool position (what a finite difference of `derivatives` sees).
//
// Friction: `FrictionModel::kViscous` (the default for loop design) keeps only b·v; Coulomb and Stribeck
// friction are left out, because at the few millimetres of a small-signal test the piston moves at speeds far
// above v_S and ε, where they act as a constant force, not as the steep slope tanh(v/ε) has at v = 0.
// `kFull` differentiates the whole law (what a finite difference of `derivatives` sees).
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "loadersim/plant/plant.hpp"

namespace loadersim {

enum class FrictionModel : std::uint8_t { kViscous = 0, kFull = 1 };

struct LinearizeOptions {
  FrictionModel friction = FrictionModel::kViscous;
  bool spool_at_null = true;
  double mechanics_step = 1e-6;  // central-difference step of the mechanics rows, m (lengths) and m/s (rates)
};

struct PlantLinearization {
  Eigen::Matrix<double, 12, 12> A = Eigen::Matrix<double, 12, 12>::Zero();  // ∂ẋ/∂x, state order of PlantState
  Eigen::Matrix<double, 12, 2> B = Eigen::Matrix<double, 12, 2>::Zero();    // ∂ẋ/∂u
  Eigen::Matrix<double, 4, 12> C = Eigen::Matrix<double, 4, 12>::Zero();    // y = (s1, s4, F_m1, F_m4)
  Eigen::Matrix<double, 4, 2> D = Eigen::Matrix<double, 4, 2>::Zero();
};

/// The plant linearised about state x with inputs `in`. Not real-time (a few forward_dynamics calls);
/// allocates nothing. kNonFiniteInput for a non-finite state, or the mechanism's status where it fails.
Status linearize(const Plant& plant, const PlantState& x, const PlantInputs& in, const LinearizeOptions& options,
                 PlantLinearization& out) noexcept;

}  // namespace loadersim
