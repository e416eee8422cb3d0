// DynamicsMap: the actuator-space dynamics of a Mechanism tabulated over its stroke, for the loops that need only
// the forces, many times per sample (the plant's integrator, the controller's feed-forward).
//
// The mechanism is rigid, so its inverse dynamics is exactly
//   F(s, ṡ, s̈) = M(s)·s̈ + c(s, ṡ) + G(s),   c_i(s, ṡ) = Γ_i,11(s)·ṡ1² + Γ_i,14(s)·ṡ1·ṡ4 + Γ_i,44(s)·ṡ4²:
// linear in the accelerations, a quadratic form in the rates (there is no friction in the mechanism). The map
// stores the eleven functions of s (M11, M14, M44, G1, G4 and the six Γ) on a regular grid over the end-stop box
// (and a margin past it, where a piston penetrates an end stop), each with its first and cross derivatives
// (central differences of the exact `inverse_dynamics`), and interpolates them with bicubic Hermite
// polynomials (C¹, error O(h⁴)). A cell with a node outside the assemblable set, and lengths outside the grid,
// fall back to the exact `inverse_dynamics`: the map is a cache of the exact model, never a different one.
// tests/cpp/test_dynamics_map.cpp bounds its error against the exact model.
//
// Model/Data as the rest of cpp/kinematics: `configure()` builds it (not real-time, allocates);
// `map_inverse_dynamics()` is noexcept and allocation-free.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "loadersim/kinematics/mechanism.hpp"

namespace loadersim {

class DynamicsMap {
 public:
  /// Number of tabulated functions: M11, M14, M44, G1, G4, Γ1,11, Γ1,14, Γ1,44, Γ4,11, Γ4,14, Γ4,44.
  static constexpr int kFunctions = 11;

  DynamicsMap() = default;  // empty: every evaluation takes the exact path
  /// Tabulates `mechanism` on nodes `spacing_m` apart over its end stops widened by `margin_m`. Not real-time.
  ConfigError configure(const Mechanism& mechanism, double spacing_m = 0.005, double margin_m = 0.01);

  bool empty() const noexcept { return !table_; }
  int nodes_s1() const noexcept { return table_ ? table_->n1 : 0; }
  int nodes_s4() const noexcept { return table_ ? table_->n4 : 0; }
  /// Share of the grid's cells that are tabulated (the rest fall back to the exact model).
  double valid_fraction() const noexcept;

  /// The interpolated functions at s (kFunctions values), or false where s is outside the tabulated cells.
  bool lookup(const Vector2& s, double* out) const noexcept;

 private:
  // The table is constant once built: copies of the map (and of the plant or model holding it) share it.
  struct Table {
    std::vector<double> nodes;          // per node: f, h1·∂f/∂s1, h4·∂f/∂s4, h1·h4·∂²f/∂s1∂s4, each for every function
    std::vector<std::uint8_t> cell_ok;  // per cell: all four nodes tabulated
    int n1 = 0, n4 = 0;
    double s1_0 = 0, s4_0 = 0, h1 = 1, h4 = 1;
  };
  std::shared_ptr<const Table> table_;
};

/// F = M(s)·s̈ + c(s, ṡ) + G(s) from the map (the exact inverse_dynamics, into `scratch`, where the map has no
/// cell), with the mass matrix M (2x2, kg) and the bias c + G (2, N). Real-time safe: noexcept, no allocation.
Status map_inverse_dynamics(const Mechanism& model, const DynamicsMap& map, MechanismData& scratch, const Vector2& s,
                            const Vector2& s_dot, const Vector2& s_ddot, Vector2& F, Matrix2& M,
                            Vector2& bias) noexcept;

}  // namespace loadersim
