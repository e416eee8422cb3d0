// Cascaded servo controller, one fixed step per sample (rate `rate_hz`), per actuator i:
//
//   F_ff[k]  = k_id·F_id,i(s_ref, ṡ_ref, s̈_ref)                 inverse-dynamics feed-forward (3.7), read from
//                                                               the model's DynamicsMap
//   F_d[k]   = clamp(PID(s_ref,i − s_meas,i; ff = F_ff), −F_pull,max, F_push,max)      outer loop, pid.hpp
//   F_m[k]   = A1·p1,meas − A2·p2,meas                           measured actuator force
//   u_ff[k]  = k_flow·[(A1² + A2²)·ṡ_ref,i / (Kv·(A1·√d1 + A2·√d2))          flow feed-forward: both lands move
//                      + Ḟ_ff,i / (βe·Kv·(A1·√d1/V1 + A2·√d2/V2))]           the piston; the oil is compressed
//              d1 = PS − p1, d2 = p2 − PT (ṡ_ref ≥ 0); d1 = p1 − PT, d2 = PS − p2 (< 0); each ≥ Δp_min;
//              Ḟ_ff = (F_ff[k] − F_ff[k−1])/T; V1, V2 the chamber volumes at the measured stroke
//   u[k]     = clamp(K_F·(F_d − F_m) + u_ff, −1, 1)              inner force loop → valve command
// `feedforward` switches both feed-forwards together; each has its own switch and gain as well. Anti-windup
// acts on both saturations: the force-demand limit is the PID's own limit, and a valve at ±1 is reported to
// the PID one sample later as an external saturation (it may then only shrink its integral).
// The command computed at sample k is applied by the plant from sample k + 1 (one-sample computation delay,
// modelled by the simulator). docs/controller.md writes these equations out for the python-control harness.
// Every constant above (A1, A2, Kv, PS, PT, βe, V1, V2, the mechanism in F_id and the stall forces) is the
// ServoModel's, never the plant's: the controller sees only its model, the sensors and its valve commands.
#pragma once

#include <array>

#include "loadersim/controller/pid.hpp"
#include "loadersim/controller/servo_model.hpp"

namespace loadersim {

struct AxisGains {
  PidGains position;               // outer loop: m → N (its limits are set from the force capability)
  double force_gain_per_n = 0.0;   // K_F: valve command per N of force error
  double flow_ff_gain = 1.0;       // k_flow (1: the nominal valve model)
  double id_ff_gain = 1.0;         // k_id (1: the nominal inverse dynamics)
};

struct ControllerParams {
  double rate_hz = 2000.0;
  std::array<AxisGains, 2> axis;
  bool feedforward = true;         // master switch of both feed-forwards
  bool flow_feedforward = true;
  bool id_feedforward = true;
  double force_limit_fraction = 0.9;  // F_d limited to this fraction of the stall force each way
  double min_valve_drop_pa = 5e5;     // Δp floor of the √ correction

  /// The gains `loadersim tune` found for the default plant (docs/controller.md gives the search and the
  /// figures; configs/default.toml carries the same numbers).
  static ControllerParams defaults();
};

struct ControllerInputs {
  Vector2 s_ref = Vector2::Zero();      // reference lengths (2), m
  Vector2 s_ref_dot = Vector2::Zero();  // (2), m/s
  Vector2 s_ref_ddot = Vector2::Zero(); // (2), m/s²
  Vector2 s_meas = Vector2::Zero();     // measured lengths (2), m
  Eigen::Vector4d p_meas = Eigen::Vector4d::Zero();  // measured chamber pressures (4), Pa
};

struct ControllerOutputs {
  Vector2 valve = Vector2::Zero();         // valve commands (2), −1..1
  Vector2 force_demand = Vector2::Zero();  // F_d (2), N
  Vector2 force_measured = Vector2::Zero();  // F_m (2), N
  Vector2 force_ff = Vector2::Zero();      // F_ff (2), N
  Vector2 valve_ff = Vector2::Zero();      // u_ff (2)
  std::array<int, 2> valve_saturation{{0, 0}};  // +1 / −1 when the valve command was clipped
  std::array<int, 2> force_saturation{{0, 0}};  // when the force demand was clipped
};

struct ControllerState {
  std::array<PidState, 2> pid;
  std::array<int, 2> valve_saturation{{0, 0}};  // of the previous sample, fed to the PID
  Vector2 last_error = Vector2::Zero();          // s_ref − s_meas of the previous sample (for bumpless retunes)
  Vector2 f_ff_prev = Vector2::Zero();           // k_id·F_id of the previous sample (2), N: its rate sizes the
  bool f_ff_valid = false;                       // compressibility part of the flow feed-forward
};

class Controller {
 public:
  Controller();
  /// Validates the gains and adopts them with the model they act on; not real-time safe. Errors name the field
  /// ("controller.…").
  ConfigError configure(const ServoModel& model, const ControllerParams& params);
  const ControllerParams& params() const noexcept { return params_; }
  const ServoModel& model() const noexcept { return model_; }
  double dt_s() const noexcept { return 1.0 / params_.rate_hz; }
  /// Changes the gains while running, without a bump in the force demand: the PIDs' integrals absorb the
  /// change (pid_retune). Not real-time safe (validates); on error nothing changes.
  ConfigError retune(const ControllerParams& params, ControllerState& state);
  /// The outer-loop gains with the force limits the model's stall forces allow.
  const std::array<PidGains, 2>& position_gains() const noexcept { return pid_gains_; }

 private:
  ServoModel model_;
  ControllerParams params_;
  std::array<PidGains, 2> pid_gains_;
};

/// One controller sample. Real-time safe: noexcept, no allocation. kNonFiniteInput (outputs held at the
/// previous command) when an input is not finite; the inverse-dynamics status otherwise.
Status step(const Controller& controller, ControllerState& state, MechanismData& scratch,
            const ControllerInputs& in, ControllerOutputs& out) noexcept;

}  // namespace loadersim
