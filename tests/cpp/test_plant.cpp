// Plant physics: hydraulic ring frequency against ωh² = βe/m·(A1²/V1 + A2²/V2); steady piston speed against the
// orifice law; end stops and relief hold; cavitation floor; the power balance (supply = mechanical + losses);
// determinism and allocation-free stepping.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "alloc_guard.hpp"
#include "loadersim/plant/plant.hpp"

namespace loadersim::test {
namespace {

constexpr double kPi = 3.141592653589793;

Plant make_plant(const HydraulicParams& h) {
  Plant p;
  const ConfigError e = p.configure(Mechanism(), h);
  EXPECT_TRUE(e.ok()) << e.what();
  return p;
}

HydraulicParams frictionless() {
  HydraulicParams h;
  for (auto& c : h.cylinder) {
    c.coulomb_n = c.static_n = 0.0;
    c.viscous_nspm = 0.0;
  }
  return h;
}

PlantState at_rest(const Plant& plant, const Vector2& s) {
  PlantState x;
  EXPECT_EQ(plant.rest_state(s, x), Status::kOk);
  return x;
}

TEST(Plant, DefaultsAreValidAndMeetTheFrequencyTargets) {
  const Plant plant;
  // Middle position, nominal payload: the mass matrix is diagonal (docs/kinematics.md), so each axis rings
  // on its own diagonal mass. Target: ≥ 30 Hz each; valve −90° ≥ 3× that.
  MechanismData d;
  ASSERT_EQ(inverse_dynamics(plant.mechanism(), d, plant.mechanism().neutral_lengths(), Vector2::Zero(),
                             Vector2::Zero()),
            Status::kOk);
  for (int i = 0; i < 2; ++i) {
    const double fh = plant.natural_frequency_rad(i, plant.mechanism().neutral_lengths()(i), d.M(i, i)) / (2 * kPi);
    EXPECT_GE(fh, 30.0) << "actuator " << i;
    EXPECT_GE(plant.params().valve[i].bandwidth_hz, 3.0 * fh) << "actuator " << i;
  }
}

TEST(Plant, RestStateIsAtRest) {
  const Plant plant;
  for (const Vector2& s : {Vector2(0.5, 0.5), Vector2(0.55, 0.53), Vector2(0.47, 0.46)}) {
    const PlantState x = at_rest(plant, s);
    PlantData data;
    PlantState xd;
    PlantInputs in;
    in.valve = x.segment<2>(state::kSpool);  // hold the spool where the rest state needs it
    ASSERT_EQ(derivatives(plant, data, x, in, xd), Status::kOk);
    EXPECT_LT(xd.segment<2>(state::kSDot).norm(), 1e-6) << s.transpose();          // no acceleration
    EXPECT_LT(xd.segment<4>(state::kP).cwiseAbs().maxCoeff(), 1.0) << s.transpose();  // Pa/s: pressures steady
  }
}

// Period of a decaying oscillation from its zero crossings (linear interpolation), s.
double period_from_crossings(const std::vector<double>& t, const std::vector<double>& y) {
  std::vector<double> crossings;
  for (std::size_t k = 1; k < y.size(); ++k)
    if ((y[k - 1] < 0) != (y[k] < 0)) crossings.push_back(t[k - 1] + (t[k] - t[k - 1]) * y[k - 1] / (y[k - 1] - y[k]));
  EXPECT_GE(crossings.size(), 8u);
  return 2.0 * (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
}

TEST(PlantPhysics, RingFrequencyAfterAValvePulseMatchesTheOilSpringFormula) {
  // Actuator 1 at mid-stroke, pitch only (mass matrix diagonal there), no Coulomb/viscous friction so that
  // the oil springs and the mass are what rings.
  const Plant plant = make_plant(frictionless());
  const Vector2 s0(plant.retracted_length_m()(0) + 0.5 * plant.stroke_m()(0), 0.5);
  PlantState x = at_rest(plant, s0);
  PlantData data;
  PlantInputs in;
  const Vector2 hold = x.segment<2>(state::kSpool);
  const double dt = 1e-4;
  std::vector<double> t, y;
  for (int k = 0; k < 3000; ++k) {
    in.valve = hold;
    if (k < 20) in.valve(0) += 0.02;  // 2 ms pulse
    ASSERT_EQ(step(plant, data, x, in, dt, 4), Status::kOk);
    t.push_back((k + 1) * dt);
    y.push_back(x(state::kP));  // cap-side pressure rings with the piston
  }
  // Detrend by the mean of the second half and drop the pulse.
  std::vector<double> tt(t.begin() + 200, t.end()), yy(y.begin() + 200, y.end());
  double mean = 0;
  for (std::size_t k = yy.size() / 2; k < yy.size(); ++k) mean += yy[k];
  mean /= static_cast<double>(yy.size() - yy.size() / 2);
  for (double& v : yy) v -= mean;
  const double f_measured = 1.0 / period_from_crossings(tt, yy);
  MechanismData d;
  ASSERT_EQ(inverse_dynamics(plant.mechanism(), d, s0, Vector2::Zero(), Vector2::Zero()), Status::kOk);
  ASSERT_LT(std::abs(d.M(0, 1)), 1e-6 * d.M(0, 0));
  const double f_formula = plant.natural_frequency_rad(0, s0(0), d.M(0, 0)) / (2 * kPi);
  EXPECT_NEAR(f_measured, f_formula, 0.05 * f_formula) << "measured " << f_measured << " Hz, formula " << f_formula;
  RecordProperty("ring_measured_hz", std::to_string(f_measured));
  RecordProperty("ring_formula_hz", std::to_string(f_formula));
  std::printf("ring frequency: measured %.3f Hz, formula %.3f Hz\n", f_measured, f_formula);
}

TEST(PlantPhysics, SteadyPistonSpeedFollowsTheOrificeLaw) {
  // Constant opening u on actuator 1 from rest: once the transient has died, the speed satisfies
  //   Kv·u·√(PS − p1) + leak = A1·v + q_il,  Kv·u·√(p2 − PT) + leak = A2·v + q_il,
  //   A1·p1 − A2·p2 = F_load + F_friction(v),
  // with F_load the inverse-dynamics force of the motion at that instant. Solved here by Newton, independently
  // of the plant's code path.
  const Plant plant;
  const HydraulicParams& h = plant.params();
  PlantState x = at_rest(plant, Vector2(0.46, 0.5));
  PlantData data;
  PlantInputs in;
  const double u = 0.3;
  in.valve = Vector2(u, x(state::kSpool + 1));
  const double dt = 1e-4;
  while (x(state::kS) < 0.50) ASSERT_EQ(step(plant, data, x, in, dt, 4), Status::kOk);
  const Vector2 s = x.segment<2>(state::kS), sd = x.segment<2>(state::kSDot), sdd = data.mech.s_ddot;
  MechanismData md;
  ASSERT_EQ(inverse_dynamics(plant.mechanism(), md, s, sd, sdd), Status::kOk);
  const double F_load = md.F(0);
  const double A1 = plant.area_cap_m2()(0), A2 = plant.area_rod_m2()(0), kv = plant.valve_gain()(0);
  const double PS = h.supply.supply_pressure_pa, PT = h.supply.tank_pressure_pa;
  const double kc = h.valve[0].null_leakage_m3ps_pa, cil = h.cylinder[0].internal_leakage_m3ps_pa;
  const CylinderParams& c = h.cylinder[0];
  auto friction = [&](double v) {
    return (c.coulomb_n + (c.static_n - c.coulomb_n) * std::exp(-std::pow(v / c.stribeck_velocity_mps, 2))) *
               std::tanh(v / c.friction_smoothing_mps) +
           c.viscous_nspm * v;
  };
  // Unknowns (v, p1, p2); residuals of the three equations; Newton with a numerical Jacobian.
  Eigen::Vector3d z(sd(0), x(state::kP), x(state::kP + 1));
  auto residual = [&](const Eigen::Vector3d& q) {
    const double v = q(0), p1 = q(1), p2 = q(2);
    return Eigen::Vector3d(kv * u * std::sqrt(PS - p1) + kc * (PS - p1) - kc * (p1 - PT) - A1 * v - cil * (p1 - p2),
                           kv * u * std::sqrt(p2 - PT) - kc * (PS - p2) + kc * (p2 - PT) - A2 * v + cil * (p1 - p2),
                           (A1 * p1 - A2 * p2 - F_load - friction(v)) * 1e-9);
  };
  for (int it = 0; it < 30; ++it) {
    Eigen::Matrix3d J;
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector3d e = Eigen::Vector3d::Zero();
      e(k) = k == 0 ? 1e-7 : 1.0;
      J.col(k) = (residual(z + e) - residual(z - e)) / (2 * e(k));
    }
    z -= J.lu().solve(residual(z));
  }
  EXPECT_NEAR(sd(0), z(0), 0.01 * z(0)) << "simulated " << sd(0) << " m/s, orifice law " << z(0) << " m/s";
  std::printf("steady speed: simulated %.5f m/s, orifice law %.5f m/s\n", sd(0), z(0));
  EXPECT_NEAR(x(state::kP), z(1), 0.01 * PS);
}

TEST(PlantPhysics, EndStopHoldsTheActuatorFullyOpen) {
  // Valve 4 fully open to extend: the piston meets its end stop and stays there, penetrating by
  // (A1·p1 − A2·p2 − F_load)/k with p1 → PS and p2 → PT, far below the relief pressure.
  const Plant plant;
  PlantState x = at_rest(plant, Vector2(0.5, 0.5));
  PlantData data;
  PlantInputs in;
  in.valve = Vector2(x(state::kSpool), 1.0);
  double p_max = 0, p_min = 1e300, v_max = 0;
  for (int k = 0; k < 20000; ++k) {
    ASSERT_EQ(step(plant, data, x, in, 1e-4, 4), Status::kOk);
    p_max = std::max(p_max, x.segment<4>(state::kP).maxCoeff());
    p_min = std::min(p_min, x.segment<4>(state::kP).minCoeff());
    v_max = std::max(v_max, std::abs(x(state::kSDot + 1)));
  }
  const HydraulicParams& h = plant.params();
  const double end = plant.retracted_length_m()(1) + plant.stroke_m()(1);
  EXPECT_NEAR(x(state::kSDot + 1), 0.0, 1e-4);
  EXPECT_NEAR(x(state::kP + 2), h.supply.supply_pressure_pa, 0.01 * h.supply.supply_pressure_pa);
  EXPECT_NEAR(x(state::kP + 3), h.supply.tank_pressure_pa, 0.5e5);
  MechanismData md;
  ASSERT_EQ(inverse_dynamics(plant.mechanism(), md, x.segment<2>(state::kS), Vector2::Zero(), Vector2::Zero()),
            Status::kOk);
  const double push = plant.area_cap_m2()(1) * x(state::kP + 2) - plant.area_rod_m2()(1) * x(state::kP + 3) - md.F(1);
  const double penetration = x(state::kS + 1) - end;
  EXPECT_NEAR(penetration, push / h.cylinder[1].end_stop_stiffness_npm, 0.02 * penetration);
  EXPECT_LT(penetration, 0.003);  // millimetres, not the oil spring
  // The impact compresses a chamber past the supply pressure for a moment; the relief valve holds it within
  // the flow it must pass (at most A1·v at impact) over its gain.
  EXPECT_LE(p_max, h.supply.relief_pressure_pa + plant.area_cap_m2()(1) * v_max / h.supply.relief_gain_m3ps_pa);
  EXPECT_GE(p_min, h.supply.vapour_pressure_pa);
}

TEST(PlantPhysics, ReliefCapsThePressureWhenAFastPistonIsStoppedAndCavitationIsFloored) {
  // Actuator 1 moving out at 0.6 m/s when the valve closes: the rod side is compressed, the cap side opens.
  auto run = [](double relief_gain, double& p_peak, double& p_floor) {
    HydraulicParams h;
    h.supply.relief_gain_m3ps_pa = relief_gain;
    const Plant plant = make_plant(h);
    PlantState x = at_rest(plant, Vector2(0.5, 0.5));
    x(state::kSDot) = 0.6;
    PlantData data;
    PlantInputs in;
    in.valve = Vector2(0.0, x(state::kSpool + 1));
    p_peak = 0;
    p_floor = 1e300;
    for (int k = 0; k < 1000; ++k) {
      ASSERT_EQ(step(plant, data, x, in, 1e-4, 8), Status::kOk);
      p_peak = std::max(p_peak, x(state::kP + 1));
      p_floor = std::min(p_floor, x(state::kP));
    }
  };
  double peak, floor, peak_no_relief, floor_no_relief;
  run(HydraulicParams{}.supply.relief_gain_m3ps_pa, peak, floor);
  run(0.0, peak_no_relief, floor_no_relief);
  const SupplyParams sp;
  // Relief flow at the peak is at most A2·v: the overshoot above the cracking pressure is ≤ A2·v/K_rv.
  const double a2 = 0.25 * kPi * (0.05 * 0.05 - 0.028 * 0.028);
  EXPECT_LE(peak, sp.relief_pressure_pa + a2 * 0.6 / sp.relief_gain_m3ps_pa);
  EXPECT_GT(peak_no_relief, peak + 20e5);  // without the relief valve the spike is much higher
  EXPECT_GE(floor, sp.vapour_pressure_pa);
  EXPECT_LT(floor, 1.0e5);  // the cap side did cavitate: the floor was exercised
}

TEST(PlantPhysics, SupplyPowerEqualsMechanicalPowerPlusLosses) {
  // Over a run with both valves moving: ∫P_supply = Δ(kinetic + potential energy) + ∫(valve, leakage, relief,
  // friction, end-stop losses + compression power). The terms are computed separately in the plant; the
  // mechanical energy comes from the mass matrix and the forward problem.
  const Plant plant;
  PlantState x = at_rest(plant, Vector2(0.5, 0.5));
  const Vector2 hold = x.segment<2>(state::kSpool);
  PlantData data;
  PlantInputs in;
  const Mechanism& m = plant.mechanism();
  auto energy = [&](const PlantState& st) {
    MechanismData md;
    EXPECT_EQ(inverse_dynamics(m, md, st.segment<2>(state::kS), st.segment<2>(state::kSDot), Vector2::Zero()),
              Status::kOk);
    const Vector2 sd = st.segment<2>(state::kSDot);
    const double z_com = (md.origin + md.R * m.params().platform_com_m).z();
    return 0.5 * sd.dot(md.M * sd) + m.params().platform_mass_kg * m.params().gravity_mps2 * z_com;
  };
  const double E0 = energy(x);
  const double dt = 1e-4;
  double supplied = 0, lost = 0, throughput = 0;
  PlantState xd;
  in.valve = hold;
  ASSERT_EQ(derivatives(plant, data, x, in, xd), Status::kOk);
  auto losses = [](const PlantData& d) {
    return d.valve_loss_w + d.leakage_loss_w + d.relief_loss_w + d.friction_loss_w + d.end_stop_power_w +
           d.compression_power_w;
  };
  double prev_supply = data.supply_power_w, prev_loss = losses(data);
  for (int k = 1; k <= 5000; ++k) {
    const double t = k * dt;
    in.valve = hold + Vector2(0.15 * std::sin(2 * kPi * 3 * t), 0.12 * std::sin(2 * kPi * 2 * t + 1.0));
    ASSERT_EQ(step(plant, data, x, in, dt, 4), Status::kOk);
    // step() leaves `data` at the end state with the inputs of this step
    supplied += 0.5 * dt * (prev_supply + data.supply_power_w);
    lost += 0.5 * dt * (prev_loss + losses(data));
    throughput += 0.5 * dt * (std::abs(prev_supply) + std::abs(data.supply_power_w));
    prev_supply = data.supply_power_w;
    prev_loss = losses(data);
  }
  const double dE = energy(x) - E0;
  EXPECT_GT(std::abs(dE), 1.0);  // the platform really moved
  EXPECT_NEAR(supplied, dE + lost, 1e-6 * throughput) << "supplied " << supplied << " J, ΔE " << dE << " J, lost "
                                                       << lost << " J";
  std::printf("energy: supplied %.4f J = dE %.4f J + losses %.4f J (residual %.2e of %.3f J throughput)\n", supplied,
              dE, lost, (supplied - dE - lost) / throughput, throughput);
}

TEST(Plant, SteppingIsDeterministicAndAllocationFree) {
  const Plant plant;
  auto run = [&](std::size_t* allocations) {
    PlantState x = at_rest(plant, Vector2(0.5, 0.5));
    PlantData data;
    PlantInputs in;
    int ok_steps = 0;
    AllocationCounter counter;
    for (int k = 0; k < 5000; ++k) {
      in.valve = Vector2(0.2 * std::sin(0.01 * k), -0.1 * std::cos(0.013 * k));
      ok_steps += step(plant, data, x, in, 5e-4, 10) == Status::kOk;  // every step must succeed
    }
    *allocations = counter.count();
    EXPECT_EQ(ok_steps, 5000);
    return x;
  };
  std::size_t a1 = 1, a2 = 1;
  const PlantState x1 = run(&a1), x2 = run(&a2);
  EXPECT_EQ(a1, 0u);
  EXPECT_EQ(a2, 0u);
  for (int k = 0; k < 12; ++k) EXPECT_EQ(x1(k), x2(k)) << k;  // bit-identical
}

TEST(Plant, ConfigurationErrorsNameTheField) {
  Plant p;
  HydraulicParams h;
  h.cylinder[1].rod_m = 0.06;
  EXPECT_EQ(p.configure(Mechanism(), h).field, "hydraulics.actuator4.cylinder.rod_m");
  h = HydraulicParams{};
  h.supply.relief_pressure_pa = 100e5;
  EXPECT_EQ(p.configure(Mechanism(), h).field, "hydraulics.supply.relief_pressure_pa");
  h = HydraulicParams{};
  h.valve[0].bandwidth_hz = -1;
  EXPECT_EQ(p.configure(Mechanism(), h).field, "hydraulics.actuator1.valve.bandwidth_hz");
}

}  // namespace
}  // namespace loadersim::test
