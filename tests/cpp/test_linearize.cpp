// The linear forms against the nonlinear code they stand for: the plant's A, B, C, D against central finite
// differences of derivatives() (every entry, at states that exercise each law), the mean-slope rule at the
// valve's null against the one-sided differences, and the controller's linear form against its own step().
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <ostream>
#include <random>

#include "loadersim/controller/linearize.hpp"
#include "loadersim/plant/linearize.hpp"

namespace loadersim::test {
namespace {

PlantState derivative(const Plant& p, const PlantState& x, const Vector2& u) {
  PlantData d;
  PlantInputs in;
  in.valve = u;
  PlantState xd;
  EXPECT_EQ(derivatives(p, d, x, in, xd), Status::kOk);
  return xd;
}

// Central differences of ẋ(x, u) in every state and input; steps scaled to each variable.
void finite_differences(const Plant& p, const PlantState& x, const Vector2& u, Eigen::Matrix<double, 12, 12>& A,
                        Eigen::Matrix<double, 12, 2>& B) {
  const double h[12] = {1e-7, 1e-7, 1e-7, 1e-7, 10.0, 10.0, 10.0, 10.0, 1e-7, 1e-7, 1e-4, 1e-4};
  for (int j = 0; j < 12; ++j) {
    PlantState xp = x, xm = x;
    xp(j) += h[j], xm(j) -= h[j];
    A.col(j) = (derivative(p, xp, u) - derivative(p, xm, u)) / (2 * h[j]);
  }
  for (int j = 0; j < 2; ++j) {
    Vector2 up = u, um = u;
    up(j) += 1e-7, um(j) -= 1e-7;
    B.col(j) = (derivative(p, x, up) - derivative(p, x, um)) / 2e-7;
  }
}

// Each row's error relative to the row's largest entry (rows mix Pa/s, m/s² and 1/s² scales).
void expect_rows_close(const Eigen::MatrixXd& lin, const Eigen::MatrixXd& fd, double rel, const char* what) {
  for (int r = 0; r < lin.rows(); ++r) {
    const double scale = std::max(fd.row(r).cwiseAbs().maxCoeff(), 1e-12);
    for (int c = 0; c < lin.cols(); ++c)
      EXPECT_NEAR(lin(r, c), fd(r, c), rel * scale) << what << " row " << r << " column " << c;
  }
}

struct Case {
  const char* name;
  Vector2 s, v, xv, xvd, u;
  Eigen::Vector4d p;
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

class PlantLinearization : public ::testing::TestWithParam<Case> {};

TEST_P(PlantLinearization, MatchesFiniteDifferencesOfTheDerivatives) {
  const Case& c = GetParam();
  const Plant plant;
  PlantState x;
  x << c.s, c.v, c.p, c.xv, c.xvd;
  loadersim::PlantLinearization lin;
  LinearizeOptions opt;
  opt.friction = FrictionModel::kFull;  // a finite difference sees the whole friction law,
  opt.spool_at_null = false;             // and the metering law at the state's own spool position
  PlantInputs in;
  in.valve = c.u;
  ASSERT_EQ(linearize(plant, x, in, opt, lin), Status::kOk);
  Eigen::Matrix<double, 12, 12> A;
  Eigen::Matrix<double, 12, 2> B;
  finite_differences(plant, x, c.u, A, B);
  expect_rows_close(lin.A, A, 2e-6, "A");
  expect_rows_close(lin.B, B, 1e-7, "B");
  // outputs: s and the hydraulic force A1·p1 − A2·p2
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(lin.C(i, state::kS + i), 1.0);
    EXPECT_DOUBLE_EQ(lin.C(2 + i, state::kP + 2 * i), plant.area_cap_m2()(i));
    EXPECT_DOUBLE_EQ(lin.C(2 + i, state::kP + 2 * i + 1), -plant.area_rod_m2()(i));
  }
}

INSTANTIATE_TEST_SUITE_P(
    States, PlantLinearization,
    ::testing::Values(
        // moving in mid-stroke, both valves open (opposite ways), Coulomb friction saturated
        Case{"moving", {0.50, 0.51}, {0.03, -0.025}, {0.2, -0.15}, {3.0, -2.0}, {0.25, -0.1}, {80e5, 120e5, 110e5, 70e5}},
        // slow: inside the Stribeck and tanh regions of the friction law
        Case{"slow", {0.52, 0.49}, {0.0021, -0.0013}, {0.05, 0.03}, {0.0, 0.0}, {0.04, 0.02}, {95e5, 105e5, 90e5, 115e5}},
        // in actuator 1's retract cushion and actuator 4's extend cushion, moving into them
        Case{"cushions", {0.425, 0.565}, {-0.05, 0.04}, {-0.3, 0.3}, {0.0, 0.0}, {-0.3, 0.3}, {60e5, 150e5, 150e5, 60e5}},
        // a land near zero drop (laminar region of the orifice law) and a chamber above the relief pressure
        Case{"laminar_and_relief", {0.5, 0.5}, {0.0, 0.0}, {0.4, -0.4}, {0.0, 0.0}, {0.4, -0.4},
             {209.5e5, 100e5, 232e5, 2.4e5}}),
    [](const ::testing::TestParamInfo<Case>& p) { return p.param.name; });

TEST(PlantLinearizationAtNull, MeteringSlopeIsTheMeanOfTheTwoLands) {
  const Plant plant;
  PlantState x;
  ASSERT_EQ(plant.rest_state(Vector2(0.5, 0.5), x), Status::kOk);
  x.segment<2>(state::kSpool).setZero();  // exactly at null: the kink of the metering law
  loadersim::PlantLinearization lin;
  ASSERT_EQ(linearize(plant, x, PlantInputs{}, LinearizeOptions{}, lin), Status::kOk);
  const double h = 1e-6;
  for (int i = 0; i < 2; ++i) {
    PlantState xp = x, xm = x;
    xp(state::kSpool + i) = h, xm(state::kSpool + i) = -h;
    const PlantState d0 = derivative(plant, x, Vector2::Zero());
    const PlantState right = (derivative(plant, xp, Vector2::Zero()) - d0) / h;
    const PlantState left = (d0 - derivative(plant, xm, Vector2::Zero())) / h;
    for (int c = 0; c < 2; ++c) {
      const int row = state::kP + 2 * i + c;
      EXPECT_GT(std::abs(right(row) - left(row)), 0.05 * std::abs(right(row)));  // a real kink: the lands differ
      EXPECT_NEAR(lin.A(row, state::kSpool + i), 0.5 * (right(row) + left(row)), 1e-6 * std::abs(right(row)));
    }
  }
}

TEST(PlantLinearizationViscous, LeavesOutOnlyTheCoulombAndStribeckSlope) {
  const Plant plant;
  PlantState x;
  ASSERT_EQ(plant.rest_state(Vector2(0.5, 0.5), x), Status::kOk);
  loadersim::PlantLinearization full, viscous;
  LinearizeOptions o;
  o.friction = FrictionModel::kFull;
  ASSERT_EQ(linearize(plant, x, PlantInputs{}, o, full), Status::kOk);
  ASSERT_EQ(linearize(plant, x, PlantInputs{}, LinearizeOptions{}, viscous), Status::kOk);
  // at v = 0 the whole law's slope is F_S/ε + b; the viscous model keeps b
  const CylinderParams& c = plant.params().cylinder[0];
  MechanismData md;
  ASSERT_EQ(forward_dynamics(plant.mechanism(), md, x.segment<2>(0), Vector2::Zero(), Vector2::Zero()), Status::kOk);
  const Eigen::Vector2d extra = md.M.inverse().col(0) * (c.static_n / c.friction_smoothing_mps);
  for (int r = 0; r < 2; ++r)
    EXPECT_NEAR(viscous.A(state::kSDot + r, state::kSDot) - full.A(state::kSDot + r, state::kSDot), extra(r),
                1e-6 * std::abs(extra(r)) + 1e-9);
}

// ---- the controller's linear form against step() ------------------------------------------------------------

struct ControllerRun {
  Controller ctl;
  ControllerState st;
  MechanismData scratch;
};

TEST(ControllerLinearization, MatchesTheStepForSmallSignals) {
  // Flow feed-forward off here (its kink at ṡ_ref = 0 is tested below); everything else on: the PIDs, the force
  // loops and the inverse-dynamics feed-forward, driven by small random deviations about rest.
  ControllerParams cp = ControllerParams::defaults();
  cp.flow_feedforward = false;
  Controller ctl;
  ASSERT_TRUE(ctl.configure(ServoModel(), cp).ok());
  const Vector2 s0 = ctl.model().mechanism().neutral_lengths();
  const Eigen::Vector4d p0(95e5, 110e5, 90e5, 115e5);
  ControllerLinearization lin;
  ASSERT_EQ(linearize(ctl, s0, p0, lin), Status::kOk);
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  ControllerState st;
  MechanismData scratch;
  ControllerInputs in;
  ControllerOutputs out;
  // linear states per axis: PID [I, D[k−1], y[k−1]] from a fresh state whose first measurement is s0 + δy0
  Eigen::Vector3d z[2];
  double worst = 0, scale = 0;
  const Vector2 f0 = [&] {  // the feed-forward force at the operating point (static load), N
    MechanismData d;
    inverse_dynamics(ctl.model().mechanism(), d, s0, Vector2::Zero(), Vector2::Zero());
    return Vector2(cp.axis[0].id_ff_gain * d.F(0), cp.axis[1].id_ff_gain * d.F(1));
  }();
  const Vector2 fm0(ctl.model().axis(0).area_cap_m2 * p0(0) - ctl.model().axis(0).area_rod_m2 * p0(1),
                    ctl.model().axis(1).area_cap_m2 * p0(2) - ctl.model().axis(1).area_rod_m2 * p0(3));
  for (int k = 0; k < 400; ++k) {
    const Vector2 ds(1e-6 * n(rng), 1e-6 * n(rng)), dy(1e-6 * n(rng), 1e-6 * n(rng));
    const Vector2 dv(1e-5 * n(rng), 1e-5 * n(rng)), da(1e-3 * n(rng), 1e-3 * n(rng));
    const Eigen::Vector4d dp(1e3 * n(rng), 1e3 * n(rng), 1e3 * n(rng), 1e3 * n(rng));
    in.s_ref = s0 + ds, in.s_ref_dot = dv, in.s_ref_ddot = da, in.s_meas = s0 + dy, in.p_meas = p0 + dp;
    ASSERT_EQ(step(ctl, st, scratch, in, out), Status::kOk);
    const Vector2 dff = lin.id_position * ds + lin.id_velocity * dv + lin.id_acceleration * da;
    for (int i = 0; i < 2; ++i) {
      const PidLinear& pl = lin.pid[static_cast<std::size_t>(i)];
      // the PID acts on absolute signals; its linear form is exact for them (it is linear where it does not clip)
      const Eigen::Vector3d w(in.s_ref(i), in.s_meas(i), f0(i) + dff(i));
      if (k == 0) z[i] = Eigen::Vector3d(0.0, 0.0, in.s_meas(i));
      const double v = pl.C.dot(z[i]) + pl.D.dot(w);
      z[i] = pl.A * z[i] + pl.B * w;
      const double fm = fm0(i) + (i == 0 ? ctl.model().axis(0).area_cap_m2 * dp(0) - ctl.model().axis(0).area_rod_m2 * dp(1)
                                         : ctl.model().axis(1).area_cap_m2 * dp(2) - ctl.model().axis(1).area_rod_m2 * dp(3));
      const double u = lin.force_gain_per_n(i) * (v - fm);
      worst = std::max(worst, std::abs(u - out.valve(i)));
      scale = std::max(scale, std::abs(out.valve(i)));
    }
  }
  EXPECT_GT(scale, 1e-4);  // the test drives the valves, it does not compare zeros
  EXPECT_LT(worst, 1e-6 * scale + 1e-12);  // second-order terms of the inverse dynamics only
}

TEST(ControllerLinearization, FlowFeedForwardIsTheMeanOfBothDirections) {
  Controller ctl;  // defaults: every feed-forward on
  const Vector2 s0 = ctl.model().mechanism().neutral_lengths();
  const Eigen::Vector4d p0(95e5, 110e5, 90e5, 115e5);
  ControllerLinearization lin;
  ASSERT_EQ(linearize(ctl, s0, p0, lin), Status::kOk);
  ControllerParams only_flow = ctl.params();
  only_flow.id_feedforward = false;
  Controller c2;
  ASSERT_TRUE(c2.configure(ctl.model(), only_flow).ok());
  auto u_ff = [&](double v) {  // the step's flow feed-forward at ṡ_ref = v on both axes, at rest
    ControllerState st;
    MechanismData scratch;
    ControllerInputs in;
    ControllerOutputs out;
    in.s_ref = in.s_meas = s0, in.p_meas = p0, in.s_ref_dot = Vector2(v, v);
    EXPECT_EQ(step(c2, st, scratch, in, out), Status::kOk);
    return out.valve_ff;
  };
  const double v = 1e-4;
  const Vector2 g_up = u_ff(v) / v, g_down = u_ff(-v) / -v;
  for (int i = 0; i < 2; ++i) {
    EXPECT_GT(std::abs(g_up(i) - g_down(i)), 1e-3 * std::abs(g_up(i)));  // the drops do switch with direction
    EXPECT_NEAR(lin.flow_velocity(i), 0.5 * (g_up(i) + g_down(i)), 1e-9 * std::abs(g_up(i)));
  }
  EXPECT_TRUE(lin.flow_force_rate.allFinite());
  EXPECT_GT(lin.flow_force_rate.minCoeff(), 0.0);
}

TEST(ControllerLinearization, UsesTheModelNotAnyPlant) {
  // Two models that differ in their payload give different inverse-dynamics feed-forwards and the same PIDs.
  MechanismParams heavy = MechanismParams::defaults();
  heavy.platform_mass_kg *= 1.2;
  heavy.platform_inertia_kgm2 *= 1.2;
  Mechanism m;
  ASSERT_TRUE(m.configure(heavy).ok());
  ServoModel model;
  ASSERT_TRUE(model.configure(m, HydraulicParams{}).ok());
  Controller nominal, heavier;
  ASSERT_TRUE(heavier.configure(model, ControllerParams::defaults()).ok());
  const Vector2 s0 = nominal.model().mechanism().neutral_lengths();
  ControllerLinearization a, b;
  ASSERT_EQ(linearize(nominal, s0, Eigen::Vector4d(95e5, 110e5, 90e5, 115e5), a), Status::kOk);
  ASSERT_EQ(linearize(heavier, s0, Eigen::Vector4d(95e5, 110e5, 90e5, 115e5), b), Status::kOk);
  EXPECT_TRUE(b.id_acceleration.isApprox(1.2 * a.id_acceleration, 1e-12));  // only the platform has mass here
  EXPECT_TRUE(b.pid[0].D.isApprox(a.pid[0].D));
}

}  // namespace
}  // namespace loadersim::test
