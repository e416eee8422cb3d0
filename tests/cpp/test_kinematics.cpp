// Kinematics: reference values, round trips, Jacobians and derivative terms against finite differences,
// the structure the paper states, and the error paths.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "loadersim/kinematics/mechanism.hpp"
#include "test_helpers.hpp"

namespace loadersim::test {
namespace {

const Mechanism& model() {
  static const Mechanism m;
  return m;
}

// Reference values computed from the default geometry, given to 5 decimals in the core issue (issue 2) and
// reproduced independently by a numpy script before this library existed.
TEST(Inverse, MatchesReferenceLengthsOfTheDefaultGeometry) {
  struct Case {
    double roll_deg, pitch_deg, s1, s4;
  };
  const Case cases[] = {{6.3, 5.3, 0.55755, 0.53492}, {-6.3, -5.3, 0.47773, 0.46378},
                        {6.3, -5.3, 0.47773, 0.53492}, {3.0, 0.0, 0.50406, 0.51692},
                        {0.0, 3.0, 0.52355, 0.50000},  {0.0, 0.0, 0.50000, 0.50000}};
  for (const Case& c : cases) {
    const Vector2 s = ik(model(), c.roll_deg * kDeg, c.pitch_deg * kDeg);
    EXPECT_NEAR(s.x(), c.s1, 5e-6) << c.roll_deg << ", " << c.pitch_deg;
    EXPECT_NEAR(s.y(), c.s4, 5e-6) << c.roll_deg << ", " << c.pitch_deg;
  }
}

TEST(Forward, SignConventions) {
  // +roll raises the left side (B2, at +y); +pitch lowers the front (x_p tips down).
  const MechanismData d = fk(model(), ik(model(), 3 * kDeg, 2 * kDeg));
  EXPECT_NEAR(d.roll_rad, 3 * kDeg, 1e-14);
  EXPECT_NEAR(d.pitch_rad, 2 * kDeg, 1e-14);
  EXPECT_GT(d.B2.z(), d.B3.z());
  EXPECT_LT(d.R(2, 0), 0.0);
  // R = Rx(roll)·Ry(pitch) exactly
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(d.roll_rad, Eigen::Vector3d::UnitX()) *
                             Eigen::AngleAxisd(d.pitch_rad, Eigen::Vector3d::UnitY()))
                                .toRotationMatrix();
  EXPECT_LT((d.R - R).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_LT((d.R.transpose() * d.R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-14);
}

TEST(Forward, JointDistancesAreThoseOfTheRigidLinks) {
  const Mechanism& m = model();
  const MechanismParams& p = m.params();
  for (double s1 : {0.425, 0.5, 0.615})
    for (double s4 : {0.435, 0.5, 0.565}) {
      const MechanismData d = fk(m, Vector2(s1, s4));
      EXPECT_NEAR((d.B1 - p.A1).norm(), s1, 1e-14);
      EXPECT_NEAR((d.C4 - p.A4).norm(), s4, 1e-14);
      EXPECT_NEAR((d.B2 - p.A2).norm(), (p.B2 - p.A2).norm(), 1e-14);
      EXPECT_NEAR((d.B3 - p.A3).norm(), (p.B3 - p.A3).norm(), 1e-14);
      EXPECT_NEAR((d.C4 - p.A2).norm(), (p.C4 - p.A2).norm(), 1e-14);
      EXPECT_NEAR((d.B2 - d.C4).norm(), (p.B2 - p.C4).norm(), 1e-14);  // C4 rigid with rocker 2
      EXPECT_NEAR((d.B2 - d.B3).norm(), (p.B2 - p.B3).norm(), 1e-14);
      // B1 is a platform point: its platform coordinates do not change.
      EXPECT_LT((d.R.transpose() * (d.B1 - d.origin) - p.B1).norm(), 1e-14);
    }
}

TEST(RoundTrip, ForwardOfInverseAndInverseOfForwardOverWorkspaceAndStrokes) {
  const Mechanism& m = model();
  const MechanismParams& p = m.params();
  int n_stroke = 0;
  // IK∘FK over the stroke box, up to the end stops (beyond the workspace).
  const int n = 41;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const Vector2 s(p.end_stop_min_m.x() + (p.end_stop_max_m.x() - p.end_stop_min_m.x()) * i / (n - 1),
                      p.end_stop_min_m.y() + (p.end_stop_max_m.y() - p.end_stop_min_m.y()) * j / (n - 1));
      MechanismData d;
      ASSERT_EQ(jacobians(m, d, s), Status::kOk) << s.transpose();
      const double cond = d.J_omega.topRows<2>().norm() * d.J_omega.topRows<2>().inverse().norm();
      ASSERT_EQ(forward(m, d, s), Status::kOk);  // the angles come from the position-level call
      MechanismData back;
      ASSERT_EQ(inverse(m, back, d.roll_rad, d.pitch_rad), Status::kOk);
      EXPECT_LT((back.s - s).cwiseAbs().maxCoeff(), 1e-12) << s.transpose() << " (condition " << cond << ")";
      ++n_stroke;
    }
  EXPECT_EQ(n_stroke, n * n);
  // FK∘IK over the workspace box and 1.5x beyond it.
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double roll = 1.5 * p.workspace_roll_max_rad * (-1.0 + 2.0 * i / (n - 1));
      const double pitch = 1.5 * p.workspace_pitch_max_rad * (-1.0 + 2.0 * j / (n - 1));
      const MechanismData d = fk(m, ik(m, roll, pitch));
      EXPECT_NEAR(d.roll_rad, roll, 1e-12);
      EXPECT_NEAR(d.pitch_rad, pitch, 1e-12);
    }
}

// Last assemblable point on the segment from `inside` towards `outside`, by bisection on forward()'s status.
Vector2 border_between(const Mechanism& m, Vector2 inside, Vector2 outside) {
  MechanismData d;
  for (int k = 0; k < 200; ++k) {
    const Vector2 mid = 0.5 * (inside + outside);
    (forward(m, d, mid) == Status::kOk ? inside : outside) = mid;
  }
  return inside;
}

TEST(RoundTrip, NearTheSingularBordersTheErrorScalesWithTheCondition) {
  // Walk towards two singular borders of the assemblable set (actuator 1's closure at s4 = 0.5; the triangle
  // A2-A4-C4 at s1 = 1.0, where it closes before actuator 1's) and round-trip with a tolerance of 1e-12 times the Jacobian's condition number.
  const Mechanism& m = model();
  const Vector2 borders[] = {border_between(m, Vector2(0.5, 0.5), Vector2(0.0, 0.5)),
                             border_between(m, Vector2(1.0, 0.5), Vector2(1.0, 0.8))};
  const Vector2 inward[] = {Vector2(1, 0), Vector2(0, -1)};
  // Make sure each walk meets the border it is meant to: just beyond it, the named closure fails.
  const Status beyond[] = {Status::kActuator1NotAssemblable, Status::kActuator4NotAssemblable};
  for (int b = 0; b < 2; ++b) {
    MechanismData d;
    EXPECT_EQ(forward(m, d, borders[b] - 1e-9 * inward[b]), beyond[b]) << b;
  }
  double worst_cond = 0;
  for (int b = 0; b < 2; ++b) {
    for (double gap : {1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8}) {
      const Vector2 s = borders[b] + gap * inward[b];
      MechanismData d;
      ASSERT_EQ(jacobians(m, d, s), Status::kOk) << s.transpose();
      const Matrix2 A = d.J_omega.topRows<2>();
      const double cond = A.norm() * A.inverse().norm();
      worst_cond = std::max(worst_cond, cond);
      ASSERT_EQ(forward(m, d, s), Status::kOk);
      MechanismData back;
      ASSERT_EQ(inverse(m, back, d.roll_rad, d.pitch_rad), Status::kOk) << s.transpose();
      EXPECT_LT((back.s - s).cwiseAbs().maxCoeff(), 1e-12 * std::max(1.0, cond)) << "gap " << gap;
    }
  }
  EXPECT_GT(worst_cond, 100.0);  // the walk really went near a singular border
}

TEST(Jacobians, RateCallsFillThePoseButMarkTheAnglesNotComputed) {
  MechanismData d, f;
  const Vector2 s(0.53, 0.47);
  ASSERT_EQ(forward(model(), f, s), Status::kOk);
  ASSERT_EQ(inverse_dynamics(model(), d, s, Vector2(0.1, 0.2), Vector2::Zero()), Status::kOk);
  EXPECT_TRUE(std::isnan(d.roll_rad) && std::isnan(d.pitch_rad));
  EXPECT_LT((d.R - f.R).norm(), 1e-15);
  EXPECT_LT((d.origin - f.origin).norm(), 1e-15);
  EXPECT_NEAR(std::atan2(d.R(2, 1), d.R(1, 1)), f.roll_rad, 1e-15);
}

TEST(Jacobians, MiddlePositionFigures) {
  MechanismData d;
  ASSERT_EQ(jacobians(model(), d, model().neutral_lengths()), Status::kOk);
  // ω = J·ṡ ⇒ d(pitch)/ds1 = 1/0.45, d(roll)/ds4 = 1/0.3267; cross terms zero.
  const Matrix2 A = d.J_omega.topRows<2>();
  EXPECT_NEAR(1.0 / A(1, 0), 0.45, 1e-12);
  EXPECT_NEAR(1.0 / A(0, 1), 0.3267, 5e-5);
  EXPECT_NEAR(A(0, 0), 0.0, 1e-12);
  EXPECT_NEAR(A(1, 1), 0.0, 1e-12);
  // Instant centre of the four-bar: the platform's velocity under ṡ4 alone is ω_x × (O_p − IC).
  const double h_ic = d.J_origin(1, 1) / d.J_omega(0, 1);
  EXPECT_NEAR(h_ic, 0.82, 0.005);
  // Same figure from the geometry: the rockers' lines meet on the axis of symmetry y = 0.
  const Mechanism::Planar& g = model().planar();
  const Eigen::Vector2d dir = g.a2 - g.b2_0;  // planar (y, z), from B2 up to A2
  const double t = -g.b2_0.x() / dir.x();
  const double z_meet = g.b2_0.y() + t * dir.y();
  EXPECT_NEAR(h_ic, z_meet, 1e-12);
}

class JacobianFd : public ::testing::TestWithParam<Vector2> {};

TEST_P(JacobianFd, EveryJacobianMatchesCentralDifferences) {
  const Mechanism& m = model();
  const Vector2 s = GetParam();
  MechanismData d;
  ASSERT_EQ(jacobians(m, d, s), Status::kOk);
  const double h = 1e-6;
  const Eigen::Vector3d rk = m.params().platform_com_m;
  const Eigen::Vector3d r_any(0.3, -0.2, 0.9);  // some other platform point
  const Matrix32 J_any = point_jacobian(d, r_any);
  for (int i = 0; i < 2; ++i) {
    Vector2 e = Vector2::Zero();
    e(i) = h;
    const MechanismData a = fk(m, s - e), b = fk(m, s + e);
    const Eigen::Vector3d w = axial((b.R - a.R) / (2 * h) * d.R.transpose());
    EXPECT_LT((d.J_omega.col(i) - w).norm(), 1e-8) << "J_omega col " << i;
    EXPECT_LT((d.J_origin.col(i) - (b.origin - a.origin) / (2 * h)).norm(), 1e-8) << "J_origin col " << i;
    EXPECT_LT((d.J_com.col(i) - (com_of(m, b) - com_of(m, a)) / (2 * h)).norm(), 1e-8) << "J_com col " << i;
    const Eigen::Vector3d pa = a.origin + a.R * r_any, pb = b.origin + b.R * r_any;
    EXPECT_LT((J_any.col(i) - (pb - pa) / (2 * h)).norm(), 1e-8) << "point_jacobian col " << i;
    EXPECT_NEAR(d.J_rocker2(i), (rotation_angle(b.rocker2_cs) - rotation_angle(a.rocker2_cs)) / (2 * h), 1e-8);
    EXPECT_NEAR(d.J_rocker3(i), (rotation_angle(b.rocker3_cs) - rotation_angle(a.rocker3_cs)) / (2 * h), 1e-8);
  }
  // point_jacobian at O_k is J_com (3.5)
  EXPECT_LT((point_jacobian(d, rk) - d.J_com).norm(), 1e-14);
}

TEST_P(JacobianFd, DerivativeTermsMatchFiniteDifferencesAlongAPath) {
  const Mechanism& m = model();
  const Vector2 s = GetParam();
  const Vector2 sd(0.31, -0.22), sdd(-2.5, 4.0);  // m/s, m/s²
  MechanismData d;
  ASSERT_EQ(motion(m, d, s, sd, sdd), Status::kOk);
  const FdMotion fd = fd_motion(m, s, sd, sdd, 2.5e-4);  // 4th-order differences: error ~h⁴, rounding ~ε/h²
  EXPECT_LT((d.omega - fd.omega).norm(), 1e-8 * (1 + fd.omega.norm()));
  EXPECT_LT((d.v_com - fd.v_com).norm(), 1e-8 * (1 + fd.v_com.norm()));
  EXPECT_LT((d.v_origin - fd.v_origin).norm(), 1e-8 * (1 + fd.v_origin.norm()));
  // 4th-order differences of a 4th-order difference (ε) and second differences (a): error ~1e-9 here.
  EXPECT_LT((d.epsilon - fd.epsilon).norm(), 1e-7 * (1 + fd.epsilon.norm()));
  EXPECT_LT((d.a_com - fd.a_com).norm(), 1e-7 * (1 + fd.a_com.norm()));
  EXPECT_LT((d.a_origin - fd.a_origin).norm(), 1e-7 * (1 + fd.a_origin.norm()));
  // Velocities are the Jacobians applied to ṡ.
  EXPECT_LT((d.omega - d.J_omega * sd).norm(), 1e-13);
  EXPECT_LT((d.v_com - d.J_com * sd).norm(), 1e-13);
}

INSTANTIATE_TEST_SUITE_P(Stroke, JacobianFd,
                         ::testing::Values(Vector2(0.5, 0.5), Vector2(0.55755, 0.53492), Vector2(0.47773, 0.46378),
                                           Vector2(0.425, 0.565), Vector2(0.615, 0.435), Vector2(0.52, 0.47)));

TEST(Structure, ActuatorOneAloneTurnsThePlatformAboutYp) {
  // h1 ∥ y_p (3.2): with ṡ4 = 0 the four-bar is still, so the platform turns about B2B3.
  const Mechanism& m = model();
  for (const Vector2& s : {Vector2(0.5, 0.5), Vector2(0.6, 0.45), Vector2(0.43, 0.56)}) {
    const double h = 1e-6;
    const MechanismData a = fk(m, s - Vector2(h, 0)), b = fk(m, s + Vector2(h, 0)), c = fk(m, s);
    const Eigen::Vector3d w = axial((b.R - a.R) / (2 * h) * c.R.transpose());
    const Eigen::Vector3d yp = c.R.col(1);
    EXPECT_LT(w.cross(yp).norm(), 1e-8 * w.norm());
    EXPECT_LT((b.origin - a.origin).norm(), 1e-12);
    // The paper's magnitude: |h1| = 1/r_1y with r_1y = b1·(z_p · s1°), b1 = |O_p B1| (B1 on the x_p axis).
    const Eigen::Vector3d s1_unit = (c.B1 - m.params().A1).normalized();
    const double r1y = m.params().B1.norm() * c.R.col(2).dot(s1_unit);
    EXPECT_NEAR(w.dot(yp), 1.0 / r1y, 1e-7);
  }
}

TEST(Structure, RockerRateIsAlongXrAndMatchesThePaperLever) {
  // ω2 = ṡ4 / r2 · x_r with r2 = c2·[(x_r × c2°)·s4°] (3.4), c2° = A2→C4, s4° = A4→C4.
  const Mechanism& m = model();
  const MechanismParams& p = m.params();
  for (const Vector2& s : {Vector2(0.5, 0.5), Vector2(0.6, 0.45), Vector2(0.43, 0.56)}) {
    MechanismData d;
    ASSERT_EQ(jacobians(m, d, s), Status::kOk);
    const double h = 1e-6;
    const MechanismData a = fk(m, s - Vector2(0, h)), b = fk(m, s + Vector2(0, h));
    const Eigen::Vector3d r = d.B2 - p.A2, rdot = (b.B2 - a.B2) / (2 * h);
    // The rocker's angular velocity per unit ṡ4 (along x_r by the planarity configure() enforces).
    const Eigen::Vector3d w2 = r.cross(rdot) / r.squaredNorm();
    EXPECT_NEAR(w2.x(), d.J_rocker2(1), 1e-8);
    EXPECT_NEAR(d.J_rocker2(0), 0.0, 1e-14);  // actuator 1 does not move the rockers
    const Eigen::Vector3d c2v = d.C4 - p.A2, s4v = (d.C4 - p.A4).normalized();
    const double r2 = c2v.norm() * Eigen::Vector3d::UnitX().cross(c2v.normalized()).dot(s4v);
    EXPECT_NEAR(d.J_rocker2(1), 1.0 / r2, 1e-12);
  }
}

TEST(InverseVelocity, InvertsTheAngularJacobianInBothFrames) {
  const Mechanism& m = model();
  const Vector2 s = ik(m, 4 * kDeg, -3 * kDeg);
  const Vector2 sd(0.2, -0.35);
  MechanismData d;
  ASSERT_EQ(jacobians(m, d, s), Status::kOk);
  for (Frame f : {Frame::kBase, Frame::kPlatform}) {
    const Eigen::Vector3d w = angular_jacobian(d, f) * sd;
    MechanismData d2;
    ASSERT_EQ(inverse_velocity(m, d2, s, w.head<2>(), f), Status::kOk);
    EXPECT_LT((d2.s_dot - sd).norm(), 1e-12);
  }
  // The platform-frame rates are the base-frame ones rotated into the cab.
  EXPECT_LT((angular_jacobian(d, Frame::kPlatform) - d.R.transpose() * d.J_omega).norm(), 1e-15);
}

TEST(Errors, EveryStatusIsReportedAndNoNaNEscapes) {
  const Mechanism& m = model();
  MechanismData d;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(forward(m, d, Vector2(nan, 0.5)), Status::kNonFiniteInput);
  EXPECT_EQ(forward(m, d, Vector2(0.5, INFINITY)), Status::kNonFiniteInput);
  EXPECT_EQ(inverse(m, d, nan, 0.0), Status::kNonFiniteInput);
  EXPECT_EQ(motion(m, d, Vector2(0.5, 0.5), Vector2(nan, 0), Vector2::Zero()), Status::kNonFiniteInput);
  EXPECT_EQ(forward_dynamics(m, d, Vector2(0.5, 0.5), Vector2::Zero(), Vector2(nan, 0)), Status::kNonFiniteInput);
  EXPECT_EQ(inverse_velocity(m, d, Vector2(0.5, 0.5), Vector2(nan, 0)), Status::kNonFiniteInput);
  // Triangle A2-A4-C4 open: s4 longer than |A2A4| + c2, or shorter than |A2A4| − c2.
  const double L = (m.planar().a4 - m.planar().a2).norm();
  EXPECT_EQ(forward(m, d, Vector2(0.5, L + m.planar().c2 + 0.01)), Status::kActuator4NotAssemblable);
  EXPECT_EQ(forward(m, d, Vector2(0.5, L - m.planar().c2 - 0.01)), Status::kActuator4NotAssemblable);
  // Actuator 1 far too long or short.
  EXPECT_EQ(forward(m, d, Vector2(3.0, 0.5)), Status::kActuator1NotAssemblable);
  EXPECT_EQ(forward(m, d, Vector2(0.01, 0.5)), Status::kActuator1NotAssemblable);
  // A roll the four-bar cannot take; a roll it can take only with C4 across A2A4 (actuator 4's other branch).
  EXPECT_EQ(inverse(m, d, 120 * kDeg, 0.0), Status::kPoseNotReachable);
  EXPECT_EQ(inverse(m, d, 80 * kDeg, 0.0), Status::kPoseBeyondActuator4DeadPoint);
  // In a narrow band of short s4 the triangle closes but the four-bar does not (found by scanning s4 at s1 = 1).
  EXPECT_EQ(forward(m, d, Vector2(1.0, 0.254)), Status::kFourBarNotAssemblable);
  // Non-positive lengths are not lengths.
  EXPECT_EQ(forward(m, d, Vector2(0.5, -0.5)), Status::kActuator4NotAssemblable);
  EXPECT_EQ(forward(m, d, Vector2(-0.5, 0.5)), Status::kActuator1NotAssemblable);
  EXPECT_EQ(jacobians(m, d, Vector2(0.5, 0.0)), Status::kActuator4NotAssemblable);
  // Finite inputs that overflow are reported, not returned as NaN.
  EXPECT_EQ(inverse_dynamics(m, d, Vector2(0.5, 0.5), Vector2(1e160, 1e160), Vector2::Zero()),
            Status::kNonFiniteResult);
  EXPECT_EQ(forward_dynamics(m, d, Vector2(0.5, 0.5), Vector2(1e160, 1e160), Vector2::Zero()),
            Status::kNonFiniteResult);
  // Between the triangle's and the four-bar's borders, if the geometry has such a band, the four-bar fails;
  // scan s4 and check that every failure is one of the named statuses and every success is finite.
  for (double s4 = 0.2; s4 < 0.7; s4 += 0.001) {
    MechanismData e;
    const Status st = jacobians(m, e, Vector2(0.5, s4));
    if (st == Status::kOk) {
      EXPECT_TRUE(e.J_omega.allFinite() && e.R.allFinite()) << s4;
    } else {
      EXPECT_TRUE(st == Status::kActuator4NotAssemblable || st == Status::kFourBarNotAssemblable ||
                  st == Status::kActuator1NotAssemblable)
          << to_string(st);
    }
  }
  for (int k = 0; k <= static_cast<int>(Status::kLast); ++k)
    EXPECT_GT(std::string(to_string(static_cast<Status>(k))).size(), 1u);
}

// The integrated inverse velocity (3.3) reproduces the prescribed platform rates: the orientations of the lengths
// it returns, differentiated by central differences, give back (ω_x, ω_y) in the platform frame, to O(dt²).
TEST(InverseVelocity, IntegratedLengthsTurnThePlatformAtThePrescribedRates) {
  const Mechanism m;
  MechanismData d;
  const double dt = 1e-3;
  const int n = 2000;
  std::vector<double> w(2 * n), s(2 * n), sd(2 * n);
  for (int k = 0; k < n; ++k) {
    const double t = k * dt;
    w[2 * k] = 0.15 * std::sin(2.0 * 3.141592653589793 * 0.7 * t);      // rad/s about x_p
    w[2 * k + 1] = -0.1 * std::sin(2.0 * 3.141592653589793 * 1.1 * t);  // about y_p
  }
  int failed = -2;
  ASSERT_EQ(integrate_inverse_velocity(m, d, m.neutral_lengths(), n, w.data(), dt, Frame::kPlatform, s.data(),
                                       sd.data(), &failed),
            Status::kOk);
  EXPECT_EQ(failed, -1);
  double worst = 0;
  for (int k = 1; k + 1 < n; ++k) {
    Eigen::Matrix3d R[3];
    for (int j = -1; j <= 1; ++j) {
      ASSERT_EQ(forward(m, d, Vector2(s[2 * (k + j)], s[2 * (k + j) + 1])), Status::kOk);
      R[j + 1] = d.R;
    }
    const Eigen::Matrix3d W = R[1].transpose() * (R[2] - R[0]) / (2 * dt);  // [ω]× in the platform frame
    worst = std::max({worst, std::abs(W(2, 1) - w[2 * k]), std::abs(W(0, 2) - w[2 * k + 1])});
  }
  EXPECT_LT(worst, 1e-5);  // the rates are 0.1–0.15 rad/s; dt² terms of the differences are about 1e-7
  // s_dot[k] is (3.3) at s[k]
  ASSERT_EQ(inverse_velocity(m, d, Vector2(s[2 * 700], s[2 * 700 + 1]), Vector2(w[2 * 700], w[2 * 700 + 1]),
                             Frame::kPlatform),
            Status::kOk);
  EXPECT_EQ(d.s_dot.x(), sd[2 * 700]);
  EXPECT_EQ(d.s_dot.y(), sd[2 * 700 + 1]);
  // from a pose that cannot be assembled it stops at sample 0, naming where it was
  Vector2 where(0, 0);
  EXPECT_NE(integrate_inverse_velocity(m, d, Vector2(5.0, 5.0), n, w.data(), dt, Frame::kPlatform, s.data(),
                                       sd.data(), &failed, &where),
            Status::kOk);
  EXPECT_EQ(failed, 0);
  EXPECT_EQ(where, Vector2(5.0, 5.0));
}

}  // namespace
}  // namespace loadersim::test
