// Dynamics: reference mass matrices, forward ∘ inverse, virtual power against finite-difference motion, the
// energy balance along a trajectory, the paper's rest statement, mirror symmetry, optional masses.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "loadersim/kinematics/mechanism.hpp"
#include "test_helpers.hpp"

namespace loadersim::test {
namespace {

Mechanism make(const MechanismParams& p) {
  Mechanism m;
  const ConfigError e = m.configure(p);
  EXPECT_TRUE(e.ok()) << e.what();
  return m;
}


TEST(MassMatrix, ReferenceValuesMiddleAndCorner) {
  const Mechanism m;
  MechanismData d;
  ASSERT_EQ(inverse_dynamics(m, d, m.neutral_lengths(), Vector2::Zero(), Vector2::Zero()), Status::kOk);
  EXPECT_NEAR(d.M(0, 0), 497.5, 0.05);
  EXPECT_NEAR(d.M(1, 1), 802.7, 0.05);
  EXPECT_NEAR(d.M(0, 1), 0.0, 1e-9);
  // Middle, by hand: pitch about B2B3 with O_k 0.45 m above it, ds1/dpitch = 0.45 m/rad.
  EXPECT_NEAR(d.M(0, 0), (300.0 * 0.45 * 0.45 + 40.0) / (0.45 * 0.45), 1e-9);
  const Vector2 s = ik(m, 6.3 * kDeg, -5.3 * kDeg);
  ASSERT_EQ(inverse_dynamics(m, d, s, Vector2::Zero(), Vector2::Zero()), Status::kOk);
  EXPECT_NEAR(d.M(0, 0), 552.6, 0.05);
  EXPECT_NEAR(d.M(0, 1), -605.5, 0.05);
  EXPECT_NEAR(d.M(1, 0), -605.5, 0.05);
  EXPECT_NEAR(d.M(1, 1), 1571.1, 0.05);
}

TEST(MassMatrix, IsTheKineticEnergyOfTheFiniteDifferenceMotion) {
  // T = ½ṡᵀMṡ must equal ½m|v|² + ½ωᵀIω with v, ω measured by differencing the forward problem.
  const Mechanism m;
  const Vector2 s = ik(m, 5 * kDeg, 4 * kDeg), sd(0.3, -0.2);
  MechanismData d;
  ASSERT_EQ(inverse_dynamics(m, d, s, sd, Vector2::Zero()), Status::kOk);
  const FdMotion fd = fd_motion(m, s, sd, Vector2::Zero(), 1e-4);
  const Eigen::Matrix3d I = d.R * m.params().platform_inertia_kgm2 * d.R.transpose();
  const double T_fd = 0.5 * 300.0 * fd.v_com.squaredNorm() + 0.5 * fd.omega.dot(I * fd.omega);
  EXPECT_NEAR(0.5 * sd.dot(d.M * sd), T_fd, 1e-8 * T_fd);
}

// Potential energy of every body with mass, from the forward problem's joint positions (defined below).
double potential(const Mechanism& m, const MechanismData& d);

TEST(Statics, MiddlePositionAtRestNeedsNoForce) {
  // Paper §2: in the middle (lowest) position actuators 1 and 4 carry none of the cab's weight.
  const Mechanism m;
  MechanismData d;
  ASSERT_EQ(inverse_dynamics(m, d, m.neutral_lengths(), Vector2::Zero(), Vector2::Zero()), Status::kOk);
  EXPECT_LT(d.F.cwiseAbs().maxCoeff(), 1e-9);
  // Away from the middle, the cab's weight loads actuator 1 (inverted pendulum in pitch).
  ASSERT_EQ(inverse_dynamics(m, d, ik(m, 0, 3 * kDeg), Vector2::Zero(), Vector2::Zero()), Status::kOk);
  EXPECT_LT(d.F.x(), 0.0);  // cab tips forward about B2B3 → actuator 1 pulls to hold it
}

TEST(Statics, ForceAtRestIsTheGradientOfPotentialEnergy) {
  // At rest, F = ∂V/∂s: V from body positions alone, differentiated numerically; with and without the
  // optional moving parts (which, with off-line mass centres, do load the actuators in the middle).
  for (const MechanismParams& p : {MechanismParams::defaults(), with_moving_parts()}) {
    const Mechanism m = make(p);
    for (const Vector2& s : {m.neutral_lengths(), ik(m, 6.3 * kDeg, -5.3 * kDeg), ik(m, -3 * kDeg, 4 * kDeg)}) {
      MechanismData d;
      ASSERT_EQ(inverse_dynamics(m, d, s, Vector2::Zero(), Vector2::Zero()), Status::kOk);
      const double h = 1e-5;
      Vector2 grad;
      for (int i = 0; i < 2; ++i) {
        Vector2 e = Vector2::Zero();
        e(i) = h;
        grad(i) = (8 * (potential(m, fk(m, s + e)) - potential(m, fk(m, s - e))) -
                   (potential(m, fk(m, s + 2 * e)) - potential(m, fk(m, s - 2 * e)))) /
                  (12 * h);
      }
      // Rounding in the difference of V (~1.3 kJ) over h = 1e-5 m is ~1e-7 N; truncation is below that.
      EXPECT_LT((d.F - grad).norm(), 1e-6) << s.transpose() << "\n F = " << d.F.transpose() << ", dV/ds = "
                                           << grad.transpose();
    }
  }
}

class DynamicsAt : public ::testing::TestWithParam<int> {};

Vector2 state_s(const Mechanism& m, int k) {
  const double rp[][2] = {{0, 0}, {6.3, 5.3}, {-6.3, -5.3}, {6.3, -5.3}, {-4, 2}, {9, -8}};
  return ik(m, rp[k][0] * kDeg, rp[k][1] * kDeg);
}

TEST_P(DynamicsAt, ForwardOfInverseIsIdentity) {
  for (const MechanismParams& p : {MechanismParams::defaults(), with_moving_parts()}) {
    const Mechanism m = make(p);
    const Vector2 s = state_s(m, GetParam()), sd(0.4, -0.3), sdd(3.0, -5.0);
    MechanismData d;
    ASSERT_EQ(inverse_dynamics(m, d, s, sd, sdd), Status::kOk);
    const Vector2 F = d.F;
    MechanismData e;
    ASSERT_EQ(forward_dynamics(m, e, s, sd, F), Status::kOk);
    EXPECT_LT((e.s_ddot - sdd).norm(), 1e-10 * sdd.norm());
    // And F = M·s̈ + bias: the acceleration enters linearly.
    EXPECT_LT((e.M * sdd + e.bias - F).norm(), 1e-9 * F.norm());
  }
}

TEST_P(DynamicsAt, VirtualPowerBalancesFiniteDifferenceMotion) {
  // ṡ·F = m·v·(a − g) + ω·(Iε + ω × Iω), with v, a, ω, ε from differences of the forward problem only.
  const Mechanism m;
  const MechanismParams& p = m.params();
  const Vector2 s = state_s(m, GetParam()), sd(0.35, 0.25), sdd(-4.0, 2.5);
  MechanismData d;
  ASSERT_EQ(inverse_dynamics(m, d, s, sd, sdd), Status::kOk);
  const FdMotion fd = fd_motion(m, s, sd, sdd, 1e-3);
  const Eigen::Matrix3d I = d.R * p.platform_inertia_kgm2 * d.R.transpose();
  const Eigen::Vector3d g(0, 0, -p.gravity_mps2);
  const double power_bodies = p.platform_mass_kg * fd.v_com.dot(fd.a_com - g) +
                              fd.omega.dot(I * fd.epsilon + fd.omega.cross(I * fd.omega));
  const double power_actuators = sd.dot(d.F);
  EXPECT_NEAR(power_actuators, power_bodies, 1e-8 * (std::abs(power_bodies) + 1.0));
}

INSTANTIATE_TEST_SUITE_P(Poses, DynamicsAt, ::testing::Range(0, 6));

double potential(const Mechanism& m, const MechanismData& d) {
  const MechanismParams& p = m.params();
  const double g = p.gravity_mps2;
  double V = p.platform_mass_kg * g * com_of(m, d).z();
  auto rocker_z = [](const Eigen::Vector3d& A, const Eigen::Vector3d& com0, double th) {
    const Eigen::Vector3d r = com0 - A;
    return A.z() + std::sin(th) * r.y() + std::cos(th) * r.z();
  };
  V += p.rocker2.mass_kg * g * rocker_z(p.A2, p.rocker2.com_m, rotation_angle(d.rocker2_cs));
  V += p.rocker3.mass_kg * g * rocker_z(p.A3, p.rocker3.com_m, rotation_angle(d.rocker3_cs));
  const Eigen::Vector3d u1 = (d.B1 - p.A1).normalized(), u4 = (d.C4 - p.A4).normalized();
  V += p.cylinder1.mass_kg * g * (p.A1 + p.cylinder1.com_offset_m * u1).z();
  V += p.piston1.mass_kg * g * (d.B1 - p.piston1.com_offset_m * u1).z();
  V += p.cylinder4.mass_kg * g * (p.A4 + p.cylinder4.com_offset_m * u4).z();
  V += p.piston4.mass_kg * g * (d.C4 - p.piston4.com_offset_m * u4).z();
  return V;
}

TEST(Energy, ActuatorPowerIsTheRateOfMechanicalEnergyAlongATrajectory) {
  // d/dt (½ṡᵀMṡ + V) = ṡ·F along s(t) = s0 + a·sin(ωt): M and F come from two different constructions
  // (Jacobian products vs. the acceleration analysis), V from the forward problem.
  for (const MechanismParams& p : {MechanismParams::defaults(), with_moving_parts()}) {
    const Mechanism m = make(p);
    const Vector2 s0 = m.neutral_lengths(), amp(0.04, 0.03);
    const double w = 2 * 3.141592653589793 * 1.3;
    auto state = [&](double t, Vector2& s, Vector2& sd, Vector2& sdd) {
      s = s0 + amp * std::sin(w * t) + Vector2(0.01, -0.005) * std::cos(2 * w * t);
      sd = amp * w * std::cos(w * t) - Vector2(0.01, -0.005) * 2 * w * std::sin(2 * w * t);
      sdd = -amp * w * w * std::sin(w * t) - Vector2(0.01, -0.005) * 4 * w * w * std::cos(2 * w * t);
    };
    auto energy = [&](double t) {
      Vector2 s, sd, sdd;
      state(t, s, sd, sdd);
      MechanismData d;
      EXPECT_EQ(inverse_dynamics(m, d, s, sd, sdd), Status::kOk);
      return 0.5 * sd.dot(d.M * sd) + potential(m, d);
    };
    for (double t : {0.05, 0.21, 0.33, 0.6}) {
      const double h = 1e-4;
      const double dEdt = (8 * (energy(t + h) - energy(t - h)) - (energy(t + 2 * h) - energy(t - 2 * h))) / (12 * h);
      Vector2 s, sd, sdd;
      state(t, s, sd, sdd);
      MechanismData d;
      ASSERT_EQ(inverse_dynamics(m, d, s, sd, sdd), Status::kOk);
      EXPECT_NEAR(sd.dot(d.F), dEdt, 1e-6 * (std::abs(dEdt) + 1.0)) << "t = " << t;
    }
  }
}

TEST(Symmetry, MirrorRollKeepsPoseS1AndF1) {
  // Roll ↔ −roll mirrors the mechanism except actuator 4's lever, which sits on one side: s1 and F1 are
  // unchanged, the pose mirrors, s4 is not symmetric.
  const Mechanism m;
  struct Motion {
    double roll, pitch, roll_d, pitch_d, roll_dd, pitch_dd;
  };
  for (const Motion& q : {Motion{4 * kDeg, 3 * kDeg, 1.5, -0.8, 20.0, 12.0},
                          Motion{6.3 * kDeg, -5.3 * kDeg, -2.0, 1.0, -30.0, 8.0}}) {
    Vector2 F1s;
    for (int side = 0; side < 2; ++side) {
      const double sg = side == 0 ? 1.0 : -1.0;
      const Vector2 s = ik(m, sg * q.roll, q.pitch);
      MechanismData d;
      ASSERT_EQ(jacobians(m, d, s), Status::kOk);
      // rates (roll˙, pitch˙) = A·ṡ with rows x_rᵀJ_ω and y_pᵀJ_ω
      Matrix2 A;
      A.row(0) = d.J_omega.row(0);
      A.row(1) = d.R.col(1).transpose() * d.J_omega;
      const Vector2 sd = A.inverse() * Vector2(sg * q.roll_d, q.pitch_d);
      ASSERT_EQ(motion(m, d, s, sd, Vector2::Zero()), Status::kOk);
      const Vector2 bias(d.epsilon.x(), d.epsilon.dot(d.R.col(1)));  // (roll¨, pitch¨) at s̈ = 0
      const Vector2 sdd = A.inverse() * (Vector2(sg * q.roll_dd, q.pitch_dd) - bias);
      ASSERT_EQ(inverse_dynamics(m, d, s, sd, sdd), Status::kOk);
      EXPECT_NEAR(std::atan2(d.R(2, 1), d.R(1, 1)), sg * q.roll, 1e-12);
      EXPECT_NEAR(d.epsilon.x(), sg * q.roll_dd, 1e-9);
      F1s(side) = d.F.x();
      if (side == 1) {
        EXPECT_NEAR(s.x(), ik(m, q.roll, q.pitch).x(), 1e-13);
        EXPECT_GT(std::abs(s.y() - ik(m, q.roll, q.pitch).y()), 1e-3);  // s4 is not mirror-symmetric
        const MechanismData dm = fk(m, ik(m, q.roll, q.pitch));
        EXPECT_NEAR(d.origin.y(), -dm.origin.y(), 1e-13);
        EXPECT_NEAR(d.origin.z(), dm.origin.z(), 1e-13);
      }
    }
    EXPECT_NEAR(F1s(0), F1s(1), 1e-9 * std::abs(F1s(0)) + 1e-9);
  }
}

}  // namespace
}  // namespace loadersim::test
