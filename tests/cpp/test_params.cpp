// Validation of the mechanism's parameters: the defaults are valid and give the documented figures; every
// refusal names its field.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <ostream>

#include "alloc_guard.hpp"
#include "loadersim/kinematics/mechanism.hpp"
#include "test_helpers.hpp"

namespace loadersim::test {
namespace {

ConfigError configure_with(void (*edit)(MechanismParams&)) {
  MechanismParams p = MechanismParams::defaults();
  edit(p);
  Mechanism m;
  const Mechanism before = m;
  const ConfigError e = m.configure(p);
  // A refused configuration leaves the model as it was.
  if (e) {
    EXPECT_EQ(m.params().A1, before.params().A1);
  }
  return e;
}

TEST(Params, DefaultsAreValidAndGiveTheDocumentedGeometry) {
  Mechanism m;
  const ConfigError e = m.configure(MechanismParams::defaults());
  ASSERT_TRUE(e.ok()) << e.what();
  const MechanismParams& p = m.params();
  EXPECT_NEAR(p.C4.y(), 0.0922, 5e-5);
  EXPECT_NEAR(p.C4.z(), 0.6297, 5e-5);
  EXPECT_NEAR(m.neutral_lengths().x(), 0.5, 1e-15);
  EXPECT_NEAR(m.neutral_lengths().y(), 0.5, 1e-15);
  // Workspace lengths (issue 2): s1 ∈ [0.4584, 0.5576], s4 ∈ [0.4638, 0.5349].
  const Matrix2& w = m.workspace_lengths();
  EXPECT_NEAR(w(0, 0), 0.4584, 5e-5);
  EXPECT_NEAR(w(0, 1), 0.5576, 5e-5);
  EXPECT_NEAR(w(1, 0), 0.4638, 5e-5);
  EXPECT_NEAR(w(1, 1), 0.5349, 5e-5);
  // s1's minimum is at the edge midpoint (0, −5.3°), not at a corner.
  EXPECT_NEAR(ik(m, 0.0, -5.3 * kDeg).x(), w(0, 0), 1e-9);
  EXPECT_GT(ik(m, 6.3 * kDeg, -5.3 * kDeg).x(), w(0, 0) + 0.01);
}

struct Refusal {
  const char* name;
  void (*edit)(MechanismParams&);
  const char* field;
};

const Refusal kRefusals[] = {
    {"NonPlanarC4", [](MechanismParams& p) { p.C4.x() = 0.01; }, "mechanism.points.C4"},
    {"NonPlanarA4", [](MechanismParams& p) { p.A4.x() = -0.02; }, "mechanism.points.A4"},
    {"NonPlanarA2", [](MechanismParams& p) { p.A2.x() = 0.005; }, "mechanism.points.A2"},
    {"C4OnTheRockerAxis", [](MechanismParams& p) { p.C4 = p.A2; }, "mechanism.points.C4"},
    {"C4CollinearWithA2A4", [](MechanismParams& p) { p.C4 = p.A2 + 0.2 * (p.A4 - p.A2).normalized(); },
     "mechanism.points.C4"},
    {"NaNPoint", [](MechanismParams& p) { p.B1.y() = std::numeric_limits<double>::quiet_NaN(); },
     "mechanism.points.B1"},
    {"OriginNotMidpoint", [](MechanismParams& p) { p.B3.y() = -0.35; }, "mechanism.points.B3"},
    {"CouplerNotAlongY", [](MechanismParams& p) { p.B2.z() = 0.01; p.B3.z() = -0.01; }, "mechanism.points.B2"},
    {"ZeroRocker", [](MechanismParams& p) { p.A2 = p.B2; }, "mechanism.points.B2"},
    {"B1OnTheCouplerAxis", [](MechanismParams& p) { p.B1 = {0.0, 0.1, 0.0}; }, "mechanism.points.B1"},
    {"ZeroMass", [](MechanismParams& p) { p.platform_mass_kg = 0.0; }, "mechanism.platform.mass_kg"},
    {"NegativeMass", [](MechanismParams& p) { p.platform_mass_kg = -5.0; }, "mechanism.platform.mass_kg"},
    {"InertiaNotSPD", [](MechanismParams& p) { p.platform_inertia_kgm2(2, 2) = -1.0; },
     "mechanism.platform.inertia_kgm2"},
    {"InertiaNotSymmetric", [](MechanismParams& p) { p.platform_inertia_kgm2(0, 1) = 3.0; },
     "mechanism.platform.inertia_kgm2"},
    {"InertiaNotOfARealBody", [](MechanismParams& p) { p.platform_inertia_kgm2.diagonal() << 10, 10, 30; },
     "mechanism.platform.inertia_kgm2"},
    {"RockerNegativeMass", [](MechanismParams& p) { p.rocker3.mass_kg = -1.0; }, "mechanism.rocker3.mass_kg"},
    {"RockerInertiaIndefinite", [](MechanismParams& p) { p.rocker2.inertia_kgm2(0, 0) = -0.1; },
     "mechanism.rocker2.inertia_kgm2"},
    {"PistonNegativeOffset", [](MechanismParams& p) { p.piston4.com_offset_m = -0.1; },
     "mechanism.piston4.com_offset_m"},
    {"EndStopsDoNotEncloseWorkspace", [](MechanismParams& p) { p.end_stop_max_m.x() = 0.55; },
     "mechanism.actuators.s1_end_stops_m"},
    {"EndStopsInverted", [](MechanismParams& p) { p.end_stop_min_m.y() = 0.7; },
     "mechanism.actuators.s4_end_stops_m"},
    {"StrokeBeyondAssemblableSet", [](MechanismParams& p) { p.end_stop_max_m.y() = 0.70; },
     "mechanism.actuators.s4_end_stops_m"},
    {"StrokeCornerNearSingularBorder", [](MechanismParams& p) { p.end_stop_min_m.x() = 0.385; },
     "mechanism.actuators"},  // fine with s4 neutral: the combination with s4's strokes is what fails
    {"S1StrokeBeyondAssemblableSet", [](MechanismParams& p) { p.end_stop_min_m.x() = 0.2; },
     "mechanism.actuators.s1_end_stops_m"},
    {"WorkspaceUnreachable", [](MechanismParams& p) { p.workspace_roll_max_rad = 80 * kDeg; },
     "mechanism.workspace.roll_max_deg"},
    {"PitchWorkspaceUnreachable", [](MechanismParams& p) { p.workspace_pitch_max_rad = 85 * kDeg; },
     "mechanism.workspace.pitch_max_deg"},
    {"ComImplausible", [](MechanismParams& p) { p.platform_com_m.z() = 450.0; }, "mechanism.platform.com_m"},
    {"InertiaWithoutMass", [](MechanismParams& p) { p.rocker2.inertia_kgm2.diagonal() << 5, 5, 5; },
     "mechanism.rocker2.inertia_kgm2"},
    {"RodInertiaWithoutMass", [](MechanismParams& p) { p.cylinder1.transverse_inertia_kgm2 = 3.0; },
     "mechanism.cylinder1.transverse_inertia_kgm2"},
    {"WorkspaceNegative", [](MechanismParams& p) { p.workspace_pitch_max_rad = -0.1; },
     "mechanism.workspace.pitch_max_deg"},
    {"GravityNaN", [](MechanismParams& p) { p.gravity_mps2 = std::numeric_limits<double>::quiet_NaN(); },
     "mechanism.gravity_mps2"},
};

void PrintTo(const Refusal& r, std::ostream* os) { *os << r.name; }

class ParamRefusal : public ::testing::TestWithParam<Refusal> {};

TEST_P(ParamRefusal, IsRefusedNamingTheField) {
  const Refusal& r = GetParam();
  const ConfigError e = configure_with(r.edit);
  ASSERT_FALSE(e.ok()) << r.name << " was accepted";
  EXPECT_EQ(e.field, r.field) << e.what();
  EXPECT_FALSE(e.message.empty());
}

INSTANTIATE_TEST_SUITE_P(All, ParamRefusal, ::testing::ValuesIn(kRefusals),
                         [](const ::testing::TestParamInfo<Refusal>& param_info) { return std::string(param_info.param.name); });

TEST(Params, ARefusedConfigurationLeavesTheModelUnchanged) {
  Mechanism m;
  MechanismParams p = MechanismParams::defaults();
  p.platform_mass_kg = 400.0;
  ASSERT_TRUE(m.configure(p).ok());
  MechanismParams bad = p;
  bad.C4.x() = 0.1;
  ASSERT_FALSE(m.configure(bad).ok());
  EXPECT_EQ(m.params().platform_mass_kg, 400.0);
  EXPECT_EQ(m.params().C4.x(), 0.0);
}

// configure() adopts parameters it validated before from its cache: the model is the one a validation gives
// (every derived constant equal), a refused set is refused again, and one changed value is validated anew.
TEST(Params, TheValidationCacheGivesTheValidatedModel) {
  MechanismParams p = MechanismParams::defaults();
  p.platform_mass_kg = 437.25;  // a value no other test uses: the first configure validates
  Mechanism first, second;
  ASSERT_TRUE(first.configure(p).ok());
  ASSERT_TRUE(second.configure(p).ok());  // from the cache
  EXPECT_EQ(first.neutral_lengths(), second.neutral_lengths());
  EXPECT_EQ(first.workspace_lengths(), second.workspace_lengths());
  EXPECT_EQ(first.planar().side_b2_ik, second.planar().side_b2_ik);
  EXPECT_EQ(first.a1(), second.a1());
  EXPECT_EQ(first.side_pitch(), second.side_pitch());
  MechanismParams bad = p;
  bad.workspace_roll_max_rad = 1.2;  // beyond what the four-bar reaches
  for (int k = 0; k < 2; ++k) {
    const ConfigError e = second.configure(bad);
    EXPECT_FALSE(e.ok()) << "attempt " << k;
    EXPECT_EQ(second.params().workspace_roll_max_rad, p.workspace_roll_max_rad);
  }
  MechanismParams wider = p;
  wider.end_stop_max_m(0) += 0.001;  // one value changed: validated anew
  ASSERT_TRUE(second.configure(wider).ok());
  EXPECT_EQ(second.params().end_stop_max_m(0), p.end_stop_max_m(0) + 0.001);
  EXPECT_EQ(second.workspace_lengths(), first.workspace_lengths());  // the box does not depend on the end stops
}

// A default-constructed Mechanism is the validated default model, and it is cheap: only the first default
// construction in a process validates (through configure()); every later one is a copy, without validation or a
// cache look-up, so it allocates nothing.
TEST(Params, ADefaultConstructedMechanismIsTheValidatedDefaultsAtTheCostOfACopy) {
  const Mechanism first;
  std::size_t allocations = 0;
  {
    const AllocationCounter counter;
    const Mechanism m;
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0u);
  const Mechanism m;
  Mechanism configured = first;
  ASSERT_TRUE(configured.configure(MechanismParams::defaults()).ok());
  EXPECT_EQ(m.params().C4, configured.params().C4);
  EXPECT_EQ(m.params().A4, configured.params().A4);
  EXPECT_EQ(m.neutral_lengths(), configured.neutral_lengths());
  EXPECT_EQ(m.workspace_lengths(), configured.workspace_lengths());
  EXPECT_EQ(m.planar().b23, configured.planar().b23);
  EXPECT_EQ(m.planar().side_b2_ik, configured.planar().side_b2_ik);
  EXPECT_EQ(m.a1(), configured.a1());
  EXPECT_EQ(m.b1_p(), configured.b1_p());
  EXPECT_EQ(m.side_pitch(), configured.side_pitch());
}

}  // namespace
}  // namespace loadersim::test
