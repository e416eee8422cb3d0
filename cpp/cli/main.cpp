// loadersim-controller: runs the servo loop (supervisor + cascade) against the plant model on a reference file.
//
//   loadersim-controller --config FILE --reference CSV --out CSV
//
// The reference CSV has a header "t,s1,s4" (s, m) or "t,roll,pitch" (s, rad) and one row per sample, time
// strictly increasing; it is checked whole before anything runs, and resampled (linearly) to the controller
// rate. The log CSV starts with comment lines (version, config file and its FNV-1a hash, units) and has one
// row per controller sample. A short summary goes to stdout. Exit codes: 0 run completed, 1 the simulation
// stopped on a status, 2 bad command line or input (one line on stderr naming file, line and column).
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "config_file.hpp"

#ifndef LOADERSIM_VERSION
#define LOADERSIM_VERSION "unknown"
#endif

namespace {

using namespace loadersim;

// The parsed configuration as JSON, keys as in the TOML file (and as Python's Config.to_dict()).
void print_config(const cli::FileConfig& c) {
  std::ostringstream o;
  o.precision(17);
  auto vec = [&](const double* v, int n) {
    o << "[";
    for (int i = 0; i < n; ++i) o << (i ? ", " : "") << v[i];
    o << "]";
  };
  auto key = [&](const char* k) { o << "\"" << k << "\": "; };
  const MechanismParams& m = c.mechanism;
  o << "{\"mechanism\": {";
  key("gravity_mps2");
  o << m.gravity_mps2 << ", \"points\": {";
  const char* names[] = {"A1", "B1", "A2", "A3", "B2", "B3", "C4", "A4"};
  const Eigen::Vector3d* pts[] = {&m.A1, &m.B1, &m.A2, &m.A3, &m.B2, &m.B3, &m.C4, &m.A4};
  for (int i = 0; i < 8; ++i) {
    o << (i ? ", " : "");
    key(names[i]);
    vec(pts[i]->data(), 3);
  }
  o << "}, \"platform\": {";
  key("mass_kg");
  o << m.platform_mass_kg << ", ";
  key("com_m");
  vec(m.platform_com_m.data(), 3);
  o << ", ";
  key("inertia_kgm2");
  o << "[";
  for (int r = 0; r < 3; ++r) {
    const Eigen::Vector3d row = m.platform_inertia_kgm2.row(r).transpose();
    o << (r ? ", " : "");
    vec(row.data(), 3);
  }
  o << "]}, \"workspace\": {";
  key("roll_max_deg");
  o << m.workspace_roll_max_rad * 57.29577951308232 << ", ";
  key("pitch_max_deg");
  o << m.workspace_pitch_max_rad * 57.29577951308232 << "}, \"actuators\": {";
  const double s1[2] = {m.end_stop_min_m(0), m.end_stop_max_m(0)}, s4[2] = {m.end_stop_min_m(1), m.end_stop_max_m(1)};
  key("s1_end_stops_m");
  vec(s1, 2);
  o << ", ";
  key("s4_end_stops_m");
  vec(s4, 2);
  o << "}}, \"hydraulics\": {\"supply\": {";
  const SupplyParams& sp = c.hydraulics.supply;
  o << "\"supply_pressure_pa\": " << sp.supply_pressure_pa << ", \"tank_pressure_pa\": " << sp.tank_pressure_pa
    << ", \"relief_pressure_pa\": " << sp.relief_pressure_pa << ", \"relief_gain_m3ps_pa\": " << sp.relief_gain_m3ps_pa
    << ", \"vapour_pressure_pa\": " << sp.vapour_pressure_pa << ", \"bulk_modulus_pa\": " << sp.bulk_modulus_pa << "}";
  for (int i = 0; i < 2; ++i) {
    const ValveParams& v = c.hydraulics.valve[static_cast<std::size_t>(i)];
    const CylinderParams& y = c.hydraulics.cylinder[static_cast<std::size_t>(i)];
    o << ", \"actuator" << (i == 0 ? 1 : 4) << "\": {\"valve\": {\"rated_flow_m3ps\": " << v.rated_flow_m3ps
      << ", \"rated_drop_pa\": " << v.rated_drop_pa << ", \"bandwidth_hz\": " << v.bandwidth_hz << ", \"damping\": "
      << v.damping << ", \"lap\": " << v.lap << ", \"null_leakage_m3ps_pa\": " << v.null_leakage_m3ps_pa
      << ", \"laminar_drop_pa\": " << v.laminar_drop_pa << "}, \"cylinder\": {\"bore_m\": " << y.bore_m
      << ", \"rod_m\": " << y.rod_m << ", \"dead_volume_cap_m3\": " << y.dead_volume_cap_m3
      << ", \"dead_volume_rod_m3\": " << y.dead_volume_rod_m3 << ", \"internal_leakage_m3ps_pa\": "
      << y.internal_leakage_m3ps_pa << ", \"viscous_nspm\": " << y.viscous_nspm << ", \"coulomb_n\": " << y.coulomb_n
      << ", \"static_n\": " << y.static_n << ", \"stribeck_velocity_mps\": " << y.stribeck_velocity_mps
      << ", \"friction_smoothing_mps\": " << y.friction_smoothing_mps << ", \"end_stop_stiffness_npm\": "
      << y.end_stop_stiffness_npm << ", \"end_stop_damping_nspm\": " << y.end_stop_damping_nspm
      << ", \"cushion_length_m\": " << y.cushion_length_m << ", \"cushion_damping_nspm\": " << y.cushion_damping_nspm
      << "}}";
  }
  const ControllerParams& k = c.controller;
  o << "}, \"controller\": {\"rate_hz\": " << k.rate_hz << ", \"feedforward\": " << (k.feedforward ? "true" : "false")
    << ", \"flow_feedforward\": " << (k.flow_feedforward ? "true" : "false") << ", \"id_feedforward\": "
    << (k.id_feedforward ? "true" : "false") << ", \"force_limit_fraction\": " << k.force_limit_fraction
    << ", \"min_valve_drop_pa\": " << k.min_valve_drop_pa;
  for (int i = 0; i < 2; ++i) {
    const AxisGains& a = k.axis[static_cast<std::size_t>(i)];
    o << ", \"actuator" << (i == 0 ? 1 : 4) << "\": {\"kp\": " << a.position.kp << ", \"ki\": " << a.position.ki
      << ", \"kd\": " << a.position.kd << ", \"tau_s\": " << a.position.tau_s << ", \"kt\": " << a.position.kt
      << ", \"force_gain_per_n\": " << a.force_gain_per_n << ", \"flow_ff_gain\": " << a.flow_ff_gain
      << ", \"id_ff_gain\": " << a.id_ff_gain << "}";
  }
  const PlantTruth& tr = c.truth;
  o << "}, \"truth\": {\"payload\": " << tr.payload << ", \"bulk_modulus\": " << tr.bulk_modulus
    << ", \"valve_gain\": " << tr.valve_gain << ", \"friction\": " << tr.friction << ", \"supply_pressure\": "
    << tr.supply_pressure << ", \"valve_bandwidth\": " << tr.valve_bandwidth << ", ";
  key("displacement_offset_m");
  vec(tr.displacement_offset_m.data(), 2);
  const SupervisorParams& sv = c.supervisor;
  o << "}, \"supervisor\": {\"end_stop_overtravel_m\": " << sv.end_stop_overtravel_m << ", ";
  key("soft_min_m");
  vec(sv.soft_min_m.data(), 2);
  o << ", ";
  key("soft_max_m");
  vec(sv.soft_max_m.data(), 2);
  o << "}, \"sensors\": {";
  key("displacement_offset_m");
  vec(c.sensors.displacement_offset_m.data(), 2);
  const SimulationParams& sim = c.simulation;
  o << "}, \"simulation\": {\"plant_substeps\": " << sim.plant_substeps << ", \"seed\": " << sim.seed
    << ", \"mechanism_update\": \"" << (sim.mechanism_update == MechanismUpdate::kEveryStage ? "every_stage" : "every_step")
    << "\", \"integrator\": \"" << (sim.integrator == Integrator::kRk4 ? "rk4" : "rk3_exact_spool")
    << "\"}}";
  std::cout << o.str() << "\n";
}

int usage(std::ostream& os, int code) {
  os << "usage: loadersim-controller --config FILE [--gains FILE] --reference CSV --out CSV\n"
        "  --config FILE     loadersim TOML configuration (configs/default.toml shows every key)\n"
        "  --gains FILE      gain file ([controller] section only, e.g. from the tuning harness) over the config\n"
        "  --reference CSV   header t,s1,s4 (s, m) or t,roll,pitch (s, rad); time strictly increasing\n"
        "  --out CSV         log, one row per controller sample\n"
        "  --print-config    print the parsed configuration as JSON and exit (needs --config)\n"
        "  --version         print the version\n";
  return code;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  const auto e = s.find_last_not_of(" \t\r");
  return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}

std::uint64_t fnv1a(const std::string& bytes) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : bytes) h = (h ^ c) * 1099511628211ull;
  return h;
}

struct Reference {
  bool lengths = true;                 // t,s1,s4 (else t,roll,pitch)
  std::vector<double> t, a, b;         // columns 1..3
};

// Reads and checks the whole reference file; on error returns false with one line in `err`.
// `overtravel_m` > 0 (the supervisor's end_stop_overtravel_m: commissioning, a zeroing sweep): lengths may reach
// that far past the end stops instead of staying inside the workspace box.
bool read_reference(const std::string& path, const Mechanism& mech, double overtravel_m, Reference& ref,
                    std::string& err) {
  std::ifstream in(path);
  if (!in) return err = path + ": cannot read", false;
  std::string line;
  int lineno = 0;
  auto where = [&](int col) { return path + ":" + std::to_string(lineno) + ":" + std::to_string(col) + ": "; };
  while (std::getline(in, line)) {
    ++lineno;
    const std::string l = trim(line);
    if (l.empty() || l[0] == '#') continue;
    // header
    std::vector<std::string> names;
    std::stringstream ss(l);
    std::string f;
    while (std::getline(ss, f, ',')) names.push_back(trim(f));
    if (l.back() == ',') names.push_back("");
    if (names == std::vector<std::string>{"t", "s1", "s4"}) ref.lengths = true;
    else if (names == std::vector<std::string>{"t", "roll", "pitch"}) ref.lengths = false;
    else return err = where(1) + "header must be 't,s1,s4' (s, m) or 't,roll,pitch' (s, rad), got '" + l + "'", false;
    break;
  }
  if (lineno == 0 || in.eof()) return err = path + ":" + std::to_string(std::max(lineno, 1)) + ":1: no header line (expected 't,s1,s4' or 't,roll,pitch')", false;
  const char* names[3] = {"t", ref.lengths ? "s1" : "roll", ref.lengths ? "s4" : "pitch"};
  const double rmax = mech.params().workspace_roll_max_rad, pmax = mech.params().workspace_pitch_max_rad;
  MechanismData d;
  while (std::getline(in, line)) {
    ++lineno;
    const std::string l = trim(line);
    if (l.empty() || l[0] == '#') continue;
    std::vector<std::string> fields;
    std::stringstream ss(l);
    std::string f;
    while (std::getline(ss, f, ',')) fields.push_back(trim(f));
    if (l.back() == ',') fields.push_back("");  // getline drops an empty last field
    if (fields.size() != 3)
      return err = where(1) + "expected 3 columns (" + names[0] + "," + names[1] + "," + names[2] + "), got " +
                   std::to_string(fields.size()), false;
    double v[3];
    for (int c = 0; c < 3; ++c) {
      char* end = nullptr;
      v[c] = std::strtod(fields[c].c_str(), &end);
      if (fields[c].empty() || end == nullptr || *end != '\0')
        return err = where(c + 1) + "column '" + names[c] + "' is not a number: '" + fields[c] + "'", false;
      if (!std::isfinite(v[c])) return err = where(c + 1) + "column '" + names[c] + "' is not finite", false;
    }
    if (!ref.t.empty() && !(v[0] > ref.t.back()))
      return err = where(1) + "time must increase strictly (" + fields[0] + " after " + std::to_string(ref.t.back()) + ")", false;
    // inside the workspace (the roll/pitch box)
    double roll = v[1], pitch = v[2];
    if (ref.lengths) {
      if (forward(mech, d, Vector2(v[1], v[2])) != Status::kOk)
        return err = where(2) + "lengths (" + fields[1] + ", " + fields[2] + ") cannot be assembled", false;
      roll = d.roll_rad, pitch = d.pitch_rad;
    }
    const double tol = 1e-9;
    if (ref.lengths && overtravel_m > 0) {
      const MechanismParams& mp = mech.params();
      for (int i = 0; i < 2; ++i)
        if (v[i + 1] < mp.end_stop_min_m(i) - overtravel_m - tol || v[i + 1] > mp.end_stop_max_m(i) + overtravel_m + tol) {
          std::ostringstream o;
          o << where(i + 2) << names[i + 1] << " = " << v[i + 1] << " m lies more than end_stop_overtravel_m ("
            << overtravel_m << " m) past the end stops [" << mp.end_stop_min_m(i) << ", " << mp.end_stop_max_m(i) << "] m";
          return err = o.str(), false;
        }
    } else if (std::abs(roll) > rmax + tol || std::abs(pitch) > pmax + tol) {
      std::ostringstream o;
      o << where(2) << "outside the workspace: roll " << roll * 57.29577951308232 << " deg, pitch "
        << pitch * 57.29577951308232 << " deg (limits ±" << rmax * 57.29577951308232 << " × ±"
        << pmax * 57.29577951308232 << " deg)";
      return err = o.str(), false;
    }
    ref.t.push_back(v[0]);
    ref.a.push_back(ref.lengths ? v[1] : roll);
    ref.b.push_back(ref.lengths ? v[2] : pitch);
  }
  if (ref.t.size() < 2) return err = path + ":" + std::to_string(lineno) + ":1: needs at least 2 samples", false;
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  std::string config, gains, reference, out;
  bool print = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](std::string& dst) {
      if (i + 1 >= argc) return false;
      dst = argv[++i];
      return true;
    };
    if (a == "--help" || a == "-h") return usage(std::cout, 0);
    if (a == "--version") return std::cout << "loadersim-controller " << LOADERSIM_VERSION << "\n", 0;
    if (a == "--config" && value(config)) continue;
    if (a == "--gains" && value(gains)) continue;
    if (a == "--reference" && value(reference)) continue;
    if (a == "--out" && value(out)) continue;
    if (a == "--print-config") {
      print = true;
      continue;
    }
    std::cerr << "loadersim-controller: unknown or incomplete argument '" << a << "'\n";
    return usage(std::cerr, 2);
  }
  if (config.empty() || (!print && (reference.empty() || out.empty()))) return usage(std::cerr, 2);

  cli::FileConfig cfg;
  std::string err;
  if (!cli::read_config(config, cfg, err)) return std::cerr << err << "\n", 2;
  if (!gains.empty() && !cli::read_gains(gains, cfg, err)) return std::cerr << err << "\n", 2;
  if (print) return print_config(cfg), 0;
  Simulator sim;
  if (!cli::build_simulator(cfg, sim, err)) return std::cerr << err << "\n", 2;
  const Mechanism& mech = sim.controller().model().mechanism();
  Reference ref;
  if (!read_reference(reference, mech, cfg.supervisor.end_stop_overtravel_m, ref, err)) return std::cerr << err << "\n", 2;

  // resample to the controller rate, lengths, derivatives by central differences
  const double dt = sim.controller().dt_s();
  const double span = ref.t.back() - ref.t.front();
  const double max_span = 1800.0;  // 30 min at the controller rate: 3.6 M samples, about 0.7 GB of log
  if (span < 2.0 * dt || span > max_span) {
    std::cerr << reference << ": the time column spans " << span << " s; it must cover at least two controller periods ("
              << 2.0 * dt << " s) and at most " << max_span << " s\n";
    return 2;
  }
  const int n = static_cast<int>(std::floor(span / dt + 1e-9)) + 1;
  std::vector<double> s(2 * n), sd(2 * n), sdd(2 * n);
  std::size_t j = 0;
  MechanismData d;
  for (int k = 0; k < n; ++k) {
    const double t = ref.t.front() + k * dt;
    while (j + 2 < ref.t.size() && ref.t[j + 1] < t) ++j;
    const double w = std::clamp((t - ref.t[j]) / (ref.t[j + 1] - ref.t[j]), 0.0, 1.0);
    const double a = ref.a[j] + w * (ref.a[j + 1] - ref.a[j]), b = ref.b[j] + w * (ref.b[j + 1] - ref.b[j]);
    if (ref.lengths) {
      s[2 * k] = a, s[2 * k + 1] = b;
    } else {
      if (inverse(mech, d, a, b) != Status::kOk) return std::cerr << reference << ": pose not reachable at t = " << t << "\n", 2;
      s[2 * k] = d.s.x(), s[2 * k + 1] = d.s.y();
    }
  }
  for (int k = 0; k < n; ++k)
    for (int i = 0; i < 2; ++i) {
      const int km = std::max(k - 1, 0), kp = std::min(k + 1, n - 1);
      sd[2 * k + i] = (s[2 * kp + i] - s[2 * km + i]) / ((kp - km) * dt);
    }
  for (int k = 0; k < n; ++k)
    for (int i = 0; i < 2; ++i) {
      const int km = std::max(k - 1, 0), kp = std::min(k + 1, n - 1);
      sdd[2 * k + i] = (sd[2 * kp + i] - sd[2 * km + i]) / ((kp - km) * dt);
    }

  std::vector<double> ls(2 * n), lsm(2 * n), lf(2 * n), lfd(2 * n), lv(2 * n), lp(4 * n), lw(n), lr(n), lq(n), la(2 * n),
      lpm(4 * n), lps(n);
  std::vector<std::uint8_t> lst(n);
  std::vector<std::uint32_t> lfa(n);
  SimulationLog log;
  log.s = ls.data(), log.s_measured = lsm.data(), log.force = lf.data(), log.force_demand = lfd.data();
  log.valve = lv.data(), log.pressure = lp.data(), log.supply_power = lw.data(), log.roll = lr.data();
  log.pitch = lq.data(), log.s_ref_applied = la.data(), log.state = lst.data(), log.faults = lfa.data();
  log.pressure_measured = lpm.data(), log.supply_pressure_measured = lps.data();
  int failed = -1;
  SimulationSummary summary;
  const Status st = simulate(sim, n, s.data(), sd.data(), sdd.data(), log, &failed, Scenario{}, &summary);

  std::ifstream cf(config);
  const std::string cfg_bytes((std::istreambuf_iterator<char>(cf)), std::istreambuf_iterator<char>());
  std::ofstream o(out);
  if (!o) return std::cerr << out << ": cannot write\n", 2;
  char hash[32];
  std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(fnv1a(cfg_bytes)));
  o << "# loadersim-controller " << LOADERSIM_VERSION << "\n# config " << config << " fnv1a64 " << hash
    << "\n# reference " << reference << ", " << n << " samples at " << 1.0 / dt << " Hz\n"
    << "# units: s, m, N, 1 (valve), Pa, W, rad; state 0 OFF 1 ENGAGING 2 ENGAGED 3 PARKING 4 PARKED 5 HOLD\n"
    << "t_s,s1_ref_m,s4_ref_m,s1_applied_m,s4_applied_m,s1_m,s4_m,s1_measured_m,s4_measured_m,force1_n,force4_n,"
       "force_demand1_n,force_demand4_n,valve1,valve4,p1_cap_pa,p1_rod_pa,p4_cap_pa,p4_rod_pa,supply_power_w,"
       "roll_rad,pitch_rad,state,faults,p1_cap_measured_pa,p1_rod_measured_pa,p4_cap_measured_pa,"
       "p4_rod_measured_pa,supply_measured_pa\n";
  o.precision(9);
  const int rows = failed >= 0 && st != Status::kOk ? failed : n;
  double e2[2] = {0, 0}, f_peak = 0, p_peak = 0;
  for (int k = 0; k < rows; ++k) {
    const double t = ref.t.front() + k * dt;
    o << t << ',' << s[2 * k] << ',' << s[2 * k + 1] << ',' << la[2 * k] << ',' << la[2 * k + 1] << ',' << ls[2 * k] << ','
      << ls[2 * k + 1] << ',' << lsm[2 * k] << ',' << lsm[2 * k + 1] << ',' << lf[2 * k] << ',' << lf[2 * k + 1] << ','
      << lfd[2 * k] << ',' << lfd[2 * k + 1] << ',' << lv[2 * k] << ',' << lv[2 * k + 1] << ',' << lp[4 * k] << ','
      << lp[4 * k + 1] << ',' << lp[4 * k + 2] << ',' << lp[4 * k + 3] << ',' << lw[k] << ',' << lr[k] << ',' << lq[k]
      << ',' << static_cast<int>(lst[k]) << ',' << lfa[k] << ',' << lpm[4 * k] << ',' << lpm[4 * k + 1] << ','
      << lpm[4 * k + 2] << ',' << lpm[4 * k + 3] << ',' << lps[k] << '\n';
    for (int i = 0; i < 2; ++i) e2[i] += (ls[2 * k + i] - s[2 * k + i]) * (ls[2 * k + i] - s[2 * k + i]);
    f_peak = std::max({f_peak, std::abs(lf[2 * k]), std::abs(lf[2 * k + 1])});
    p_peak = std::max(p_peak, lw[k]);
  }
  const SupervisorReport& rep = summary.report;
  std::printf("loadersim-controller %s: %d samples (%.3f s) at %.0f Hz\n", LOADERSIM_VERSION, rows, rows * dt, 1.0 / dt);
  std::printf("  RMS tracking error   s1 %.4f mm   s4 %.4f mm\n", 1e3 * std::sqrt(e2[0] / std::max(rows, 1)),
              1e3 * std::sqrt(e2[1] / std::max(rows, 1)));
  std::printf("  peak force           %.2f kN\n", f_peak / 1e3);
  std::printf("  peak hydraulic power %.2f kW\n", p_peak / 1e3);
  std::printf("  supervisor           final state %s, fault word 0x%x, clamps position %u/%u velocity %u/%u "
              "acceleration %u/%u, references rejected %u\n",
              to_string(rep.state), rep.faults, rep.clamp_position[0], rep.clamp_position[1], rep.clamp_velocity[0],
              rep.clamp_velocity[1], rep.clamp_acceleration[0], rep.clamp_acceleration[1], rep.reference_rejected);
  std::printf("  log                  %s\n", out.c_str());
  if (st != Status::kOk) {
    std::fprintf(stderr, "loadersim-controller: simulation stopped at sample %d: %s\n", failed, to_string(st));
    return 1;
  }
  return 0;
}
