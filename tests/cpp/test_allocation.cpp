// The real-time calls allocate nothing: 10,000 calls of each with allocation counting on.
#include <gtest/gtest.h>

#include <cstdlib>
#include <new>
#include <vector>

#include "alloc_guard.hpp"
#include "loadersim/kinematics/mechanism.hpp"
#include "loadersim/planner/planner.hpp"
#include "test_helpers.hpp"

namespace loadersim::test {
namespace {

TEST(Allocation, TheCounterSeesAnAllocation) {
  // The check below could not fail if the counter were blind: prove it is not.
  AllocationCounter counter;
  std::vector<double>* v = new std::vector<double>(100);
  const std::size_t n = counter.count();
  delete v;
  EXPECT_GE(n, 2u);
}

TEST(Allocation, TheCounterSeesEveryAllocatorEntryPoint) {
  // malloc, calloc, realloc, aligned_alloc, posix_memalign, and new in its plain, array, aligned and nothrow forms
  AllocationCounter counter;
  std::size_t before = counter.count();
  static void* volatile sink = nullptr;  // each pointer escapes, so that no allocation is elided by the compiler
  (void)sink;
  auto counted = [&] {
    const std::size_t now = counter.count(), n = now - before;
    before = now;
    return n;
  };
  void* m = std::malloc(24);
  sink = m;
  EXPECT_GE(counted(), 1u);
  void* c = std::calloc(3, 8);
  sink = c;
  EXPECT_GE(counted(), 1u);
  m = std::realloc(m, 4096);
  sink = m;
  EXPECT_GE(counted(), 1u);
  void* a = std::aligned_alloc(64, 128);
  sink = a;
  EXPECT_GE(counted(), 1u);
  void* pm = nullptr;
  ASSERT_EQ(posix_memalign(&pm, 64, 128), 0);
  sink = pm;
  EXPECT_GE(counted(), 1u);
  struct alignas(64) Wide {
    double x[8];
  };
  Wide* w = new Wide;  // aligned new
  sink = w;
  EXPECT_GE(counted(), 1u);
  Wide* ws = new Wide[3];
  sink = ws;
  EXPECT_GE(counted(), 1u);
  int* i = new (std::nothrow) int(3);
  sink = i;
  EXPECT_GE(counted(), 1u);
  delete i;
  delete[] ws;
  delete w;
  std::free(pm);
  std::free(a);
  std::free(c);
  std::free(m);
  EXPECT_EQ(counted(), 0u);  // frees are not allocations
}

// Runs every hot call 10,000 times on `model`; returns the allocations counted.
std::size_t allocations_in_hot_calls(const Mechanism& model) {
  MechanismData data;
  Vector2 acc = Vector2::Zero();
  std::size_t allocations = 0;
  double omega[2 * 20], s_out[2 * 20], sd_out[2 * 20];  // integrate_inverse_velocity: 20 samples per call
  for (int k = 0; k < 20; ++k) omega[2 * k] = 0.1 * std::sin(0.3 * k), omega[2 * k + 1] = -0.05;
  {
    AllocationCounter counter;
    for (int k = 0; k < 10000; ++k) {
      const double t = 1e-3 * k;
      const Vector2 s(0.5 + 0.04 * std::sin(7 * t), 0.5 + 0.03 * std::cos(5 * t));
      const Vector2 sd(0.3 * std::cos(7 * t), -0.2 * std::sin(5 * t)), sdd(-2.0, 1.0);
      Status st = forward(model, data, s);
      st = inverse(model, data, data.roll_rad, data.pitch_rad);
      st = jacobians(model, data, s);
      acc += (point_jacobian(data, Vector3(0.1, 0.2, 0.3)) * sd).head<2>();
      acc += angular_jacobian(data, Frame::kPlatform).topRows<2>() * sd;
      st = motion(model, data, s, sd, sdd);
      st = inverse_dynamics(model, data, s, sd, sdd);
      st = forward_dynamics(model, data, s, sd, data.F);
      st = inverse_velocity(model, data, s, Vector2(0.1, -0.2), Frame::kPlatform);
      if (k % 100 == 0) st = integrate_inverse_velocity(model, data, s, 20, omega, 1e-3, Frame::kPlatform, s_out, sd_out);
      st = forward(model, data, Vector2(5.0, 5.0));  // an error path
      (void)to_string(st);
      acc += data.s_ddot + data.s_dot;
    }
    allocations = counter.count();
  }
  EXPECT_TRUE(acc.allFinite());
  return allocations;
}

TEST(Allocation, HotCallsDoNotAllocate) {
  const Mechanism model;
  EXPECT_EQ(allocations_in_hot_calls(model), 0u);
}

TEST(Allocation, HotCallsWithEveryMovingPartDoNotAllocate) {
  const MechanismParams p = with_moving_parts();
  Mechanism model;
  ASSERT_TRUE(model.configure(p).ok());
  EXPECT_EQ(allocations_in_hot_calls(model), 0u);
}

}  // namespace
}  // namespace loadersim::test

namespace loadersim::test {
namespace {

TEST(Allocation, ThePlannersStepDoesNotAllocate) {
  // plan_step, the live chain's per-sample call, 10,000 times on a moving cue (filters, RK4, forward, washout,
  // clamp, inverse, governor), plus the refused non-finite cue
  const ServoModel model;
  const Supervisor sup;
  std::array<GovernorLimits, 2> lim{};
  ASSERT_TRUE(planner_limits(model, sup.params(), PlanParams{}, lim).ok());
  Planner planner;
  ASSERT_TRUE(planner.configure(model.mechanism(), PlanParams{}, 2000.0, lim).ok());
  PlannerData data;
  reset(planner, data);
  Vector2 acc = Vector2::Zero();
  std::size_t allocations = 0;
  {
    AllocationCounter counter;
    for (int k = 0; k < 10000; ++k) {
      const double t = 5e-4 * k;
      Status st = plan_step(planner, data, Vector2(0.05 * std::sin(4.0 * t), -0.04 * std::cos(7.0 * t)));
      acc += data.s + data.s_dot;
      if (k % 1000 == 0) st = plan_step(planner, data, Vector2(std::nan(""), 0.0));
      (void)st;
    }
    allocations = counter.count();
  }
  EXPECT_TRUE(acc.allFinite());
  EXPECT_EQ(data.counters.samples, 10000);
  EXPECT_EQ(allocations, 0u);
}

}  // namespace
}  // namespace loadersim::test
