#include "live_loop.hpp"

#include <sched.h>
#include <sys/resource.h>
#include <sys/mman.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <memory>
#include <thread>
#include <vector>

#include "live_io.hpp"
#include "loadersim/live/live.hpp"
#include "loadersim/live/ring.hpp"
#include "loadersim/live/telemetry.hpp"

namespace loadersim::cli {
namespace {

std::atomic<int> g_signals{0};
extern "C" void on_signal(int) { g_signals.fetch_add(1); }

constexpr int kMaxDatagramsPerSample = 64;

// The commands and cues of one datagram, applied to this sample; true when it was a cue or pose the stream
// accepted. Within one sample the later of two opposite commands wins (ENGAGE then PARK parks).
bool take(const Datagram& g, const LiveParams& p, LiveData& d, LiveCommands& cmd) {
  const Message m = g.truncated ? Message{} : parse_message(g.data.data(), g.size, p.limits);
  if (m.kind == MessageKind::kCommand) {
    ++d.counters.commands;
    switch (m.command) {
      case CommandKind::kEngage: cmd.engage = true, cmd.park = false; break;
      case CommandKind::kPark: cmd.park = true, cmd.engage = false; break;
      case CommandKind::kReset: cmd.reset = true; break;
      case CommandKind::kPause: cmd.pause = true, cmd.resume = false; break;
      case CommandKind::kResume: cmd.resume = true, cmd.pause = false; break;
      case CommandKind::kIntensity: cmd.intensity = m.intensity; break;
    }
    return false;
  }
  return d.stream.offer(m, g.arrival_s);
}

void try_realtime(bool want) {
  if (!want) return;
  sched_param sp{};
  sp.sched_priority = 80;
  if (sched_setscheduler(0, SCHED_FIFO, &sp) != 0)
    std::fprintf(stderr, "loadersim-controller: SCHED_FIFO not permitted (%s); running at normal priority\n", std::strerror(errno));
  if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0)
    std::fprintf(stderr, "loadersim-controller: mlockall not permitted (%s); pages may fault\n", std::strerror(errno));
}

// Everything a run owns, built before the loop (not real-time).
struct Setup {
  Simulator sim;
  Planner planner;
  LiveController live;
  LiveParams lp;
  CueSocket sock;
  UdpSender telemetry;
  SimulatedIo io;
  std::unique_ptr<LiveData> data = std::make_unique<LiveData>();
};

// Returns 0, or the exit code with a message printed.
int configure_run(const LiveArgs& args, const FileConfig& cfg, Setup& u) {
  std::string err;
  if (!build_simulator(cfg, u.sim, err)) return std::fprintf(stderr, "%s\n", err.c_str()), 2;
  std::array<GovernorLimits, 2> lim{};
  const Controller& ctl = u.sim.controller();
  auto bad = [&cfg](const ConfigError& e) {
    std::fprintf(stderr, "%s: %s\n", cfg.locate(e.field).c_str(), e.what().c_str());
    return 2;
  };
  if (ConfigError e = planner_limits(ctl.model(), u.sim.supervisor().params(), cfg.params.plan, lim)) return bad(e);
  if (ConfigError e = u.planner.configure(ctl.model().mechanism(), cfg.params.plan, 1.0 / ctl.dt_s(), lim)) return bad(e);
  u.lp = cfg.params.live;
  if (args.lockstep) u.lp.playback_delay_s = 0.0;  // cue time is loop time: nothing to wait for
  if (ConfigError e = u.live.configure(u.sim.supervisor(), u.planner, u.lp)) return bad(e);
  if (!u.sock.open(args.listen, err)) return std::fprintf(stderr, "loadersim-controller: %s\n", err.c_str()), 2;
  if (!args.telemetry.empty() && !u.telemetry.open(args.telemetry, err))
    return std::fprintf(stderr, "loadersim-controller: %s\n", err.c_str()), 2;
  const Vector2 park = u.sim.supervisor().park_lengths();
  if (u.io.start(u.sim, park) != Status::kOk)
    return std::fprintf(stderr, "loadersim-controller: the plant cannot rest at park\n"), 1;
  live_reset(u.live, *u.data, park + u.sim.zero_error_m());
  return 0;
}

// What the loop and the threads around it share. The loop owns `drained` and adds to the histograms; the
// receiver (wall clock) owns kernel_drops; the others read them.
struct Counts {
  std::atomic<std::uint32_t> kernel_drops{0};
  std::uint64_t drained = 0;                  // datagrams read
  Histogram jitter{20001, 1.0};               // wake-up lateness: 1 µs bins to 20 ms
  Histogram latency{20001, 10.0};             // datagram arrival → first valve command using it: 10 µs bins to 200 ms
  std::uint64_t unread_at_exit = 0;           // datagrams that arrived after the loop's last sample
  double t0 = 0;                              // CLOCK_MONOTONIC of loop time zero, s
};

struct Loop {
  Loop(const Simulator& s, const LiveController& l, SimulatedIo& i, LiveData& data, SpscRing<LogRow>& lg, Counts& cs,
       const SpscRing<Datagram>& cues)
      : sim(s), live(l), io(i), d(data), log(lg), c(cs), cue_ring(cues) {}
  const Simulator& sim;
  const LiveController& live;
  SimulatedIo& io;
  LiveData& d;
  SpscRing<LogRow>& log;
  Counts& c;
  const SpscRing<Datagram>& cue_ring;
  SpscRing<TelemetrySample>* telemetry = nullptr;  // null without --telemetry
  std::int64_t telemetry_every = 40;               // loop samples per telemetry datagram
  std::int64_t k = 0;
  bool stopping = false, hold_exit = false;
  std::int64_t stop_at = -1;
  double estop_at_s = -1.0, door_open_at_s = -1.0;
  bool wait_for_log = false;  // lockstep: wait for the writer instead of dropping a row (no deadline to keep)
  bool wall = false;          // wall clock: arrivals are on CLOCK_MONOTONIC, so the latency can be measured
  double used_arrival_s = -1.0;
  IoInputs in;                // the last sample's readings
  bool enable = false;        // the last sample's enable output

  // The counters the telemetry and the exit summary share, as they stand.
  LiveTotals totals(std::uint64_t telemetry_drops) const {
    LiveTotals t;
    const CueStream& cs = d.stream;
    t.datagrams = c.drained;
    t.unread_at_exit = c.unread_at_exit;
    t.valid = cs.valid;
    t.dropped = cs.dropped;
    t.sequence_resets = cs.sequence_resets;
    t.commands = d.counters.commands;
    t.kernel_drops = c.kernel_drops.load();
    t.ring_drops = cue_ring.dropped();
    t.governed_samples = {d.planner.counters.limited[0], d.planner.counters.limited[1]};
    t.late_steps = d.counters.late_steps;
    t.missed_periods = d.counters.missed_periods;
    t.log_drops = log.dropped();
    t.telemetry_drops = telemetry_drops;
    t.extrapolated = cs.extrapolated;
    t.held = cs.held;
    t.engage_refused = d.counters.engage_refused;
    return t;
  }

  TelemetrySample telemetry_sample(bool final) const {
    TelemetrySample t;
    t.t_s = static_cast<double>(k) * live.dt_s();
    t.state = static_cast<std::uint8_t>(d.servo.report.state);
    t.faults = d.servo.report.faults;
    t.s = in.s_m;
    t.s_ref = d.servo_in.controller.s_ref;
    t.valve = io.applied().valve;
    for (int i = 0; i < 4; ++i) t.pressure_pa[static_cast<std::size_t>(i)] = in.pressure_pa(i);
    t.supply_pa = in.supply_pressure_pa;
    t.intensity = d.intensity;
    t.cue_gain = d.gain;
    t.cue_age_s = std::isfinite(d.cue_age_s) ? d.cue_age_s : -1.0;
    t.paused = d.paused;
    t.enable = enable;
    t.final = final;
    t.totals = totals(telemetry ? telemetry->dropped() : 0);
    return t;
  }

  // One sample; returns false when the run is over.
  bool sample(const LiveCommands& cmd_in, double last_step_s, double wake_late_s) {
    LiveCommands cmd = cmd_in;
    const int signals = g_signals.load();
    if (signals >= 2 && !hold_exit) cmd.hold = true, hold_exit = true;
    if (signals >= 1 && !stopping) stopping = true;
    if (stopping && stop_at < 0) cmd.park = true, stop_at = k;
    const double t = static_cast<double>(k) * live.dt_s();
    if (estop_at_s >= 0 && t >= estop_at_s) io.estop = true;
    if (door_open_at_s >= 0 && t >= door_open_at_s) io.door_closed = false;
    io.read(in);
    IoOutputs out;
    live_step(live, d, t, in, cmd, last_step_s, wake_late_s, out);
    io.write(out);
    enable = out.enable;
    if (d.stream.used_arrival_s() > used_arrival_s) {  // a newer cue entered the sample
      used_arrival_s = d.stream.used_arrival_s();
      // it reached the valves if the servo tracks the cue: ENGAGED, with the cue's gain on (not paused or faded out)
      const bool driving = d.servo.report.state == MotionState::kEngaged && d.gain > 0 && out.enable;
      if (wall && driving) c.latency.add(monotonic_s() - c.t0 - used_arrival_s);
    }
    LogRow r;
    r.t_s = t;
    r.s_ref = d.servo_in.controller.s_ref;
    r.s_applied = d.servo_out.s_ref_applied;
    r.s_true = io.state().segment<2>(state::kS);
    r.s_meas = in.s_m;
    r.force = d.servo_out.controller.force_measured;
    r.force_demand = d.servo_out.controller.force_demand;
    r.valve = io.applied().valve;
    r.p_true = io.state().segment<4>(state::kP);
    r.p_meas = in.pressure_pa;
    r.supply_power_w = io.data().supply_power_w;
    r.supply_meas_pa = in.supply_pressure_pa;
    r.state = static_cast<std::uint8_t>(d.servo.report.state);
    r.faults = d.servo.report.faults;
    r.cue_age_s = std::isfinite(d.cue_age_s) ? d.cue_age_s : -1.0;
    r.cue_x = d.cue(0), r.cue_y = d.cue(1), r.cue_gain = d.gain;
    r.enable = out.enable ? 1 : 0;
    if (wait_for_log)
      while (log.size() >= log.capacity()) std::this_thread::sleep_for(std::chrono::microseconds(200));
    log.push(r);  // in real time a full ring is counted by the ring: never waited for
    if (telemetry && k % telemetry_every == 0) telemetry->push(telemetry_sample(false));  // a full ring counts
    ++k;
    const MotionState s = d.servo.report.state;
    if (hold_exit) return false;
    if (stopping && (s == MotionState::kParked || s == MotionState::kOff || s == MotionState::kHold)) return false;
    if (stopping && static_cast<double>(k - stop_at) * live.dt_s() > 30.0) return false;  // a park never ends
    return true;
  }
};

// Lockstep: the loop advances to each accepted cue's time; deterministic on a lossless stream. A cue arrives at the
// loop time it is received at, so the watchdog and a sequence reset work as live; one cue advances the loop by at
// most kMaxLockstepGap_s (a sender clock that jumps is a lost stream to the watchdog, not a hang).
constexpr double kMaxLockstepGap_s = 1.0;

void run_lockstep(const LiveArgs& args, Setup& u, Loop& loop, Counts& c) {
  LiveCommands pending;
  pending.engage = args.engage;
  loop.wait_for_log = true;
  bool more = true;
  Datagram g;
  const double dt = u.live.dt_s();
  while (more) {
    std::uint32_t kd = 0;
    double arrival_monotonic_s = 0;  // unused: in lockstep a cue arrives at the loop time it is read at
    const bool got = u.sock.receive(g, static_cast<int>(1000 * args.lockstep_idle_s), kd, arrival_monotonic_s);
    if (kd > c.kernel_drops.load()) c.kernel_drops = kd;
    if (!got || g_signals.load() > 0) break;
    ++c.drained;
    const double now = static_cast<double>(loop.k) * dt;
    g.arrival_s = now;
    if (!take(g, u.lp, *u.data, pending)) continue;
    const double target = std::min(u.data->stream.loop_time_of(u.data->stream.newest_t_s()), now + kMaxLockstepGap_s);
    while (more && static_cast<double>(loop.k) * dt <= target + 1e-9) {
      if (args.duration_s > 0 && static_cast<double>(loop.k) * dt >= args.duration_s) loop.stopping = true;
      more = loop.sample(pending, 0.0, 0.0);
      pending = LiveCommands{};
    }
  }
  loop.stopping = true;  // the stream ended (or a signal came): park
  while (more) more = loop.sample(LiveCommands{}, 0.0, 0.0);
  c.unread_at_exit += u.sock.drain();
}

// Wall clock: the receiver thread feeds the ring; the loop runs on absolute deadlines.
void run_wall(const LiveArgs& args, Setup& u, Loop& loop, Counts& c, SpscRing<Datagram>& cue_ring, timespec next) {
  std::atomic<bool> stop_rx{false};
  std::thread receiver([&] {
    Datagram g;
    while (!stop_rx.load()) {
      std::uint32_t kd = 0;
      double arrival_monotonic_s = 0;
      if (!u.sock.receive(g, 10, kd, arrival_monotonic_s)) continue;
      if (kd > c.kernel_drops.load()) c.kernel_drops = kd;
      g.arrival_s = arrival_monotonic_s - c.t0;
      cue_ring.push(g);  // a full ring is counted
    }
  });
  try_realtime(args.realtime);  // the loop thread only: the receiver and the writer stay at normal priority
  const long dt_ns = static_cast<long>(std::llround(u.live.dt_s() * 1e9));
  double last_step = 0.0, wake_late = 0.0;
  bool more = true;
  while (more) {
    LiveCommands cmd;
    cmd.engage = loop.k == 0 && args.engage;
    Datagram g;
    for (int i = 0; i < kMaxDatagramsPerSample && cue_ring.pop(g); ++i, ++c.drained) take(g, u.lp, *u.data, cmd);
    if (args.duration_s > 0 && static_cast<double>(loop.k) * u.live.dt_s() >= args.duration_s) loop.stopping = true;
    const double start = monotonic_s();
    more = loop.sample(cmd, last_step, wake_late);
    last_step = monotonic_s() - start;
    next.tv_nsec += dt_ns;
    while (next.tv_nsec >= 1000000000L) next.tv_nsec -= 1000000000L, ++next.tv_sec;
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr) == EINTR) {
    }
    const double deadline = static_cast<double>(next.tv_sec) + 1e-9 * static_cast<double>(next.tv_nsec);
    wake_late = monotonic_s() - deadline;  // judged by the next sample (live_step's overrun policy)
    c.jitter.add(wake_late);
  }
  stop_rx = true;
  receiver.join();
  Datagram g;  // what arrived after the loop's last sample: counted, not read
  while (cue_ring.pop(g)) ++c.unread_at_exit;
  c.unread_at_exit += u.sock.drain();
}

// The JSON list of the latched faults' names.
std::string fault_list(std::uint32_t faults) {
  std::string out;
  for (int b = 0; b < kFaultBits; ++b)
    if (faults >> b & 1u) out += (out.empty() ? "" : ", ") + std::string("\"") + fault_name(b) + "\"";
  return out;
}

void print_summary(const LiveArgs& args, const Loop& loop, const LogFile& file, const LiveTotals& t,
                   const UdpSender& telemetry) {
  const LiveData& d = loop.d;
  const Counts& c = loop.c;
  const SupervisorReport& rep = d.servo.report;
  const double dt = loop.live.dt_s();
  const double wall_s = monotonic_s() - c.t0;
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);  // every thread of the process
  const double cpu_s = static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
                       1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
  auto u = [](std::uint64_t x) { return static_cast<unsigned long long>(x); };
  std::printf("loadersim-controller --live: %lld samples (%.3f s) at %.0f Hz, %s; final state %s\n",
              static_cast<long long>(loop.k), static_cast<double>(loop.k) * dt, 1.0 / dt,
              args.lockstep ? "lockstep" : "wall clock", to_string(rep.state));
  const std::string faults = fault_list(rep.faults);
  std::printf("  faults latched       [%s]\n", faults.c_str());
  std::printf("  datagrams            %llu read: %llu valid cues, %llu commands; kernel drops %llu, ring drops %llu, "
              "%llu unread at exit\n",
              u(t.datagrams), u(t.valid), u(t.commands), u(t.kernel_drops), u(t.ring_drops), u(t.unread_at_exit));
  std::printf("  log                  %llu rows in %d file(s), %llu dropped%s\n", u(file.rows()), file.files(),
              u(t.log_drops), file.failed() ? ", WRITE FAILED" : "");
  const Histogram& j = c.jitter;
  const Histogram& l = c.latency;
  if (!args.lockstep) {
    std::printf("  wake-up jitter       p50 %.0f us, p99 %.0f us, p99.9 %.0f us, max %.0f us; late steps %llu\n",
                j.percentile_us(0.5), j.percentile_us(0.99), j.percentile_us(0.999), j.max_us(), u(t.late_steps));
    std::printf("  cue latency          arrival to valve command: p50 %.0f us, p99 %.0f us, max %.0f us (%llu cues)\n",
                l.percentile_us(0.5), l.percentile_us(0.99), l.max_us(), u(l.count()));
  }
  std::printf("  cpu                  %.2f s in %.2f s (%.1f %% of one core)\n", cpu_s, wall_s, 100.0 * cpu_s / wall_s);
  if (!args.telemetry.empty())
    std::printf("  telemetry            %llu datagrams to %s, %llu failed, %llu dropped\n", u(telemetry.sent()),
                args.telemetry.c_str(), u(telemetry.failed()), u(t.telemetry_drops));
  std::string drops;
  for (int i = 0; i < static_cast<int>(Drop::kCount); ++i)
    drops += std::string(i ? ", " : "") + "\"" + to_string(static_cast<Drop>(i)) +
             "\": " + std::to_string(t.dropped[static_cast<std::size_t>(i)]);
  std::printf(
      "{\"summary\": {\"samples\": %lld, \"state\": \"%s\", \"faults\": [%s], \"datagrams\": %llu, \"valid\": %llu, "
      "\"dropped\": {%s}, \"sequence_resets\": %llu, \"kernel_drops\": %llu, \"ring_drops\": %llu, "
      "\"unread_at_exit\": %llu, \"log_rows\": %llu, "
      "\"log_drops\": %llu, \"log_files\": %d, \"governed_samples\": [%lld, %lld], \"late_steps\": %llu, "
      "\"missed_periods\": %llu, \"commands\": %llu, \"engage_refused\": %llu, \"extrapolated\": %llu, \"held\": %llu, "
      "\"jitter_us\": [%.0f, %.0f, %.0f, %.0f], \"latency_us\": [%.0f, %.0f, %.0f], \"latency_cues\": %llu, "
      "\"telemetry_sent\": %llu, \"telemetry_failed\": %llu, \"telemetry_drops\": %llu, "
      "\"cpu_s\": %.3f, \"wall_s\": %.3f, \"t0_monotonic_s\": %.6f}}\n",
      static_cast<long long>(loop.k), to_string(rep.state), faults.c_str(), u(t.datagrams), u(t.valid), drops.c_str(),
      u(t.sequence_resets), u(t.kernel_drops), u(t.ring_drops), u(t.unread_at_exit), u(file.rows()), u(t.log_drops), file.files(),
      static_cast<long long>(t.governed_samples[0]), static_cast<long long>(t.governed_samples[1]), u(t.late_steps),
      u(t.missed_periods), u(t.commands), u(t.engage_refused), u(t.extrapolated), u(t.held), j.percentile_us(0.5),
      j.percentile_us(0.99), j.percentile_us(0.999), j.max_us(), l.percentile_us(0.5), l.percentile_us(0.99),
      l.max_us(), u(l.count()), u(telemetry.sent()), u(telemetry.failed()), u(t.telemetry_drops), cpu_s, wall_s, c.t0);
  std::fflush(stdout);
}

// The telemetry thread: not real-time. It fills in the attitude (from the measured lengths) and the histograms'
// percentiles, formats, and sends; it ends after the final sample.
void send_telemetry(const Mechanism& mech, const Counts& c, SpscRing<TelemetrySample>& ring, UdpSender& out) {
  MechanismData pose;
  TelemetrySample t;
  std::array<char, kTelemetryMaxBytes> buf{};
  while (true) {
    if (!ring.pop(t)) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
      continue;
    }
    const bool ok = forward(mech, pose, t.s) == Status::kOk;
    t.roll_rad = ok ? pose.roll_rad : std::nan("");
    t.pitch_rad = ok ? pose.pitch_rad : std::nan("");
    t.jitter_us = {c.jitter.percentile_us(0.5), c.jitter.percentile_us(0.99), c.jitter.percentile_us(0.999),
                   c.jitter.max_us()};
    t.latency_us = {c.latency.percentile_us(0.5), c.latency.percentile_us(0.99), c.latency.max_us()};
    const std::size_t n = format_telemetry(t, buf.data(), buf.size());
    if (n > 0) out.send(buf.data(), n);
    else out.count_failure();  // it did not fit: not sent, and counted as a failed send
    if (t.final) return;
  }
}

}  // namespace

int run_live(const LiveArgs& args, const FileConfig& cfg, const std::string& config_path) {
  auto u = std::make_unique<Setup>();
  if (const int code = configure_run(args, cfg, *u)) return code;
  LogFile file(args.out, args.rotate_mb, log_header(config_path, args, 1.0 / u->live.dt_s()));
  std::string err;
  if (!file.open_first(err)) return std::fprintf(stderr, "%s\n", err.c_str()), 3;
  SpscRing<LogRow> log_ring(1 << 16);  // 32 s at 2 kHz before a stalled writer loses a row
  SpscRing<Datagram> cue_ring(1 << 12);
  SpscRing<TelemetrySample> telemetry_ring(256);  // 5 s at 50 Hz
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::atomic<bool> loop_done{false};
  const Mechanism& mech = u->sim.controller().model().mechanism();
  std::thread writer([&] {  // the log writer: not real-time; the attitude of each row is computed here
    MechanismData pose;
    LogRow r;
    while (true) {
      bool any = false;
      while (log_ring.pop(r)) {
        any = true;
        const bool ok = forward(mech, pose, r.s_true) == Status::kOk;
        r.roll_rad = ok ? pose.roll_rad : std::nan("");
        r.pitch_rad = ok ? pose.pitch_rad : std::nan("");
        file.write(r);
      }
      if (any) continue;
      if (loop_done.load()) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  });
  Counts c;
  Loop loop(u->sim, u->live, u->io, *u->data, log_ring, c, cue_ring);
  loop.estop_at_s = args.sim_estop_at_s;
  loop.door_open_at_s = args.sim_door_open_at_s;
  loop.wall = !args.lockstep;
  const bool with_telemetry = !args.telemetry.empty();
  if (with_telemetry) {
    loop.telemetry = &telemetry_ring;
    loop.telemetry_every = std::max<std::int64_t>(1, std::llround(1.0 / (u->live.dt_s() * u->lp.telemetry_rate_hz)));
  }
  std::thread telemetry;
  if (with_telemetry) telemetry = std::thread([&] { send_telemetry(mech, c, telemetry_ring, u->telemetry); });
  timespec next{};
  clock_gettime(CLOCK_MONOTONIC, &next);  // the loop's time zero: sample k is due at t0 + k·dt
  c.t0 = static_cast<double>(next.tv_sec) + 1e-9 * static_cast<double>(next.tv_nsec);
  if (args.lockstep) run_lockstep(args, *u, loop, c);
  else run_wall(args, *u, loop, c, cue_ring, next);
  loop_done = true;
  writer.join();
  if (with_telemetry) {  // the final datagram, with the counters of the summary; the loop is over, so it may wait
    const TelemetrySample last = loop.telemetry_sample(true);
    while (telemetry_ring.size() >= telemetry_ring.capacity()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    telemetry_ring.push(last);
    telemetry.join();
  }
  const bool log_ok = file.close() && log_ring.dropped() == 0;
  print_summary(args, loop, file, loop.totals(telemetry_ring.dropped()), u->telemetry);
  if (!log_ok)
    return std::fprintf(stderr, "loadersim-controller: %s: the log lost rows or could not be written\n", args.out.c_str()), 3;
  const SupervisorReport& rep = u->data->servo.report;
  const bool parked = rep.state == MotionState::kParked || rep.state == MotionState::kOff;
  return rep.faults == 0 && parked ? 0 : 1;
}

}  // namespace loadersim::cli
