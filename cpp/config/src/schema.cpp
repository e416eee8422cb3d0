// The configuration table: every key of a loadersim configuration, its type, unit, range, doc line and the
// parameter it sets. The ranges are the single-field checks of the configure() calls (a gtest holds the two
// together: tests/cpp/test_config.cpp); the doc lines say what the key does. Keep the order: it is the order of
// the written document and of docs/configuration.md.
#include <cmath>
#include <string>
#include <utility>

#include "loadersim/config/schema.hpp"

namespace loadersim::config {
namespace {

using P = ConfigParams;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.141592653589793;

Range any() { return Range{}; }
Range at_least(double lo) { return Range{lo, kInf, false, false}; }
Range above(double lo) { return Range{lo, kInf, true, false}; }
Range closed(double lo, double hi) { return Range{lo, hi, false, false}; }
Range open(double lo, double hi) { return Range{lo, hi, true, true}; }
Range left_open(double lo, double hi) { return Range{lo, hi, true, false}; }
Range right_open(double lo, double hi) { return Range{lo, hi, false, true}; }

// Casting away const to reach a member through the same accessor that writes it: the getters only read.
P& mut(const P& c) { return const_cast<P&>(c); }

Node list(const double* v, int n) {
  Node a = Node::array();
  for (int i = 0; i < n; ++i) a.items.push_back(Node::of(v[i]));
  return a;
}

struct Table {
  std::vector<Field>& out;
  std::string prefix;  // "hydraulics.supply."

  Field& add(Field f) {
    f.key = prefix + f.key;
    out.push_back(std::move(f));
    return out.back();
  }
  Field& real(std::string key, std::string unit, Range r, std::string doc, std::function<double&(P&)> ref) {
    Field f;
    f.key = std::move(key);
    f.unit = std::move(unit);
    f.range = r;
    f.doc = std::move(doc);
    f.get = [ref](const P& c) { return Node::of(ref(mut(c))); };
    f.set = [ref](P& c, const Node& v) { ref(c) = v.number(); };
    return add(std::move(f));
  }
  template <int N>
  Field& reals(std::string key, std::string unit, Range r, std::string doc,
               std::function<Eigen::Matrix<double, N, 1>&(P&)> ref) {
    Field f;
    f.key = std::move(key);
    f.type = FieldType::kReals;
    f.size = N;
    f.unit = std::move(unit);
    f.range = r;
    f.doc = std::move(doc);
    f.get = [ref](const P& c) { return list(ref(mut(c)).data(), N); };
    f.set = [ref](P& c, const Node& v) {
      for (int i = 0; i < N; ++i) ref(c)(i) = v.items[static_cast<std::size_t>(i)].number();
    };
    return add(std::move(f));
  }
  Field& matrix(std::string key, std::string unit, std::string doc, std::function<Eigen::Matrix3d&(P&)> ref) {
    Field f;
    f.key = std::move(key);
    f.type = FieldType::kMatrix3;
    f.unit = std::move(unit);
    f.doc = std::move(doc);
    f.get = [ref](const P& c) {
      Node rows = Node::array();
      for (int r = 0; r < 3; ++r) {
        const Eigen::Vector3d row = ref(mut(c)).row(r).transpose();
        rows.items.push_back(list(row.data(), 3));
      }
      return rows;
    };
    f.set = [ref](P& c, const Node& v) {  // read() hands over the 3x3 form
      for (int r = 0; r < 3; ++r)
        for (int k = 0; k < 3; ++k)
          ref(c)(r, k) = v.items[static_cast<std::size_t>(r)].items[static_cast<std::size_t>(k)].number();
    };
    return add(std::move(f));
  }
  Field& integer(std::string key, Range r, std::string doc, std::function<int&(P&)> ref) {
    Field f;
    f.key = std::move(key);
    f.type = FieldType::kInteger;
    f.range = r;
    f.doc = std::move(doc);
    f.get = [ref](const P& c) { return Node::of_integer(ref(mut(c))); };
    f.set = [ref](P& c, const Node& v) { ref(c) = static_cast<int>(v.integer); };
    return add(std::move(f));
  }
  Field& boolean(std::string key, std::string doc, std::function<bool&(P&)> ref) {
    Field f;
    f.key = std::move(key);
    f.type = FieldType::kBoolean;
    f.doc = std::move(doc);
    f.get = [ref](const P& c) { return Node::of_bool(ref(mut(c))); };
    f.set = [ref](P& c, const Node& v) { ref(c) = v.boolean; };
    return add(std::move(f));
  }
  template <class E>
  Field& choice(std::string key, std::vector<std::pair<std::string, E>> options, std::string doc,
                std::function<E&(P&)> ref) {
    Field f;
    f.key = std::move(key);
    f.type = FieldType::kChoice;
    f.doc = std::move(doc);
    for (const auto& o : options) f.choices.push_back(o.first);
    f.get = [ref, options](const P& c) {
      for (const auto& o : options)
        if (o.second == ref(mut(c))) return Node::of_text(o.first);
      return Node::of_text("?");
    };
    f.set = [ref, options](P& c, const Node& v) {
      for (const auto& o : options)
        if (o.first == v.text) ref(c) = o.second;
    };
    return add(std::move(f));
  }
};

void mechanism(std::vector<Field>& out) {
  Table t{out, "mechanism."};
  t.real("gravity_mps2", "m/s2", at_least(0), "gravity, along -z of the base frame",
         [](P& c) -> double& { return c.system.mechanism.gravity_mps2; });
  const std::pair<const char*, const char*> points[] = {
      {"A1", "universal joint of actuator 1 on the frame"},   {"B1", "spherical joint of actuator 1 on the platform"},
      {"A2", "revolute joint of rocker 2 (axis along x)"},    {"A3", "revolute joint of rocker 3 (axis along x)"},
      {"B2", "spherical joint of rocker 2 on the platform"},  {"B3", "spherical joint of rocker 3 on the platform"},
      {"C4", "spherical joint of actuator 4 on rocker 2's lever"}, {"A4", "universal joint of actuator 4 on the frame"}};
  Eigen::Vector3d MechanismParams::*members[] = {&MechanismParams::A1, &MechanismParams::B1, &MechanismParams::A2,
                                                 &MechanismParams::A3, &MechanismParams::B2, &MechanismParams::B3,
                                                 &MechanismParams::C4, &MechanismParams::A4};
  for (int i = 0; i < 8; ++i) {
    Eigen::Vector3d MechanismParams::*m = members[i];
    t.reals<3>(std::string("points.") + points[i].first, "m", any(),
               std::string(points[i].second) + ", base frame, middle position",
               [m](P& c) -> Eigen::Vector3d& { return c.system.mechanism.*m; })
        .all_or_none = true;
  }
  t.real("platform.mass_kg", "kg", above(0), "platform: cab, seat and operator",
         [](P& c) -> double& { return c.system.mechanism.platform_mass_kg; });
  t.reals<3>("platform.com_m", "m", any(), "the platform's mass centre O_k, platform frame",
             [](P& c) -> Eigen::Vector3d& { return c.system.mechanism.platform_com_m; });
  t.matrix("platform.inertia_kgm2", "kg m2", "about O_k, platform axes (3x3, or [Ixx, Iyy, Izz])",
           [](P& c) -> Eigen::Matrix3d& { return c.system.mechanism.platform_inertia_kgm2; });
  Field roll;
  roll.key = "workspace.roll_max_deg";
  roll.unit = "deg";
  roll.range = open(0, 90);
  roll.doc = "workspace: the largest roll a reference may ask for, either way";
  roll.get = [](const P& c) { return Node::of(c.system.mechanism.workspace_roll_max_rad * (180.0 / kPi)); };
  roll.set = [](P& c, const Node& v) { c.system.mechanism.workspace_roll_max_rad = v.number() * (kPi / 180.0); };
  t.add(roll);
  Field pitch = roll;
  pitch.key = "workspace.pitch_max_deg";
  pitch.doc = "workspace: the largest pitch a reference may ask for, either way";
  pitch.get = [](const P& c) { return Node::of(c.system.mechanism.workspace_pitch_max_rad * (180.0 / kPi)); };
  pitch.set = [](P& c, const Node& v) { c.system.mechanism.workspace_pitch_max_rad = v.number() * (kPi / 180.0); };
  t.add(pitch);
  for (int i = 0; i < 2; ++i) {
    Field f;
    f.key = i == 0 ? "actuators.s1_end_stops_m" : "actuators.s4_end_stops_m";
    f.type = FieldType::kReals;
    f.size = 2;
    f.unit = "m";
    f.range = above(0);
    f.doc = std::string("[min, max] pin-to-pin length of actuator ") + (i == 0 ? "1" : "4") + ", fully retracted and extended";
    f.get = [i](const P& c) {
      const double v[2] = {c.system.mechanism.end_stop_min_m(i), c.system.mechanism.end_stop_max_m(i)};
      return list(v, 2);
    };
    f.set = [i](P& c, const Node& v) {
      c.system.mechanism.end_stop_min_m(i) = v.items[0].number();
      c.system.mechanism.end_stop_max_m(i) = v.items[1].number();
    };
    t.add(f);
  }
  for (const char* name : {"rocker2", "rocker3"}) {
    RockerBodyParams MechanismParams::*b = std::string(name) == "rocker2" ? &MechanismParams::rocker2 : &MechanismParams::rocker3;
    const std::string n = name;
    Field& m = t.real(n + ".mass_kg", "kg", at_least(0), "optional: the rocker's mass (0: massless, the paper's assumption)",
                      [b](P& c) -> double& { return (c.system.mechanism.*b).mass_kg; });
    m.written_if = "mass_kg";
    m.required_if_nonzero = "com_m";
    t.reals<3>(n + ".com_m", "m", any(), "its mass centre, base frame, middle position",
               [b](P& c) -> Eigen::Vector3d& { return (c.system.mechanism.*b).com_m; })
        .written_if = "mass_kg";
    t.matrix(n + ".inertia_kgm2", "kg m2", "about its mass centre, base axes (3x3, or [Ixx, Iyy, Izz])",
             [b](P& c) -> Eigen::Matrix3d& { return (c.system.mechanism.*b).inertia_kgm2; })
        .written_if = "mass_kg";
  }
  const std::pair<const char*, ActuatorBodyParams MechanismParams::*> bodies[] = {
      {"cylinder1", &MechanismParams::cylinder1}, {"piston1", &MechanismParams::piston1},
      {"cylinder4", &MechanismParams::cylinder4}, {"piston4", &MechanismParams::piston4}};
  for (const auto& [name, b] : bodies) {
    const std::string n = name;
    const bool cyl = n.rfind("cylinder", 0) == 0;
    ActuatorBodyParams MechanismParams::*body = b;
    Field& m = t.real(n + ".mass_kg", "kg", at_least(0),
                      std::string("optional: the ") + (cyl ? "barrel's" : "piston and rod's") + " mass (0: massless)",
                      [body](P& c) -> double& { return (c.system.mechanism.*body).mass_kg; });
    m.written_if = "mass_kg";
    m.required_if_nonzero = "com_offset_m";
    t.real(n + ".com_offset_m", "m", at_least(0),
           cyl ? "distance from A along the line to its mass centre" : "distance from B back along the line to its mass centre",
           [body](P& c) -> double& { return (c.system.mechanism.*body).com_offset_m; })
        .written_if = "mass_kg";
    t.real(n + ".transverse_inertia_kgm2", "kg m2", at_least(0), "about its mass centre, about any axis normal to the line",
           [body](P& c) -> double& { return (c.system.mechanism.*body).transverse_inertia_kgm2; })
        .written_if = "mass_kg";
  }
}

void hydraulics(std::vector<Field>& out) {
  Table s{out, "hydraulics.supply."};
  auto sup = [](double SupplyParams::*m) { return [m](P& c) -> double& { return c.system.hydraulics.supply.*m; }; };
  s.real("supply_pressure_pa", "Pa", above(0), "supply pressure PS", sup(&SupplyParams::supply_pressure_pa));
  s.real("tank_pressure_pa", "Pa", above(0), "tank pressure PT (below PS)", sup(&SupplyParams::tank_pressure_pa));
  s.real("relief_pressure_pa", "Pa", above(0), "per-chamber relief to tank (above PS)", sup(&SupplyParams::relief_pressure_pa));
  s.real("relief_gain_m3ps_pa", "m3/(s Pa)", at_least(0), "relief valve flow gain K_rv", sup(&SupplyParams::relief_gain_m3ps_pa));
  s.real("vapour_pressure_pa", "Pa", at_least(0), "cavitation floor, absolute (below PT)", sup(&SupplyParams::vapour_pressure_pa));
  s.real("bulk_modulus_pa", "Pa", above(0), "effective bulk modulus of oil, hose and air", sup(&SupplyParams::bulk_modulus_pa));
  for (int i = 0; i < 2; ++i) {
    const std::string a = std::string("hydraulics.actuator") + (i == 0 ? "1" : "4");
    const std::size_t k = static_cast<std::size_t>(i);
    Table v{out, a + ".valve."};
    auto valve = [k](double ValveParams::*m) { return [k, m](P& c) -> double& { return c.system.hydraulics.valve[k].*m; }; };
    v.real("rated_flow_m3ps", "m3/s", above(0), "rated flow QN per metering land at rated_drop_pa",
           valve(&ValveParams::rated_flow_m3ps));
    v.real("rated_drop_pa", "Pa", above(0), "pressure drop per land at which QN is rated", valve(&ValveParams::rated_drop_pa));
    v.real("bandwidth_hz", "Hz", above(0), "spool: frequency of -90 deg phase (its natural frequency)",
           valve(&ValveParams::bandwidth_hz));
    v.real("damping", "", above(0), "spool damping ratio", valve(&ValveParams::damping));
    v.real("lap", "", open(-0.5, 0.5), "overlap, fraction of full opening (> 0 overlap, < 0 underlap)", valve(&ValveParams::lap));
    v.real("null_leakage_m3ps_pa", "m3/(s Pa)", at_least(0), "laminar leakage at null, per chamber",
           valve(&ValveParams::null_leakage_m3ps_pa));
    v.real("laminar_drop_pa", "Pa", above(0), "drop below which the orifice law turns laminar",
           valve(&ValveParams::laminar_drop_pa));
    Table y{out, a + ".cylinder."};
    auto cyl = [k](double CylinderParams::*m) {
      return [k, m](P& c) -> double& { return c.system.hydraulics.cylinder[k].*m; };
    };
    y.real("bore_m", "m", above(0), "piston diameter", cyl(&CylinderParams::bore_m));
    y.real("rod_m", "m", above(0), "rod diameter (below the bore)", cyl(&CylinderParams::rod_m));
    y.real("dead_volume_cap_m3", "m3", above(0), "cap side at full retraction, with the line to the valve",
           cyl(&CylinderParams::dead_volume_cap_m3));
    y.real("dead_volume_rod_m3", "m3", above(0), "rod side at full extension, with the line",
           cyl(&CylinderParams::dead_volume_rod_m3));
    y.real("internal_leakage_m3ps_pa", "m3/(s Pa)", at_least(0), "leakage across the piston",
           cyl(&CylinderParams::internal_leakage_m3ps_pa));
    y.real("viscous_nspm", "N s/m", at_least(0), "viscous friction b", cyl(&CylinderParams::viscous_nspm));
    y.real("coulomb_n", "N", at_least(0), "Coulomb friction F_C", cyl(&CylinderParams::coulomb_n));
    y.real("static_n", "N", at_least(0), "static friction F_S, the Stribeck peak at rest (>= coulomb_n)",
           cyl(&CylinderParams::static_n));
    y.real("stribeck_velocity_mps", "m/s", above(0), "Stribeck velocity v_S", cyl(&CylinderParams::stribeck_velocity_mps));
    y.real("friction_smoothing_mps", "m/s", above(0), "width of the tanh that smooths the friction's sign",
           cyl(&CylinderParams::friction_smoothing_mps));
    y.real("end_stop_stiffness_npm", "N/m", above(0), "contact stiffness past either stroke end",
           cyl(&CylinderParams::end_stop_stiffness_npm));
    y.real("end_stop_damping_nspm", "N s/m", at_least(0), "contact damping past either stroke end",
           cyl(&CylinderParams::end_stop_damping_nspm));
    y.real("cushion_length_m", "m", at_least(0), "cushioning zone inside each stroke end (under half the stroke)",
           cyl(&CylinderParams::cushion_length_m));
    y.real("cushion_damping_nspm", "N s/m", at_least(0), "cushion damping at the stroke end, fading to 0 at cushion_length_m",
           cyl(&CylinderParams::cushion_damping_nspm));
  }
}

void truth(std::vector<Field>& out) {
  Table t{out, "truth."};
  auto tr = [](double PlantTruth::*m) { return [m](P& c) -> double& { return c.system.truth.*m; }; };
  t.real("payload", "", left_open(0.2, 5), "simulated plant: platform mass and inertia together (mass centre kept), factor",
         tr(&PlantTruth::payload));
  t.real("bulk_modulus", "", closed(0.1, 10), "simulated plant: effective bulk modulus, factor", tr(&PlantTruth::bulk_modulus));
  t.real("valve_gain", "", closed(0.2, 5), "simulated plant: rated flow of both valves, factor", tr(&PlantTruth::valve_gain));
  t.real("friction", "", closed(0, 10), "simulated plant: Coulomb, static and viscous friction of both cylinders, factor",
         tr(&PlantTruth::friction));
  t.real("supply_pressure", "", above(0), "simulated plant: supply pressure, factor (kept between tank and relief)",
         tr(&PlantTruth::supply_pressure));
  t.real("valve_bandwidth", "", closed(0.1, 10), "simulated plant: spool bandwidth of both valves, factor",
         tr(&PlantTruth::valve_bandwidth));
  t.reals<2>("displacement_offset_m", "m", closed(-0.05, 0.05),
             "simulated plant: the length transducers' zero error left after the [sensors] offsets (additive)",
             [](P& c) -> Eigen::Vector2d& { return c.system.truth.displacement_offset_m; });
}

void sensors(std::vector<Field>& out) {
  Table t{out, "sensors."};
  auto se = [](double SensorParams::*m) { return [m](P& c) -> double& { return c.system.sensors.*m; }; };
  t.real("displacement_resolution_m", "m", at_least(0), "quantisation step of the length transducers",
         se(&SensorParams::displacement_resolution_m));
  t.real("displacement_noise_m", "m", at_least(0), "standard deviation of their white noise",
         se(&SensorParams::displacement_noise_m));
  t.reals<2>("displacement_offset_m", "m", any(),
             "the commissioned zero (s1, s4): what the transducers read at length 0, subtracted by the I/O layer",
             [](P& c) -> Eigen::Vector2d& { return c.system.sensors.displacement_offset_m; });
  t.real("pressure_resolution_pa", "Pa", at_least(0), "quantisation step of the pressure transducers",
         se(&SensorParams::pressure_resolution_pa));
  t.real("pressure_noise_pa", "Pa", at_least(0), "standard deviation of their white noise", se(&SensorParams::pressure_noise_pa));
  t.reals<4>("pressure_offset_pa", "Pa", any(), "zero error of the chamber readings (p1, p2 of actuator 1, then actuator 4)",
             [](P& c) -> Eigen::Vector4d& { return c.system.sensors.pressure_offset_pa; });
}

void controller(std::vector<Field>& out) {
  Table t{out, "controller."};
  t.real("rate_hz", "Hz", closed(1000, 20000), "servo loop rate (fixed step)",
         [](P& c) -> double& { return c.system.controller.rate_hz; });
  t.boolean("feedforward", "master switch of both feed-forwards", [](P& c) -> bool& { return c.system.controller.feedforward; });
  t.boolean("flow_feedforward", "the valve-flow feed-forward of the inner loop",
            [](P& c) -> bool& { return c.system.controller.flow_feedforward; });
  t.boolean("id_feedforward", "the inverse-dynamics force feed-forward of the outer loop",
            [](P& c) -> bool& { return c.system.controller.id_feedforward; });
  t.real("force_limit_fraction", "", left_open(0, 1), "the force demand is limited to this fraction of the stall force",
         [](P& c) -> double& { return c.system.controller.force_limit_fraction; });
  t.real("min_valve_drop_pa", "Pa", above(0), "floor of the pressure drop in the square-root correction",
         [](P& c) -> double& { return c.system.controller.min_valve_drop_pa; });
  for (int i = 0; i < 2; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    Table a{out, std::string("controller.actuator") + (i == 0 ? "1" : "4") + "."};
    auto pid = [k](double PidGains::*m) { return [k, m](P& c) -> double& { return c.system.controller.axis[k].position.*m; }; };
    auto ax = [k](double AxisGains::*m) { return [k, m](P& c) -> double& { return c.system.controller.axis[k].*m; }; };
    a.real("kp", "N/m", at_least(0), "outer position loop: proportional gain", pid(&PidGains::kp));
    a.real("ki", "N/(m s)", at_least(0), "integral gain", pid(&PidGains::ki));
    a.real("kd", "N s/m", at_least(0), "derivative gain, on the measurement", pid(&PidGains::kd));
    a.real("tau_s", "s", above(0), "derivative filter time constant", pid(&PidGains::tau_s));
    a.real("kt", "1/s", at_least(0), "back-calculation anti-windup gain (0: off)", pid(&PidGains::kt));
    a.real("force_gain_per_n", "1/N", at_least(0), "inner force loop: valve command per N of force error",
           ax(&AxisGains::force_gain_per_n));
    a.real("flow_ff_gain", "", at_least(0), "scale of the flow feed-forward (1: the nominal valve model)",
           ax(&AxisGains::flow_ff_gain));
    a.real("id_ff_gain", "", at_least(0), "scale of the inverse-dynamics feed-forward (1: nominal)", ax(&AxisGains::id_ff_gain));
  }
}

void supervisor(std::vector<Field>& out) {
  Table t{out, "supervisor."};
  auto sv = [](double SupervisorParams::*m) { return [m](P& c) -> double& { return c.system.supervisor.*m; }; };
  auto sv2 = [](Vector2 SupervisorParams::*m) { return [m](P& c) -> Eigen::Vector2d& { return c.system.supervisor.*m; }; };
  t.choice<SoftLimits>("soft_limits", {{"workspace", SoftLimits::kWorkspace}, {"explicit", SoftLimits::kExplicit}},
                       "workspace: the workspace lengths ∓ soft_margin_m; explicit: soft_min_m and soft_max_m",
                       [](P& c) -> SoftLimits& { return c.system.supervisor.soft_limits; });
  t.real("soft_margin_m", "m", closed(0, 0.02), "with soft_limits = workspace: the soft limits lie this far outside the workspace lengths",
         [](P& c) -> double& { return c.system.supervisor.soft_margin_m; });
  t.reals<2>("soft_min_m", "m", any(), "with soft_limits = explicit: the low soft length limits (s1, s4); 0 otherwise",
             sv2(&SupervisorParams::soft_min_m));
  t.reals<2>("soft_max_m", "m", any(), "with soft_limits = explicit: the high soft length limits; 0 otherwise",
             sv2(&SupervisorParams::soft_max_m));
  t.reals<2>("velocity_limit_mps", "m/s", above(0), "length rate limits of the reference",
             sv2(&SupervisorParams::velocity_limit_mps));
  t.reals<2>("accel_limit_mps2", "m/s2", above(0), "length acceleration limits of the reference",
             sv2(&SupervisorParams::accel_limit_mps2));
  t.real("park_accel_at_com_g", "g", left_open(0, 1), "bound on the acceleration of O_k while parking",
         sv(&SupervisorParams::park_accel_at_com_g));
  t.real("park_velocity_mps", "m/s", above(0), "length rate of the park", sv(&SupervisorParams::park_velocity_mps));
  t.real("park_jerk_mps3", "m/s3", above(0), "jerk of the park and engage ramps (smooth start and stop)",
         sv(&SupervisorParams::park_jerk_mps3));
  t.real("engage_pressure_time_s", "s", at_least(0), "engaging, phase 1: pressure up at park",
         sv(&SupervisorParams::engage_pressure_time_s));
  t.real("engage_speed_mps", "m/s", above(0), "engaging, phase 2: ramp speed to the first reference",
         sv(&SupervisorParams::engage_speed_mps));
  t.real("following_error_m", "m", above(0), "bound on |s_ref - s| while engaged", sv(&SupervisorParams::following_error_m));
  t.real("pressure_limit_pa", "Pa", above(0), "working limit of a chamber pressure (above the supply, below the relief)",
         sv(&SupervisorParams::pressure_limit_pa));
  t.real("pressure_max_pa", "Pa", above(0), "a reading above this is a broken transducer (above the working limit)",
         sv(&SupervisorParams::pressure_max_pa));
  t.real("pressure_min_pa", "Pa", any(), "a reading below this is a broken transducer (below the working limit)",
         sv(&SupervisorParams::pressure_min_pa));
  t.real("supply_min_pa", "Pa", above(0), "supply lost below this", sv(&SupervisorParams::supply_min_pa));
  t.real("displacement_margin_m", "m", at_least(0), "plausible length readings: the end stops widened by this",
         sv(&SupervisorParams::displacement_margin_m));
  t.real("displacement_rate_max_mps", "m/s", above(0), "a reading moving faster between two samples is not motion",
         sv(&SupervisorParams::displacement_rate_max_mps));
  t.integer("stuck_samples", closed(2, 20000), "a reading identical for this many samples while the valve drives is stuck",
            [](P& c) -> int& { return c.system.supervisor.stuck_samples; });
  t.real("stuck_valve_min", "", right_open(0, 1), "the valve drives when |command| is above this",
         sv(&SupervisorParams::stuck_valve_min));
  t.real("overrun_budget_s", "s", closed(0, 0.01), "a step longer than this is an overrun (0: one sample period)",
         sv(&SupervisorParams::overrun_budget_s));
  t.real("end_stop_overtravel_m", "m", closed(0, 0.005),
         "commissioning only: the soft limits may lie this far past the end stops (0 in service)",
         sv(&SupervisorParams::end_stop_overtravel_m));
}

void simulation(std::vector<Field>& out) {
  Table t{out, "simulation."};
  t.integer("plant_substeps", closed(1, 1000), "plant integration sub-steps per controller sample, at least",
            [](P& c) -> int& { return c.system.simulation.plant_substeps; });
  Field seed;
  seed.key = "seed";
  seed.type = FieldType::kInteger;
  seed.range = closed(0, 9007199254740992.0);  // 2^53: exact in a double, so JSON and Python carry it unchanged
  seed.doc = "seed of the sensor noise";
  seed.get = [](const P& c) { return Node::of_integer(static_cast<std::int64_t>(c.system.simulation.seed)); };
  seed.set = [](P& c, const Node& v) { c.system.simulation.seed = static_cast<std::uint64_t>(v.integer); };
  t.add(seed);
  t.choice<MechanismUpdate>("mechanism_update",
                            {{"every_step", MechanismUpdate::kEveryStep}, {"every_stage", MechanismUpdate::kEveryStage}},
                            "how often the plant re-solves the mechanism (every_stage: the reference)",
                            [](P& c) -> MechanismUpdate& { return c.system.simulation.mechanism_update; });
  t.choice<Integrator>("integrator", {{"rk3_exact_spool", Integrator::kRk3ExactSpool}, {"rk4", Integrator::kRk4}},
                       "the plant's integrator (rk4: the reference)",
                       [](P& c) -> Integrator& { return c.system.simulation.integrator; });
}

void plan(std::vector<Field>& out) {
  Table t{out, "plan."};
  auto pl = [](double PlanParams::*m) { return [m](P& c) -> double& { return c.plan.*m; }; };
  t.real("f_gr_hz", "Hz", at_least(0), "low-pass cut-off on the loader's roll and pitch rates (paper §5); 0 = none",
         pl(&PlanParams::f_gr_hz));
  t.integer("filter_order", closed(1, 8), "Butterworth order of that low-pass", [](P& c) -> int& { return c.plan.filter_order; });
  t.boolean("zero_phase", "offline only: forward-backward filtering (no lag, not causal)",
            [](P& c) -> bool& { return c.plan.zero_phase; });
  t.real("drift_hz", "Hz", open(0, 1), "high-pass on the rates before integration: removes only the slow drift",
         pl(&PlanParams::drift_hz));
  t.real("washout_hz", "Hz", right_open(0, 2), "reference layer: washout of roll and pitch to the middle; 0 = off",
         pl(&PlanParams::washout_hz));
  t.real("roll_scale", "", left_open(0, 2), "reference layer: motion scaling of roll about the middle", pl(&PlanParams::roll_scale));
  t.real("pitch_scale", "", left_open(0, 2), "reference layer: motion scaling of pitch about the middle",
         pl(&PlanParams::pitch_scale));
  t.real("velocity_fraction", "", left_open(0, 1), "planner's velocity limit, fraction of supervisor.velocity_limit_mps",
         pl(&PlanParams::velocity_fraction));
  t.real("accel_fraction", "", left_open(0, 1), "planner's acceleration limit, fraction of supervisor.accel_limit_mps2",
         pl(&PlanParams::accel_fraction));
  t.real("force_fraction", "", left_open(0, 1), "share of the actuator force the planned motion may use",
         pl(&PlanParams::force_fraction));
  t.real("lead_in_s", "s", closed(0, 60), "the servo holds the middle this long before the ride starts",
         pl(&PlanParams::lead_in_s));
}

void live(std::vector<Field>& out) {
  Table t{out, "live."};
  auto lv = [](double LiveParams::*m) { return [m](P& c) -> double& { return c.live.*m; }; };
  auto lim = [](double CueLimits::*m) { return [m](P& c) -> double& { return c.live.limits.*m; }; };
  t.real("cue_timeout_s", "s", left_open(0, 10), "the watchdog: no valid cue this long and the platform parks (cue_lost)",
         lv(&LiveParams::cue_timeout_s));
  t.real("playback_delay_s", "s", closed(0, 0.5), "cues play this long after they arrive: room to interpolate",
         lv(&LiveParams::playback_delay_s));
  t.real("extrapolation_horizon_s", "s", closed(0, 0.5), "beyond the newest cue, extrapolate at most this far, then hold",
         lv(&LiveParams::extrapolation_horizon_s));
  t.real("fade_time_s", "s", left_open(0, 60), "a pause, resume, intensity change or engage fades over this long",
         lv(&LiveParams::fade_time_s));
  t.real("estop_enable_delay_s", "s", closed(0, 1), "after an e-stop the park runs, and the enable drops this long after",
         lv(&LiveParams::estop_enable_delay_s));
  t.integer("overrun_consecutive", closed(1, 1000), "this many late steps in a row latch overrun (each one is counted)",
            [](P& c) -> int& { return c.live.overrun_consecutive; });
  t.real("stall_limit_s", "s", left_open(0, 1), "a wake-up later than this (the loop stalled) latches overrun at once",
         lv(&LiveParams::stall_limit_s));
  t.real("telemetry_rate_hz", "Hz", closed(50, 100), "telemetry datagrams per second (--telemetry); must divide the controller rate",
         lv(&LiveParams::telemetry_rate_hz));
  t.real("cue_omega_max_radps", "rad/s", left_open(0, 100), "a cue's rate beyond this is dropped as out of range",
         lim(&CueLimits::omega_max_radps));
  t.real("cue_force_max_mps2", "m/s2", left_open(0, 1000), "a cue's specific force beyond this is dropped as out of range",
         lim(&CueLimits::force_max_mps2));
  t.real("cue_angle_max_rad", "rad", left_open(0, 1.5), "a pose's roll or pitch beyond this is dropped as out of range",
         lim(&CueLimits::angle_max_rad));
}

std::vector<Field> build() {
  std::vector<Field> f;
  f.reserve(200);
  mechanism(f);
  hydraulics(f);
  truth(f);
  sensors(f);
  controller(f);
  supervisor(f);
  simulation(f);
  plan(f);
  live(f);
  return f;
}

}  // namespace

const std::vector<Field>& config_fields() {
  static const std::vector<Field> fields = build();
  return fields;
}

const Field* find_field(const std::string& key) {
  for (const Field& f : config_fields())
    if (f.key == key) return &f;
  return nullptr;
}

}  // namespace loadersim::config
