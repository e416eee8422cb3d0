// Servo-loop timings: one controller step (everything the step does today: inverse-dynamics feed-forward,
// two PIDs, force loops, flow feed-forward), one plant step (8 RK4 sub-steps), and the simulator's real-time
// factor (simulated time / wall time, reported as a counter). Run: build/cpp/bench/bench_loop
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "loadersim/sim/simulator.hpp"

namespace {
using namespace loadersim;

void BM_ControllerStep(benchmark::State& state) {
  const Controller c;
  ControllerState st;
  MechanismData scratch;
  ControllerInputs in;
  ControllerOutputs out;
  in.p_meas = Eigen::Vector4d(90e5, 120e5, 90e5, 120e5);
  int k = 0;
  for (auto _ : state) {
    const double t = 5e-4 * k++;
    in.s_ref = Vector2(0.5 + 0.02 * std::sin(12.6 * t), 0.5 + 0.015 * std::cos(12.6 * t));
    in.s_ref_dot = Vector2(0.25 * std::cos(12.6 * t), -0.19 * std::sin(12.6 * t));
    in.s_ref_ddot = Vector2(-3.2 * std::sin(12.6 * t), -2.4 * std::cos(12.6 * t));
    in.s_meas = in.s_ref + Vector2(1e-5, -2e-5);
    benchmark::DoNotOptimize(step(c, st, scratch, in, out));
    benchmark::DoNotOptimize(out.valve);
  }
}

void BM_PlantStep8(benchmark::State& state) {
  const Plant plant;
  PlantState x;
  plant.rest_state(Vector2(0.5, 0.5), x);
  PlantData data;
  PlantInputs in;
  int k = 0;
  for (auto _ : state) {
    in.valve = Vector2(0.05 * std::sin(0.01 * k), 0.04 * std::cos(0.013 * k));
    ++k;
    benchmark::DoNotOptimize(step(plant, data, x, in, 5e-4, 8));
  }
}

void BM_SimulatorRealTimeFactor(benchmark::State& state) {
  const Simulator sim;
  const int n = 20000;  // 10 s at 2 kHz (the rest-state search at the start is included)
  std::vector<double> r(2 * n), rd(2 * n), rdd(2 * n), s(2 * n);
  for (int k = 0; k < n; ++k) {
    const double t = k * 5e-4, w = 2 * 3.141592653589793 * 2;
    r[2 * k] = 0.5 + 0.02 * std::sin(w * t), rd[2 * k] = 0.02 * w * std::cos(w * t), rdd[2 * k] = -0.02 * w * w * std::sin(w * t);
    r[2 * k + 1] = 0.5 + 0.015 * std::sin(w * t), rd[2 * k + 1] = 0.015 * w * std::cos(w * t),
              rdd[2 * k + 1] = -0.015 * w * w * std::sin(w * t);
  }
  SimulationLog log;
  log.s = s.data();
  for (auto _ : state) benchmark::DoNotOptimize(simulate(sim, n, r.data(), rd.data(), rdd.data(), log, nullptr));
  state.counters["real_time_factor"] =
      benchmark::Counter(10.0 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

BENCHMARK(BM_ControllerStep)->Repetitions(9)->ReportAggregatesOnly(true);
BENCHMARK(BM_PlantStep8)->Repetitions(9)->ReportAggregatesOnly(true);
BENCHMARK(BM_SimulatorRealTimeFactor)->Repetitions(3)->ReportAggregatesOnly(true)->Unit(benchmark::kMillisecond);
}  // namespace

BENCHMARK_MAIN();
