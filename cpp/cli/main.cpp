// loadersim-controller: runs the servo loop (supervisor + cascade) against the plant model on a reference file.
//
//   loadersim-controller --config FILE --reference CSV --out CSV
//
// The reference CSV has a header "t,s1,s4" (s, m) or "t,roll,pitch" (s, rad) and one row per sample, time
// strictly increasing; it is checked whole before anything runs, and resampled (linearly) to the controller
// rate. The log CSV starts with comment lines (version, config file and its FNV-1a hash, units) and has one
// row per controller sample. A short summary goes to stdout. Every write is checked. Exit codes (ExitCode below,
// README.md): 0 ok, 1 the run ended in a fault, 2 bad input, 3 I/O error or log loss; every error is one line on
// stderr naming the file (and, for bad input, its line and column).
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <new>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "config_file.hpp"
#include "loadersim/inputs/reference.hpp"
#include "live_loop.hpp"

#ifndef LOADERSIM_VERSION
#define LOADERSIM_VERSION "unknown"
#endif

namespace {

using namespace loadersim;

/// The exit codes, one table for every command (README.md, the loadersim-controller section). When the run
/// faulted and its log or summary could not be written either, the I/O error wins: nothing is reported.
enum ExitCode : int {
  kExitOk = 0,        // the run ended ENGAGED with no fault latched; or --print-config, --version, --help
  kExitFault = 1,     // the run ended in a fault: a non-ok status, a latched fault, or a final state not ENGAGED
  kExitBadInput = 2,  // command line, configuration, gain file or reference refused; nothing ran
  kExitIo = 3,        // a file could not be read or written, or stdout failed: the log or the summary is lost
};

constexpr double kDegPerRad = 57.29577951308232;  // 180/π

int fail(const std::string& message, int code) {
  std::cerr << message << "\n";
  return code;
}

/// " (reason)" from errno, or nothing when the library did not set it.
std::string reason(int err) { return err != 0 ? std::string(" (") + std::strerror(err) + ")" : std::string(); }

/// Flushes stdout (the summary, --print-config, --version, --help): true if everything written to it arrived.
bool stdout_ok(std::string& err) {
  errno = 0;
  std::cout.flush();
  if (std::fflush(stdout) == 0 && !std::ferror(stdout) && std::cout) return true;
  err = "loadersim-controller: cannot write to stdout" + reason(errno);
  return false;
}

int finish_stdout() {
  std::string err;
  return stdout_ok(err) ? kExitOk : fail(err, kExitIo);
}

// ---- --print-config: the parsed configuration as JSON, every key as in the TOML file (the same document as
// Python's Config.to_dict(), written by the one configuration writer), 17 digits so that doubles round-trip.
void print_config(const cli::FileConfig& c) { std::cout << config::to_json(config::write(c.params)) << "\n"; }

int usage(std::ostream& os, int code) {
  os << "usage: loadersim-controller --config FILE [--gains FILE] --reference CSV --out CSV\n"
        "       loadersim-controller --live --config FILE [--gains FILE] --out CSV [--listen HOST:PORT] [--engage]\n"
        "                            [--lockstep] [--duration S] [--rotate-mb MB] [--no-realtime] [--telemetry HOST:PORT]\n"
        "  --config FILE     loadersim TOML configuration (configs/default.toml shows every key)\n"
        "  --gains FILE      gain file ([controller] section only, e.g. from the tuning harness) over the config\n"
        "  --reference CSV   header t,s1,s4 (s, m) or t,roll,pitch (s, rad); time strictly increasing\n"
        "  --out CSV         log, one row per controller sample\n"
        "  --print-config    print the parsed configuration as JSON and exit (needs --config)\n"
        "  --live            the real-time loop on UDP cues (docs/live.md); starts PARKED\n"
        "  --listen H:P      the cue socket (default 127.0.0.1:5600)\n"
        "  --engage          engage at once (interlocks permitting) instead of on an ENGAGE command\n"
        "  --lockstep        advance on the cues' timestamps, not the wall clock (a deterministic replay)\n"
        "  --duration S      stop after S s of loop time (park, flush the log, exit)\n"
        "  --rotate-mb MB    start a new log file after MB megabytes (default 256)\n"
        "  --telemetry H:P   send JSON telemetry there ([live] telemetry_rate_hz; PlotJuggler's UDP server reads it)\n"
        "  --sim-estop-at S, --sim-door-open-at S   software in the loop: open the e-stop or the door at S s\n"
        "  --version         print the version\n"
        "exit codes: 0 ok, 1 the run ended in a fault, 2 bad input, 3 I/O error or log loss\n";
  return code;
}

std::uint64_t fnv1a(const std::string& bytes) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : bytes) h = (h ^ c) * 1099511628211ull;
  return h;
}

/// The whole file into `bytes`; false if it cannot be opened or a read fails.
bool read_bytes(const std::string& path, std::string& bytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream b;
  b << in.rdbuf();
  if (in.bad()) return false;
  bytes = b.str();
  return true;
}

// ---- The run, its log and its summary.

/// The buffers simulate() logs into, one row per controller sample.
struct Channels {
  explicit Channels(int n)
      : s(2 * n), s_measured(2 * n), force(2 * n), force_demand(2 * n), valve(2 * n), pressure(4 * n),
        supply_power(n), roll(n), pitch(n), s_applied(2 * n), pressure_measured(4 * n), supply_measured(n), state(n),
        faults(n) {}
  std::vector<double> s, s_measured, force, force_demand, valve, pressure, supply_power, roll, pitch, s_applied,
      pressure_measured, supply_measured;
  std::vector<std::uint8_t> state;
  std::vector<std::uint32_t> faults;

  SimulationLog log() {
    SimulationLog l;
    l.s_m = s.data(), l.s_measured_m = s_measured.data(), l.force_n = force.data(), l.force_demand_n = force_demand.data();
    l.valve = valve.data(), l.pressure_pa = pressure.data(), l.supply_power_w = supply_power.data(), l.roll_rad = roll.data();
    l.pitch_rad = pitch.data(), l.s_ref_applied_m = s_applied.data(), l.state = state.data(), l.faults = faults.data();
    l.pressure_measured_pa = pressure_measured.data(), l.supply_pressure_measured_pa = supply_measured.data();
    return l;
  }
};

struct Run {
  Status status = Status::kOk;
  int failed = -1;  // sample of the first non-ok status, or −1
  int rows = 0;     // rows logged and summarised: up to the failure, else all
  SimulationSummary summary;
};

Run run_loop(const Simulator& sim, const Trajectory& tr, Channels& ch) {
  Run r;
  r.status = simulate(sim, tr.n, tr.s.data(), tr.s_dot.data(), tr.s_ddot.data(), ch.log(), &r.failed, Scenario{},
                      &r.summary);
  r.rows = r.failed >= 0 && r.status != Status::kOk ? r.failed : tr.n;
  return r;
}

/// Opens the log before the run, so that an output that cannot be written costs no run.
bool open_log(const std::string& out, std::ofstream& o, std::string& err) {
  errno = 0;
  o.open(out);
  if (!o) return err = out + ": cannot write" + reason(errno), false;
  return true;
}

/// Writes the log and closes it; false with `err` naming the file if any write failed (a full disk): the log is
/// then incomplete.
bool write_log(std::ofstream& o, const std::string& out, const std::string& config, std::uint64_t config_hash,
               const std::string& reference, const Trajectory& tr, const Channels& c, int rows, std::string& err) {
  char hash[32];
  std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(config_hash));
  errno = 0;
  o << "# loadersim-controller " << LOADERSIM_VERSION << "\n# config " << config << " fnv1a64 " << hash
    << "\n# reference " << reference << ", " << tr.n << " samples at " << 1.0 / tr.dt_s << " Hz\n"
    << "# units: s, m, N, 1 (valve), Pa, W, rad; state 0 OFF 1 ENGAGING 2 ENGAGED 3 PARKING 4 PARKED 5 HOLD\n"
    << "t_s,s1_ref_m,s4_ref_m,s1_applied_m,s4_applied_m,s1_m,s4_m,s1_measured_m,s4_measured_m,force1_n,force4_n,"
       "force_demand1_n,force_demand4_n,valve1,valve4,p1_cap_pa,p1_rod_pa,p4_cap_pa,p4_rod_pa,supply_power_w,"
       "roll_rad,pitch_rad,state,faults,p1_cap_measured_pa,p1_rod_measured_pa,p4_cap_measured_pa,"
       "p4_rod_measured_pa,supply_measured_pa\n";
  o.precision(9);
  const std::vector<double>& s = tr.s;
  for (int k = 0; k < rows && o; ++k) {
    const double t = tr.t0_s + k * tr.dt_s;
    o << t << ',' << s[2 * k] << ',' << s[2 * k + 1] << ',' << c.s_applied[2 * k] << ',' << c.s_applied[2 * k + 1]
      << ',' << c.s[2 * k] << ',' << c.s[2 * k + 1] << ',' << c.s_measured[2 * k] << ',' << c.s_measured[2 * k + 1]
      << ',' << c.force[2 * k] << ',' << c.force[2 * k + 1] << ',' << c.force_demand[2 * k] << ','
      << c.force_demand[2 * k + 1] << ',' << c.valve[2 * k] << ',' << c.valve[2 * k + 1] << ',' << c.pressure[4 * k]
      << ',' << c.pressure[4 * k + 1] << ',' << c.pressure[4 * k + 2] << ',' << c.pressure[4 * k + 3] << ','
      << c.supply_power[k] << ',' << c.roll[k] << ',' << c.pitch[k] << ',' << static_cast<int>(c.state[k]) << ','
      << c.faults[k] << ',' << c.pressure_measured[4 * k] << ',' << c.pressure_measured[4 * k + 1] << ','
      << c.pressure_measured[4 * k + 2] << ',' << c.pressure_measured[4 * k + 3] << ',' << c.supply_measured[k] << '\n';
  }
  if (o) o.flush();
  const int write_errno = errno;
  o.close();
  if (!o.fail()) return true;
  err = out + ": cannot write the log" + reason(write_errno != 0 ? write_errno : errno) + "; it is incomplete";
  return false;
}

void print_summary(const Trajectory& tr, const Channels& c, const Run& run, const std::string& out) {
  const int rows = run.rows;
  const double dt = tr.dt_s;
  double e2[2] = {0, 0}, f_peak = 0, p_peak = 0;
  for (int k = 0; k < rows; ++k) {
    for (int i = 0; i < 2; ++i) e2[i] += (c.s[2 * k + i] - tr.s[2 * k + i]) * (c.s[2 * k + i] - tr.s[2 * k + i]);
    f_peak = std::max({f_peak, std::abs(c.force[2 * k]), std::abs(c.force[2 * k + 1])});
    p_peak = std::max(p_peak, c.supply_power[k]);
  }
  const SupervisorReport& rep = run.summary.report;
  std::printf("loadersim-controller %s: %d samples (%.3f s) at %.0f Hz\n", LOADERSIM_VERSION, rows, rows * dt,
              1.0 / dt);
  std::printf("  RMS tracking error   s1 %.4f mm   s4 %.4f mm\n", 1e3 * std::sqrt(e2[0] / std::max(rows, 1)),
              1e3 * std::sqrt(e2[1] / std::max(rows, 1)));
  std::printf("  peak force           %.2f kN\n", f_peak / 1e3);
  std::printf("  peak hydraulic power %.2f kW\n", p_peak / 1e3);
  std::printf("  supervisor           final state %s, fault word 0x%x, clamps position %u/%u velocity %u/%u "
              "acceleration %u/%u, references rejected %u\n",
              to_string(rep.state), rep.faults, rep.clamp_position[0], rep.clamp_position[1], rep.clamp_velocity[0],
              rep.clamp_velocity[1], rep.clamp_acceleration[0], rep.clamp_acceleration[1], rep.reference_rejected);
  std::printf("  log                  %s\n", out.c_str());
}

/// The run's exit code. It ended in a fault (kExitFault, one line on stderr) if simulate() returned a non-ok
/// status, if the supervisor latched any fault, or if it did not end ENGAGED: the run starts ENGAGED and a
/// reference file has no park or off command, so any other final state is a fault's doing.
int verdict(const Run& run) {
  const SupervisorReport& rep = run.summary.report;
  if (run.status != Status::kOk) {
    std::fprintf(stderr, "loadersim-controller: simulation stopped at sample %d: %s\n", run.failed,
                 to_string(run.status));
    return kExitFault;
  }
  if (rep.faults == kFaultNone && rep.state == MotionState::kEngaged) return kExitOk;
  std::fprintf(stderr, "loadersim-controller: the run ended in a fault: final state %s, fault word 0x%x\n",
               to_string(rep.state), rep.faults);
  return kExitFault;
}

// ---- The command line.

struct Args {
  std::string config, gains, reference, out;
  bool print = false;
  bool live = false;
  cli::LiveArgs live_args;
};

/// Parses the command line into `args`. Returns an exit code when the command line alone decides (--help,
/// --version, a usage error), else nothing.
std::optional<int> parse_args(int argc, char** argv, Args& args) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](std::string& dst) {
      if (i + 1 >= argc) return false;
      dst = argv[++i];
      return true;
    };
    if (a == "--help" || a == "-h") return usage(std::cout, kExitOk), finish_stdout();
    if (a == "--version") return std::cout << "loadersim-controller " << LOADERSIM_VERSION << "\n", finish_stdout();
    if (a == "--config" && value(args.config)) continue;
    if (a == "--gains" && value(args.gains)) continue;
    if (a == "--reference" && value(args.reference)) continue;
    if (a == "--out" && value(args.out)) continue;
    if (a == "--print-config") {
      args.print = true;
      continue;
    }
    std::string v;
    auto number = [&](double& dst) {
      if (!value(v)) return false;
      char* end = nullptr;
      dst = std::strtod(v.c_str(), &end);
      return *end == '\0' && std::isfinite(dst) && dst >= 0;
    };
    if (a == "--live") { args.live = true; continue; }
    if (a == "--engage") { args.live_args.engage = true; continue; }
    if (a == "--lockstep") { args.live_args.lockstep = true; continue; }
    if (a == "--no-realtime") { args.live_args.realtime = false; continue; }
    if (a == "--listen" && value(args.live_args.listen)) continue;
    if (a == "--telemetry" && value(args.live_args.telemetry)) continue;
    if (a == "--duration" && number(args.live_args.duration_s)) continue;
    if (a == "--sim-estop-at" && number(args.live_args.sim_estop_at_s)) continue;
    if (a == "--sim-door-open-at" && number(args.live_args.sim_door_open_at_s)) continue;
    if (a == "--rotate-mb" && number(args.live_args.rotate_mb) && args.live_args.rotate_mb > 0) continue;
    std::cerr << "loadersim-controller: unknown or incomplete argument '" << a << "'\n";
    return usage(std::cerr, kExitBadInput);
  }
  if (args.live) {
    if (args.config.empty() || args.out.empty() || !args.reference.empty() || args.print) return usage(std::cerr, kExitBadInput);
    args.live_args.out = args.out;
    return std::nullopt;
  }
  if (args.config.empty() || (!args.print && (args.reference.empty() || args.out.empty())))
    return usage(std::cerr, kExitBadInput);
  return std::nullopt;
}

/// The configuration with the gain file over it, and the simulator built from them; false with one line in `err`.
bool configure(const Args& args, cli::FileConfig& cfg, Simulator* sim, std::string& err) {
  if (!cli::read_config(args.config, cfg, err)) return false;
  if (!args.gains.empty() && !cli::read_gains(args.gains, cfg, err)) return false;
  return sim == nullptr || cli::build_simulator(cfg, *sim, err);
}

}  // namespace

namespace {

int run_main(int argc, char** argv) {
  Args args;
  if (const std::optional<int> code = parse_args(argc, argv, args)) return *code;
  cli::FileConfig cfg;
  std::string err;
  if (args.print) {
    if (!configure(args, cfg, nullptr, err)) return fail(err, kExitBadInput);
    print_config(cfg);
    return finish_stdout();
  }
  if (args.live) {
    if (!configure(args, cfg, nullptr, err)) return fail(err, kExitBadInput);
    return cli::run_live(args.live_args, cfg, args.config);
  }
  Simulator sim;
  if (!configure(args, cfg, &sim, err)) return fail(err, kExitBadInput);
  const Mechanism& mech = sim.controller().model().mechanism();
  Reference ref;
  const ReadStatus rs = read_reference(args.reference, mech, cfg.params.system.supervisor.end_stop_overtravel_m, ref, err);
  if (rs != ReadStatus::kOk) return fail(err, rs == ReadStatus::kIoError ? kExitIo : kExitBadInput);
  Trajectory tr;
  if (!resample(ref, mech, sim.controller().dt_s(), args.reference, tr, err)) return fail(err, kExitBadInput);

  std::string config_bytes;  // hashed into the log's header
  if (!read_bytes(args.config, config_bytes)) return fail(args.config + ": cannot read" + reason(errno), kExitIo);
  Channels channels(tr.n);  // before the log is opened: a run too large for memory costs no old log
  std::ofstream log_file;
  if (!open_log(args.out, log_file, err)) return fail(err, kExitIo);
  const Run run = run_loop(sim, tr, channels);
  if (!write_log(log_file, args.out, args.config, fnv1a(config_bytes), args.reference, tr, channels, run.rows, err))
    return fail(err, kExitIo);
  print_summary(tr, channels, run, args.out);
  if (!stdout_ok(err)) return fail(err, kExitIo);
  return verdict(run);
}

}  // namespace

// Everything that escapes the program ends here as one line and exit code 2, never as an abort: memory that cannot
// be had (a file or a run too large for this machine), or any other exception.
int main(int argc, char** argv) {
  try {
    return run_main(argc, argv);
  } catch (const std::bad_alloc&) {
    std::fputs("loadersim-controller: out of memory (an input too large for this machine?)\n", stderr);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "loadersim-controller: %s\n", e.what());
  } catch (...) {
    std::fputs("loadersim-controller: an unknown error\n", stderr);
  }
  return kExitBadInput;
}
