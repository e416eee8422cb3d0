// The motion planner (cpp/planner): its filters against the textbook Butterworth response, its chain against the
// library calls it is made of (integrate_inverse_velocity, govern_sequence), its counters and its limits.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <vector>

#include "loadersim/planner/planner.hpp"

namespace loadersim {
namespace {

constexpr double kPi = 3.141592653589793;
constexpr double kRate = 2000.0;

std::complex<double> response(const Butterworth& f, double f_hz, double rate_hz) {
  const std::complex<double> z1 = std::polar(1.0, -2.0 * kPi * f_hz / rate_hz);  // z⁻¹ on the unit circle
  std::complex<double> h = 1.0;
  for (int i = 0; i < f.sections; ++i) {
    const Biquad& q = f.section[static_cast<std::size_t>(i)];
    h *= (q.b0 + q.b1 * z1 + q.b2 * z1 * z1) / (1.0 + q.a1 * z1 + q.a2 * z1 * z1);
  }
  return h;
}

TEST(Butterworth, HasTheTextbookResponseAtEveryOrder) {
  // |H| = 1/√(1 + (Ω/Ωc)^(2N)) with Ω = tan(πf/fs), the bilinear transform's warped frequency
  for (int order = 1; order <= kMaxFilterOrder; ++order)
    for (const bool hp : {false, true}) {
      Butterworth f;
      ASSERT_TRUE(design_butterworth(order, 8.0, kRate, hp, f, "x").ok());
      EXPECT_EQ(f.sections, (order + 1) / 2);
      // rounding: a biquad's poles sit within ω_c·dt of z = 1, so a coefficient's ε moves its gain by ~ε/(ω_c·dt)²
      const double wdt = 2.0 * kPi * 8.0 / kRate;
      const double tol = 8.0 * f.sections * 2.2e-16 / (wdt * wdt);
      for (const double fq : {0.5, 3.0, 8.0, 20.0, 150.0}) {
        const double x = std::tan(kPi * fq / kRate) / std::tan(kPi * 8.0 / kRate);
        const double r = hp ? 1.0 / x : x;
        EXPECT_NEAR(std::abs(response(f, fq, kRate)), 1.0 / std::sqrt(1.0 + std::pow(r, 2 * order)), tol)
            << order << (hp ? " hp " : " lp ") << fq;
      }
      EXPECT_NEAR(std::abs(response(f, hp ? 0.5 * kRate : 0.0, kRate)), 1.0, tol);  // pass band
    }
  Butterworth f;
  EXPECT_EQ(design_butterworth(9, 8.0, kRate, false, f, "plan.filter_order").field, "plan.filter_order");
  EXPECT_EQ(design_butterworth(2, 1000.0, kRate, false, f, "plan.f_gr_hz").field, "plan.f_gr_hz");
}

struct Fixture : ::testing::Test {
  ServoModel model;
  Planner planner;
  std::array<GovernorLimits, 2> limits{};
  PlanParams params;

  void SetUp() override {
    Supervisor sup;  // configured on the default controller: soft limits resolved
    ASSERT_TRUE(planner_limits(model, sup.params(), params, limits).ok());
    ASSERT_TRUE(planner.configure(model.mechanism(), params, kRate, limits).ok());
  }
  // The loader's rates: a lead-in at rest, then a few sines, rad/s
  std::vector<double> rates(int n, double amp = 1.0) const {
    std::vector<double> w(2 * static_cast<std::size_t>(n), 0.0);
    for (int k = 2000; k < n; ++k) {
      const double t = (k - 2000) / kRate;
      w[2 * k] = amp * (0.05 * std::sin(2 * kPi * 0.7 * t) + 0.02 * std::sin(2 * kPi * 5.0 * t));
      w[2 * k + 1] = amp * (-0.04 * std::sin(2 * kPi * 1.1 * t) + 0.015 * std::sin(2 * kPi * 11.0 * t));
    }
    return w;
  }
};

TEST_F(Fixture, AtRestItStaysInTheMiddle) {
  PlannerData d;
  reset(planner, d);
  for (int k = 0; k < 1000; ++k) ASSERT_EQ(plan_step(planner, d, Vector2::Zero()), Status::kOk);
  EXPECT_EQ(d.s, model.mechanism().neutral_lengths());
  EXPECT_EQ(d.s_dot, Vector2::Zero());
  EXPECT_EQ(d.counters.limited[0] + d.counters.limited[1], 0);
  EXPECT_EQ(d.counters.samples, 1000);
}

TEST_F(Fixture, ItsPaperLayerIsIntegrateInverseVelocityOfTheFilteredRates) {
  const int n = 12000;
  const std::vector<double> w = rates(n);
  std::vector<double> s(2 * n), sp(2 * n), spd(2 * n), wf(2 * n), req(2 * n), sd(2 * n), sdd(2 * n);
  std::vector<std::int32_t> acted(2 * n);
  PlannerData d;
  reset(planner, d);
  PlanOutputs out;
  out.s = s.data(), out.s_dot = sd.data(), out.s_ddot = sdd.data(), out.s_requested = req.data();
  out.s_paper = sp.data(), out.s_paper_dot = spd.data(), out.omega_filtered = wf.data(), out.acted = acted.data();
  int failed = 0;
  ASSERT_EQ(plan_sequence(planner, d, n, w.data(), out, &failed), Status::kOk);
  EXPECT_EQ(failed, -1);
  // the same RK4 steps over the same rates: the same numbers
  MechanismData md;
  std::vector<double> s2(2 * n), sd2(2 * n);
  ASSERT_EQ(integrate_inverse_velocity(model.mechanism(), md, model.mechanism().neutral_lengths(), n, wf.data(), 1.0 / kRate,
                                       Frame::kPlatform, s2.data(), sd2.data()),
            Status::kOk);
  for (int i = 0; i < 2 * n; ++i) {
    ASSERT_NEAR(sp[i], s2[i], 1e-15) << i;
    ASSERT_NEAR(spd[i], sd2[i], 1e-15) << i;
  }
  // and the governed reference is govern_sequence of the request with backward differences
  std::vector<double> v_d(2 * n, 0.0), a_d(2 * n, 0.0), s3(2 * n), v3(2 * n), a3(2 * n);
  std::vector<std::int32_t> acted3(2 * n);
  for (int k = 1; k < n; ++k)
    for (int i = 0; i < 2; ++i) {
      v_d[2 * k + i] = (req[2 * k + i] - req[2 * (k - 1) + i]) * kRate;
      a_d[2 * k + i] = (v_d[2 * k + i] - v_d[2 * (k - 1) + i]) * kRate;
    }
  for (int i = 0; i < 2; ++i)
    govern_sequence(n, req.data() + i, v_d.data() + i, a_d.data() + i, 2, limits[static_cast<std::size_t>(i)], 1.0 / kRate,
                    s3.data() + i, v3.data() + i, a3.data() + i, acted3.data() + i);
  for (int i = 0; i < 2 * n; ++i) {
    ASSERT_EQ(s[i], s3[i]) << i;
    ASSERT_EQ(sd[i], v3[i]) << i;
    ASSERT_EQ(acted[i], acted3[i]) << i;
  }
  // the rates really moved the platform: at least 3 mm of stroke
  double span = 0;
  for (int k = 0; k < n; ++k) span = std::max(span, std::abs(s[2 * k] - s[0]));
  EXPECT_GT(span, 3e-3);
}

TEST_F(Fixture, AClampedRideIsCountedAndStaysInTheBox) {
  PlanParams big = params;
  big.roll_scale = 2.0;
  big.pitch_scale = 2.0;
  Planner p;
  ASSERT_TRUE(p.configure(model.mechanism(), big, kRate, limits).ok());
  PlannerData d;
  reset(p, d);
  const std::vector<double> w = rates(20000, 2.5);
  const double rmax = model.mechanism().params().workspace_roll_max_rad;
  const double qmax = model.mechanism().params().workspace_pitch_max_rad;
  std::int64_t beyond = 0;
  for (int k = 0; k < 20000; ++k) {
    ASSERT_EQ(plan_step(p, d, Vector2(w[2 * k], w[2 * k + 1])), Status::kOk) << k;
    ASSERT_LE(std::abs(d.roll_rad), rmax);
    ASSERT_LE(std::abs(d.pitch_rad), qmax);
    if (std::abs(d.roll_rad) == rmax) ++beyond;  // the clamp sets the bound itself
    for (int i = 0; i < 2; ++i) {
      ASSERT_GE(d.s(i), limits[static_cast<std::size_t>(i)].s_min_m);
      ASSERT_LE(std::abs(d.s_dot(i)), limits[static_cast<std::size_t>(i)].v_max_mps * (1 + 1e-12));
    }
  }
  EXPECT_GT(d.counters.workspace_roll_samples, 0);
  EXPECT_EQ(d.counters.workspace_roll_samples, beyond);
}

TEST_F(Fixture, ANonFiniteCueIsRefusedAndChangesNothing) {
  PlannerData d;
  reset(planner, d);
  ASSERT_EQ(plan_step(planner, d, Vector2(0.01, 0.0)), Status::kOk);
  const PlannerData before = d;
  EXPECT_EQ(plan_step(planner, d, Vector2(std::nan(""), 0.0)), Status::kNonFiniteInput);
  EXPECT_EQ(d.k, before.k);
  EXPECT_EQ(d.s, before.s);
}

TEST_F(Fixture, TheEnvelopeHoldsAtEveryPoseOfItsGrid) {
  // a_rest: with force_fraction of the smaller stall force, the static load and the worst row of M at a_rest
  // both ways leave nothing over at the worst pose, and something at every other
  MechanismData md;
  const Mechanism& m = model.mechanism();
  double worst[2] = {1e300, 1e300};
  for (double r : {-1.0, -0.5, 0.0, 0.5, 1.0})
    for (double q : {-1.0, -0.5, 0.0, 0.5, 1.0}) {
      ASSERT_EQ(inverse(m, md, r * m.params().workspace_roll_max_rad, q * m.params().workspace_pitch_max_rad), Status::kOk);
      const Vector2 s = md.s;
      ASSERT_EQ(inverse_dynamics(m, md, s, Vector2::Zero(), Vector2::Zero()), Status::kOk);
      for (int i = 0; i < 2; ++i) {
        const double f0 = std::min(model.axis(i).stall_push_n, model.axis(i).stall_pull_n);
        const double need = std::abs(md.F(i)) + (std::abs(md.M(i, 0)) + std::abs(md.M(i, 1))) * limits[i].a_rest_mps2;
        worst[i] = std::min(worst[i], params.force_fraction * f0 - need);
      }
    }
  for (int i = 0; i < 2; ++i) {
    EXPECT_GE(worst[i], -1e-6);  // never more than the share
    EXPECT_LT(worst[i], 0.35 * params.force_fraction * model.axis(i).stall_push_n);  // and not far from it
  }
}

}  // namespace
}  // namespace loadersim
