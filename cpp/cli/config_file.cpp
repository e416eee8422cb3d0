#include "config_file.hpp"

#include <cmath>
#include <initializer_list>
#include <sstream>
#include <toml++/toml.h>

namespace loadersim::cli {
namespace {

constexpr double kDeg = 3.141592653589793 / 180.0;

struct Reader {
  FileConfig& cfg;
  std::string error;

  std::string at(const toml::node& n) const {
    const toml::source_region& r = n.source();
    std::ostringstream o;
    o << cfg.path << ":" << r.begin.line << ":" << r.begin.column;
    return o.str();
  }
  bool fail(const toml::node& n, const std::string& field, const std::string& msg) {
    error = at(n) + ": " + field + ": " + msg;
    return false;
  }
  void note(const toml::node& n, const std::string& field) { cfg.where[field] = at(n); }

  bool keys(const toml::table& t, const std::string& prefix, std::initializer_list<const char*> allowed) {
    for (auto&& [k, v] : t) {
      bool ok = false;
      for (const char* a : allowed) ok = ok || k.str() == a;
      if (!ok) {
        std::string list;
        for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
        return fail(v, prefix + "." + std::string(k.str()), "unknown key (known: " + list + ")");
      }
    }
    return true;
  }
  // Sub-table, or null when absent; false on a non-table.
  bool sub(const toml::table& t, const char* key, const std::string& prefix, const toml::table*& out) {
    out = nullptr;
    const toml::node* n = t.get(key);
    if (!n) return true;
    if (!n->is_table()) return fail(*n, prefix + "." + key, "expected a table");
    out = n->as_table();
    note(*n, prefix + "." + key);
    return true;
  }
  bool number(const toml::node& n, const std::string& field, double& out) {
    if (!n.is_number()) return fail(n, field, "expected a number");
    const double v = n.value<double>().value_or(NAN);
    if (!std::isfinite(v)) return fail(n, field, "must be finite");
    out = v;
    return true;
  }
  bool num(const toml::table& t, const char* key, const std::string& prefix, double& out) {
    const toml::node* n = t.get(key);
    if (!n) return true;
    note(*n, prefix + "." + key);
    return number(*n, prefix + "." + key, out);
  }
  bool integer(const toml::table& t, const char* key, const std::string& prefix, int& out) {
    const toml::node* n = t.get(key);
    if (!n) return true;
    note(*n, prefix + "." + key);
    if (!n->is_integer()) return fail(*n, prefix + "." + key, "expected an integer");
    const std::int64_t v = n->value<std::int64_t>().value_or(0);
    if (v < 0 || v > 1000000000) return fail(*n, prefix + "." + key, "must be in [0, 1e9]");
    out = static_cast<int>(v);
    return true;
  }
  bool boolean(const toml::table& t, const char* key, const std::string& prefix, bool& out) {
    const toml::node* n = t.get(key);
    if (!n) return true;
    note(*n, prefix + "." + key);
    if (!n->is_boolean()) return fail(*n, prefix + "." + key, "expected true or false");
    out = n->value<bool>().value_or(false);
    return true;
  }
  template <int N>
  bool vec(const toml::table& t, const char* key, const std::string& prefix, Eigen::Matrix<double, N, 1>& out) {
    const toml::node* n = t.get(key);
    if (!n) return true;
    const std::string f = prefix + "." + key;
    note(*n, f);
    const toml::array* a = n->as_array();
    if (!a || static_cast<int>(a->size()) != N) return fail(*n, f, "expected a list of " + std::to_string(N) + " numbers");
    for (int i = 0; i < N; ++i)
      if (!number(*a->get(static_cast<std::size_t>(i)), f + "[" + std::to_string(i) + "]", out(i))) return false;
    return true;
  }
  bool inertia(const toml::table& t, const char* key, const std::string& prefix, Eigen::Matrix3d& out) {
    const toml::node* n = t.get(key);
    if (!n) return true;
    const std::string f = prefix + "." + key;
    note(*n, f);
    const toml::array* a = n->as_array();
    if (!a || a->size() != 3) return fail(*n, f, "expected a 3x3 matrix or [Ixx, Iyy, Izz]");
    if (!a->get(0)->is_array()) {
      Eigen::Vector3d d;
      for (int i = 0; i < 3; ++i)
        if (!number(*a->get(static_cast<std::size_t>(i)), f + "[" + std::to_string(i) + "]", d(i))) return false;
      out = d.asDiagonal();
      return true;
    }
    for (int r = 0; r < 3; ++r) {
      const toml::array* row = a->get(static_cast<std::size_t>(r))->as_array();
      if (!row || row->size() != 3) return fail(*a->get(static_cast<std::size_t>(r)), f, "expected rows of 3 numbers");
      for (int c = 0; c < 3; ++c)
        if (!number(*row->get(static_cast<std::size_t>(c)), f + "[" + std::to_string(r) + "]", out(r, c))) return false;
    }
    return true;
  }

  bool mechanism(const toml::table& m) {
    const std::string P = "mechanism";
    if (!keys(m, P, {"gravity_mps2", "points", "platform", "workspace", "actuators", "rocker2", "rocker3", "cylinder1",
                     "piston1", "cylinder4", "piston4"}))
      return false;
    MechanismParams& p = cfg.mechanism;
    if (!num(m, "gravity_mps2", P, p.gravity_mps2)) return false;
    const toml::table* t = nullptr;
    if (!sub(m, "points", P, t)) return false;
    if (t) {
      const char* names[] = {"A1", "B1", "A2", "A3", "B2", "B3", "C4", "A4"};
      Eigen::Vector3d* pts[] = {&p.A1, &p.B1, &p.A2, &p.A3, &p.B2, &p.B3, &p.C4, &p.A4};
      if (!keys(*t, P + ".points", {"A1", "B1", "A2", "A3", "B2", "B3", "C4", "A4"})) return false;
      for (int i = 0; i < 8; ++i) {
        if (!t->get(names[i]))
          return fail(*m.get("points"), P + ".points." + names[i], "missing; a [mechanism.points] table must give all eight points");
        if (!vec<3>(*t, names[i], P + ".points", *pts[i])) return false;
      }
    }
    if (!sub(m, "platform", P, t)) return false;
    if (t) {
      if (!keys(*t, P + ".platform", {"mass_kg", "com_m", "inertia_kgm2"}) ||
          !num(*t, "mass_kg", P + ".platform", p.platform_mass_kg) ||
          !vec<3>(*t, "com_m", P + ".platform", p.platform_com_m) ||
          !inertia(*t, "inertia_kgm2", P + ".platform", p.platform_inertia_kgm2))
        return false;
    }
    if (!sub(m, "workspace", P, t)) return false;
    if (t) {
      double r = p.workspace_roll_max_rad / kDeg, q = p.workspace_pitch_max_rad / kDeg;
      if (!keys(*t, P + ".workspace", {"roll_max_deg", "pitch_max_deg"}) || !num(*t, "roll_max_deg", P + ".workspace", r) ||
          !num(*t, "pitch_max_deg", P + ".workspace", q))
        return false;
      p.workspace_roll_max_rad = r * kDeg;
      p.workspace_pitch_max_rad = q * kDeg;
    }
    if (!sub(m, "actuators", P, t)) return false;
    if (t) {
      Eigen::Vector2d a(p.end_stop_min_m(0), p.end_stop_max_m(0)), b(p.end_stop_min_m(1), p.end_stop_max_m(1));
      if (!keys(*t, P + ".actuators", {"s1_end_stops_m", "s4_end_stops_m"}) ||
          !vec<2>(*t, "s1_end_stops_m", P + ".actuators", a) || !vec<2>(*t, "s4_end_stops_m", P + ".actuators", b))
        return false;
      p.end_stop_min_m = Vector2(a(0), b(0));
      p.end_stop_max_m = Vector2(a(1), b(1));
    }
    for (auto [name, body] : {std::pair{"rocker2", &p.rocker2}, std::pair{"rocker3", &p.rocker3}}) {
      if (!sub(m, name, P, t)) return false;
      if (t && (!keys(*t, P + "." + name, {"mass_kg", "com_m", "inertia_kgm2"}) || !num(*t, "mass_kg", P + "." + name, body->mass_kg) ||
                !vec<3>(*t, "com_m", P + "." + name, body->com_m) || !inertia(*t, "inertia_kgm2", P + "." + name, body->inertia_kgm2)))
        return false;
    }
    for (auto [name, body] : {std::pair{"cylinder1", &p.cylinder1}, std::pair{"piston1", &p.piston1},
                              std::pair{"cylinder4", &p.cylinder4}, std::pair{"piston4", &p.piston4}}) {
      if (!sub(m, name, P, t)) return false;
      const std::string f = P + "." + name;
      if (t && (!keys(*t, f, {"mass_kg", "com_offset_m", "transverse_inertia_kgm2"}) || !num(*t, "mass_kg", f, body->mass_kg) ||
                !num(*t, "com_offset_m", f, body->com_offset_m) ||
                !num(*t, "transverse_inertia_kgm2", f, body->transverse_inertia_kgm2)))
        return false;
    }
    return true;
  }

  bool hydraulics(const toml::table& h) {
    const std::string P = "hydraulics";
    if (!keys(h, P, {"supply", "actuator1", "actuator4"})) return false;
    const toml::table* t = nullptr;
    SupplyParams& s = cfg.hydraulics.supply;
    if (!sub(h, "supply", P, t)) return false;
    if (t) {
      const std::string f = P + ".supply";
      if (!keys(*t, f, {"supply_pressure_pa", "tank_pressure_pa", "relief_pressure_pa", "relief_gain_m3ps_pa",
                        "vapour_pressure_pa", "bulk_modulus_pa"}) ||
          !num(*t, "supply_pressure_pa", f, s.supply_pressure_pa) || !num(*t, "tank_pressure_pa", f, s.tank_pressure_pa) ||
          !num(*t, "relief_pressure_pa", f, s.relief_pressure_pa) || !num(*t, "relief_gain_m3ps_pa", f, s.relief_gain_m3ps_pa) ||
          !num(*t, "vapour_pressure_pa", f, s.vapour_pressure_pa) || !num(*t, "bulk_modulus_pa", f, s.bulk_modulus_pa))
        return false;
    }
    for (int i = 0; i < 2; ++i) {
      const char* act = i == 0 ? "actuator1" : "actuator4";
      const std::string A = P + "." + act;
      if (!sub(h, act, P, t)) return false;
      if (!t) continue;
      if (!keys(*t, A, {"valve", "cylinder"})) return false;
      const toml::table* v = nullptr;
      if (!sub(*t, "valve", A, v)) return false;
      ValveParams& vp = cfg.hydraulics.valve[static_cast<std::size_t>(i)];
      const std::string fv = A + ".valve";
      if (v && (!keys(*v, fv, {"rated_flow_m3ps", "rated_drop_pa", "bandwidth_hz", "damping", "lap", "null_leakage_m3ps_pa",
                               "laminar_drop_pa"}) ||
                !num(*v, "rated_flow_m3ps", fv, vp.rated_flow_m3ps) || !num(*v, "rated_drop_pa", fv, vp.rated_drop_pa) ||
                !num(*v, "bandwidth_hz", fv, vp.bandwidth_hz) || !num(*v, "damping", fv, vp.damping) ||
                !num(*v, "lap", fv, vp.lap) || !num(*v, "null_leakage_m3ps_pa", fv, vp.null_leakage_m3ps_pa) ||
                !num(*v, "laminar_drop_pa", fv, vp.laminar_drop_pa)))
        return false;
      const toml::table* c = nullptr;
      if (!sub(*t, "cylinder", A, c)) return false;
      CylinderParams& cp = cfg.hydraulics.cylinder[static_cast<std::size_t>(i)];
      const std::string fc = A + ".cylinder";
      if (c) {
        const std::pair<const char*, double*> fields[] = {
            {"bore_m", &cp.bore_m}, {"rod_m", &cp.rod_m}, {"dead_volume_cap_m3", &cp.dead_volume_cap_m3},
            {"dead_volume_rod_m3", &cp.dead_volume_rod_m3}, {"internal_leakage_m3ps_pa", &cp.internal_leakage_m3ps_pa},
            {"viscous_nspm", &cp.viscous_nspm}, {"coulomb_n", &cp.coulomb_n}, {"static_n", &cp.static_n},
            {"stribeck_velocity_mps", &cp.stribeck_velocity_mps}, {"friction_smoothing_mps", &cp.friction_smoothing_mps},
            {"end_stop_stiffness_npm", &cp.end_stop_stiffness_npm}, {"end_stop_damping_nspm", &cp.end_stop_damping_nspm},
            {"cushion_length_m", &cp.cushion_length_m}, {"cushion_damping_nspm", &cp.cushion_damping_nspm}};
        for (auto&& [k, v2] : *c) {
          bool known = false;
          for (const auto& fd : fields) known = known || k.str() == fd.first;
          if (!known) return fail(v2, fc + "." + std::string(k.str()), "unknown key");
        }
        for (const auto& fd : fields)
          if (!num(*c, fd.first, fc, *fd.second)) return false;
      }
    }
    return true;
  }

  bool controller(const toml::table& c) {
    const std::string P = "controller";
    if (!keys(c, P, {"rate_hz", "feedforward", "flow_feedforward", "id_feedforward", "force_limit_fraction",
                     "min_valve_drop_pa", "actuator1", "actuator4"}))
      return false;
    ControllerParams& p = cfg.controller;
    if (!num(c, "rate_hz", P, p.rate_hz) || !boolean(c, "feedforward", P, p.feedforward) ||
        !boolean(c, "flow_feedforward", P, p.flow_feedforward) || !boolean(c, "id_feedforward", P, p.id_feedforward) ||
        !num(c, "force_limit_fraction", P, p.force_limit_fraction) || !num(c, "min_valve_drop_pa", P, p.min_valve_drop_pa))
      return false;
    for (int i = 0; i < 2; ++i) {
      const char* act = i == 0 ? "actuator1" : "actuator4";
      const toml::table* t = nullptr;
      if (!sub(c, act, P, t)) return false;
      if (!t) continue;
      AxisGains& a = p.axis[static_cast<std::size_t>(i)];
      const std::string f = P + "." + act;
      if (!keys(*t, f, {"kp", "ki", "kd", "tau_s", "kt", "force_gain_per_n", "flow_ff_gain", "id_ff_gain"}) ||
          !num(*t, "kp", f, a.position.kp) || !num(*t, "ki", f, a.position.ki) || !num(*t, "kd", f, a.position.kd) ||
          !num(*t, "tau_s", f, a.position.tau_s) || !num(*t, "kt", f, a.position.kt) ||
          !num(*t, "force_gain_per_n", f, a.force_gain_per_n) || !num(*t, "flow_ff_gain", f, a.flow_ff_gain) ||
          !num(*t, "id_ff_gain", f, a.id_ff_gain))
        return false;
    }
    return true;
  }

  bool sensors(const toml::table& s) {
    const std::string P = "sensors";
    SensorParams& p = cfg.sensors;
    return keys(s, P, {"displacement_resolution_m", "displacement_noise_m", "displacement_offset_m",
                       "pressure_resolution_pa", "pressure_noise_pa", "pressure_offset_pa"}) &&
           num(s, "displacement_resolution_m", P, p.displacement_resolution_m) &&
           num(s, "displacement_noise_m", P, p.displacement_noise_m) &&
           vec<2>(s, "displacement_offset_m", P, p.displacement_offset_m) &&
           num(s, "pressure_resolution_pa", P, p.pressure_resolution_pa) && num(s, "pressure_noise_pa", P, p.pressure_noise_pa) &&
           vec<4>(s, "pressure_offset_pa", P, p.pressure_offset_pa);
  }

  bool supervisor(const toml::table& s) {
    const std::string P = "supervisor";
    SupervisorParams& p = cfg.supervisor;
    if (!keys(s, P, {"soft_min_m", "soft_max_m", "velocity_limit_mps", "accel_limit_mps2", "park_accel_at_com_g",
                     "park_velocity_mps", "park_jerk_mps3", "engage_pressure_time_s", "engage_speed_mps",
                     "following_error_m", "pressure_limit_pa", "pressure_max_pa", "pressure_min_pa", "supply_min_pa",
                     "displacement_margin_m", "displacement_rate_max_mps", "stuck_samples", "stuck_valve_min",
                     "overrun_budget_s", "end_stop_overtravel_m"}))
      return false;
    const std::pair<const char*, double*> f[] = {
        {"park_accel_at_com_g", &p.park_accel_at_com_g}, {"park_velocity_mps", &p.park_velocity_mps},
        {"park_jerk_mps3", &p.park_jerk_mps3}, {"engage_pressure_time_s", &p.engage_pressure_time_s},
        {"engage_speed_mps", &p.engage_speed_mps}, {"following_error_m", &p.following_error_m},
        {"pressure_limit_pa", &p.pressure_limit_pa}, {"pressure_max_pa", &p.pressure_max_pa},
        {"pressure_min_pa", &p.pressure_min_pa}, {"supply_min_pa", &p.supply_min_pa},
        {"displacement_margin_m", &p.displacement_margin_m}, {"displacement_rate_max_mps", &p.displacement_rate_max_mps},
        {"stuck_valve_min", &p.stuck_valve_min}, {"overrun_budget_s", &p.overrun_budget_s},
        {"end_stop_overtravel_m", &p.end_stop_overtravel_m}};
    for (const auto& [k, v] : f)
      if (!num(s, k, P, *v)) return false;
    return vec<2>(s, "soft_min_m", P, p.soft_min_m) && vec<2>(s, "soft_max_m", P, p.soft_max_m) &&
           vec<2>(s, "velocity_limit_mps", P, p.velocity_limit_mps) && vec<2>(s, "accel_limit_mps2", P, p.accel_limit_mps2) &&
           integer(s, "stuck_samples", P, p.stuck_samples);
  }

  bool truth(const toml::table& t) {
    const std::string P = "truth";
    PlantTruth& p = cfg.truth;
    return keys(t, P, {"payload", "bulk_modulus", "valve_gain", "friction", "supply_pressure", "valve_bandwidth",
                       "displacement_offset_m"}) &&
           num(t, "payload", P, p.payload) && num(t, "bulk_modulus", P, p.bulk_modulus) &&
           num(t, "valve_gain", P, p.valve_gain) && num(t, "friction", P, p.friction) &&
           num(t, "supply_pressure", P, p.supply_pressure) && num(t, "valve_bandwidth", P, p.valve_bandwidth) &&
           vec<2>(t, "displacement_offset_m", P, p.displacement_offset_m);
  }

  bool simulation(const toml::table& s) {
    const std::string P = "simulation";
    if (!keys(s, P, {"plant_substeps", "seed", "mechanism_update", "integrator"})) return false;
    int seed = static_cast<int>(cfg.simulation.seed);
    if (!integer(s, "plant_substeps", P, cfg.simulation.plant_substeps) || !integer(s, "seed", P, seed)) return false;
    cfg.simulation.seed = static_cast<std::uint64_t>(seed);
    if (const toml::node* n = s.get("mechanism_update")) {
      note(*n, P + ".mechanism_update");
      const std::string v = n->value<std::string>().value_or("");
      if (v == "every_step") cfg.simulation.mechanism_update = MechanismUpdate::kEveryStep;
      else if (v == "every_stage") cfg.simulation.mechanism_update = MechanismUpdate::kEveryStage;
      else return fail(*n, P + ".mechanism_update", "must be 'every_step' or 'every_stage'");
    }
    if (const toml::node* n = s.get("integrator")) {
      note(*n, P + ".integrator");
      const std::string v = n->value<std::string>().value_or("");
      if (v == "rk3_exact_spool") cfg.simulation.integrator = Integrator::kRk3ExactSpool;
      else if (v == "rk4") cfg.simulation.integrator = Integrator::kRk4;
      else return fail(*n, P + ".integrator", "must be 'rk3_exact_spool' or 'rk4'");
    }
    return true;
  }
};

// Parses `path`; on failure one line "file[:line:column]: …" in `error`.
bool parse(const std::string& path, toml::table& doc, std::string& error) {
  try {  // this toml++ build reports parse errors as exceptions (non-real-time code: fine)
    doc = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    std::ostringstream o;
    if (e.source().begin.line == 0) o << path << ": cannot read or parse: " << e.description();
    else o << path << ":" << e.source().begin.line << ":" << e.source().begin.column << ": not valid TOML: " << e.description();
    error = o.str();
    return false;
  }
  return true;
}

}  // namespace

std::string FileConfig::locate(const std::string& field) const {
  std::string f = field;
  while (!f.empty()) {
    const auto it = where.find(f);
    if (it != where.end()) return it->second;
    const auto dot = f.find_last_of('.');
    if (dot == std::string::npos) break;
    f = f.substr(0, dot);
  }
  return path;
}

bool read_config(const std::string& path, FileConfig& out, std::string& error) {
  out = FileConfig{};
  out.path = path;
  toml::table doc;
  if (!parse(path, doc, error)) return false;
  Reader r{out, {}};
  for (auto&& [k, v] : doc) {
    const std::string key(k.str());
    const toml::table* t = v.as_table();
    if (!t) {
      r.fail(v, key, "expected a table");
      error = r.error;
      return false;
    }
    r.note(v, key);
    bool ok = true;
    if (key == "mechanism") ok = r.mechanism(*t);
    else if (key == "hydraulics") ok = r.hydraulics(*t);
    else if (key == "controller") ok = r.controller(*t);
    else if (key == "sensors") ok = r.sensors(*t);
    else if (key == "supervisor") ok = r.supervisor(*t);
    else if (key == "simulation") ok = r.simulation(*t);
    else if (key == "truth") ok = r.truth(*t);
    else if (key == "plan") ok = true;  // the motion planner's section, read by the Python harness (planner.py)
    else ok = r.fail(v, key, "unknown section (known: controller, hydraulics, mechanism, plan, sensors, simulation, supervisor, truth)");
    if (!ok) {
      error = r.error;
      return false;
    }
  }
  return true;
}

bool read_gains(const std::string& path, FileConfig& cfg, std::string& error) {
  toml::table doc;
  if (!parse(path, doc, error)) return false;
  const std::string config_path = cfg.path;
  cfg.path = path;  // locations noted while reading point into the gain file
  Reader r{cfg, {}};
  bool ok = true;
  for (auto&& [k, v] : doc) {
    const std::string key(k.str());
    const toml::table* t = v.as_table();
    if (key != "controller") ok = r.fail(v, key, "a gain file holds only the [controller] section");
    else if (!t) ok = r.fail(v, key, "expected a table");
    else {
      r.note(v, key);
      ok = r.controller(*t);
    }
    if (!ok) break;
  }
  cfg.path = config_path;
  if (!ok) error = r.error;
  return ok;
}

SystemParams system_params(const FileConfig& cfg) {
  SystemParams p;
  p.mechanism = cfg.mechanism;
  p.hydraulics = cfg.hydraulics;
  p.truth = cfg.truth;
  p.controller = cfg.controller;
  p.sensors = cfg.sensors;
  p.supervisor = cfg.supervisor;
  p.simulation = cfg.simulation;
  return p;
}

bool build_simulator(const FileConfig& cfg, Simulator& sim, std::string& error) {
  if (ConfigError e = sim.configure(system_params(cfg))) {
    error = cfg.locate(e.field) + ": " + e.field + ": " + e.message;
    return false;
  }
  return true;
}

}  // namespace loadersim::cli
