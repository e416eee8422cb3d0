// Controller ↔ plant: the closed loop follows a small (smooth) step and a 2 Hz sine in both axes; the
// feed-forwards reduce the tracking error; the loop is deterministic, allocation-free, and its sub-stepping
// converges (against a 10× finer run).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "alloc_guard.hpp"
#include "loadersim/sim/simulator.hpp"

namespace loadersim::test {
namespace {

constexpr double kPi = 3.141592653589793;

struct Reference {
  std::vector<double> s, sd, sdd;
  explicit Reference(int n) : s(2 * n), sd(2 * n), sdd(2 * n) {}
};

// Minimum-jerk move of amplitude A starting at t0 over T seconds (value, rate, acceleration).
void min_jerk(double t, double t0, double T, double A, double& x, double& xd, double& xdd) {
  const double u = (t - t0) / T;
  if (u <= 0) {
    x = xd = xdd = 0;
  } else if (u >= 1) {
    x = A;
    xd = xdd = 0;
  } else {
    x = A * (10 * u * u * u - 15 * u * u * u * u + 6 * u * u * u * u * u);
    xd = A / T * (30 * u * u - 60 * u * u * u + 30 * u * u * u * u);
    xdd = A / (T * T) * (60 * u - 180 * u * u + 120 * u * u * u);
  }
}

Reference steps(int n, double dt) {
  Reference r(n);
  for (int k = 0; k < n; ++k) {
    double x, xd, xdd;
    min_jerk(k * dt, 0.1, 0.1, 0.005, x, xd, xdd);
    r.s[2 * k] = 0.5 + x, r.sd[2 * k] = xd, r.sdd[2 * k] = xdd;
    min_jerk(k * dt, 0.6, 0.1, -0.004, x, xd, xdd);
    r.s[2 * k + 1] = 0.5 + x, r.sd[2 * k + 1] = xd, r.sdd[2 * k + 1] = xdd;
  }
  return r;
}

Reference sine(int n, double dt, double f_hz, double a1, double a4) {
  Reference r(n);
  const double w = 2 * kPi * f_hz;
  for (int k = 0; k < n; ++k) {
    const double t = k * dt;
    r.s[2 * k] = 0.5 + a1 * std::sin(w * t), r.sd[2 * k] = a1 * w * std::cos(w * t);
    r.sdd[2 * k] = -a1 * w * w * std::sin(w * t);
    r.s[2 * k + 1] = 0.5 + a4 * std::sin(w * t + 1.0), r.sd[2 * k + 1] = a4 * w * std::cos(w * t + 1.0);
    r.sdd[2 * k + 1] = -a4 * w * w * std::sin(w * t + 1.0);
  }
  return r;
}

Simulator make_sim(bool feedforward, int substeps = SimulationParams{}.plant_substeps,
                   MechanismUpdate update = SimulationParams{}.mechanism_update,
                   Integrator integrator = SimulationParams{}.integrator) {
  ControllerParams cp = ControllerParams::defaults();
  cp.feedforward = feedforward;
  Controller c;
  EXPECT_TRUE(c.configure(ServoModel(), cp).ok());
  Simulator sim;
  SimulationParams sp;
  sp.plant_substeps = substeps;
  sp.mechanism_update = update;
  sp.integrator = integrator;
  EXPECT_TRUE(sim.configure(Plant(), c, SensorParams{}, sp).ok());
  return sim;
}

std::vector<double> run(const Simulator& sim, const Reference& r, int n) {
  std::vector<double> s(2 * n);
  SimulationLog log;
  log.s_m = s.data();
  int failed = -2;
  EXPECT_EQ(simulate(sim, n, r.s.data(), r.sd.data(), r.sdd.data(), log, &failed), Status::kOk) << failed;
  return s;
}

double rms_error(const std::vector<double>& s, const Reference& r, int axis, int from, int to) {
  double e2 = 0;
  for (int k = from; k < to; ++k) e2 += std::pow(s[2 * k + axis] - r.s[2 * k + axis], 2);
  return std::sqrt(e2 / (to - from));
}

TEST(ClosedLoop, FollowsASmallStepInBothAxes) {
  const Simulator sim = make_sim(true);
  const int n = 2400;  // 1.2 s at 2 kHz
  const Reference r = steps(n, sim.controller().dt_s());
  const std::vector<double> s = run(sim, r, n);
  // actuator 1: 5 mm at 0.1 s; actuator 4: −4 mm at 0.6 s. Check overshoot and settling.
  double peak1 = 0;
  for (int k = 200; k < 1200; ++k) peak1 = std::max(peak1, s[2 * k] - 0.5);
  EXPECT_LT(peak1, 0.005 * 1.10);
  EXPECT_NEAR(s[2 * 1150], 0.505, 0.05e-3);  // 0.475 s: settled within 50 µm
  double low4 = 0;
  for (int k = 1200; k < n; ++k) low4 = std::min(low4, s[2 * k + 1] - 0.5);
  EXPECT_GT(low4, -0.004 * 1.10);
  EXPECT_NEAR(s[2 * (n - 1) + 1], 0.496, 0.05e-3);
  EXPECT_NEAR(s[2 * (n - 1)], 0.505, 0.05e-3);  // the other axis held while this one moved
}

TEST(ClosedLoop, FollowsA2HzSineAndTheFeedForwardsReduceTheError) {
  // With the feed-forwards (the operating mode): 20 / 15 mm at 2 Hz, within 2 % of the reference RMS. The
  // comparison with feedback alone is made at 5 / 3.75 mm: at 20 mm feedback alone lags by ≈ 6 mm, Kp·e then
  // asks more than the force-demand limit (0.9 × stall), the integrator is clamped, and the supervisor parks on
  // the 10 mm following error (docs/controller.md).
  const int n = 4000;  // 2 s
  const Simulator with_ff = make_sim(true), without_ff = make_sim(false);
  const double a1 = 0.02, a4 = 0.015;
  const Reference big = sine(n, with_ff.controller().dt_s(), 2.0, a1, a4);
  const std::vector<double> s_big = run(with_ff, big, n);
  const double e1_big = rms_error(s_big, big, 0, n / 2, n), e4_big = rms_error(s_big, big, 1, n / 2, n);
  EXPECT_LT(e1_big, 0.02 * a1 / std::sqrt(2.0));
  EXPECT_LT(e4_big, 0.02 * a4 / std::sqrt(2.0));
  const double b1 = 0.005, b4 = 0.00375;
  const Reference r = sine(n, with_ff.controller().dt_s(), 2.0, b1, b4);
  const std::vector<double> s_ff = run(with_ff, r, n), s_fb = run(without_ff, r, n);
  const double e1_ff = rms_error(s_ff, r, 0, n / 2, n), e4_ff = rms_error(s_ff, r, 1, n / 2, n);
  const double e1_fb = rms_error(s_fb, r, 0, n / 2, n), e4_fb = rms_error(s_fb, r, 1, n / 2, n);
  std::printf("2 Hz sine rms error: 20/15 mm with feed-forward %.3f / %.3f mm; 5/3.75 mm with feed-forward %.3f / "
              "%.3f mm, feedback alone %.3f / %.3f mm\n",
              1e3 * e1_big, 1e3 * e4_big, 1e3 * e1_ff, 1e3 * e4_ff, 1e3 * e1_fb, 1e3 * e4_fb);
  EXPECT_LT(e1_ff, 0.5 * e1_fb);
  EXPECT_LT(e4_ff, 0.5 * e4_fb);
  EXPECT_LT(e1_fb, 0.5 * b1 / std::sqrt(2.0));  // feedback alone still follows, if with lag
  EXPECT_LT(e4_fb, 0.5 * b4 / std::sqrt(2.0));
}

TEST(ClosedLoop, DeterministicAllocationFreeAndAccurateAgainstATenTimesFinerCoupledRun) {
  // The default scheme (exact spool, third-order Runge–Kutta for the rest, mass matrix and bias held per sample at the
  // predicted mid-point) against the reference: RK4 at 10× the sub-steps with the mechanism evaluated at every
  // stage.
  const int n = 2000;
  const SimulationParams defaults;
  const Simulator sim = make_sim(true);
  const Simulator reference =
      make_sim(true, 10 * defaults.plant_substeps, MechanismUpdate::kEveryStage, Integrator::kRk4);
  // 2 Hz, ±40 / ±25 mm: fast, but inside the soft limits, so that the supervisor's governor passes it through
  const Reference r = sine(n, sim.controller().dt_s(), 2.0, 0.04, 0.025);
  std::vector<double> a(2 * n), b(2 * n);
  SimulationLog la, lb;
  la.s_m = a.data();
  lb.s_m = b.data();
  std::size_t allocations = 1;
  {
    AllocationCounter counter;
    EXPECT_EQ(simulate(sim, n, r.s.data(), r.sd.data(), r.sdd.data(), la, nullptr), Status::kOk);
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(simulate(sim, n, r.s.data(), r.sd.data(), r.sdd.data(), lb, nullptr), Status::kOk);
  for (int k = 0; k < 2 * n; ++k) ASSERT_EQ(a[k], b[k]) << k;  // bit-identical
  const std::vector<double> c = run(reference, r, n);
  double worst = 0;
  for (int k = 0; k < 2 * n; ++k) worst = std::max(worst, std::abs(a[k] - c[k]));
  std::printf("default scheme vs 10x finer fully coupled run (2 Hz, 40/25 mm): max |ds| = %.3g m\n", worst);
  EXPECT_LT(worst, 1e-6);  // 1 µm on a 40 mm motion
}

// The default integrator against the one it replaced (RK4, the mechanism held per step), on steps, a fast large
// sine and a small 8 Hz sine: |Δs| ≤ 1 µm and |Δp| ≤ 0.5 bar over the whole run.
TEST(ClosedLoop, Rk3WithExactSpoolAgreesWithRk4) {
  const Simulator fast = make_sim(true);
  const Simulator rk4 = make_sim(true, SimulationParams{}.plant_substeps, MechanismUpdate::kEveryStep, Integrator::kRk4);
  const double dt = fast.controller().dt_s();
  const int n = 4000;
  const Reference cases[] = {steps(n, dt), sine(n, dt, 2.0, 0.020, 0.015), sine(n, dt, 8.0, 0.0015, 0.0015)};
  const char* names[] = {"steps", "2 Hz 20/15 mm", "8 Hz 1.5 mm"};
  for (int c = 0; c < 3; ++c) {
    const Reference& r = cases[c];
    std::vector<double> sa(2 * n), sb(2 * n), pa(4 * n), pb(4 * n);
    SimulationLog la, lb;
    la.s_m = sa.data(), la.pressure_pa = pa.data(), lb.s_m = sb.data(), lb.pressure_pa = pb.data();
    ASSERT_EQ(simulate(fast, n, r.s.data(), r.sd.data(), r.sdd.data(), la, nullptr), Status::kOk);
    ASSERT_EQ(simulate(rk4, n, r.s.data(), r.sd.data(), r.sdd.data(), lb, nullptr), Status::kOk);
    double ds = 0, dp = 0, motion = 0;
    for (int k = 0; k < 2 * n; ++k) ds = std::max(ds, std::abs(sa[k] - sb[k]));
    for (int k = 0; k < 4 * n; ++k) dp = std::max(dp, std::abs(pa[k] - pb[k]));
    for (int k = 0; k < 2 * n; ++k) motion = std::max(motion, std::abs(sb[k] - sb[k % 2]));
    std::printf("%s: max |ds| = %.3g m of %.3g m, max |dp| = %.3g bar\n", names[c], ds, motion, dp / 1e5);
    EXPECT_LT(ds, 1e-6) << names[c];
    EXPECT_LT(dp, 0.5e5) << names[c];
    EXPECT_GT(motion, 1e-3) << names[c];  // the runs move (steps of 4–5 mm, sines of 1.5–20 mm)
  }
}

TEST(Controller, RetuneWhileRunningIsBumpless) {
  Controller c;
  ControllerState st;
  MechanismData scratch;
  ControllerInputs in;
  in.p_meas = Eigen::Vector4d(90e5, 120e5, 90e5, 120e5);
  ControllerOutputs out;
  for (int k = 0; k < 300; ++k) {  // a lasting error builds up the integrals
    in.s_ref = Vector2(0.502, 0.499);
    in.s_meas = Vector2(0.5, 0.5);
    ASSERT_EQ(step(c, st, scratch, in, out), Status::kOk);
  }
  Controller same = c;
  ControllerState same_st = st;
  ControllerOutputs ref_out;
  ASSERT_EQ(step(same, same_st, scratch, in, ref_out), Status::kOk);  // what the old gains give next
  ControllerParams p = c.params();
  p.axis[0].position.kp *= 1.7;
  p.axis[1].position.ki *= 2.5;
  ASSERT_TRUE(c.retune(p, st).ok());
  ASSERT_EQ(step(c, st, scratch, in, out), Status::kOk);
  EXPECT_NEAR(out.force_demand(0), ref_out.force_demand(0), 1e-9 * std::abs(ref_out.force_demand(0)) + 1e-9);
  EXPECT_NEAR(out.force_demand(1), ref_out.force_demand(1), 1e-9 * std::abs(ref_out.force_demand(1)) + 1e-9);
  p.rate_hz = 4000;
  EXPECT_EQ(c.retune(p, st).field, "controller.rate_hz");
}

TEST(Controller, RefusesNonFiniteInputAndValidatesItsGains) {
  const Controller c;
  ControllerState st;
  MechanismData scratch;
  ControllerInputs in;
  in.s_ref = in.s_meas = Vector2(0.5, 0.5);
  ControllerOutputs out;
  EXPECT_EQ(step(c, st, scratch, in, out), Status::kOk);
  in.s_meas(1) = NAN;
  EXPECT_EQ(step(c, st, scratch, in, out), Status::kNonFiniteInput);
  ControllerParams p = ControllerParams::defaults();
  p.rate_hz = 500;
  Controller d;
  EXPECT_EQ(d.configure(ServoModel(), p).field, "controller.rate_hz");
  p = ControllerParams::defaults();
  p.axis[1].position.tau_s = 0;
  EXPECT_EQ(d.configure(ServoModel(), p).field, "controller.actuator4.tau_s");
  p = ControllerParams::defaults();
  p.axis[0].position.ki = -1.0;
  EXPECT_EQ(d.configure(ServoModel(), p).field, "controller.actuator1.ki");
}

}  // namespace
}  // namespace loadersim::test

namespace loadersim::test {
namespace {

// The summary's figures, reduced inside the loop, equal the same figures computed from the full log of the same
// run (two formulations); a batch gives each run exactly what the run alone gives, and a truth or an offset that
// differs changes its figures.
TEST(ClosedLoop, SummaryFiguresEqualTheLogsAndABatchEqualsItsRuns) {
  const Simulator sim = make_sim(true);
  const double dt = sim.controller().dt_s();
  const int n = 3000;
  const Reference r = sine(n, dt, 2.0, 0.01, 0.008);
  std::vector<double> s(2 * n), p(4 * n), power(n);
  std::vector<std::uint8_t> state(n);
  SimulationLog log;
  log.s_m = s.data();
  log.pressure_pa = p.data();
  log.supply_power_w = power.data();
  log.state = state.data();
  SimulationSummary sum;
  ASSERT_EQ(simulate(sim, n, r.s.data(), r.sd.data(), r.sdd.data(), log, nullptr, Scenario{}, &sum), Status::kOk);
  double sq[2] = {0, 0}, mx[2] = {0, 0}, peak = 0, energy = 0;
  int engaged = 0;
  for (int k = 0; k < n; ++k) {
    if (state[k] == static_cast<std::uint8_t>(MotionState::kEngaged)) {
      ++engaged;
      for (int i = 0; i < 2; ++i) {
        const double e = s[2 * k + i] - r.s[2 * k + i];
        sq[i] += e * e;
        mx[i] = std::max(mx[i], std::abs(e));
      }
    }
    for (int j = 0; j < 4; ++j) peak = std::max(peak, p[4 * k + j]);
    energy += power[k] * dt;
  }
  EXPECT_EQ(sum.samples, n);
  EXPECT_EQ(sum.engaged_samples, engaged);
  EXPECT_GT(engaged, n / 2);
  for (int i = 0; i < 2; ++i) {
    EXPECT_DOUBLE_EQ(sum.tracking_rms_m()(i), std::sqrt(sq[i] / engaged));
    EXPECT_DOUBLE_EQ(sum.tracking_max_m(i), mx[i]);
  }
  EXPECT_DOUBLE_EQ(sum.peak_pressure_pa, peak);
  EXPECT_NEAR(sum.mean_supply_power_w(), energy / (n * dt), 1e-9 * std::abs(energy / (n * dt)));

  // a batch of three: the default system, a heavier plant, an offset transducer
  SystemParams base;
  std::vector<SystemParams> systems(3, base);
  systems[1].truth.payload = 1.2;
  systems[2].truth.displacement_offset_m = Vector2(3e-4, -2e-4);  // a zero error left after commissioning
  std::vector<SimulationSummary> sums(3);
  std::vector<Status> st(3);
  std::vector<ConfigError> err(3);
  simulate_batch(systems.data(), 3, n, r.s.data(), r.sd.data(), r.sdd.data(), sums.data(), st.data(), err.data());
  for (int i = 0; i < 3; ++i) {
    ASSERT_FALSE(err[i]) << err[i].what();
    EXPECT_EQ(st[i], Status::kOk);
    Simulator one;
    ASSERT_TRUE(one.configure(systems[i]).ok());
    SimulationSummary alone;
    Scenario where_read;
    where_read.start_where_read = true;
    ASSERT_EQ(simulate(one, n, r.s.data(), r.sd.data(), r.sdd.data(), SimulationLog{}, nullptr, where_read, &alone),
              Status::kOk);
    EXPECT_EQ(sums[i].tracking_sq_sum_m2, alone.tracking_sq_sum_m2);
    EXPECT_EQ(sums[i].peak_pressure_pa, alone.peak_pressure_pa);
    EXPECT_EQ(sums[i].supply_energy_j, alone.supply_energy_j);
  }
  EXPECT_NE(sums[1].tracking_sq_sum_m2, sums[0].tracking_sq_sum_m2);
  // The controller tracks the measured length, so the true one sits off the reference by the offset: the error
  // becomes e0 − offset, and over whole periods of the sine its mean square grows by the offset's square. (The
  // batch starts each run where its transducers read the reference, so there is no step at t = 0.)
  for (int i = 0; i < 2; ++i) {
    const double off = systems[2].truth.displacement_offset_m(i);
    const double expect = std::pow(sums[0].tracking_rms_m()(i), 2) + off * off;
    EXPECT_NEAR(std::pow(sums[2].tracking_rms_m()(i), 2), expect, 0.05 * expect) << "axis " << i;
    // the loop's own error leaves the zero error out: as without the offset, but for the 0.3 mm shift of the
    // operating point
    EXPECT_NEAR(sums[2].servo_rms_m()(i), sums[0].servo_rms_m()(i), 0.05 * sums[0].servo_rms_m()(i)) << i;
    EXPECT_EQ(sums[0].servo_rms_m()(i), sums[0].tracking_rms_m()(i));  // no offset: the two are one
  }

  // a configuration error is reported for its run alone
  systems[1].truth.payload = -1.0;
  simulate_batch(systems.data(), 3, n, r.s.data(), r.sd.data(), r.sdd.data(), sums.data(), st.data(), err.data());
  EXPECT_TRUE(err[1]);
  EXPECT_NE(err[1].what().find("truth.payload"), std::string::npos) << err[1].what();
  EXPECT_EQ(sums[1].samples, 0);
  EXPECT_FALSE(err[0]);
  EXPECT_EQ(sums[0].samples, n);
}


// A plant failure ends the run, and every row after it says so: NaN in the numeric channels, the state and the
// fault word as they were; nothing is left as the caller's buffer held it.
TEST(ClosedLoop, APlantFailureEndsTheRunAndFillsEveryRowAfterIt) {
  const Simulator sim = make_sim(true);
  const int n = 2000, at = 1200;
  const Reference r = steps(n, sim.controller().dt_s());
  constexpr double kUnset = 12345.0;
  std::vector<double> s(2 * n, kUnset), valve(2 * n, kUnset), pressure(4 * n, kUnset), roll(n, kUnset),
      power(n, kUnset);
  std::vector<std::uint8_t> state(n, 0xAB);
  std::vector<std::uint32_t> faults(n, 0xABCDu);
  SimulationLog log;
  log.s_m = s.data(), log.valve = valve.data(), log.pressure_pa = pressure.data(), log.roll_rad = roll.data();
  log.supply_power_w = power.data(), log.state = state.data(), log.faults = faults.data();
  Scenario sc;
  sc.valve_nan_at = at;  // the command reaching valve 1 is corrupted from there on
  int failed = -2;
  SimulationSummary sum;
  const Status st = simulate(sim, n, r.s.data(), r.sd.data(), r.sdd.data(), log, &failed, sc, &sum);
  EXPECT_EQ(st, Status::kNonFiniteInput);
  EXPECT_EQ(failed, at);
  EXPECT_EQ(sum.failed_at, at);
  EXPECT_EQ(sum.samples, at);
  for (int k = 0; k < n; ++k) {
    const bool after = k >= at;
    for (int i = 0; i < 2; ++i) {
      EXPECT_EQ(std::isnan(s[2 * k + i]), after) << k;
      EXPECT_EQ(std::isnan(valve[2 * k + i]), after) << k;
    }
    for (int j = 0; j < 4; ++j) EXPECT_EQ(std::isnan(pressure[4 * k + j]), after) << k;
    EXPECT_EQ(std::isnan(roll[k]), after) << k;
    EXPECT_EQ(std::isnan(power[k]), after) << k;
    EXPECT_EQ(state[k], static_cast<std::uint8_t>(MotionState::kEngaged)) << k;  // it never left ENGAGED
    EXPECT_EQ(faults[k], 0u) << k;
    if (HasFailure()) break;  // one sample's report is enough
  }
}

// The plant alone under valve commands (simulate_open_loop): at rest with the valves at null it stays where it
// is (only the leakage moves it); a valve opened to extend extends it; a pose it cannot hold is reported as the
// failure of sample 0, every row NaN.
TEST(OpenLoop, ThePlantAloneRestsExtendsAndReportsAPoseItCannotHold) {
  const Simulator sim = make_sim(true);
  const int n = 1000;
  std::vector<double> valve(2 * n, 0.0), s(2 * n, 7.0), p(4 * n, 7.0);
  OpenLoopLog log;
  log.s_m = s.data(), log.pressure_pa = p.data();
  int failed = -2;
  const Plant& plant = sim.plant();
  PlantState x0;
  ASSERT_EQ(plant.rest_state(Vector2(0.5, 0.5), x0), Status::kOk);
  const Vector2 null_valve = x0.segment<2>(state::kSpool);  // the openings that hold the pose at rest
  for (int k = 0; k < n; ++k) valve[2 * k] = null_valve(0), valve[2 * k + 1] = null_valve(1);
  ASSERT_EQ(simulate_open_loop(sim, n, valve.data(), Vector2(0.5, 0.5), log, &failed), Status::kOk);
  EXPECT_EQ(failed, -1);
  EXPECT_NEAR(s[2 * (n - 1)], 0.5, 1e-6);
  EXPECT_NEAR(s[2 * (n - 1) + 1], 0.5, 1e-6);
  for (int k = 0; k < n; ++k) valve[2 * k] = null_valve(0) + 0.05;
  ASSERT_EQ(simulate_open_loop(sim, n, valve.data(), Vector2(0.5, 0.5), log, &failed), Status::kOk);
  EXPECT_GT(s[2 * (n - 1)], 0.5 + 1e-3);  // extends
  // a step that fails mid-run: the rows before it are kept, the rest are NaN
  std::vector<double> sd(2 * n, 7.0), f(2 * n, 7.0), w(n, 7.0), q(n, 7.0);
  log.s_dot_mps = sd.data(), log.force_n = f.data(), log.supply_power_w = w.data(), log.supply_flow_m3ps = q.data();
  valve[2 * 600] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(simulate_open_loop(sim, n, valve.data(), Vector2(0.5, 0.5), log, &failed), Status::kNonFiniteInput);
  EXPECT_EQ(failed, 600);
  for (int k = 0; k < n; ++k) {
    const bool after = k >= 600;
    ASSERT_EQ(std::isnan(s[2 * k]), after) << k;
    ASSERT_EQ(std::isnan(sd[2 * k + 1]), after) << k;
    ASSERT_EQ(std::isnan(f[2 * k]), after) << k;
    ASSERT_EQ(std::isnan(p[4 * k + 3]), after) << k;
    ASSERT_EQ(std::isnan(w[k]), after) << k;
    ASSERT_EQ(std::isnan(q[k]), after) << k;
  }
  valve[2 * 600] = null_valve(0) + 0.05;
  const Status bad = simulate_open_loop(sim, n, valve.data(), Vector2(0.05, 0.05), log, &failed);
  EXPECT_NE(bad, Status::kOk);
  EXPECT_EQ(failed, 0);
  for (int k = 0; k < 2 * n; ++k) ASSERT_TRUE(std::isnan(s[k])) << k;
  for (int k = 0; k < 4 * n; ++k) ASSERT_TRUE(std::isnan(p[k])) << k;
}

}  // namespace
}  // namespace loadersim::test
