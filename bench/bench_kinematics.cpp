// Kinematics and dynamics timings. Run: build/cpp/bench/bench_kinematics (see README "Benchmarks").
// Each benchmark cycles through 1024 precomputed states spread over the workspace, so nothing is folded to a
// constant and the branch predictor sees realistic variety. Repetitions give the median the notes quote.
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>

#include "loadersim/kinematics/dynamics_map.hpp"
#include "loadersim/kinematics/mechanism.hpp"

namespace {

using namespace loadersim;

struct States {
  static constexpr int kN = 1024;
  std::array<Vector2, kN> s, sd, sdd, F;
  std::array<double, kN> roll, pitch;
  States() {
    const Mechanism m;
    MechanismData d;
    for (int i = 0; i < kN; ++i) {
      roll[i] = 0.11 * std::sin(0.37 * i);
      pitch[i] = 0.092 * std::cos(0.23 * i);
      inverse(m, d, roll[i], pitch[i]);
      s[i] = d.s;
      sd[i] = Vector2(0.4 * std::cos(0.11 * i), 0.3 * std::sin(0.07 * i));
      sdd[i] = Vector2(5.0 * std::sin(0.05 * i), -4.0 * std::cos(0.13 * i));
      inverse_dynamics(m, d, s[i], sd[i], sdd[i]);
      F[i] = d.F;
    }
  }
};

const States& states() {
  static const States st;
  return st;
}

void BM_Forward(benchmark::State& state) {
  const Mechanism m;
  MechanismData d;
  const States& x = states();
  int i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(forward(m, d, x.s[i]));
    benchmark::DoNotOptimize(d.R);
    i = (i + 1) & (States::kN - 1);
  }
}

void BM_Inverse(benchmark::State& state) {
  const Mechanism m;
  MechanismData d;
  const States& x = states();
  int i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(inverse(m, d, x.roll[i], x.pitch[i]));
    benchmark::DoNotOptimize(d.s);
    i = (i + 1) & (States::kN - 1);
  }
}

void BM_Jacobians(benchmark::State& state) {
  const Mechanism m;
  MechanismData d;
  const States& x = states();
  int i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(jacobians(m, d, x.s[i]));
    benchmark::DoNotOptimize(d.J_com);
    i = (i + 1) & (States::kN - 1);
  }
}

void BM_Motion(benchmark::State& state) {
  const Mechanism m;
  MechanismData d;
  const States& x = states();
  int i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(motion(m, d, x.s[i], x.sd[i], x.sdd[i]));
    benchmark::DoNotOptimize(d.a_com);
    i = (i + 1) & (States::kN - 1);
  }
}

// The shared call: pose, Jacobians, ω, ε, v and a of O_p and O_k, mass matrix and forces, in one pass.
void BM_InverseDynamicsShared(benchmark::State& state) {
  const Mechanism m;
  MechanismData d;
  const States& x = states();
  int i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(inverse_dynamics(m, d, x.s[i], x.sd[i], x.sdd[i]));
    benchmark::DoNotOptimize(d.F);
    benchmark::DoNotOptimize(d.M);
    i = (i + 1) & (States::kN - 1);
  }
}

// The same results obtained by separate calls, nothing shared: forward + jacobians + inverse_dynamics.
// The same forces from the tabulated dynamics (kinematics/dynamics_map.hpp): what the plant's integrator and the
// controller's feed-forward read every sample.
void BM_DynamicsMap(benchmark::State& state) {
  const Mechanism m;
  DynamicsMap map;
  if (map.configure(m)) state.SkipWithError("map");
  MechanismData scratch;
  Vector2 F, bias;
  Matrix2 M;
  int k = 0;
  for (auto _ : state) {
    const Vector2 s(0.5 + 0.01 * std::sin(0.001 * k), 0.5 + 0.01 * std::cos(0.0013 * k));
    ++k;
    benchmark::DoNotOptimize(map_inverse_dynamics(m, map, scratch, s, Vector2(0.1, -0.05), Vector2(2.0, 1.0), F, M, bias));
    benchmark::DoNotOptimize(F);
  }
}

void BM_SeparateCalls(benchmark::State& state) {
  const Mechanism m;
  MechanismData d;
  const States& x = states();
  int i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(forward(m, d, x.s[i]));
    benchmark::DoNotOptimize(jacobians(m, d, x.s[i]));
    benchmark::DoNotOptimize(inverse_dynamics(m, d, x.s[i], x.sd[i], x.sdd[i]));
    benchmark::DoNotOptimize(d.F);
    i = (i + 1) & (States::kN - 1);
  }
}

void BM_ForwardDynamics(benchmark::State& state) {
  const Mechanism m;
  MechanismData d;
  const States& x = states();
  int i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(forward_dynamics(m, d, x.s[i], x.sd[i], x.F[i]));
    benchmark::DoNotOptimize(d.s_ddot);
    i = (i + 1) & (States::kN - 1);
  }
}

void BM_InverseVelocity(benchmark::State& state) {
  const Mechanism m;
  MechanismData d;
  const States& x = states();
  int i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(inverse_velocity(m, d, x.s[i], x.sd[i], Frame::kPlatform));
    benchmark::DoNotOptimize(d.s_dot);
    i = (i + 1) & (States::kN - 1);
  }
}

#define LOADERSIM_BENCH(fn) BENCHMARK(fn)->Repetitions(9)->ReportAggregatesOnly(true)->MinWarmUpTime(0.05)
LOADERSIM_BENCH(BM_Forward);
LOADERSIM_BENCH(BM_Inverse);
LOADERSIM_BENCH(BM_Jacobians);
LOADERSIM_BENCH(BM_Motion);
LOADERSIM_BENCH(BM_InverseDynamicsShared);
LOADERSIM_BENCH(BM_SeparateCalls);
LOADERSIM_BENCH(BM_DynamicsMap);
LOADERSIM_BENCH(BM_ForwardDynamics);
LOADERSIM_BENCH(BM_InverseVelocity);

}  // namespace

BENCHMARK_MAIN();
