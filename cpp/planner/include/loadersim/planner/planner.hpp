// The motion planner's causal chain, one sample at a time: the loader's roll and pitch rates in, the limited
// reference (s, ṡ, s̈) the servo controller follows out. The same code runs offline (Python's plan(), through the
// binding, fed the resampled ride) and live (loadersim-controller --live, fed the UDP cues). docs/planning.md
// gives the chain and its reasons:
//   1. drift removal: a first-order Butterworth high-pass at drift_hz on ω_x, ω_y;
//   2. the low-pass f_gr: a Butterworth low-pass of filter_order (f_gr_hz = 0: none);
//   3. the inverse velocity problem (3.3), ṡ = A(s)⁻¹·ω in the platform frame, integrated by RK4 with the rates
//      linear between samples (the same steps as integrate_inverse_velocity): the paper's layer, s_paper;
//   4. its roll and pitch (forward problem), a first-order washout at washout_hz back to the middle, scaling
//      about the middle, the workspace clamp (counted);
//   5. the inverse position problem, ṡ and s̈ by backward differences (causal), and the pass-through governor
//      (governor.hpp, govern_sequence's first-sample rule) with the planner's limits: stroke window, velocity,
//      acceleration and the hydraulic envelope a ≤ a_rest − a_drop·v² (planner_limits).
// Model/Data shape: Planner::configure validates and designs (not real-time); plan_step is noexcept and allocates
// nothing (tests/cpp/test_allocation.cpp).
#pragma once

#include <array>
#include <cstdint>

#include "loadersim/controller/governor.hpp"
#include "loadersim/controller/servo_model.hpp"
#include "loadersim/controller/supervisor.hpp"
#include "loadersim/kinematics/mechanism.hpp"
#include "loadersim/planner/filter.hpp"
#include "loadersim/planner/params.hpp"

namespace loadersim {

/// The planner's limits per actuator (docs/planning.md): the stroke window (the workspace lengths inside the
/// supervisor's soft limits), velocity_fraction and accel_fraction of the supervisor's limits, and the envelope
/// of what force_fraction of the actuator's force can accelerate anywhere in the workspace box:
/// a(v) = a_rest − a_drop·v², with a_rest = (force_fraction·F_0 − max|F_static|) / max row sum of |M| and
/// a_drop = force_fraction·C / the same, F_0 the smaller stall force, C the capability's loss at 1 m/s (it falls
/// as C·v²). `supervisor` must be the configured supervisor's parameters (soft limits resolved). Worst case
/// over a `grid` × `grid` of poses. Not real-time. Errors name plan.force_fraction when no force is left.
ConfigError planner_limits(const ServoModel& model, const SupervisorParams& supervisor, const PlanParams& plan,
                           std::array<GovernorLimits, 2>& out, int grid = 5);

/// The constant model of the chain.
class Planner {
 public:
  /// `mechanism` is the controller's (the model's), `rate_hz` the sample rate (the controller's). Designs the
  /// filters and checks the plan's ranges (config::validate's table lives above this library: the checks here
  /// are the ones the chain needs). Not real-time.
  ConfigError configure(const Mechanism& mechanism, const PlanParams& params, double rate_hz,
                        const std::array<GovernorLimits, 2>& limits);

  const Mechanism& mechanism() const noexcept { return mechanism_; }
  const PlanParams& params() const noexcept { return params_; }
  const std::array<GovernorLimits, 2>& limits() const noexcept { return limits_; }
  double dt_s() const noexcept { return dt_s_; }
  const Butterworth& drift_filter() const noexcept { return drift_; }
  const Butterworth& lowpass_filter() const noexcept { return lowpass_; }
  const Butterworth& washout_filter() const noexcept { return washout_; }

 private:
  Mechanism mechanism_;
  PlanParams params_;
  std::array<GovernorLimits, 2> limits_{};
  double dt_s_ = 5e-4;
  Butterworth drift_, lowpass_, washout_;
};

/// Events of a run, counted per sample (what Python's Reference.events reports).
struct PlannerCounters {
  std::int64_t samples = 0;
  std::int64_t workspace_roll_samples = 0, workspace_pitch_samples = 0;  // clamped to the workspace box
  std::array<double, 2> workspace_clamp_max_rad{};                       // how far beyond the box, roll and pitch
  std::array<std::int64_t, 2> position{}, velocity{}, acceleration{}, jump{};  // governor bits per actuator
  std::array<std::int64_t, 2> limited{};                                 // samples the governor set, per actuator
  std::array<double, 2> max_deviation_m{};                               // max |s − s_requested|
};

/// The chain's state, scratch and the last sample's outputs. Zero state = at rest in the middle.
struct PlannerData {
  MechanismData mech;
  std::array<FilterState, 2> drift, lowpass, washout;  // per rate / angle channel
  Vector2 omega_prev = Vector2::Zero();                // filtered rates of the last sample, rad/s
  Vector2 k1_prev = Vector2::Zero();                   // (3.3) at the last sample: its ṡ_paper
  Vector2 s_d_prev = Vector2::Zero(), v_d_prev = Vector2::Zero();
  std::array<TrackState, 2> track{};
  std::int64_t k = 0;                                  // samples run

  // ---- outputs of the last plan_step ----
  Vector2 omega_filtered = Vector2::Zero();  // ω_x, ω_y after drift removal and low-pass, rad/s
  Vector2 s_paper = Vector2::Zero();         // the paper layer's lengths, m
  Vector2 s_paper_dot = Vector2::Zero();     // (3.3) there, m/s
  double roll_paper_rad = 0, pitch_paper_rad = 0;
  double roll_rad = 0, pitch_rad = 0;        // after washout, scaling and the clamp: what is asked for
  Vector2 s_requested = Vector2::Zero();     // its inverse problem, m
  Vector2 s = Vector2::Zero(), s_dot = Vector2::Zero(), s_ddot = Vector2::Zero();  // the governed reference
  std::array<std::int32_t, 2> acted{};       // GovernorActed masks
  PlannerCounters counters;
};

/// Back to rest in the middle: filters, integration and governor. Real-time safe.
void reset(const Planner& planner, PlannerData& data) noexcept;

/// One sample: the loader's body rates ω_x, ω_y (rad/s, the frame of the ride logs) → data.s, s_dot, s_ddot.
/// Returns kOk, or the status of a kinematic problem that failed (the paper layer left the reachable set, or a
/// requested pose cannot be reached); data is then left at the last good sample.
Status plan_step(const Planner& planner, PlannerData& data, const Vector2& omega_xy) noexcept;

/// One sample of a pose cue (roll, pitch, rad): it bypasses the rate chain (filters, integration, washout and
/// scaling) and goes to the workspace clamp, the inverse problem and the governor, as Moog's DOF mode does.
Status plan_pose_step(const Planner& planner, PlannerData& data, double roll_rad, double pitch_rad) noexcept;

/// plan_step over n samples of omega_xy (n, 2) from rest; every output array (n, 2) row-major, or null to skip
/// (acted: int32). Returns kOk or the first failing status, with its sample in *failed_at. Real-time safe.
struct PlanOutputs {
  double* s = nullptr;
  double* s_dot = nullptr;
  double* s_ddot = nullptr;
  double* s_requested = nullptr;
  double* s_paper = nullptr;
  double* s_paper_dot = nullptr;
  double* omega_filtered = nullptr;
  double* roll_paper_rad = nullptr;   // (n)
  double* pitch_paper_rad = nullptr;  // (n)
  std::int32_t* acted = nullptr;
};
Status plan_sequence(const Planner& planner, PlannerData& data, int n, const double* omega_xy, const PlanOutputs& out,
                     int* failed_at) noexcept;

}  // namespace loadersim
