// Kinematics and dynamics of the 2-DOF cab platform (rockers A2-B2, A3-B3, actuators 1 and 4).
//
// Frames. Base frame r: x forward, y left, z up, origin at the platform origin O_p in the middle position.
// Platform frame p: origin O_p = midpoint of B2B3, y_p along B3→B2; it coincides with r in the middle
// position. Orientation R = Rx(roll)·Ry(pitch) (exact for this mechanism): +roll raises the left side,
// +pitch lowers the front. Actuator lengths s = (s1, s4) are pin-to-pin, in m; a positive force extends.
//
// Architecture (Pinocchio's Model/Data): a constant `Mechanism`, validated once by the non-real-time
// `configure()`, and a `MechanismData` that holds every result. Every hot call has the shape
// `call(model, data, inputs...) -> Status`, is noexcept, works on fixed-size Eigen types and allocates
// nothing (tests/cpp/test_allocation.cpp proves it). A call that fails leaves `data` partly written and says
// why in its Status; it never produces NaN silently.
//
// The paper's equations (docs/kinematics.md maps each): (3.1) `forward` → data.R; (3.2) data.J_omega;
// (3.3) `inverse_velocity`; (3.4)–(3.5) data.J_com and `point_jacobian`; (3.6)–(3.7) `inverse_dynamics`.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <string>

#include "loadersim/kinematics/params.hpp"
#include "loadersim/kinematics/status.hpp"

namespace loadersim {

using Vector2 = Eigen::Vector2d;
using Vector3 = Eigen::Vector3d;
using Matrix2 = Eigen::Matrix2d;
using Matrix3 = Eigen::Matrix3d;
using Matrix32 = Eigen::Matrix<double, 3, 2>;
using RowVector2 = Eigen::RowVector2d;

enum class Frame : std::uint8_t {
  kBase = 0,      // vectors in the base frame r
  kPlatform = 1,  // vectors in the platform frame p (what a cab-mounted IMU measures)
};

/// The constant model: validated parameters and the constants derived from them.
/// Default-constructed, it holds the default geometry (MechanismParams::defaults()), validated once per process:
/// the first default construction runs configure() on it, every later one copies that model (cheap: no
/// validation, no lock, no allocation).
class Mechanism {
 public:
  Mechanism();

  /// Validates `params` and, if they are acceptable, replaces this model with them.
  /// NOT real-time safe (builds messages, samples the workspace). On error the model is left unchanged and
  /// the returned error names the TOML field (e.g. "mechanism.points.C4") and what is wrong with it.
  /// Parameters validated before (byte for byte) are adopted from a cache of validated models, without sampling
  /// again: the same model, sooner.
  ConfigError configure(const MechanismParams& params);

  const MechanismParams& params() const noexcept { return params_; }
  /// Actuator lengths in the middle position (2), m.
  const Vector2& neutral_lengths() const noexcept { return neutral_s_; }
  /// Range of each actuator length over the roll/pitch workspace box: column 0 min, column 1 max (2x2), m.
  const Matrix2& workspace_lengths() const noexcept { return workspace_s_; }

  // ---- Derived constants, used by the algorithms (read-only) ------------------------------------------
  // Planar (y, z) coordinates in the four-bar plane x = 0.
  struct Planar {
    Eigen::Vector2d a2, a3, a4;    // fixed joints, m
    Eigen::Vector2d b2_0, b3_0;    // B2, B3 in the middle position, m
    Eigen::Vector2d c4_0;          // C4 in the middle position, m
    double c2 = 0, d2 = 0, d3 = 0, b23 = 0;  // |A2C4|, |A2B2|, |A3B3|, |B2B3|, m
    double inv_c2sq = 0, inv_d2sq = 0, inv_d3sq = 0, inv_b23 = 0;  // their reciprocals (squares), 1/m², 1/m
    double l24sq = 0, inv_l24sq = 0;  // |A2A4|² and its reciprocal (the fixed side of triangle A2-A4-C4)
    double side_c4 = 1;    // branch: side of line A2→A4 on which C4 lies (+1 left, −1 right)
    double side_b3 = 1;    // branch: side of line B2→A3 on which B3 lies
    double side_b2_ik = 1; // branch of the inverse problem: side of line A2→(A3 + b23·e) on which B2 lies
  };
  const Planar& planar() const noexcept { return planar_; }
  const Vector3& a1() const noexcept { return a1_; }          // A1, base frame, m
  const Vector3& b1_p() const noexcept { return b1_p_; }      // B1 in platform frame, m
  double side_pitch() const noexcept { return side_pitch_; }  // branch of the actuator-1 closure

 private:
  struct Unconfigured {};
  explicit Mechanism(Unconfigured) {}
  ConfigError validate_and_adopt(const MechanismParams& params);  // configure() without its cache
  MechanismParams params_;
  Planar planar_;
  Vector3 a1_ = Vector3::Zero();
  Vector3 b1_p_ = Vector3::Zero();
  double side_pitch_ = 1;
  Vector2 neutral_s_ = Vector2::Zero();
  Matrix2 workspace_s_ = Matrix2::Zero();
};

/// Every result of the algorithms, preallocated (MuJoCo's mjData). Fields carry units and shapes.
struct MechanismData {
  // ---- position level: filled by every call ----
  Vector2 s = Vector2::Zero();           // actuator lengths (s1, s4) (2), m
  // The angles are filled by forward() and inverse() only; the rate and dynamics calls set them to NaN
  // ("not computed here": two atan2 would cost a fifth of the servo step). Take them from R if needed.
  double roll_rad = 0;                   // rotation about x_r
  double pitch_rad = 0;                  // rotation about y_p
  Matrix3 R = Matrix3::Identity();       // orientation (3.1): columns x_p, y_p, z_p in the base frame
  Vector3 origin = Vector3::Zero();      // O_p, base frame (3), m
  Vector3 B1 = Vector3::Zero();          // joint centres, base frame (3 each), m
  Vector3 B2 = Vector3::Zero();
  Vector3 B3 = Vector3::Zero();
  Vector3 C4 = Vector3::Zero();
  Vector2 rocker2_cs = Vector2(1, 0);    // rocker rotations from the middle position about +x_r, as
  Vector2 rocker3_cs = Vector2(1, 0);    //   (cos, sin); the angle is rotation_angle(rocker2_cs), rad

  // ---- velocity level: jacobians / motion / dynamics ----
  Matrix32 J_omega = Matrix32::Zero();   // ω_p = J_omega·ṡ (3.2), base frame (3x2), rad/m
  Matrix32 J_origin = Matrix32::Zero();  // v(O_p) = J_origin·ṡ, base frame (3x2), 1
  Matrix32 J_com = Matrix32::Zero();     // v(O_k) = J_com·ṡ (3.5), base frame (3x2), 1
  RowVector2 J_rocker2 = RowVector2::Zero();  // ω_2 = (J_rocker2·ṡ)·x_r (1x2), rad/m
  RowVector2 J_rocker3 = RowVector2::Zero();  // ω_3 = (J_rocker3·ṡ)·x_r (1x2), rad/m

  // ---- motion: motion / inverse_dynamics (exact: analytic rate analysis, no finite differences) ----
  Vector2 s_dot = Vector2::Zero();       // (2), m/s
  Vector2 s_ddot = Vector2::Zero();      // (2), m/s²
  Vector3 omega = Vector3::Zero();       // ω_p, base frame (3), rad/s
  Vector3 epsilon = Vector3::Zero();     // ε_p = dω_p/dt, base frame (3), rad/s²
  Vector3 v_origin = Vector3::Zero();    // velocity and acceleration of O_p, base frame (3), m/s, m/s²
  Vector3 a_origin = Vector3::Zero();
  Vector3 v_com = Vector3::Zero();       // velocity and acceleration of O_k, base frame (3), m/s, m/s²
  Vector3 a_com = Vector3::Zero();

  // ---- dynamics: inverse_dynamics / forward_dynamics ----
  Matrix2 M = Matrix2::Identity();       // actuator-space mass matrix (2x2), kg
  Vector2 F = Vector2::Zero();           // actuator forces (2), N, positive extends
  Vector2 bias = Vector2::Zero();        // forces at s̈ = 0: gravity + velocity terms (2), N
};

/// Angle (rad) of a rotation stored as (cos, sin).
inline double rotation_angle(const Vector2& cos_sin) noexcept { return std::atan2(cos_sin.y(), cos_sin.x()); }

// ---- Algorithms. All real-time safe: noexcept, no allocation, no I/O. ------------------------------------

/// Forward position problem (closed form, the paper's Fig. 2): s → pose. Fills the position-level fields.
/// Fails with kActuator4NotAssemblable / kFourBarNotAssemblable / kActuator1NotAssemblable outside the
/// assemblable set, kNonFiniteInput for NaN/Inf.
Status forward(const Mechanism& model, MechanismData& data, const Vector2& s) noexcept;

/// Inverse position problem (closed form): (roll, pitch) → s, written to data.s with the whole pose.
/// Fails with kPoseNotReachable where the four-bar cannot take that roll.
Status inverse(const Mechanism& model, MechanismData& data, double roll_rad, double pitch_rad) noexcept;

/// Position level plus every Jacobian (J_omega, J_origin, J_com, J_rocker2/3), exact.
Status jacobians(const Mechanism& model, MechanismData& data, const Vector2& s) noexcept;

/// Jacobians plus velocities and accelerations of the platform (ω, ε, v and a of O_p and O_k), exact.
Status motion(const Mechanism& model, MechanismData& data, const Vector2& s, const Vector2& s_dot,
              const Vector2& s_ddot) noexcept;

/// Inverse dynamics (3.6)–(3.7) by virtual power over every body with mass: platform, and optionally
/// rockers, cylinders and pistons. Fills everything `motion` fills, data.F, and data.M (computed from the same
/// Jacobians, so this is the one call the controller needs per step). data.bias is NOT filled here.
Status inverse_dynamics(const Mechanism& model, MechanismData& data, const Vector2& s, const Vector2& s_dot,
                        const Vector2& s_ddot) noexcept;

/// Forward dynamics: s̈ = M⁻¹·(F − bias) written to data.s_ddot; also fills data.M and data.bias.
/// The motion fields (epsilon, a_com, a_origin) hold the bias accelerations, i.e. those at s̈ = 0.
/// kSingular if M is not positive definite.
Status forward_dynamics(const Mechanism& model, MechanismData& data, const Vector2& s, const Vector2& s_dot,
                        const Vector2& F) noexcept;

/// Inverse velocity problem (3.3): (ω_x, ω_y) → ṡ, written to data.s_dot. `frame` says in which frame
/// omega_xy is given (base: the paper's form; platform: what a cab IMU measures). Fills the Jacobians.
/// kSingular where the 2x2 block cannot be inverted.
Status inverse_velocity(const Mechanism& model, MechanismData& data, const Vector2& s, const Vector2& omega_xy,
                        Frame frame = Frame::kBase) noexcept;

/// The lengths under prescribed platform rates: s(t) from s0 by (3.3), ṡ = A(s)⁻¹·(ω_x, ω_y), integrated by the
/// classical RK4 over n samples of dt_s with the rates linear between samples. omega_xy, s_out and s_dot_out are
/// (n, 2) row-major; s_dot_out[k] is (3.3) at s_out[k]. Returns kOk, or the first failing status (a singular
/// pose) with the sample in *failed_at and the length it was at in *failed_s (both optional); rows from there on
/// are left as they were. Real-time safe: no allocation.
Status integrate_inverse_velocity(const Mechanism& model, MechanismData& data, const Vector2& s0, int n,
                                  const double* omega_xy, double dt_s, Frame frame, double* s_out, double* s_dot_out,
                                  int* failed_at = nullptr, Vector2* failed_s = nullptr) noexcept;

/// Velocity Jacobian (3x2) of the platform point r_p (platform frame, m), base frame:
/// v = J·ṡ with J = J_origin − [R·r_p]× J_omega. Needs `jacobians` (or a later call) done on `data`.
Matrix32 point_jacobian(const MechanismData& data, const Vector3& r_p) noexcept;

/// J_omega expressed in `frame` (3x2). Needs `jacobians` done on `data`.
Matrix32 angular_jacobian(const MechanismData& data, Frame frame) noexcept;

}  // namespace loadersim
