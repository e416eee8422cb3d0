// The configuration table (cpp/config): one reader and writer for every key, and ranges that agree with the
// configure() checks of the libraries.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "loadersim/config/schema.hpp"

namespace loadersim::config {
namespace {

bool starts_with(const std::string& s, const std::string& p) { return s.compare(0, p.size(), p) == 0; }

// A doc with one key set: {"a": {"b": {"c": value}}} for "a.b.c".
Node doc_with(const std::string& key, const Node& value) {
  Node doc = Node::table();
  Node* t = &doc;
  std::size_t start = 0;
  for (std::size_t dot = key.find('.'); dot != std::string::npos; dot = key.find('.', start)) {
    t = &t->child(key.substr(start, dot - start));
    start = dot + 1;
  }
  t->keys.push_back(key.substr(start));
  t->items.push_back(value);
  return doc;
}

// The value of `f` in `p` with every number moved to another value inside its range.
Node changed(const Field& f, const ConfigParams& p) {
  Node v = f.get(p);
  auto move = [&f](Node& n) {
    double x = n.number() * 0.8 + 0.01;
    if (!f.range.contains(x)) x = f.range.lo + (std::isfinite(f.range.hi) ? 0.25 * (f.range.hi - f.range.lo) : 1.0);
    if (n.type == Node::Type::kInteger)
      n.integer += f.range.contains(static_cast<double>(n.integer + 1)) ? 1 : -1;
    else
      n.real = x;
  };
  if (v.type == Node::Type::kBoolean) v.boolean = !v.boolean;
  else if (v.type == Node::Type::kString) v.text = f.choices.back() == v.text ? f.choices.front() : f.choices.back();
  else if (v.type == Node::Type::kArray)
    for (Node& x : v.items)
      if (x.type == Node::Type::kArray)
        for (Node& y : x.items) move(y);
      else move(x);
  else move(v);
  return v;
}

// The libraries' own checks of a whole configuration: the Simulator's, then the live controller's.
ConfigError configure_all(const ConfigParams& p) {
  Simulator sim;
  if (ConfigError e = sim.configure(p.system)) return e;
  std::array<GovernorLimits, 2> lim{};
  if (ConfigError e = planner_limits(sim.controller().model(), sim.supervisor().params(), p.plan, lim)) return e;
  Planner planner;
  if (ConfigError e = planner.configure(sim.controller().model().mechanism(), p.plan, 1.0 / sim.controller().dt_s(), lim)) return e;
  LiveController live;
  return live.configure(sim.supervisor(), planner, p.live);
}

TEST(ConfigTable, KeysAreUniqueAndEveryFieldHasADocLine) {
  const auto& fields = config_fields();
  ASSERT_GT(fields.size(), 140u);
  for (std::size_t i = 0; i < fields.size(); ++i) {
    EXPECT_FALSE(fields[i].doc.empty()) << fields[i].key;
    EXPECT_EQ(find_field(fields[i].key), &fields[i]) << fields[i].key << " is declared twice";
  }
}

TEST(ConfigTable, DefaultsAreInsideTheirRanges) {
  EXPECT_TRUE(validate(ConfigParams{}).ok()) << validate(ConfigParams{}).what();
}

TEST(ConfigTable, WriteThenReadIsTheIdentityForEveryKey) {
  // each key changed alone: written, read back into the same base, the same value; no other key moves. The optional
  // bodies are given mass so that their tables are written; a table whose keys go together is given whole.
  ConfigParams base;
  for (RockerBodyParams* r : {&base.system.mechanism.rocker2, &base.system.mechanism.rocker3}) {
    r->mass_kg = 12.0;
    r->com_m = Eigen::Vector3d(0.0, 0.3, 0.2);
    r->inertia_kgm2 = Eigen::Vector3d(0.5, 0.4, 0.3).asDiagonal();
  }
  for (ActuatorBodyParams* b : {&base.system.mechanism.cylinder1, &base.system.mechanism.piston1,
                                &base.system.mechanism.cylinder4, &base.system.mechanism.piston4}) {
    b->mass_kg = 4.0;
    b->com_offset_m = 0.1;
    b->transverse_inertia_kgm2 = 0.02;
  }
  for (const Field& f : config_fields()) {
    ConfigParams p = base;
    const Node v = changed(f, p);
    Node doc = doc_with(f.key, v);
    if (f.all_or_none || !f.written_if.empty()) {
      doc = Node::table();
      const std::string top = f.key.substr(0, f.key.find('.'));
      Node& t = doc.child(top).child(f.table().substr(top.size() + 1));  // these tables sit one level down
      for (const Field& g : config_fields()) {
        if (g.table() != f.table()) continue;
        t.keys.push_back(g.name());
        t.items.push_back(g.key == f.key ? v : g.get(base));
      }
    }
    const ConfigError e = read(doc, p);
    ASSERT_TRUE(e.ok()) << f.key << ": " << e.what();
    EXPECT_EQ(to_json(f.get(p)), to_json(v)) << f.key;
    EXPECT_NE(to_json(f.get(p)), to_json(f.get(base))) << f.key << " did not change";
    ConfigParams back = base;
    ASSERT_TRUE(read(write(p), back).ok()) << f.key;
    EXPECT_EQ(to_json(write(back)), to_json(write(p))) << f.key;
    for (const Field& g : config_fields()) {
      if (g.key == f.key) continue;
      EXPECT_EQ(to_json(g.get(p)), to_json(g.get(base))) << "setting " << f.key << " moved " << g.key;
    }
  }
}

TEST(ConfigTable, RangesAgreeWithTheConfigureChecks) {
  // Just outside each declared bound, the reader refuses the value, and so does Simulator::configure (the
  // libraries' own checks, for C++ callers that never read a file), naming the same key.
  const double inf = std::numeric_limits<double>::infinity();
  int checked = 0;
  for (const Field& f : config_fields()) {
    if (starts_with(f.key, "plan.") || !f.range.bounded()) continue;  // the plan's ranges live in the table only
    if (f.key == "simulation.seed") continue;  // any uint64 seeds; the file's range keeps it exact in a double
    if (f.type != FieldType::kReal && f.type != FieldType::kReals && f.type != FieldType::kInteger) continue;
    std::vector<double> outside;
    if (f.range.lo > -inf) outside.push_back(f.type == FieldType::kInteger ? f.range.lo - 1 : f.range.lo_open ? f.range.lo : std::nextafter(f.range.lo, -inf));
    if (f.range.hi < inf) outside.push_back(f.type == FieldType::kInteger ? f.range.hi + 1 : f.range.hi_open ? f.range.hi : std::nextafter(f.range.hi, inf));
    for (const double x : outside) {
      for (int i = 0; i < (f.type == FieldType::kReals ? f.size : 1); ++i) {
        ConfigParams p;
        Node v = f.get(p);
        Node& n = f.type == FieldType::kReals ? v.items[static_cast<std::size_t>(i)] : v;
        if (f.type == FieldType::kInteger) n.integer = static_cast<std::int64_t>(x);
        else n.real = x;
        const ConfigError by_reader = read(doc_with(f.key, v), p);
        EXPECT_TRUE(starts_with(by_reader.field, f.key)) << f.key << " = " << x << ": the reader said " << by_reader.what();
        f.set(p, v);  // what a C++ caller could do
        const ConfigError by_configure = configure_all(p);
        EXPECT_TRUE(starts_with(by_configure.field, f.key))
            << f.key << "[" << i << "] = " << x << ": configure said '" << by_configure.what() << "'";
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 80);
}

TEST(ConfigTable, AClosedBoundIsAcceptedByConfigureToo) {
  // the other side of the agreement: a value on a closed bound is not refused by configure naming that key (a
  // table bound looser than configure's would fail here)
  const double inf = std::numeric_limits<double>::infinity();
  int checked = 0;
  for (const Field& f : config_fields()) {
    if (starts_with(f.key, "plan.") || !f.range.bounded()) continue;
    if (f.type != FieldType::kReal && f.type != FieldType::kReals && f.type != FieldType::kInteger) continue;
    if (f.key == "simulation.seed") continue;
    std::vector<double> on;
    if (f.range.lo > -inf && !f.range.lo_open) on.push_back(f.range.lo);
    if (f.range.hi < inf && !f.range.hi_open) on.push_back(f.range.hi);
    for (const double x : on) {
      ConfigParams p;
      Node v = f.get(p);
      Node& n = f.type == FieldType::kReals ? v.items[0] : v;
      if (f.type == FieldType::kInteger) n.integer = static_cast<std::int64_t>(x);
      else n.real = x;
      ASSERT_TRUE(read(doc_with(f.key, v), p).ok()) << f.key;
      if (f.name() == "static_n")  // the one cross-field pair with a bound on a bound: static ≥ Coulomb, so both
        for (CylinderParams& c : p.system.hydraulics.cylinder) c.coulomb_n = std::min(c.coulomb_n, c.static_n);
      const ConfigError e = configure_all(p);
      EXPECT_FALSE(starts_with(e.field, f.key)) << f.key << " = " << x << ": configure refused it: " << e.what();
      ++checked;
    }
  }
  EXPECT_GT(checked, 30);
}

TEST(ConfigReader, FormErrorsNameTheFieldTheValueAndWhere) {
  auto error_of = [](const std::string& key, const Node& v, std::string* where = nullptr) {
    ConfigParams p;
    return read(doc_with(key, v), p, {}, where).what();
  };
  Node text = Node::of_text("high");
  text.where = "f.toml:3:7";
  std::string where;
  EXPECT_EQ(error_of("sensors.pressure_noise_pa", text, &where), "sensors.pressure_noise_pa: expected a number, got \"high\"");
  EXPECT_EQ(where, "f.toml:3:7");
  EXPECT_EQ(error_of("sensors.pressure_noise_pa", Node::of(std::nan(""))), "sensors.pressure_noise_pa: must be finite, got nan");
  EXPECT_EQ(error_of("controller.rate_hz", Node::of(300)), "controller.rate_hz: must be in [1000, 20000] Hz, got 300.0");
  EXPECT_EQ(error_of("sensors.displacement_offset_m", Node::of(1.0)),
            "sensors.displacement_offset_m: expected a list of 2 numbers, got 1.0");
  Node pair = Node::array();
  pair.items = {Node::of(0.1), Node::of(0.2)};
  EXPECT_EQ(error_of("truth.displacement_offset_m", pair), "truth.displacement_offset_m[0]: must be in [-0.05, 0.05] m, got 0.1");
  EXPECT_EQ(error_of("supervisor.stuck_samples", Node::of(3.0)), "supervisor.stuck_samples: expected an integer, got 3.0");
  EXPECT_EQ(error_of("supervisor.stuck_samples", Node::of_integer(1000000000)),
            "supervisor.stuck_samples: must be in [2, 20000], got 1000000000");
  EXPECT_EQ(error_of("controller.feedforward", Node::of_integer(1)), "controller.feedforward: expected true or false, got 1");
  EXPECT_EQ(error_of("simulation.integrator", Node::of_text("euler")),
            "simulation.integrator: must be 'rk3_exact_spool' or 'rk4', got \"euler\"");
  EXPECT_EQ(error_of("supervisor.stuck_sample", Node::of_integer(3)).substr(0, 48), "supervisor.stuck_sample: unknown key (known: sof");
  EXPECT_EQ(error_of("plan.velocity_fraction", Node::of(1.5)), "plan.velocity_fraction: must be in (0, 1], got 1.5");
  // the value as written, to the last digit; integers compared exactly
  EXPECT_EQ(error_of("controller.rate_hz", Node::of(20000.0001)),
            "controller.rate_hz: must be in [1000, 20000] Hz, got 20000.0001");
  EXPECT_EQ(error_of("simulation.seed", Node::of_integer(9007199254740993)),
            "simulation.seed: must be in [0, 9007199254740992], got 9007199254740993");
  EXPECT_EQ(error_of("controller.rate_hz", Node::other("a date or time")),
            "controller.rate_hz: expected a number, got a date or time");
}

TEST(ConfigReader, AKeyWithADotInsideIsNotATable) {
  // TOML's quoted "a.b" is one key, not a path: refused, never applied
  ConfigParams p;
  Node doc = Node::table();
  doc.child("mechanism").keys.push_back("platform.mass_kg");
  doc.child("mechanism").items.push_back(Node::of(-5.0));
  const ConfigError e = read(doc, p);
  EXPECT_EQ(e.field, "mechanism.platform.mass_kg");
  EXPECT_EQ(e.message.substr(0, 22), "unknown key (known: gr");
  Node top = Node::table();
  top.keys.push_back("controller.rate_hz");
  top.items.push_back(Node::of(3000.0));
  EXPECT_EQ(read(top, p).message.substr(0, 15), "unknown section");
  EXPECT_EQ(p.system.controller.rate_hz, 2000.0);
}

TEST(ConfigReader, AnEmptyPointsTableIsRefused) {
  ConfigParams p;
  Node doc = Node::table();
  doc.child("mechanism").child("points");
  EXPECT_EQ(read(doc, p).field, "mechanism.points.A1");
}

TEST(ConfigReader, TablesSectionsAndTheTableRules) {
  ConfigParams p;
  Node doc = Node::table();
  doc.child("bogus");
  EXPECT_EQ(read(doc, p).field, "bogus");
  EXPECT_NE(read(doc, p).message.find("unknown section (known: mechanism, hydraulics"), std::string::npos);
  Node not_table = Node::table();
  not_table.keys.push_back("controller");
  not_table.items.push_back(Node::of(1.0));
  EXPECT_EQ(read(not_table, p).what(), "controller: expected a table, got 1.0");
  // a gain file: [controller] only
  ReadOptions gains{{"controller"}, "a gain file holds only the [controller] section"};
  EXPECT_EQ(read(doc_with("plan.f_gr_hz", Node::of(4.0)), p, gains).what(),
            "plan: a gain file holds only the [controller] section");
  EXPECT_TRUE(read(doc_with("controller.actuator1.kp", Node::of(2e6)), p, gains).ok());
  EXPECT_EQ(p.system.controller.axis[0].position.kp, 2e6);
  // all eight points or none
  Node one = Node::array();
  one.items = {Node::of(-0.4), Node::of(0.0), Node::of(-0.5)};
  EXPECT_EQ(read(doc_with("mechanism.points.A1", one), p).field, "mechanism.points.B1");
  // a massive body needs its mass centre; a massless one is not written
  EXPECT_EQ(read(doc_with("mechanism.rocker2.mass_kg", Node::of(20.0)), p).field, "mechanism.rocker2.com_m");
  EXPECT_EQ(write(ConfigParams{}).find("mechanism")->find("rocker2"), nullptr);
  // an inertia as its diagonal
  ConfigParams q;
  // the reader takes a negative diagonal: whether an inertia is a body's is Mechanism::configure's to say
  ASSERT_TRUE(read(doc_with("mechanism.platform.inertia_kgm2", one), q).ok());
  Node diag = Node::array();
  diag.items = {Node::of(50.0), Node::of(45.0), Node::of(30.0)};
  ASSERT_TRUE(read(doc_with("mechanism.platform.inertia_kgm2", diag), q).ok());
  EXPECT_EQ(q.system.mechanism.platform_inertia_kgm2(1, 1), 45.0);
  EXPECT_EQ(q.system.mechanism.platform_inertia_kgm2(0, 1), 0.0);
}

TEST(ConfigReader, DegreesAndEndStopsConvertBothWays) {
  ConfigParams p;
  ASSERT_TRUE(read(doc_with("mechanism.workspace.roll_max_deg", Node::of(5.0)), p).ok());
  EXPECT_DOUBLE_EQ(p.system.mechanism.workspace_roll_max_rad, 5.0 * 3.141592653589793 / 180.0);
  EXPECT_DOUBLE_EQ(find_field("mechanism.workspace.roll_max_deg")->get(p).number(), 5.0);
  Node stops = Node::array();
  stops.items = {Node::of(0.41), Node::of(0.63)};
  ASSERT_TRUE(read(doc_with("mechanism.actuators.s4_end_stops_m", stops), p).ok());
  EXPECT_EQ(p.system.mechanism.end_stop_min_m(1), 0.41);
  EXPECT_EQ(p.system.mechanism.end_stop_max_m(1), 0.63);
}

TEST(ConfigTable, ValidateChecksParametersSetFromCode) {
  PlanParams plan;
  EXPECT_TRUE(validate(plan).ok());
  plan.drift_hz = 1.0;
  EXPECT_EQ(validate(plan).what(), "plan.drift_hz: must be in (0, 1) Hz, got 1.0");
  ConfigParams p;
  p.system.supervisor.velocity_limit_mps(1) = std::numeric_limits<double>::infinity();
  EXPECT_EQ(validate(p).field, "supervisor.velocity_limit_mps[1]");
}

TEST(ConfigTable, TheMarkdownListsEveryKey) {
  const std::string md = markdown();
  for (const Field& f : config_fields()) EXPECT_NE(md.find("| `" + f.name() + "` |"), std::string::npos) << f.key;
  EXPECT_NE(md.find("### [hydraulics.actuator4.cylinder]"), std::string::npos);
}

}  // namespace
}  // namespace loadersim::config
