// PID value type: the discrete equation in pid.hpp, anti-windup (own limits and directional external
// saturation), derivative on the measurement, bumpless retune, refusal of non-finite input.
#include <gtest/gtest.h>

#include <vector>

#include <cmath>
#include <limits>

#include "loadersim/controller/pid.hpp"

namespace loadersim::test {
namespace {

TEST(Pid, FollowsTheDocumentedDiscreteEquation) {
  PidGains g;
  g.kp = 2.0;
  g.ki = 5.0;
  g.kd = 0.1;
  g.tau_s = 0.01;
  PidState s;
  const double T = 0.001;
  double I = 0, D = 0, y_prev = 0.3;
  for (int k = 0; k < 50; ++k) {
    const double r = std::sin(0.1 * k), y = 0.3 + 0.2 * std::cos(0.07 * k);
    const PidOutput o = pid_update(g, s, r, y, T);
    const double e = r - y;
    D = g.tau_s / (g.tau_s + T) * D - g.kd / (g.tau_s + T) * (y - (k == 0 ? y : y_prev));
    const double v = g.kp * e + I + D;
    EXPECT_NEAR(o.v, v, 1e-14) << k;
    EXPECT_EQ(o.u, o.v);
    I += g.ki * T * e;
    y_prev = y;
  }
}

TEST(Pid, DerivativeActsOnTheMeasurementSoAReferenceStepDoesNotKick) {
  PidGains g;
  g.kd = 1.0;
  g.tau_s = 0.005;
  PidState s;
  pid_update(g, s, 0.0, 0.0, 0.001);
  const PidOutput step_r = pid_update(g, s, 1.0, 0.0, 0.001);  // reference jumps, measurement does not
  EXPECT_EQ(step_r.v, 0.0);
  const PidOutput step_y = pid_update(g, s, 1.0, 0.01, 0.001);  // measurement moves up → D pushes down
  EXPECT_LT(step_y.v, 0.0);
}

TEST(Pid, ConditionalIntegrationStopsWindupAtTheOwnLimit) {
  PidGains g;
  g.ki = 100.0;
  g.u_max = 1.0;
  g.u_min = -1.0;
  PidGains unlimited = g;
  unlimited.u_max = 1e300;
  unlimited.u_min = -1e300;
  PidState s, free_run;
  for (int k = 0; k < 1000; ++k) {  // 1 s of a large error with the output at its limit
    pid_update(g, s, 10.0, 0.0, 0.001);
    pid_update(unlimited, free_run, 10.0, 0.0, 0.001);
  }
  EXPECT_NEAR(free_run.integral, 1000.0, 1e-9);                  // what it would have wound up to
  EXPECT_LE(s.integral, g.u_max + g.ki * 0.001 * 10.0 + 1e-12);  // at most one step past the limit
  int steps = 0;  // error reverses: the output leaves the limit within a few samples
  while (pid_update(g, s, -0.5, 0.0, 0.001).u >= g.u_max && steps < 100) ++steps;
  EXPECT_LE(steps, 25);
}

TEST(Pid, BackCalculationTracksTheLimit) {
  // With a proportional part that alone exceeds the limit, back-calculation drives the unsaturated output v
  // to the limit (I → u_max − Kp·e) instead of leaving it far above.
  PidGains g;
  g.kp = 0.5;
  g.ki = 100.0;
  g.u_max = 1.0;
  PidGains aw = g;
  aw.kt = 200.0;
  PidState s_plain, s_aw;
  PidOutput plain, tracked;
  for (int k = 0; k < 2000; ++k) {
    plain = pid_update(g, s_plain, 10.0, 0.0, 0.001);
    tracked = pid_update(aw, s_aw, 10.0, 0.0, 0.001);
  }
  EXPECT_GT(plain.v - g.u_max, 3.0);
  EXPECT_LT(std::abs(tracked.v - g.u_max), 0.05);
}

TEST(Pid, ExternalSaturationLetsTheIntegralOnlyShrink) {
  PidGains g;
  g.ki = 10.0;
  PidState s;
  for (int k = 0; k < 100; ++k) pid_update(g, s, 1.0, 0.0, 0.001);
  const double before = s.integral;
  pid_update(g, s, 1.0, 0.0, 0.001, 0.0, +1);  // the valve reports it is clipping upwards
  EXPECT_EQ(s.integral, before);                // no further growth
  pid_update(g, s, -1.0, 0.0, 0.001, 0.0, +1);  // error reversed: shrinking is allowed
  EXPECT_LT(s.integral, before);
  const double mid = s.integral;
  pid_update(g, s, -1.0, 0.0, 0.001, 0.0, -1);  // clipping downwards now: no further decrease
  EXPECT_EQ(s.integral, mid);
}

TEST(Pid, RetuneIsBumpless) {
  PidGains g;
  g.kp = 3.0;
  g.ki = 20.0;
  g.kd = 0.05;
  g.tau_s = 0.002;
  PidState s;
  double r = 0.5, y = 0;
  for (int k = 0; k < 200; ++k) {
    y = 0.5 * (1 - std::exp(-0.01 * k));
    pid_update(g, s, r, y, 0.001);
  }
  PidGains h = g;
  h.kp = 7.0;
  h.ki = 50.0;
  h.kd = 0.2;
  h.tau_s = 0.004;
  PidState old_path = s;  // what the old gains would output next
  const double v_old = pid_update(g, old_path, r, y, 0.001).v;
  ASSERT_TRUE(pid_retune(g, h, s, r - y, 0.001));
  const double v_new = pid_update(h, s, r, y, 0.001).v;
  EXPECT_NEAR(v_new, v_old, 1e-12);
  // Without the compensation the same change jumps by (Kp' − Kp)·e and more.
  PidState naive = old_path;
  EXPECT_GT(std::abs(pid_update(h, naive, r, y, 0.001).v - v_old), 1e-3);
  h.tau_s = -1;
  EXPECT_FALSE(pid_retune(g, h, s, r - y, 0.001));
}

TEST(Pid, NonFiniteInputIsRefusedWithoutTouchingTheState) {
  PidGains g;
  g.kp = 1.0;
  g.ki = 1.0;
  PidState s;
  pid_update(g, s, 1.0, 0.0, 0.001);
  const PidState before = s;
  const PidOutput o = pid_update(g, s, std::numeric_limits<double>::quiet_NaN(), 0.0, 0.001);
  EXPECT_FALSE(o.ok);
  EXPECT_EQ(o.u, before.u);
  EXPECT_EQ(s.integral, before.integral);
  EXPECT_EQ(s.y_prev, before.y_prev);
  EXPECT_FALSE(pid_update(g, s, 1.0, INFINITY, 0.001).ok);
  EXPECT_FALSE(pid_update(g, s, 1.0, 0.0, 0.0).ok);
  EXPECT_TRUE(g.valid());
  g.tau_s = 0;
  EXPECT_FALSE(g.valid());
}

}  // namespace
// pid_response, the PID over a sequence, against its linear form pid_linear (the state space the python-control
// model uses) in the unsaturated range: two formulations of the documented discrete equation.
TEST(Pid, TheResponseOverASequenceIsTheLinearFormsWhileNothingClips) {
  PidGains g;
  g.kp = 3.0, g.ki = 40.0, g.kd = 0.02, g.tau_s = 0.005;
  const double dt = 5e-4;
  const int n = 500;
  std::vector<double> r(n), y(n), ff(n), u(n), v(n);
  for (int k = 0; k < n; ++k)
    r[k] = std::sin(0.05 * k), y[k] = 0.8 * std::sin(0.05 * k - 0.3), ff[k] = 0.1 * std::cos(0.02 * k);
  ASSERT_EQ(pid_response(g, n, r.data(), y.data(), ff.data(), dt, u.data(), v.data()), -1);
  const PidLinear lin = pid_linear(g, dt);
  Eigen::Vector3d z(0.0, 0.0, y[0]);  // the first sample: no derivative kick
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector3d w(r[k], y[k], ff[k]);
    EXPECT_NEAR(v[k], lin.C.dot(z) + lin.D.dot(w), 1e-12) << k;
    EXPECT_EQ(u[k], v[k]) << k;
    z = lin.A * z + lin.B * w;
  }
  r[7] = std::nan("");
  EXPECT_EQ(pid_response(g, n, r.data(), y.data(), ff.data(), dt, u.data(), v.data()), 7);  // where it stops
}

}  // namespace loadersim::test
