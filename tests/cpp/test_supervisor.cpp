// Supervisor: every transition; the reference limits (clamped and counted, never passed on); each check trips
// on its fault and reacts as docs/safety.md says, within its bounds (park with |a(O_k)| ≤ 0.3 g; valves to
// null within one sample).
#include <limits>
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "loadersim/sim/simulator.hpp"

namespace loadersim::test {
namespace {

constexpr double kPi = 3.141592653589793;

struct Trace {
  std::vector<double> s, s_ref, valve;
  std::vector<std::uint8_t> state;
  std::vector<std::uint32_t> faults;
  SimulationSummary summary;
  Status status = Status::kOk;
  int n = 0;
  MotionState at(int k) const { return static_cast<MotionState>(state[k]); }
  int first(MotionState m, int from = 0) const {
    for (int k = from; k < n; ++k)
      if (at(k) == m) return k;
    return -1;
  }
};

struct Ref {
  std::vector<double> s, sd, sdd;
};

Ref sine_ref(int n, double dt, double a1, double a4, double f_hz) {
  Ref r{std::vector<double>(2 * n), std::vector<double>(2 * n), std::vector<double>(2 * n)};
  const double w = 2 * kPi * f_hz;
  for (int k = 0; k < n; ++k) {
    const double t = k * dt;
    r.s[2 * k] = 0.5 + a1 * std::sin(w * t), r.sd[2 * k] = a1 * w * std::cos(w * t),
            r.sdd[2 * k] = -a1 * w * w * std::sin(w * t);
    r.s[2 * k + 1] = 0.5 + a4 * std::sin(w * t), r.sd[2 * k + 1] = a4 * w * std::cos(w * t),
                r.sdd[2 * k + 1] = -a4 * w * w * std::sin(w * t);
  }
  return r;
}

Simulator make(const SupervisorParams& sp = SupervisorParams{}, const SensorParams& sensors = SensorParams{}) {
  Simulator sim;
  const ConfigError e = sim.configure(Plant(), Controller(), sensors, SimulationParams{}, sp);
  EXPECT_TRUE(e.ok()) << e.what();
  return sim;
}

Trace run(const Simulator& sim, const Ref& r, const Scenario& sc) {
  Trace out;
  out.n = static_cast<int>(r.s.size() / 2);
  out.s.resize(r.s.size());
  out.s_ref.resize(r.s.size());
  out.valve.resize(r.s.size());
  out.state.resize(out.n);
  out.faults.resize(out.n);
  SimulationLog log;
  log.s_m = out.s.data();
  log.s_ref_applied_m = out.s_ref.data();
  log.valve = out.valve.data();
  log.state = out.state.data();
  log.faults = out.faults.data();
  int failed = -1;
  out.status = simulate(sim, out.n, r.s.data(), r.sd.data(), r.sdd.data(), log, &failed, sc, &out.summary);
  return out;
}

// Largest |a(O_k)| over samples [from, to), from second differences of the forward problem on the true s.
double max_com_accel(const Simulator& sim, const Trace& r, int from, int to) {
  const Mechanism& m = sim.plant().mechanism();
  const double dt = sim.controller().dt_s();
  auto com = [&](int k) {
    MechanismData d;
    EXPECT_EQ(forward(m, d, Vector2(r.s[2 * k], r.s[2 * k + 1])), Status::kOk);
    return Eigen::Vector3d(d.origin + d.R * m.params().platform_com_m);
  };
  double worst = 0;
  for (int k = std::max(from, 1); k < std::min(to, r.n - 1); ++k)
    worst = std::max(worst, ((com(k + 1) - 2.0 * com(k) + com(k - 1)) / (dt * dt)).norm());
  return worst;
}

TEST(Supervisor, EngageFromParkedRampsToTheReferenceThenParksAndSwitchesOff) {
  const Simulator sim = make();
  const double dt = sim.controller().dt_s();
  const int n = 12000;  // 6 s
  Ref r = sine_ref(n, dt, 0.01, 0.008, 0.5);
  Scenario sc;
  sc.start = MotionState::kParked;
  sc.engage_at = 100;
  sc.park_at = 8000;
  sc.off_at = 11500;
  const Trace out = run(sim, r, sc);
  ASSERT_EQ(out.status, Status::kOk);
  EXPECT_EQ(out.at(50), MotionState::kParked);
  EXPECT_EQ(out.at(101), MotionState::kEngaging);
  const int engaged = out.first(MotionState::kEngaged);
  ASSERT_GT(engaged, 0);
  // phase 1 holds at park for the pressure-up time, then the ramp moves at the engage speed at most
  EXPECT_GE((engaged - 100) * dt, sim.supervisor().params().engage_pressure_time_s);
  for (int k = 101; k < engaged; ++k) {
    const double v = std::abs(out.s_ref[2 * k] - out.s_ref[2 * (k - 1)]) / dt;
    EXPECT_LE(v, sim.supervisor().params().engage_speed_mps + 1e-9) << k;
  }
  EXPECT_LT(engaged * dt, 2.0);  // bounded: pressure-up plus a 10 mm ramp
  // after engaging the reference is followed
  EXPECT_NEAR(out.s_ref[2 * 6000], r.s[2 * 6000], 1e-6);
  EXPECT_EQ(out.at(8001), MotionState::kParking);
  const int parked = out.first(MotionState::kParked, 8001);
  ASSERT_GT(parked, 0);
  EXPECT_LT((parked - 8000) * dt, 2.0);
  EXPECT_NEAR(out.s[2 * parked], sim.supervisor().park_lengths()(0), 0.5e-3);
  EXPECT_EQ(out.at(11501), MotionState::kOff);
  EXPECT_EQ(out.valve[2 * (n - 1)], 0.0);
  EXPECT_EQ(out.summary.report.faults, 0u);
}

TEST(Supervisor, ReferenceIsClampedToTheLimitsCountedAndNeverPassedOn) {
  const Simulator sim = make();
  const SupervisorParams& p = sim.supervisor().params();
  const double dt = sim.controller().dt_s();
  const int n = 4000;
  // 2 Hz, ±80 mm on actuator 1: beyond the soft limits and the velocity limit.
  Ref r = sine_ref(n, dt, 0.08, 0.005, 2.0);
  const Trace out = run(sim, r, Scenario{});
  ASSERT_EQ(out.status, Status::kOk);
  double vmax = 0, smax = 0, smin = 1;
  for (int k = 1; k < n; ++k) {
    smax = std::max(smax, out.s_ref[2 * k]);
    smin = std::min(smin, out.s_ref[2 * k]);
    vmax = std::max(vmax, std::abs(out.s_ref[2 * k] - out.s_ref[2 * k - 2]) / dt);
  }
  EXPECT_LE(smax, p.soft_max_m(0) + 1e-12);
  EXPECT_GE(smin, p.soft_min_m(0) - 1e-12);
  EXPECT_LE(vmax, p.velocity_limit_mps(0) + 1e-6);
  double amax = 0;
  for (int k = 2; k < n; ++k)
    amax = std::max(amax, std::abs(out.s_ref[2 * k] - 2 * out.s_ref[2 * k - 2] + out.s_ref[2 * k - 4]) / (dt * dt));
  EXPECT_LE(amax, p.accel_limit_mps2(0) * 1.001);  // the braking envelope is reached within the acceleration limit
  EXPECT_GT(out.summary.report.clamp_position[0] + out.summary.report.clamp_velocity[0], 100u);
  EXPECT_EQ(out.summary.report.clamp_position[1], 0u);  // the other axis stayed inside
  EXPECT_EQ(out.summary.report.faults, 0u);             // limiting is not a fault
}

TEST(Supervisor, NonFiniteReferenceIsRejectedAndParks) {
  const Simulator sim = make();
  const int n = 6000;
  Ref r = sine_ref(n, sim.controller().dt_s(), 0.01, 0.01, 1.0);
  r.s[2 * 1000] = std::nan("");
  const Trace out = run(sim, r, Scenario{});
  EXPECT_EQ(out.summary.report.reference_rejected, 1u);
  EXPECT_TRUE(out.faults[1000] & kFaultReferenceNonFinite);
  EXPECT_EQ(out.at(1000), MotionState::kParking);
  EXPECT_TRUE(std::isfinite(out.s_ref[2 * 1000]));
  EXPECT_GT(out.first(MotionState::kParked, 1000), 0);
  EXPECT_LE(max_com_accel(sim, out, 1000, n), 0.3 * 9.81);
}

TEST(Supervisor, FollowingErrorParksWithinTheAccelerationBound) {
  SupervisorParams sp;
  sp.following_error_m = 0.5e-3;  // tighter than a 6 Hz, 15 mm motion is followed; wide enough for a park
  const Simulator sim = make(sp);
  const double dt = sim.controller().dt_s();
  const int n = 8000;
  // the amplitude ramps in over 1 s, so the loop is engaged and moving when it loses track
  Ref r = sine_ref(n, dt, 0.015, 0.005, 6.0);
  for (int k = 0; k < n; ++k) {
    const double e = std::min(1.0, k * dt / 1.0);
    for (int i = 0; i < 2; ++i) r.s[2 * k + i] = 0.5 + e * (r.s[2 * k + i] - 0.5), r.sd[2 * k + i] *= e, r.sdd[2 * k + i] *= e;
  }
  const Trace out = run(sim, r, Scenario{});
  const int trip = out.first(MotionState::kParking);
  ASSERT_GT(trip, 100);
  EXPECT_TRUE(out.faults[trip] & kFaultFollowingError);
  const int parked = out.first(MotionState::kParked, trip);
  ASSERT_GT(parked, 0) << "state at end " << to_string(out.at(n - 1));
  EXPECT_LT((parked - trip) * dt, 3.0);
  // The platform cannot stop accelerating at the instant of the trip: the park starts at the measured position
  // and velocity with zero acceleration, and the servo takes the motion's own acceleration out within its
  // response time. Within those first 50 ms |a(O_k)| must stay of the motion's order (≤ 1.25× its peak before
  // the trip; measured 1.09×); after them the 0.3 g bound holds.
  const int settle = trip + static_cast<int>(0.05 / dt);
  const double before = max_com_accel(sim, out, trip - static_cast<int>(0.05 / dt), trip);
  const double transition = max_com_accel(sim, out, trip, settle);
  const double a = max_com_accel(sim, out, settle, parked);
  std::printf("park after following error: %.3f s; |a(O_k)| max %.2f before the trip, %.2f in the 50 ms after, "
              "%.3f m/s^2 then\n", (parked - trip) * dt, before, transition, a);
  EXPECT_LE(transition, std::max(1.25 * before, 0.3 * 9.81));
  EXPECT_LE(a, 0.3 * 9.81);
}

TEST(Supervisor, APositionStepInTheReferenceIsGovernedAndCounted) {
  const Simulator sim = make();
  const SupervisorParams& p = sim.supervisor().params();
  const double dt = sim.controller().dt_s();
  const int n = 2000;
  Ref r{std::vector<double>(2 * n, 0.5), std::vector<double>(2 * n), std::vector<double>(2 * n)};
  for (int k = 1000; k < n; ++k) r.s[2 * k] = 0.53;  // 30 mm step, no ṡ or s̈ to explain it
  const Trace out = run(sim, r, Scenario{});
  double vmax = 0;
  for (int k = 1; k < n; ++k) vmax = std::max(vmax, std::abs(out.s_ref[2 * k] - out.s_ref[2 * k - 2]) / dt);
  EXPECT_LE(vmax, p.velocity_limit_mps(0) + 1e-6);
  EXPECT_GT(out.summary.report.clamp_velocity[0] + out.summary.report.clamp_acceleration[0], 0u);
  EXPECT_NEAR(out.s_ref[2 * (n - 1)], 0.53, 1e-6);  // and it gets there
  EXPECT_EQ(out.at(n - 1), MotionState::kEngaged);
}

TEST(Supervisor, EngagingOntoAMovingReferenceHandsOverAndATimeoutParks) {
  const Simulator sim = make();
  const int n = 8000;
  const Ref r = sine_ref(n, sim.controller().dt_s(), 0.02, 0.015, 2.0);
  Scenario sc;
  sc.start = MotionState::kParked;
  sc.engage_at = 0;
  const Trace out = run(sim, r, sc);
  EXPECT_NE(out.first(MotionState::kEngaged), -1);
  EXPECT_EQ(out.summary.report.faults, 0u);
  SupervisorParams sp;
  sp.engage_timeout_s = 0.01;  // far too short for a 10 mm ramp at 0.05 m/s
  const Simulator quick = make(sp);
  Ref far = sine_ref(n, quick.controller().dt_s(), 0.0, 0.0, 1.0);
  for (int k = 0; k < n; ++k) far.s[2 * k] = 0.51;
  const Trace t2 = run(quick, far, sc);
  const int parking = t2.first(MotionState::kParking);
  ASSERT_GT(parking, 0);
  EXPECT_TRUE(t2.faults[parking] & kFaultEngageTimeout);
}

TEST(Supervisor, DisplacementOutOfRangeAndNonFiniteReadingsHold) {
  SensorParams sensors;
  sensors.displacement_offset_m(1) = 0.2;  // reads beyond the end stop
  const Simulator bad = make(SupervisorParams{}, sensors);
  const int n = 1000;
  const Ref r = sine_ref(n, bad.controller().dt_s(), 0.0, 0.0, 1.0);
  const Trace a = run(bad, r, Scenario{});
  EXPECT_TRUE(a.faults[0] & kFaultDisplacementRange);
  EXPECT_EQ(a.at(0), MotionState::kHold);
  const Simulator sim = make();
  Scenario sc;
  sc.sensor_nan_at = 300;
  const Trace b = run(sim, r, sc);
  EXPECT_TRUE(b.faults[300] & kFaultInputNonFinite);
  EXPECT_EQ(b.at(300), MotionState::kHold);
  EXPECT_EQ(b.valve[2 * 301], 0.0);
}

TEST(Supervisor, PressureAboveTheWorkingLimitParks) {
  SupervisorParams sp;
  sp.pressure_limit_pa = 110e5;  // below the rod-side rest pressure (≈ 125 bar): trips at once, loop intact
  const Simulator sim = make(sp);
  const int n = 6000;
  const Trace out = run(sim, sine_ref(n, sim.controller().dt_s(), 0.01, 0.0, 1.0), Scenario{});
  EXPECT_TRUE(out.faults[0] & kFaultPressureHigh);
  EXPECT_EQ(out.at(0), MotionState::kParking);
  EXPECT_NE(out.first(MotionState::kParked), -1);
}

TEST(Supervisor, ImplausiblePressureReadingHolds) {
  SensorParams sensors;
  sensors.pressure_offset_pa(0) = 200e5;  // a transducer reading 200 bar high: the force loop cannot be trusted
  const Simulator sim = make(SupervisorParams{}, sensors);
  const int n = 2000;
  const Trace out = run(sim, sine_ref(n, sim.controller().dt_s(), 0.0, 0.0, 1.0), Scenario{});
  EXPECT_TRUE(out.faults[0] & kFaultPressureRange);
  EXPECT_EQ(out.at(0), MotionState::kHold);
  EXPECT_EQ(out.valve[2 * 1], 0.0);
}

TEST(Supervisor, SupplyLossNullsTheValvesWithinOneSample) {
  const Simulator sim = make();
  const int n = 4000;
  Scenario sc;
  sc.supply_lost_at = 1000;
  const Trace out = run(sim, sine_ref(n, sim.controller().dt_s(), 0.02, 0.01, 1.0), sc);
  const int hold = out.first(MotionState::kHold);
  ASSERT_GE(hold, 1000);
  EXPECT_LE(hold, 1001);  // detected at the next measurement
  EXPECT_TRUE(out.faults[hold] & kFaultSupplyLost);
  for (int k = hold + 1; k < n; ++k) ASSERT_EQ(out.valve[2 * k], 0.0) << k;  // null from the next sample on
  // on trapped oil the platform creeps with the valve null leakage only: well under 1 mm in 1.5 s
  const double creep = std::max(std::abs(out.s[2 * (n - 1)] - out.s[2 * hold]), std::abs(out.s[2 * (n - 1) + 1] - out.s[2 * hold + 1]));
  std::printf("creep on trapped oil after supply loss: %.3f mm in %.2f s\n", 1e3 * creep, (n - 1 - hold) * 5e-4);
  EXPECT_LT(creep, 1e-3);
}

TEST(Supervisor, DisplacementSensorFaultsHold) {
  const Simulator sim = make();
  const int n = 3000;
  const Ref r = sine_ref(n, sim.controller().dt_s(), 0.02, 0.01, 1.0);
  Scenario jump;
  jump.sensor_jump_at = 800;
  const Trace a = run(sim, r, jump);
  EXPECT_EQ(a.at(800), MotionState::kHold);
  EXPECT_TRUE(a.faults[800] & kFaultDisplacementRate);
  Scenario stuck;
  stuck.sensor_stuck_at = 800;
  stuck.stuck_axis = 1;
  const Trace b = run(sim, r, stuck);
  const int hold = b.first(MotionState::kHold);
  ASSERT_GT(hold, 800);
  EXPECT_TRUE(b.faults[hold] & kFaultDisplacementStuck);
  std::printf("stuck reading detected after %d samples\n", hold - 800);
  EXPECT_LE(hold - 800, sim.supervisor().params().stuck_samples + 20);  // the valve drives throughout here
}

TEST(Supervisor, OverrunParksAndFaultsStayLatchedUntilResetWhileParked) {
  const Simulator sim = make();
  const int n = 12000;
  Scenario sc;
  sc.overrun_at = 500;
  sc.engage_at = 3000;   // refused: faults latched
  sc.reset_at = 9000;    // accepted once parked
  const Trace out = run(sim, sine_ref(n, sim.controller().dt_s(), 0.01, 0.0, 0.5), sc);
  EXPECT_EQ(out.at(500), MotionState::kParking);
  EXPECT_TRUE(out.faults[500] & kFaultOverrun);
  const int parked = out.first(MotionState::kParked, 500);
  ASSERT_GT(parked, 0);
  ASSERT_LT(parked, 3000);
  EXPECT_EQ(out.at(3001), MotionState::kParked);  // engage refused with a latched fault
  EXPECT_NE(out.faults[8999], 0u);
  EXPECT_EQ(out.faults[9000], 0u);  // reset while parked clears the word
}

TEST(Supervisor, AParkAtSpeedTowardsAnEndStopStopsShortOfIt) {
  // A fault while the platform runs towards its end stop faster than the gentle park could stop in the room
  // left: the park brakes harder (up to the acceleration limit) and stays short of the cushion.
  const Simulator sim = make();
  const SupervisorParams& p = sim.supervisor().params();
  const double dt = sim.controller().dt_s();
  const int n = 6000;
  // actuator 1 ramps up at 0.5 m/s from the middle; the overrun trips 8 mm before the soft maximum, where the
  // gentle park (≈ 1.5 m/s²) would need 85 mm to stop and 68 mm are left to the cushion
  Ref r{std::vector<double>(2 * n), std::vector<double>(2 * n), std::vector<double>(2 * n)};
  for (int k = 0; k < n; ++k) {
    const double t = k * dt, v = 0.5;
    r.s[2 * k] = std::min(0.5 + v * t, p.soft_max_m(0)), r.sd[2 * k] = r.s[2 * k] < p.soft_max_m(0) ? v : 0.0;
    r.s[2 * k + 1] = 0.5;
  }
  Scenario sc;
  sc.overrun_at = static_cast<int>((p.soft_max_m(0) - 0.008 - 0.5) / 0.5 / dt);
  const Trace out = run(sim, r, sc);
  EXPECT_EQ(out.at(sc.overrun_at), MotionState::kParking);
  double peak_ref = 0, peak_s = 0;
  for (int k = 0; k < n; ++k) peak_ref = std::max(peak_ref, out.s_ref[2 * k]), peak_s = std::max(peak_s, out.s[2 * k]);
  const double end_stop = sim.plant().mechanism().params().end_stop_max_m(0);
  const double cushion = sim.plant().params().cylinder[0].cushion_length_m;
  EXPECT_LE(peak_ref, end_stop - cushion - 0.005 + 1e-12);
  EXPECT_LT(peak_s, end_stop - cushion);  // clear of the end stop and its cushion
  std::printf("park at 0.5 m/s towards the end stop: peak s1 %.4f m (end stop %.3f m, cushion from %.3f m)\n", peak_s,
              end_stop, end_stop - cushion);
  EXPECT_NE(out.first(MotionState::kParked, sc.overrun_at), -1);
}

TEST(Supervisor, ParkDuringEngageHoldCommandAndOffFromHold) {
  const Simulator sim = make();
  const int n = 8000;
  const Ref r = sine_ref(n, sim.controller().dt_s(), 0.01, 0.008, 0.5);
  Scenario a;  // park requested while still engaging
  a.start = MotionState::kParked;
  a.engage_at = 10;
  a.park_at = 500;  // inside the 0.5 s pressure-up phase
  const Trace ta = run(sim, r, a);
  EXPECT_EQ(ta.at(499), MotionState::kEngaging);
  EXPECT_EQ(ta.at(500), MotionState::kParking);
  EXPECT_NE(ta.first(MotionState::kParked, 500), -1);
  Scenario b;  // operator hold while engaged, then off from HOLD: a hold latches no fault
  b.hold_at = 1000;
  b.off_at = 3000;
  b.engage_at = 2000;  // refused in HOLD: only OFF leaves it
  const Trace tb = run(sim, r, b);
  EXPECT_EQ(tb.at(999), MotionState::kEngaged);
  EXPECT_EQ(tb.at(1000), MotionState::kHold);
  EXPECT_EQ(tb.valve[2 * 1001], 0.0);
  EXPECT_EQ(tb.at(2001), MotionState::kHold);
  EXPECT_EQ(tb.at(3000), MotionState::kOff);
  EXPECT_EQ(tb.at(n - 1), MotionState::kOff);
  EXPECT_EQ(tb.faults[n - 1], 0u);
  Scenario c;  // a latched fault, parked, switched off: a reset in OFF clears it
  c.overrun_at = 200;
  c.off_at = 5000;
  c.reset_at = 6000;
  const Trace tc = run(sim, r, c);
  EXPECT_EQ(tc.at(4999), MotionState::kParked);
  EXPECT_EQ(tc.at(5000), MotionState::kOff);
  EXPECT_NE(tc.faults[5999] & kFaultOverrun, 0u);  // still latched in OFF until the reset
  EXPECT_EQ(tc.faults[6000], 0u);
  EXPECT_EQ(tc.at(n - 1), MotionState::kOff);
}

TEST(Supervisor, ValidatesItsParameters) {
  Supervisor s;
  SupervisorParams p;
  p.soft_max_m = Vector2(0.70, 0.55);  // beyond actuator 1's end stop
  EXPECT_EQ(s.configure(Controller(), p).field, "supervisor.soft_max_m[0]");
  p = SupervisorParams{};
  p.soft_max_m = Vector2(0.55, 0.52);  // inside the workspace
  EXPECT_EQ(s.configure(Controller(), p).field, "supervisor.soft_max_m[0]");
  p = SupervisorParams{};
  p.overrun_budget_s = -1;
  EXPECT_EQ(s.configure(Controller(), p).field, "supervisor.overrun_budget_s");
  p = SupervisorParams{};
  p.displacement_margin_m = -0.5;
  EXPECT_EQ(s.configure(Controller(), p).field, "supervisor.displacement_margin_m");
  p = SupervisorParams{};
  p.supply_min_pa = -1;
  EXPECT_EQ(s.configure(Controller(), p).field, "supervisor.supply_min_pa");
  p = SupervisorParams{};
  p.accel_limit_mps2 = Vector2(0.5, 0.5);  // below the park acceleration: still valid, the park uses its own
  EXPECT_TRUE(s.configure(Controller(), p).ok());
  p = SupervisorParams{};
  p.following_error_m = 0;
  EXPECT_EQ(s.configure(Controller(), p).field, "supervisor.following_error_m");
}

// Commissioning: the soft limits may pass the end stops only by end_stop_overtravel_m, itself at most 5 mm.
TEST(Supervisor, SoftLimitsPastTheEndStopsOnlyWithTheCommissioningOvertravel) {
  const Controller controller;
  const MechanismParams& mp = controller.model().mechanism().params();
  SupervisorParams p;
  p.soft_limits = SoftLimits::kExplicit;
  p.soft_min_m = mp.end_stop_min_m - Vector2::Constant(0.002);
  p.soft_max_m = mp.end_stop_max_m + Vector2::Constant(0.002);
  Supervisor sup;
  ConfigError e = sup.configure(controller, p);
  EXPECT_EQ(e.field, "supervisor.soft_min_m[0]");
  EXPECT_NE(e.message.find("inside the end stops"), std::string::npos) << e.message;
  p.end_stop_overtravel_m = 0.002;
  EXPECT_TRUE(sup.configure(controller, p).ok());
  p.end_stop_overtravel_m = 0.0015;  // 2 mm past, 1.5 mm allowed
  e = sup.configure(controller, p);
  EXPECT_EQ(e.field, "supervisor.soft_min_m[0]");
  EXPECT_NE(e.message.find("end_stop_overtravel_m"), std::string::npos) << e.message;
  for (const double bad : {0.006, -0.001, std::numeric_limits<double>::quiet_NaN()}) {
    p.end_stop_overtravel_m = bad;
    EXPECT_EQ(sup.configure(controller, p).field, "supervisor.end_stop_overtravel_m") << bad;
  }
}

// Soft limits are derived from the workspace, or given; a number is never silently replaced, and 0 is a length.
TEST(Supervisor, SoftLimitsAreDerivedOrGivenNeverBothAndZeroIsNoDefault) {
  const Controller controller;
  const Matrix2& ws = controller.model().mechanism().workspace_lengths();
  Supervisor sup;
  SupervisorParams p;  // workspace, 2 mm
  ASSERT_TRUE(sup.configure(controller, p).ok());
  for (int i = 0; i < 2; ++i) {
    EXPECT_DOUBLE_EQ(sup.params().soft_min_m(i), ws(i, 0) - 0.002);
    EXPECT_DOUBLE_EQ(sup.params().soft_max_m(i), ws(i, 1) + 0.002);
  }
  EXPECT_EQ(sup.params().soft_limits, SoftLimits::kExplicit);  // params() holds the numbers in use
  Supervisor again;
  EXPECT_TRUE(again.configure(controller, sup.params()).ok());  // and configure the same again
  p.soft_margin_m = 0.001;
  ASSERT_TRUE(sup.configure(controller, p).ok());
  EXPECT_DOUBLE_EQ(sup.params().soft_max_m(1), ws(1, 1) + 0.001);
  p.soft_margin_m = 0.03;
  EXPECT_EQ(sup.configure(controller, p).field, "supervisor.soft_margin_m");
  p.soft_margin_m = 0.002;
  p.soft_max_m(1) = 0.55;  // a number with the workspace rule: refused, not ignored
  ConfigError e = sup.configure(controller, p);
  EXPECT_EQ(e.field, "supervisor.soft_max_m[1]");
  EXPECT_NE(e.message.find("\"explicit\""), std::string::npos) << e.message;
  p.soft_limits = SoftLimits::kExplicit;  // explicit, with soft_min_m left at 0: a length of 0 m, refused
  p.soft_max_m = Vector2(ws(0, 1) + 0.002, ws(1, 1) + 0.002);
  e = sup.configure(controller, p);
  EXPECT_EQ(e.field, "supervisor.soft_min_m[0]");
  EXPECT_NE(e.message.find("inside the end stops"), std::string::npos) << e.message;
  p.soft_min_m = Vector2(ws(0, 0) - 0.002, ws(1, 0) - 0.002);
  EXPECT_TRUE(sup.configure(controller, p).ok());
}

// The I/O layer subtracts the calibration: with the transducers reading exactly that zero, the loop runs as with
// none (but for the quantisation of the raw readings); a zero error beyond it shifts the true lengths by it.
TEST(Supervisor, TheCalibrationIsSubtractedAndTheZeroErrorLeftIsFelt) {
  const Ref r = sine_ref(4000, Controller().dt_s(), 0.004, 0.003, 1.0);
  SensorParams offset;
  offset.displacement_offset_m = Vector2(4e-4, -3e-4);
  auto mean_error = [&](const SensorParams& s, const Vector2& calibration) {
    Simulator sim;
    EXPECT_TRUE(sim.configure(Plant(), Controller(), s, SimulationParams{}, SupervisorParams{}, calibration).ok());
    EXPECT_EQ(sim.zero_error_m(), s.displacement_offset_m - calibration);
    std::vector<double> s_true(r.s.size());
    SimulationLog log;
    log.s_m = s_true.data();
    Scenario where_read;
    where_read.start_where_read = true;
    EXPECT_EQ(simulate(sim, 4000, r.s.data(), r.sd.data(), r.sdd.data(), log, nullptr, where_read), Status::kOk);
    Vector2 m = Vector2::Zero();
    for (int k = 2000; k < 4000; ++k)
      for (int i = 0; i < 2; ++i) m(i) += (s_true[2 * k + i] - r.s[2 * k + i]) / 2000.0;
    return m;
  };
  const Vector2 none = mean_error(SensorParams{}, Vector2::Zero());
  const Vector2 calibrated = mean_error(offset, offset.displacement_offset_m);
  const Vector2 felt = mean_error(offset, Vector2::Zero());
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(calibrated(i), none(i), 1e-6) << i;
    EXPECT_NEAR(felt(i) - none(i), -offset.displacement_offset_m(i), 2e-6) << i;
  }
}

}  // namespace
}  // namespace loadersim::test
