// The reference governor (governor.hpp): pass-through inside the limits, the limits held outside them.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "loadersim/controller/governor.hpp"

namespace loadersim {
namespace {

constexpr double kPi = 3.141592653589793;
constexpr double kDt = 5e-4;

struct Sine {
  double mean, amp, f_hz;
  double s(double t) const { return mean + amp * std::sin(2 * kPi * f_hz * t); }
  double v(double t) const { return amp * 2 * kPi * f_hz * std::cos(2 * kPi * f_hz * t); }
  double a(double t) const { return -amp * std::pow(2 * kPi * f_hz, 2) * std::sin(2 * kPi * f_hz * t); }
};

TEST(Governor, PassesAReferenceInsideEveryLimitThroughBitForBit) {
  const GovernorLimits lim{0.45, 0.55, 0.8, 40.0};
  const Sine ref{0.5, 0.02, 2.0};  // 0.25 m/s, 3.2 m/s² peak
  TrackState st{ref.s(0), ref.v(0), ref.a(0), true};
  for (int k = 1; k < 8000; ++k) {
    const double t = k * kDt;
    ASSERT_EQ(track_reference(st, ref.s(t), ref.v(t), ref.a(t), lim, kDt), 0) << k;
    ASSERT_EQ(st.s, ref.s(t));
    ASSERT_EQ(st.v, ref.v(t));
  }
}

TEST(Governor, HandsBackToTheInputAfterAGlitchWhileItMoves) {
  // A 0.1 mm step in a 2 Hz, 20 mm sine (0.25 m/s): governed as a jump, then caught up and passed through again
  // within a fraction of a second, long before the next velocity zero.
  const GovernorLimits lim{0.45, 0.55, 0.8, 40.0};
  const Sine ref{0.5, 0.02, 2.0};
  TrackState st{ref.s(0), ref.v(0), ref.a(0), true};
  int handed_back_at = -1;
  for (int k = 1; k < 8000; ++k) {
    const double t = k * kDt;
    const double glitch = k >= 1000 ? 1e-4 : 0.0;
    const int acted = track_reference(st, ref.s(t) + glitch, ref.v(t), ref.a(t), lim, kDt);
    if (k == 1000) {
      ASSERT_TRUE(acted & kGovernedJump);
    }
    if (k > 1000 && acted == 0 && handed_back_at < 0) handed_back_at = k;
    if (handed_back_at > 0) {
      ASSERT_EQ(acted, 0) << k;  // and stays handed back
      ASSERT_EQ(st.s, ref.s(t) + glitch);
    }
  }
  ASSERT_GT(handed_back_at, 1000);
  EXPECT_LT((handed_back_at - 1000) * kDt, 0.2);  // the governor's 25 Hz law settles in tens of ms
}

TEST(Governor, HoldsTheLimitsOfATooFastReferenceAndSaysWhichActed) {
  const GovernorLimits lim{0.45, 0.55, 0.2, 10.0};
  const Sine ref{0.5, 0.08, 2.0};  // 1 m/s asked, ±80 mm beyond the ±50 mm window
  TrackState st{ref.s(0), 0.0, 0.0, false};
  int velocity = 0, position = 0, governing = 0;
  for (int k = 1; k < 8000; ++k) {
    const double t = k * kDt;
    const int acted = track_reference(st, ref.s(t), ref.v(t), ref.a(t), lim, kDt);
    velocity += (acted & kGovernedVelocity) != 0;
    position += (acted & kGovernedPosition) != 0;
    governing += (acted & kGoverning) != 0;
    ASSERT_LE(std::abs(st.v), lim.v_max_mps + 1e-12);
    ASSERT_LE(std::abs(st.a), lim.a_max_mps2 + 1e-9);
  }
  EXPECT_GT(velocity, 0);
  EXPECT_GT(position, 0);
  EXPECT_EQ(governing, 7999);  // never inside: governed on every sample
}

TEST(Governor, KeepsTheAccelerationInsideItsVelocityEnvelope) {
  // |a| ≤ min(a_max, a_rest − a_drop·v²) at the velocity each step starts from; the envelope binds at speed.
  GovernorLimits lim{0.40, 0.60, 0.6, 40.0};
  lim.a_rest_mps2 = 18.0;
  lim.a_drop_mps2_per_mps2 = 25.0;  // 9 m/s² left at 0.6 m/s
  const Sine ref{0.5, 0.08, 3.0};   // asks 1.5 m/s and 28 m/s²
  TrackState st{ref.s(0), 0.0, 0.0, false};
  double peak_fast = 0.0;
  for (int k = 1; k < 8000; ++k) {
    const double t = k * kDt, v0 = st.v;
    track_reference(st, ref.s(t), ref.v(t), ref.a(t), lim, kDt);
    ASSERT_LE(std::abs(st.a), lim.accel_at(v0) + 1e-9) << k;
    if (std::abs(v0) > 0.5) peak_fast = std::max(peak_fast, std::abs(st.a));
  }
  EXPECT_NEAR(lim.accel_at(0.0), 18.0, 1e-12);
  EXPECT_NEAR(lim.accel_at(0.6), 9.0, 1e-12);
  EXPECT_NEAR(lim.accel_at(2.0), 9.0, 1e-12);  // beyond v_max it stays at its v_max value
  // at speed the request wants more than the envelope allows, and the governor uses what it allows
  EXPECT_GT(peak_fast, 0.9 * lim.accel_at(0.6));
}

TEST(Governor, BrakesBeforeAStrokeLimitWithinTheAccelerationLimit) {
  // Moving at the velocity limit towards the upper limit: it must come to rest at the limit by braking at no
  // more than a_max — the room √(2·a_max·d) is what it needs to start braking in time. The stroke clamp in
  // govern() never has to act: the velocity envelope alone stops it (the position never overshoots the limit
  // by integration, checked before the clamp would hide it).
  const GovernorLimits lim{0.40, 0.50, 0.5, 5.0};
  TrackState st{0.45, 0.5, 0.0, false};
  for (int k = 0; k < 4000; ++k) {
    const double s0 = st.s, v0 = st.v;
    track_reference(st, 0.60, 0.5, 0.0, lim, kDt);  // asks to go on beyond the limit
    ASSERT_LE(s0 + 0.5 * (v0 + st.v) * kDt, lim.s_max_m + 1e-9) << k;  // the unclamped trapezoid step
    ASSERT_LE(std::abs(st.a), lim.a_max_mps2 + 1e-9);
  }
  EXPECT_NEAR(st.s, lim.s_max_m, 1e-6);
  EXPECT_NEAR(st.v, 0.0, 1e-6);
}

}  // namespace
// govern_sequence owns the first-sample rule: a sequence whose first sample is inside the limits passes through
// bit for bit from it; one that starts outside starts at rest on its first sample clamped into the stroke,
// governing, and reaches the input (strided columns of an (n, 2) array, one axis per call).
TEST(Governor, ASequenceStartsOnItsFirstSampleOrAtRestClampedIntoTheStroke) {
  const GovernorLimits lim{0.45, 0.55, 0.8, 40.0};
  const int n = 4000;
  std::vector<double> in_s(2 * n), in_v(2 * n), in_a(2 * n), s(2 * n), v(2 * n), a(2 * n);
  std::vector<std::int32_t> acted(2 * n);
  const Sine inside{0.5, 0.02, 2.0}, outside{0.57, 0.0, 1.0};  // axis 1: a constant 2 cm past s_max
  for (int k = 0; k < n; ++k) {
    const double t = k * kDt;
    in_s[2 * k] = inside.s(t), in_v[2 * k] = inside.v(t), in_a[2 * k] = inside.a(t);
    in_s[2 * k + 1] = outside.s(t), in_v[2 * k + 1] = 0.0, in_a[2 * k + 1] = 0.0;
  }
  for (int i = 0; i < 2; ++i)
    govern_sequence(n, in_s.data() + i, in_v.data() + i, in_a.data() + i, 2, lim, kDt, s.data() + i, v.data() + i,
                    a.data() + i, acted.data() + i);
  for (int k = 0; k < n; ++k) {
    ASSERT_EQ(s[2 * k], in_s[2 * k]) << k;  // axis 0: passed through, first sample included
    ASSERT_EQ(v[2 * k], in_v[2 * k]) << k;
    ASSERT_EQ(a[2 * k], in_a[2 * k]) << k;
    ASSERT_EQ(acted[2 * k], 0) << k;
  }
  EXPECT_EQ(s[1], 0.55);  // axis 1: at rest on the stroke limit,
  EXPECT_EQ(v[1], 0.0);
  EXPECT_EQ(acted[1], kGoverning | kGovernedPosition);  // governing from the first sample
  for (int k = 1; k < n; ++k) {
    ASSERT_LE(s[2 * k + 1], 0.55) << k;
    ASSERT_NE(acted[2 * k + 1] & kGoverning, 0) << k;  // the input stays out of reach: never handed back
  }
}

}  // namespace loadersim
