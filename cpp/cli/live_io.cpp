#include "live_io.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <ctime>

#ifndef LOADERSIM_VERSION
#define LOADERSIM_VERSION "unknown"
#endif

namespace loadersim::cli {

double monotonic_s() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

bool parse_ipv4(const std::string& option, const std::string& text, void* out, std::string& err) {
  const auto colon = text.rfind(':');
  if (colon == std::string::npos) return err = option + " " + text + ": expected HOST:PORT", false;
  const std::string host = text.substr(0, colon);
  char* end = nullptr;
  const char* digits = text.c_str() + colon + 1;
  const long port = std::strtol(digits, &end, 10);
  if (end == digits || *end != '\0' || port < 1 || port > 65535) return err = option + " " + text + ": bad port", false;
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  if (inet_pton(AF_INET, host.c_str(), &a.sin_addr) != 1) return err = option + " " + text + ": bad IPv4 address", false;
  std::memcpy(out, &a, sizeof a);
  return true;
}

// ---- the cue socket ----------------------------------------------------------------------------------------
CueSocket::~CueSocket() {
  if (fd_ >= 0) ::close(fd_);
}

bool CueSocket::open(const std::string& listen, std::string& err) {
  sockaddr_in a{};
  if (!parse_ipv4("--listen", listen, &a, err)) return false;
  fd_ = ::socket(AF_INET, SOCK_DGRAM, 0);
  if (fd_ < 0) return err = std::string("socket: ") + std::strerror(errno), false;
  const int one = 1;
  (void)setsockopt(fd_, SOL_SOCKET, SO_RXQ_OVFL, &one, sizeof one);  // the kernel's drop counter, per datagram
  (void)setsockopt(fd_, SOL_SOCKET, SO_TIMESTAMPNS, &one, sizeof one);  // the kernel's receive time
  const int rcvbuf = 4 << 20;
  (void)setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof rcvbuf);
  if (::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0)
    return err = "--listen " + listen + ": cannot bind (" + std::strerror(errno) + ")", false;
  return true;
}

bool CueSocket::receive(Datagram& d, int timeout_ms, std::uint32_t& kernel_drops, double& arrival_monotonic_s) {
  pollfd p{fd_, POLLIN, 0};
  if (::poll(&p, 1, timeout_ms) <= 0) return false;
  iovec iov{d.data.data(), d.data.size()};
  alignas(cmsghdr) char control[CMSG_SPACE(sizeof(std::uint32_t)) + CMSG_SPACE(sizeof(timespec))];
  msghdr m{};
  m.msg_iov = &iov;
  m.msg_iovlen = 1;
  m.msg_control = control;
  m.msg_controllen = sizeof control;
  const ssize_t n = ::recvmsg(fd_, &m, 0);
  if (n < 0) return false;
  timespec mono{}, real{};
  clock_gettime(CLOCK_MONOTONIC, &mono);
  clock_gettime(CLOCK_REALTIME, &real);
  const double mono_now = static_cast<double>(mono.tv_sec) + 1e-9 * static_cast<double>(mono.tv_nsec);
  const double real_now = static_cast<double>(real.tv_sec) + 1e-9 * static_cast<double>(real.tv_nsec);
  arrival_monotonic_s = mono_now;
  d.size = static_cast<std::uint16_t>(n);
  d.truncated = (m.msg_flags & MSG_TRUNC) != 0;
  for (cmsghdr* c = CMSG_FIRSTHDR(&m); c; c = CMSG_NXTHDR(&m, c)) {
    if (c->cmsg_level != SOL_SOCKET) continue;
    if (c->cmsg_type == SO_RXQ_OVFL) std::memcpy(&kernel_drops, CMSG_DATA(c), sizeof kernel_drops);
    if (c->cmsg_type == SCM_TIMESTAMPNS) {
      // the kernel's receive time is on CLOCK_REALTIME: carried over to CLOCK_MONOTONIC by the clocks' offset now,
      // so the wait in the socket's queue counts in the latency (never later than now)
      timespec ts{};
      std::memcpy(&ts, CMSG_DATA(c), sizeof ts);
      const double kernel_real = static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
      arrival_monotonic_s = std::min(mono_now, kernel_real - (real_now - mono_now));
    }
  }
  return true;
}

std::uint64_t CueSocket::drain() {
  std::uint64_t n = 0;
  char buf[kDatagramBytes];
  while (::recv(fd_, buf, sizeof buf, MSG_DONTWAIT) >= 0) ++n;
  return n;
}

// ---- the telemetry sender -----------------------------------------------------------------------------------
UdpSender::~UdpSender() {
  if (fd_ >= 0) ::close(fd_);
}

bool UdpSender::open(const std::string& to, std::string& err) {
  sockaddr_in a{};
  if (!parse_ipv4("--telemetry", to, &a, err)) return false;
  fd_ = ::socket(AF_INET, SOCK_DGRAM, 0);
  if (fd_ < 0) return err = std::string("socket: ") + std::strerror(errno), false;
  if (::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0)
    return err = "--telemetry " + to + ": " + std::strerror(errno), false;
  return true;
}

bool UdpSender::send(const char* data, std::size_t size) {
  // a refused port (nobody listening yet) reports ECONNREFUSED on a later send: counted, not fatal
  const ssize_t n = ::send(fd_, data, size, MSG_DONTWAIT);
  if (n == static_cast<ssize_t>(size)) return ++sent_, true;
  return ++failed_, false;
}

// ---- the log -------------------------------------------------------------------------------------------------
LogFile::LogFile(std::string path, double rotate_mb, std::string header) : path_(std::move(path)), header_(std::move(header)) {
  rotate_bytes_ = static_cast<std::uint64_t>(std::max(rotate_mb, 0.001) * 1e6);
}

LogFile::~LogFile() { close(); }

bool LogFile::write(const LogRow& r) {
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

bool LogFile::close() {
  if (!f_) return !failed_;
  const bool ok = std::fflush(f_) == 0 && !std::ferror(f_);
  const bool closed = std::fclose(f_) == 0;
  f_ = nullptr;
  failed_ = failed_ || !ok || !closed;
  return !failed_;
}

bool LogFile::open_next(std::string& err) {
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

}  // namespace loadersim::cli
