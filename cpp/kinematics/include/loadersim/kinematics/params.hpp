// Parameters of the mechanism as a user writes them (the [mechanism] table of a loadersim TOML file).
// Plain data: no validation here — Mechanism::configure() validates and names the field of every error.
// Field names follow the TOML keys, so an error "mechanism.platform.mass_kg" points at `platform.mass_kg`.
#pragma once

#include <Eigen/Core>

namespace loadersim {

/// A rigid body rotating with a rocker about the rocker's axis (parallel to x_r).
struct RockerBodyParams {
  double mass_kg = 0.0;                            // 0: massless (the paper's assumption)
  Eigen::Vector3d com_m = Eigen::Vector3d::Zero(); // mass centre, base frame, middle position, m
  Eigen::Matrix3d inertia_kgm2 = Eigen::Matrix3d::Zero();  // about the mass centre, base axes, middle position
};

/// An axisymmetric body on an actuator's line (cylinder barrel or piston with rod). It swings with the line;
/// its spin about the line is the mechanism's local mobility and carries no inertia here.
struct ActuatorBodyParams {
  double mass_kg = 0.0;              // 0: massless
  double com_offset_m = 0.0;         // cylinder: distance A→com along the line; piston: distance B→com back along it
  double transverse_inertia_kgm2 = 0.0;  // about the mass centre, about any axis normal to the line
};

struct MechanismParams {
  // ---- points, base frame, middle position, m ----
  Eigen::Vector3d A1{-0.45, 0.0, -0.50};  // universal joint of actuator 1 on the frame
  Eigen::Vector3d B1{-0.45, 0.0, 0.0};    // spherical joint of actuator 1 on the platform
  Eigen::Vector3d A2{0.0, 0.18, 0.45};    // revolute joint of rocker 2 (axis ∥ x_r)
  Eigen::Vector3d A3{0.0, -0.18, 0.45};   // revolute joint of rocker 3 (axis ∥ x_r)
  Eigen::Vector3d B2{0.0, 0.40, 0.0};     // spherical joint of rocker 2 on the platform
  Eigen::Vector3d B3{0.0, -0.40, 0.0};    // spherical joint of rocker 3 on the platform
  Eigen::Vector3d C4{0.0, 0.0, 0.0};      // spherical joint of actuator 4 on rocker 2's lever (set by defaults())
  Eigen::Vector3d A4{0.0, 0.0, 0.0};      // universal joint of actuator 4 on the frame (set by defaults())

  // ---- platform = cab + seat + operator ----
  double platform_mass_kg = 300.0;
  Eigen::Vector3d platform_com_m{0.0, 0.0, 0.45};  // O_k in platform frame, m
  Eigen::Matrix3d platform_inertia_kgm2 = Eigen::Vector3d(45.0, 40.0, 35.0).asDiagonal();  // about O_k, p axes

  // ---- optional moving parts (massless by default) ----
  RockerBodyParams rocker2, rocker3;
  ActuatorBodyParams cylinder1, piston1, cylinder4, piston4;

  double gravity_mps2 = 9.81;  // along −z_r

  // ---- the three sets ----
  // Workspace: the roll/pitch box that references must stay in (the measured ranges, paper §4).
  double workspace_roll_max_rad = 6.3 * 0.017453292519943295;
  double workspace_pitch_max_rad = 5.3 * 0.017453292519943295;
  // End stops: pin-to-pin length of each actuator fully retracted / extended (the stroke), m.
  // The box [s1 min,max] x [s4 min,max] must enclose the workspace and lie inside the assemblable set, away
  // from its singular borders (docs/kinematics.md, "The three sets", says why these defaults).
  Eigen::Vector2d end_stop_min_m{0.42, 0.43};  // (s1, s4)
  Eigen::Vector2d end_stop_max_m{0.62, 0.57};  // (s1, s4)

  /// The default geometry of docs/kinematics.md (C4 on rocker 2's line, 0.20 m above A2; A4 0.50 m to the
  /// left of C4, so s1 = s4 = 0.50 m in the middle position).
  static MechanismParams defaults();
};

}  // namespace loadersim
