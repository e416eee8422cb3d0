// The controller's own linear form about an operating point at rest (reference and measurement at lengths s,
// measured chamber pressures p), for the python-control harness. The harness joins it to the plant's
// (plant/linearize.hpp), so a model whose truth differs from the ServoModel keeps the two apart: here every
// constant is the model's.
//
// Per axis i, with deviations δ from the operating point:
//   F_ff  = P_id·δs_ref + V_id·δṡ_ref + M_id·δs̈_ref                 inverse-dynamics feed-forward (with k_id)
//   v     = PID_i(δs_ref,i, δs_meas,i, F_ff,i)                        pid_linear, state [I, D[k−1], y[k−1]]
//   u_c   = K_F·(v − δF_m,i) + g_v·δṡ_ref,i + g_F·Ḟ_ff,i,  Ḟ_ff = (F_ff[k] − F_ff[k−1])/T
// P_id = ∂F_id/∂s (central differences of inverse_dynamics), V_id = ∂F_id/∂ṡ (0 at rest: the velocity terms
// are quadratic), M_id = the model's mass matrix; g_v and g_F are the derivatives of the flow feed-forward's two
// parts (controller.hpp) with k_flow, each the mean over the two flow directions, since the land drops d1, d2
// switch with the sign of ṡ_ref. A switched-off feed-forward gives zeros.
#pragma once

#include <Eigen/Core>
#include <array>

#include "loadersim/controller/controller.hpp"

namespace loadersim {

struct ControllerLinearization {
  double dt_s = 0;                                 // sample time T, s
  std::array<PidLinear, 2> pid;                    // per axis
  Vector2 force_gain_per_n = Vector2::Zero();      // K_F (2), 1/N
  Matrix2 id_position = Matrix2::Zero();           // P_id (2x2), N/m
  Matrix2 id_velocity = Matrix2::Zero();           // V_id (2x2), N·s/m
  Matrix2 id_acceleration = Matrix2::Zero();       // M_id (2x2), kg
  Vector2 flow_velocity = Vector2::Zero();         // g_v (2), valve command per m/s
  Vector2 flow_force_rate = Vector2::Zero();       // g_F (2), valve command per N/s
};

/// The linear form at rest at lengths s (2, m) with measured chamber pressures p_meas (4, Pa). Not real-time
/// (a few inverse-dynamics calls); allocates nothing. kNonFiniteInput, or the mechanism's status at s.
Status linearize(const Controller& controller, const Vector2& s, const Eigen::Vector4d& p_meas,
                 ControllerLinearization& out, double step_m = 1e-6) noexcept;

}  // namespace loadersim
