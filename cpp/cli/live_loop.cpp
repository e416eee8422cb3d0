#include "live_loop.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/socket.h>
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

#include "loadersim/live/live.hpp"
#include "loadersim/live/ring.hpp"

#ifndef LOADERSIM_VERSION
#define LOADERSIM_VERSION "unknown"
#endif

namespace loadersim::cli {
namespace {

std::atomic<int> g_signals{0};
extern "C" void on_signal(int) { g_signals.fetch_add(1); }

double monotonic_s() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

constexpr std::size_t kDatagramBytes = 512;
constexpr int kMaxDatagramsPerSample = 64;

struct Datagram {
  std::array<char, kDatagramBytes> data{};
  std::uint16_t size = 0;
  bool truncated = false;
  double arrival_s = 0.0;  // loop clock
};

// ---- the cue socket ----------------------------------------------------------------------------------------
class CueSocket {
 public:
  ~CueSocket() {
    if (fd_ >= 0) ::close(fd_);
  }
  bool open(const std::string& listen, std::string& err) {
    const auto colon = listen.rfind(':');
    if (colon == std::string::npos) return err = "--listen " + listen + ": expected HOST:PORT", false;
    const std::string host = listen.substr(0, colon);
    char* end = nullptr;
    const char* digits = listen.c_str() + colon + 1;
    const long port = std::strtol(digits, &end, 10);
    if (end == digits || *end != '\0' || port < 1 || port > 65535) return err = "--listen " + listen + ": bad port", false;
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    if (inet_pton(AF_INET, host.c_str(), &a.sin_addr) != 1) return err = "--listen " + listen + ": bad IPv4 address", false;
    fd_ = ::socket(AF_INET, SOCK_DGRAM, 0);
    if (fd_ < 0) return err = std::string("socket: ") + std::strerror(errno), false;
    const int one = 1;
    (void)setsockopt(fd_, SOL_SOCKET, SO_RXQ_OVFL, &one, sizeof one);  // the kernel's drop counter, per datagram
    const int rcvbuf = 4 << 20;
    (void)setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof rcvbuf);
    if (::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0)
      return err = "--listen " + listen + ": cannot bind (" + std::strerror(errno) + ")", false;
    return true;
  }
  /// Waits up to timeout_ms for one datagram; false on timeout. kernel_drops takes the socket's drop count.
  bool receive(Datagram& d, int timeout_ms, std::uint32_t& kernel_drops) {
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, timeout_ms) <= 0) return false;
    iovec iov{d.data.data(), d.data.size()};
    alignas(cmsghdr) char control[CMSG_SPACE(sizeof(std::uint32_t))];
    msghdr m{};
    m.msg_iov = &iov;
    m.msg_iovlen = 1;
    m.msg_control = control;
    m.msg_controllen = sizeof control;
    const ssize_t n = ::recvmsg(fd_, &m, 0);
    if (n < 0) return false;
    d.size = static_cast<std::uint16_t>(n);
    d.truncated = (m.msg_flags & MSG_TRUNC) != 0;
    for (cmsghdr* c = CMSG_FIRSTHDR(&m); c; c = CMSG_NXTHDR(&m, c))
      if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_RXQ_OVFL) std::memcpy(&kernel_drops, CMSG_DATA(c), sizeof kernel_drops);
    return true;
  }

 private:
  int fd_ = -1;
};

// ---- the log -------------------------------------------------------------------------------------------------
struct LogRow {
  double t_s = 0;
  Vector2 s_ref, s_applied, s_true, s_meas, force, force_demand, valve;
  Eigen::Vector4d p_true, p_meas;
  double supply_power_w = 0, supply_meas_pa = 0, roll_rad = 0, pitch_rad = 0;
  std::uint8_t state = 0;
  std::uint32_t faults = 0;
  double cue_age_s = 0, cue_x = 0, cue_y = 0, cue_gain = 0;
  std::uint8_t enable = 0;
};

class LogFile {
 public:
  LogFile(std::string path, double rotate_mb, std::string header) : path_(std::move(path)), header_(std::move(header)) {
    rotate_bytes_ = static_cast<std::uint64_t>(std::max(rotate_mb, 0.001) * 1e6);
  }
  ~LogFile() { close(); }
  bool open_first(std::string& err) { return open_next(err); }
  bool write(const LogRow& r) {
    if (!f_) return false;
    const int n = std::fprintf(
        f_,
        "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,"
        "%d,%u,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.17g,%.17g,%.17g,%d\n",  // the cue exact: a replay reproduces it
        r.t_s, r.s_ref(0), r.s_ref(1), r.s_applied(0), r.s_applied(1), r.s_true(0), r.s_true(1), r.s_meas(0), r.s_meas(1),
        r.force(0), r.force(1), r.force_demand(0), r.force_demand(1), r.valve(0), r.valve(1), r.p_true(0), r.p_true(1),
        r.p_true(2), r.p_true(3), r.supply_power_w, r.roll_rad, r.pitch_rad, static_cast<int>(r.state), r.faults,
        r.p_meas(0), r.p_meas(1), r.p_meas(2), r.p_meas(3), r.supply_meas_pa, r.cue_age_s, r.cue_x, r.cue_y, r.cue_gain,
        static_cast<int>(r.enable));
    if (n < 0) return failed_ = true, false;
    bytes_ += static_cast<std::uint64_t>(n);
    ++rows_;
    if (bytes_ >= rotate_bytes_) {
      std::string err;
      if (!open_next(err)) return failed_ = true, false;
    }
    return true;
  }
  bool close() {
    if (!f_) return !failed_;
    const bool ok = std::fflush(f_) == 0 && !std::ferror(f_);
    const bool closed = std::fclose(f_) == 0;
    f_ = nullptr;
    failed_ = failed_ || !ok || !closed;
    return !failed_;
  }
  bool failed() const { return failed_; }
  std::uint64_t rows() const { return rows_; }
  int files() const { return index_; }
  const std::string& current() const { return current_; }

 private:
  bool open_next(std::string& err) {
    if (f_ && !close()) return err = current_ + ": cannot write the log", false;
    current_ = index_ == 0 ? path_ : path_ + "." + std::to_string(index_);
    ++index_;
    errno = 0;
    f_ = std::fopen(current_.c_str(), "w");
    if (!f_) return err = current_ + ": cannot write (" + std::strerror(errno) + ")", failed_ = true, false;
    bytes_ = 0;
    if (std::fputs(header_.c_str(), f_) < 0) return err = current_ + ": cannot write", failed_ = true, false;
    return true;
  }
  std::string path_, header_, current_;
  std::FILE* f_ = nullptr;
  std::uint64_t rotate_bytes_ = 0, bytes_ = 0, rows_ = 0;
  int index_ = 0;
  bool failed_ = false;
};

std::string log_header(const std::string& config, const LiveArgs& a, double rate_hz) {
  char line[256];
  std::snprintf(line, sizeof line, "# live: listen %s, %.0f Hz, %s\n", a.listen.c_str(), rate_hz,
                a.lockstep ? "lockstep (cue time)" : "wall clock");
  return std::string("# loadersim-controller ") + LOADERSIM_VERSION + "\n# config " + config + "\n" + line +
         "# units: s, m, N, 1 (valve), Pa, W, rad; state 0 OFF 1 ENGAGING 2 ENGAGED 3 PARKING 4 PARKED 5 HOLD; "
         "cue_x, cue_y: rad/s (a cue) or rad (a pose)\n"
         "t_s,s1_ref_m,s4_ref_m,s1_applied_m,s4_applied_m,s1_m,s4_m,s1_measured_m,s4_measured_m,force1_n,force4_n,"
         "force_demand1_n,force_demand4_n,valve1,valve4,p1_cap_pa,p1_rod_pa,p4_cap_pa,p4_rod_pa,supply_power_w,"
         "roll_rad,pitch_rad,state,faults,p1_cap_measured_pa,p1_rod_measured_pa,p4_cap_measured_pa,"
         "p4_rod_measured_pa,supply_measured_pa,cue_age_s,cue_x,cue_y,cue_gain,enable\n";
}

// ---- wake-up jitter, without allocation in the loop: 1 µs bins up to 20 ms ---------------------------------------
struct Jitter {
  static constexpr int kBins = 20001;
  std::vector<std::uint64_t> bins = std::vector<std::uint64_t>(kBins, 0);
  std::uint64_t count = 0;
  double max_s = 0;
  void add(double late_s) noexcept {
    const double us = std::max(late_s, 0.0) * 1e6;
    bins[static_cast<std::size_t>(std::min(us, static_cast<double>(kBins - 1)))] += 1;
    ++count;
    max_s = std::max(max_s, late_s);
  }
  double percentile_us(double q) const {
    if (count == 0) return 0;
    const std::uint64_t want = static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(count)));
    std::uint64_t seen = 0;
    for (int i = 0; i < kBins; ++i)
      if ((seen += bins[static_cast<std::size_t>(i)]) >= want) return i;
    return kBins - 1;
  }
};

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

struct Loop {
  const Simulator& sim;
  const LiveController& live;
  SimulatedIo& io;
  LiveData& d;
  SpscRing<LogRow>& log;
  std::int64_t k = 0;
  bool stopping = false, hold_exit = false;
  std::int64_t stop_at = -1;
  double estop_at_s = -1.0, door_open_at_s = -1.0;
  bool wait_for_log = false;  // lockstep: wait for the writer instead of dropping a row (no deadline to keep)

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
    IoInputs in;
    io.read(in);
    IoOutputs out;
    live_step(live, d, t, in, cmd, last_step_s, wake_late_s, out);
    io.write(out);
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
    ++k;
    const MotionState s = d.servo.report.state;
    if (hold_exit) return false;
    if (stopping && (s == MotionState::kParked || s == MotionState::kOff || s == MotionState::kHold)) return false;
    if (stopping && static_cast<double>(k - stop_at) * live.dt_s() > 30.0) return false;  // a park never ends
    return true;
  }
};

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
  const Vector2 park = u.sim.supervisor().park_lengths();
  if (u.io.start(u.sim, park) != Status::kOk)
    return std::fprintf(stderr, "loadersim-controller: the plant cannot rest at park\n"), 1;
  live_reset(u.live, *u.data, park + u.sim.zero_error_m());
  return 0;
}

struct Counts {
  std::atomic<std::uint32_t> kernel_drops{0};
  std::uint64_t drained = 0;
  Jitter jitter;
  double t0 = 0;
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
    const bool got = u.sock.receive(g, static_cast<int>(1000 * args.lockstep_idle_s), kd);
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
}

// Wall clock: the receiver thread feeds the ring; the loop runs on absolute deadlines.
void run_wall(const LiveArgs& args, Setup& u, Loop& loop, Counts& c, SpscRing<Datagram>& cue_ring, timespec next) {
  std::atomic<bool> stop_rx{false};
  std::thread receiver([&] {
    Datagram g;
    while (!stop_rx.load()) {
      std::uint32_t kd = 0;
      if (!u.sock.receive(g, 10, kd)) continue;
      if (kd > c.kernel_drops.load()) c.kernel_drops = kd;
      g.arrival_s = monotonic_s() - c.t0;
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
}

void print_summary(const LiveArgs& args, const Setup& u, const Loop& loop, const Counts& c, const LogFile& file,
                   const SpscRing<LogRow>& log_ring, const SpscRing<Datagram>& cue_ring) {
  const LiveData& d = *u.data;
  const SupervisorReport& rep = d.servo.report;
  const CueStream& cs = d.stream;
  const double dt = u.live.dt_s();
  std::printf("loadersim-controller --live: %lld samples (%.3f s) at %.0f Hz, %s; final state %s\n",
              static_cast<long long>(loop.k), static_cast<double>(loop.k) * dt, 1.0 / dt,
              args.lockstep ? "lockstep" : "wall clock", to_string(rep.state));
  std::string faults;
  for (int b = 0; b < kFaultBits; ++b)
    if (rep.faults >> b & 1u) faults += (faults.empty() ? "" : ",") + std::string("\"") + fault_name(b) + "\"";
  std::printf("  faults latched       [%s]\n", faults.c_str());
  std::printf("  datagrams            %llu read: %llu valid cues, %llu commands; kernel drops %u, ring drops %llu\n",
              static_cast<unsigned long long>(c.drained), static_cast<unsigned long long>(cs.valid),
              static_cast<unsigned long long>(d.counters.commands),
              c.kernel_drops.load(), static_cast<unsigned long long>(cue_ring.dropped()));
  std::printf("  log                  %llu rows in %d file(s), %llu dropped%s\n",
              static_cast<unsigned long long>(file.rows()), file.files(),
              static_cast<unsigned long long>(log_ring.dropped()), file.failed() ? ", WRITE FAILED" : "");
  const Jitter& j = c.jitter;
  if (!args.lockstep)
    std::printf("  wake-up jitter       p50 %.0f us, p99 %.0f us, p99.9 %.0f us, max %.0f us; late steps %llu\n",
                j.percentile_us(0.5), j.percentile_us(0.99), j.percentile_us(0.999), 1e6 * j.max_s,
                static_cast<unsigned long long>(d.counters.late_steps));
  std::string drops;
  for (int i = 0; i < static_cast<int>(Drop::kCount); ++i)
    drops += std::string(i ? ", " : "") + "\"" + to_string(static_cast<Drop>(i)) +
             "\": " + std::to_string(cs.dropped[static_cast<std::size_t>(i)]);
  std::printf(
      "{\"summary\": {\"samples\": %lld, \"state\": \"%s\", \"faults\": [%s], \"datagrams\": %llu, \"valid\": %llu, "
      "\"dropped\": {%s}, \"sequence_resets\": %llu, \"kernel_drops\": %u, \"ring_drops\": %llu, \"log_rows\": %llu, "
      "\"log_drops\": %llu, \"log_files\": %d, \"governed_samples\": [%lld, %lld], \"late_steps\": %llu, "
      "\"missed_periods\": %llu, \"commands\": %llu, \"engage_refused\": %llu, \"extrapolated\": %llu, \"held\": %llu, \"jitter_us\": [%.0f, %.0f, %.0f, %.0f], "
      "\"wall_s\": %.3f, \"t0_monotonic_s\": %.6f}}\n",
      static_cast<long long>(loop.k), to_string(rep.state), faults.c_str(), static_cast<unsigned long long>(c.drained),
      static_cast<unsigned long long>(cs.valid), drops.c_str(), static_cast<unsigned long long>(cs.sequence_resets),
      c.kernel_drops.load(), static_cast<unsigned long long>(cue_ring.dropped()),
      static_cast<unsigned long long>(file.rows()), static_cast<unsigned long long>(log_ring.dropped()), file.files(),
      static_cast<long long>(d.planner.counters.limited[0]), static_cast<long long>(d.planner.counters.limited[1]),
      static_cast<unsigned long long>(d.counters.late_steps), static_cast<unsigned long long>(d.counters.missed_periods),
      static_cast<unsigned long long>(d.counters.commands), static_cast<unsigned long long>(d.counters.engage_refused),
      static_cast<unsigned long long>(cs.extrapolated), static_cast<unsigned long long>(cs.held), j.percentile_us(0.5),
      j.percentile_us(0.99), j.percentile_us(0.999), 1e6 * j.max_s, monotonic_s() - c.t0, c.t0);
  std::fflush(stdout);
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
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::atomic<bool> loop_done{false};
  std::thread writer([&] {  // the log writer: not real-time; the attitude of each row is computed here
    const Mechanism& mech = u->sim.controller().model().mechanism();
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
  Loop loop{u->sim, u->live, u->io, *u->data, log_ring, 0, false, false, -1, args.sim_estop_at_s, args.sim_door_open_at_s};
  Counts c;
  timespec next{};
  clock_gettime(CLOCK_MONOTONIC, &next);  // the loop's time zero: sample k is due at t0 + k·dt
  c.t0 = static_cast<double>(next.tv_sec) + 1e-9 * static_cast<double>(next.tv_nsec);
  if (args.lockstep) run_lockstep(args, *u, loop, c);
  else run_wall(args, *u, loop, c, cue_ring, next);
  loop_done = true;
  writer.join();
  const bool log_ok = file.close() && log_ring.dropped() == 0;
  print_summary(args, *u, loop, c, file, log_ring, cue_ring);
  if (!log_ok)
    return std::fprintf(stderr, "loadersim-controller: %s: the log lost rows or could not be written\n", args.out.c_str()), 3;
  const SupervisorReport& rep = u->data->servo.report;
  const bool parked = rep.state == MotionState::kParked || rep.state == MotionState::kOff;
  return rep.faults == 0 && parked ? 0 : 1;
}

}  // namespace loadersim::cli
