// Finite-difference oracles, independent of the rate analysis under test: they use only `forward`.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "loadersim/kinematics/mechanism.hpp"

namespace loadersim::test {

constexpr double kDeg = 3.141592653589793 / 180.0;

inline Eigen::Vector3d axial(const Eigen::Matrix3d& W) {  // vector of the skew part of W
  return 0.5 * Eigen::Vector3d(W(2, 1) - W(1, 2), W(0, 2) - W(2, 0), W(1, 0) - W(0, 1));
}

// Default geometry with every optional moving part given a mass (values of the order of real parts; the rocker
// mass centres slightly off their lines so that no term vanishes by symmetry).
inline MechanismParams with_moving_parts() {
  MechanismParams p = MechanismParams::defaults();
  p.rocker2 = {18.0, 0.5 * (p.A2 + p.B2) + Eigen::Vector3d(0.02, 0.01, 0.0),
               Eigen::Vector3d(0.45, 0.40, 0.08).asDiagonal()};
  p.rocker3 = {15.0, 0.5 * (p.A3 + p.B3), Eigen::Vector3d(0.40, 0.36, 0.07).asDiagonal()};
  p.cylinder1 = {9.0, 0.15, 0.05};
  p.piston1 = {4.0, 0.20, 0.03};
  p.cylinder4 = {7.0, 0.14, 0.04};
  p.piston4 = {3.0, 0.18, 0.02};
  return p;
}

inline MechanismData fk(const Mechanism& m, const Vector2& s) {
  MechanismData d;
  const Status st = forward(m, d, s);
  EXPECT_EQ(st, Status::kOk) << to_string(st) << " at s = " << s.transpose();
  return d;
}

inline Vector2 ik(const Mechanism& m, double roll, double pitch) {
  MechanismData d;
  const Status st = inverse(m, d, roll, pitch);
  EXPECT_EQ(st, Status::kOk) << to_string(st);
  return d.s;
}

inline Eigen::Vector3d com_of(const Mechanism& m, const MechanismData& d) {
  return d.origin + d.R * m.params().platform_com_m;
}

// Quantities along the path s(t) = s + ṡ·t + ½·s̈·t², by central differences of forward() in t.
struct FdMotion {
  Eigen::Vector3d omega, epsilon, v_com, a_com, v_origin, a_origin;
};

inline FdMotion fd_motion(const Mechanism& m, const Vector2& s, const Vector2& sd, const Vector2& sdd, double h) {
  auto at = [&](double t) { return fk(m, s + sd * t + 0.5 * sdd * t * t); };
  const MechanismData dm2 = at(-2 * h), dm = at(-h), d0 = at(0), dp = at(h), dp2 = at(2 * h);
  // ω from Ṙ·Rᵀ (4th-order central difference of R), ε from the difference of ω at ±h.
  auto omega_at = [&](double t) {
    const MechanismData a = at(t - h), b = at(t + h), a2 = at(t - 2 * h), b2 = at(t + 2 * h), c = at(t);
    const Eigen::Matrix3d Rd = (8.0 * (b.R - a.R) - (b2.R - a2.R)) / (12.0 * h);
    return axial(Rd * c.R.transpose());
  };
  FdMotion r;
  r.omega = omega_at(0);
  r.epsilon = (8.0 * (omega_at(h) - omega_at(-h)) - (omega_at(2 * h) - omega_at(-2 * h))) / (12.0 * h);
  auto d1 = [&](const Eigen::Vector3d& f_m2, const Eigen::Vector3d& f_m, const Eigen::Vector3d& f_p,
                const Eigen::Vector3d& f_p2) { return (8.0 * (f_p - f_m) - (f_p2 - f_m2)) / (12.0 * h); };
  auto d2 = [&](const Eigen::Vector3d& f_m2, const Eigen::Vector3d& f_m, const Eigen::Vector3d& f0,
                const Eigen::Vector3d& f_p, const Eigen::Vector3d& f_p2) {
    return (-(f_p2 + f_m2) + 16.0 * (f_p + f_m) - 30.0 * f0) / (12.0 * h * h);
  };
  r.v_com = d1(com_of(m, dm2), com_of(m, dm), com_of(m, dp), com_of(m, dp2));
  r.a_com = d2(com_of(m, dm2), com_of(m, dm), com_of(m, d0), com_of(m, dp), com_of(m, dp2));
  r.v_origin = d1(dm2.origin, dm.origin, dp.origin, dp2.origin);
  r.a_origin = d2(dm2.origin, dm.origin, d0.origin, dp.origin, dp2.origin);
  return r;
}

}  // namespace loadersim::test
