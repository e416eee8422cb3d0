// The controller's model and the truth: ServoModel is built from the description alone; [truth] scales the plant
// and never the model; a mismatched payload changes the plant's response and not the controller's feed-forward.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "loadersim/sim/simulator.hpp"

namespace loadersim::test {
namespace {

TEST(ServoModel, HoldsTheDescribedRigWithThePlantsFormulas) {
  const ServoModel model;
  const Plant plant;  // the same description, nominal truth
  for (int i = 0; i < 2; ++i) {
    const ServoAxisModel& a = model.axis(i);
    EXPECT_EQ(a.area_cap_m2, plant.area_cap_m2()(i));
    EXPECT_EQ(a.area_rod_m2, plant.area_rod_m2()(i));
    EXPECT_EQ(a.valve_gain, plant.valve_gain()(i));
    EXPECT_EQ(a.stroke_m, plant.stroke_m()(i));
    for (double s : {0.43, 0.5, 0.56}) EXPECT_EQ(model.volumes(i, s), plant.volumes(i, s));
    // stall forces: A1·PS − A2·PT and A2·PS − A1·PT, from the textbook areas π/4·d²
    const CylinderParams& c = plant.params().cylinder[static_cast<std::size_t>(i)];
    const double A1 = 0.25 * 3.141592653589793 * c.bore_m * c.bore_m;
    const double A2 = A1 - 0.25 * 3.141592653589793 * c.rod_m * c.rod_m;
    EXPECT_NEAR(a.stall_push_n, A1 * 210e5 - A2 * 2e5, 1e-6);
    EXPECT_NEAR(a.stall_pull_n, A2 * 210e5 - A1 * 2e5, 1e-6);
    // capability at rest is the stall force; at speed it loses (A1³ + A2³)·v²/Kv²
    EXPECT_DOUBLE_EQ(model.force_capability_n(i, 1.0, 0.0), a.stall_push_n);
    const double v = 0.3, kv = a.valve_gain;
    EXPECT_NEAR(model.force_capability_n(i, 1.0, v), a.stall_push_n - (A1 * A1 * A1 + A2 * A2 * A2) * v * v / (kv * kv),
                1e-6 * a.stall_push_n);
  }
}

TEST(ServoModel, RefusesABadDescriptionNamingTheField) {
  HydraulicParams h;
  h.cylinder[1].rod_m = 0.06;
  ServoModel m;
  EXPECT_EQ(m.configure(Mechanism(), h).field, "hydraulics.actuator4.cylinder.rod_m");
  h = HydraulicParams{};
  h.supply.bulk_modulus_pa = -1;
  EXPECT_EQ(m.configure(Mechanism(), h).field, "hydraulics.supply.bulk_modulus_pa");
}

TEST(Truth, ScalesThePlantsParameters) {
  MechanismParams m = MechanismParams::defaults();
  HydraulicParams h;
  PlantTruth t;
  t.payload = 1.2, t.bulk_modulus = 0.7, t.valve_gain = 1.1, t.friction = 2.0, t.supply_pressure = 0.9,
  t.valve_bandwidth = 0.8;
  const MechanismParams m0 = m;
  const HydraulicParams h0 = h;
  ASSERT_TRUE(apply_truth(t, m, h).ok());
  EXPECT_DOUBLE_EQ(m.platform_mass_kg, 1.2 * m0.platform_mass_kg);
  EXPECT_TRUE(m.platform_inertia_kgm2.isApprox(1.2 * m0.platform_inertia_kgm2));
  EXPECT_EQ(m.platform_com_m, m0.platform_com_m);  // the mass centre is kept
  EXPECT_DOUBLE_EQ(h.supply.bulk_modulus_pa, 0.7e9);
  EXPECT_DOUBLE_EQ(h.supply.supply_pressure_pa, 0.9 * 210e5);
  for (int i = 0; i < 2; ++i) {
    EXPECT_DOUBLE_EQ(h.valve[i].rated_flow_m3ps, 1.1 * h0.valve[i].rated_flow_m3ps);
    EXPECT_DOUBLE_EQ(h.valve[i].bandwidth_hz, 0.8 * h0.valve[i].bandwidth_hz);
    EXPECT_DOUBLE_EQ(h.cylinder[i].coulomb_n, 2.0 * h0.cylinder[i].coulomb_n);
    EXPECT_DOUBLE_EQ(h.cylinder[i].static_n, 2.0 * h0.cylinder[i].static_n);
    EXPECT_DOUBLE_EQ(h.cylinder[i].viscous_nspm, 2.0 * h0.cylinder[i].viscous_nspm);
    EXPECT_EQ(h.cylinder[i].bore_m, h0.cylinder[i].bore_m);
  }
}

TEST(Truth, BadFactorsAreRefusedNamingTheKey) {
  struct Bad {
    double PlantTruth::*field;
    double value;
    const char* key;
  };
  const Bad bad[] = {{&PlantTruth::payload, 0.0, "truth.payload"},
                     {&PlantTruth::payload, NAN, "truth.payload"},
                     {&PlantTruth::bulk_modulus, -1.0, "truth.bulk_modulus"},
                     {&PlantTruth::valve_gain, 100.0, "truth.valve_gain"},
                     {&PlantTruth::friction, -0.1, "truth.friction"},
                     {&PlantTruth::supply_pressure, 1.2, "truth.supply_pressure"},  // above the relief
                     {&PlantTruth::valve_bandwidth, INFINITY, "truth.valve_bandwidth"}};
  for (const Bad& b : bad) {
    PlantTruth t;
    t.*(b.field) = b.value;
    MechanismParams m = MechanismParams::defaults();
    HydraulicParams h;
    const ConfigError e = apply_truth(t, m, h);
    EXPECT_EQ(e.field, b.key) << e.what();
    EXPECT_EQ(m.platform_mass_kg, MechanismParams::defaults().platform_mass_kg);  // nothing changed
    SystemParams sp;
    sp.truth = t;
    Simulator sim;
    EXPECT_EQ(sim.configure(sp).field, b.key);
  }
}

struct Trace {
  std::vector<double> s, force, force_ff;
};

Trace run(const SystemParams& p) {
  Simulator sim;
  const ConfigError e = sim.configure(p);
  EXPECT_TRUE(e.ok()) << e.what();
  const int n = 3000;
  const double dt = sim.controller().dt_s(), w = 2 * 3.141592653589793 * 3.0;
  std::vector<double> r(2 * n), rd(2 * n), rdd(2 * n);
  const Vector2 s0 = sim.controller().model().mechanism().neutral_lengths();
  for (int k = 0; k < n; ++k)
    for (int i = 0; i < 2; ++i) {
      const double a = i == 0 ? 0.01 : 0.008, t = k * dt;
      r[2 * k + i] = s0(i) + a * std::sin(w * t) * std::sin(w * t);  // starts at rest
      rd[2 * k + i] = a * w * std::sin(2 * w * t);
      rdd[2 * k + i] = 2 * a * w * w * std::cos(2 * w * t);
    }
  Trace out;
  out.s.resize(2 * n), out.force.resize(2 * n), out.force_ff.resize(2 * n);
  SimulationLog log;
  log.s_m = out.s.data(), log.force_n = out.force.data(), log.force_ff_n = out.force_ff.data();
  int failed = 0;
  EXPECT_EQ(simulate(sim, n, r.data(), rd.data(), rdd.data(), log, &failed), Status::kOk);
  return out;
}

double max_abs_diff(const std::vector<double>& a, const std::vector<double>& b) {
  double m = 0;
  for (std::size_t k = 0; k < a.size(); ++k) m = std::max(m, std::abs(a[k] - b[k]));
  return m;
}

TEST(Truth, APayloadMismatchChangesThePlantAndNotTheControllersFeedForward) {
  SystemParams nominal;
  SystemParams heavy_plant = nominal;
  heavy_plant.truth.payload = 1.2;  // the plant is 20 % heavier; the controller's model is not
  SystemParams heavy_machine = nominal;  // the machine described is heavier: both sides
  heavy_machine.mechanism.platform_mass_kg *= 1.2;
  heavy_machine.mechanism.platform_inertia_kgm2 *= 1.2;
  const Trace a = run(nominal), b = run(heavy_plant), c = run(heavy_machine);
  EXPECT_EQ(max_abs_diff(a.force_ff, b.force_ff), 0.0);  // the controller's feed-forward knows nothing of it
  EXPECT_GT(max_abs_diff(a.s, b.s), 1e-6);                 // the plant responds differently
  EXPECT_GT(max_abs_diff(a.force, b.force), 50.0);         // it takes more force to move
  EXPECT_GT(max_abs_diff(a.force_ff, c.force_ff), 50.0);   // a heavier description does change the model
  Simulator sim;
  ASSERT_TRUE(sim.configure(heavy_plant).ok());
  EXPECT_DOUBLE_EQ(sim.plant().mechanism().params().platform_mass_kg, 1.2 * nominal.mechanism.platform_mass_kg);
  EXPECT_DOUBLE_EQ(sim.controller().model().mechanism().params().platform_mass_kg, nominal.mechanism.platform_mass_kg);
}

}  // namespace
}  // namespace loadersim::test
