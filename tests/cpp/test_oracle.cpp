// Two formulations agree: the hand-derived rate analysis (mechanism.hpp) and the Taylor-arithmetic oracle
// (oracle.hpp), which differentiates the position chain mechanically. Across the stroke box, with and without
// the optional moving parts.
#include <gtest/gtest.h>

#include "loadersim/kinematics/mechanism.hpp"
#include "oracle.hpp"
#include "test_helpers.hpp"

namespace loadersim::test {
namespace {



template <class A, class B>
double rel(const Eigen::MatrixBase<A>& a, const Eigen::MatrixBase<B>& b) {
  return (a - b).norm() / (1.0 + b.norm());
}

TEST(Oracle, AnalyticRatesAndDynamicsEqualTheTaylorArithmetic) {
  for (const MechanismParams& p : {MechanismParams::defaults(), with_moving_parts()}) {
    Mechanism m;
    ASSERT_TRUE(m.configure(p).ok());
    const int n = 9;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        const Vector2 s(p.end_stop_min_m.x() + (p.end_stop_max_m.x() - p.end_stop_min_m.x()) * i / (n - 1),
                        p.end_stop_min_m.y() + (p.end_stop_max_m.y() - p.end_stop_min_m.y()) * j / (n - 1));
        const Vector2 sd(0.5 * std::sin(1.0 + i), 0.4 * std::cos(2.0 + j)), sdd(6.0 * std::cos(0.3 * i * j), -5.0);
        MechanismData a, b;
        ASSERT_EQ(inverse_dynamics(m, a, s, sd, sdd), Status::kOk);
        ASSERT_EQ(oracle::inverse_dynamics(m, b, s, sd, sdd), Status::kOk);
        EXPECT_LT(rel(a.J_omega, b.J_omega), 1e-12);
        EXPECT_LT(rel(a.J_origin, b.J_origin), 1e-12);
        EXPECT_LT(rel(a.J_com, b.J_com), 1e-12);
        EXPECT_LT(rel(a.J_rocker2, b.J_rocker2), 1e-12);
        EXPECT_LT(rel(a.J_rocker3, b.J_rocker3), 1e-12);
        EXPECT_LT(rel(a.omega, b.omega), 1e-12);
        EXPECT_LT(rel(a.epsilon, b.epsilon), 1e-11);
        EXPECT_LT(rel(a.a_com, b.a_com), 1e-11);
        EXPECT_LT(rel(a.a_origin, b.a_origin), 1e-11);
        EXPECT_LT(rel(a.M, b.M), 1e-12);
        EXPECT_LT(rel(a.F, b.F), 1e-11) << s.transpose();
      }
  }
}

TEST(Oracle, SameStatusesOutsideTheAssemblableSet) {
  const Mechanism m;
  for (const Vector2& s : {Vector2(3.0, 0.5), Vector2(0.5, 0.9), Vector2(0.01, 0.5)}) {
    MechanismData a, b;
    EXPECT_EQ(jacobians(m, a, s), oracle::jacobians(m, b, s));
    EXPECT_NE(jacobians(m, a, s), Status::kOk);
  }
}

}  // namespace
}  // namespace loadersim::test
