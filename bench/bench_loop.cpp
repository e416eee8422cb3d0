// Servo-loop timings (run: build/cpp/bench/bench_loop; see README "Benchmarks"):
//   BM_ServoStep           one controller step, everything it does: supervisor checks and reference governor,
//                          inverse-dynamics feed-forward, two PIDs, two force loops, flow feed-forward
//   BM_PlantStep           one plant step, under a proportional position loop, at the simulator's default (third-order Runge–Kutta with the spool
//                          exact, the mechanism from its dynamics map once per step); BM_PlantStepRk4 the same
//                          with the reference RK4
//   BM_SimulatorRealTimeFactor  a 10 s closed-loop run; counter real_time_factor = simulated s per wall s
//   BM_PlanStep            one sample of the C++ planner (filters, RK4 of (3.3), forward, washout, clamp,
//                          inverse, governor) on a moving cue
//   BM_LiveStep            one sample of the live controller (cue stream, planner, supervised servo) with the
//                          simulated I/O read and written: what --live does per sample, sockets aside
// `bench_loop --percentiles N` times N servo steps one by one (steady_clock) and prints median, p99, p99.9,
// max in ns; `bench_loop --steps N` just runs N servo steps (for instruction counts under callgrind).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <vector>

#include "loadersim/live/live.hpp"
#include "loadersim/sim/simulator.hpp"

namespace {
using namespace loadersim;

// Inputs precomputed for 1024 samples of a 2 Hz motion, so that the timing is the step's alone.
struct ServoFixture {
  Supervisor sup;
  ServoState st;
  MechanismData scratch;
  std::vector<ServoInputs> inputs;
  ServoOutputs out;
  std::size_t k = 0;
  ServoFixture() : inputs(1024) {
    servo_reset(sup, st, MotionState::kEngaged, Vector2(0.5, 0.5 + 0.015));
    for (std::size_t i = 0; i < inputs.size(); ++i) {
      const double t = 5e-4 * static_cast<double>(i), w = 2.0 * 3.141592653589793 * 1.953125;  // 1024 samples a period
      ControllerInputs& c = inputs[i].controller;
      c.s_ref = Vector2(0.5 + 0.02 * std::sin(w * t), 0.5 + 0.015 * std::cos(w * t));
      c.s_ref_dot = Vector2(0.02 * w * std::cos(w * t), -0.015 * w * std::sin(w * t));
      c.s_ref_ddot = Vector2(-0.02 * w * w * std::sin(w * t), -0.015 * w * w * std::cos(w * t));
      c.s_meas = c.s_ref + Vector2(1e-5 * std::sin(3.0 * t), -2e-5);
      c.p_meas = Eigen::Vector4d(90e5, 120e5, 90e5, 120e5);
      inputs[i].supervisor.supply_pressure_pa = 210e5;
    }
  }
  Status step() {
    const Status s = servo_step(sup, st, scratch, inputs[k], out);
    k = (k + 1) & 1023;
    return s;
  }
};

void BM_ServoStep(benchmark::State& state) {
  ServoFixture f;
  for (auto _ : state) {
    benchmark::DoNotOptimize(f.step());
    benchmark::DoNotOptimize(f.out.controller.valve);
  }
}

void plant_steps(benchmark::State& state, Integrator integrator) {
  const Plant plant;
  PlantState x;
  plant.rest_state(Vector2(0.5, 0.5), x);
  PlantData data;
  PlantInputs in;
  const SimulationParams sp;
  int k = 0;
  for (auto _ : state) {
    // a proportional position loop around a 2 Hz motion, so that the plant runs as in service (an open-loop
    // valve command drifts into an end stop, whose cushion is a different, stiffer problem)
    const double w_t = 2 * 3.141592653589793 * 2 * 5e-4 * k;
    const Vector2 s_ref(0.5 + 0.02 * std::sin(w_t), 0.5 + 0.015 * std::cos(w_t));
    in.valve = (40.0 * (s_ref - x.segment<2>(state::kS))).cwiseMax(-1.0).cwiseMin(1.0);
    ++k;
    benchmark::DoNotOptimize(step(plant, data, x, in, 5e-4, sp.plant_substeps, sp.mechanism_update, integrator));
  }
  // how often the third-order rule's step control took a step again, and where the run ended (m)
  state.counters["retried_fraction"] = static_cast<double>(data.retried_steps) / std::max(k, 1);
  state.counters["s1_m"] = x(state::kS);
  state.counters["s4_m"] = x(state::kS + 1);
}
void BM_PlantStep(benchmark::State& state) { plant_steps(state, SimulationParams{}.integrator); }
void BM_PlantStepRk4(benchmark::State& state) { plant_steps(state, Integrator::kRk4); }

void BM_SimulatorRealTimeFactor(benchmark::State& state) {
  const Simulator sim;
  const int n = 20000;  // 10 s at 2 kHz (the rest-state search at the start is included)
  std::vector<double> r(2 * n), rd(2 * n), rdd(2 * n), s(2 * n);
  for (int k = 0; k < n; ++k) {
    const double t = k * 5e-4, w = 2 * 3.141592653589793 * 2;
    r[2 * k] = 0.5 + 0.02 * std::sin(w * t), rd[2 * k] = 0.02 * w * std::cos(w * t);
    rdd[2 * k] = -0.02 * w * w * std::sin(w * t);
    r[2 * k + 1] = 0.5 + 0.015 * std::sin(w * t), rd[2 * k + 1] = 0.015 * w * std::cos(w * t);
    rdd[2 * k + 1] = -0.015 * w * w * std::sin(w * t);
  }
  SimulationLog log;
  log.s_m = s.data();
  for (auto _ : state) benchmark::DoNotOptimize(simulate(sim, n, r.data(), rd.data(), rdd.data(), log, nullptr));
  state.counters["real_time_factor"] =
      benchmark::Counter(10.0 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_PlanStep(benchmark::State& state) {
  const ServoModel model;
  const Supervisor sup;
  std::array<GovernorLimits, 2> lim{};
  (void)planner_limits(model, sup.params(), PlanParams{}, lim);
  Planner planner;
  (void)planner.configure(model.mechanism(), PlanParams{}, 2000.0, lim);
  PlannerData d;
  reset(planner, d);
  double t = 0;
  for (auto _ : state) {
    t += 5e-4;
    benchmark::DoNotOptimize(plan_step(planner, d, Vector2(0.05 * std::sin(4.0 * t), -0.04 * std::cos(7.0 * t))));
    benchmark::DoNotOptimize(d.s);
  }
}

void BM_LiveStep(benchmark::State& state) {
  const Simulator sim;
  std::array<GovernorLimits, 2> lim{};
  (void)planner_limits(sim.controller().model(), sim.supervisor().params(), PlanParams{}, lim);
  Planner planner;
  (void)planner.configure(sim.controller().model().mechanism(), PlanParams{}, 2000.0, lim);
  LiveController live;
  (void)live.configure(sim.supervisor(), planner, LiveParams{});
  SimulatedIo io;
  (void)io.start(sim, sim.supervisor().park_lengths());
  auto d = std::make_unique<LiveData>();
  live_reset(live, *d, sim.supervisor().park_lengths());
  double t = 0;
  std::uint32_t seq = 0;
  LiveCommands engage;
  engage.engage = true;
  IoInputs in;
  IoOutputs out;
  Message m;
  m.kind = MessageKind::kCue;
  for (int k = 0; k < 8000; ++k, t += 5e-4) {  // engaged, the cues flowing, before the timing starts
    if (k % 20 == 0) m.seq = ++seq, m.t_s = t, m.value = {0.02 * std::sin(3 * t), 0.01, 0, 0, 0, 9.81}, d->stream.offer(m, t);
    io.read(in);
    live_step(live, *d, t, in, k == 0 ? engage : LiveCommands{}, 0.0, 0.0, out);
    io.write(out);
  }
  int k = 0;
  for (auto _ : state) {
    if (++k % 20 == 0) m.seq = ++seq, m.t_s = t, m.value = {0.02 * std::sin(3 * t), 0.01, 0, 0, 0, 9.81}, d->stream.offer(m, t);
    io.read(in);
    benchmark::DoNotOptimize(live_step(live, *d, t, in, LiveCommands{}, 0.0, 0.0, out));
    io.write(out);
    t += 5e-4;
  }
  state.counters["engaged"] = d->servo.report.state == MotionState::kEngaged ? 1 : 0;
}

BENCHMARK(BM_ServoStep)->Repetitions(9)->ReportAggregatesOnly(true);
BENCHMARK(BM_PlantStep)->Repetitions(9)->ReportAggregatesOnly(true);
BENCHMARK(BM_PlantStepRk4)->Repetitions(9)->ReportAggregatesOnly(true);
BENCHMARK(BM_PlanStep)->Repetitions(9)->ReportAggregatesOnly(true);
BENCHMARK(BM_LiveStep)->Repetitions(9)->ReportAggregatesOnly(true);
BENCHMARK(BM_SimulatorRealTimeFactor)->Repetitions(3)->ReportAggregatesOnly(true)->Unit(benchmark::kMillisecond);

int percentiles(long n) {
  ServoFixture f;
  for (int i = 0; i < 20000; ++i) f.step();  // warm-up
  std::vector<double> ns(static_cast<std::size_t>(n));
  for (long i = 0; i < n; ++i) {
    const auto a = std::chrono::steady_clock::now();
    f.step();
    const auto b = std::chrono::steady_clock::now();
    ns[static_cast<std::size_t>(i)] = std::chrono::duration<double, std::nano>(b - a).count();
  }
  std::sort(ns.begin(), ns.end());
  auto q = [&](double p) { return ns[std::min(ns.size() - 1, static_cast<std::size_t>(p * static_cast<double>(ns.size())))]; };
  std::printf("servo step over %ld samples (steady_clock, includes ~20 ns of clock reads): median %.0f ns, p99 %.0f ns, "
              "p99.9 %.0f ns, max %.0f ns\n", n, q(0.5), q(0.99), q(0.999), ns.back());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 3 && std::strcmp(argv[1], "--percentiles") == 0) return percentiles(std::atol(argv[2]));
  if (argc == 3 && std::strcmp(argv[1], "--steps") == 0) {
    ServoFixture f;
    const long n = std::atol(argv[2]);
    for (long i = 0; i < n; ++i) f.step();
    return f.out.controller.valve.allFinite() ? 0 : 1;
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
