// The live loop's non-real-time I/O (cpp/cli): the cue socket, the telemetry sender, the CSV log with rotation,
// and the lock-free histograms the loop fills and other threads read. None of this runs in the real-time step;
// the loop only pushes into rings and bumps the histograms (docs/live.md, "The chain").
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>

#include "live_loop.hpp"
#include "loadersim/live/histogram.hpp"
#include "loadersim/live/live.hpp"

namespace loadersim::cli {

double monotonic_s();

constexpr std::size_t kDatagramBytes = 512;

struct Datagram {
  std::array<char, kDatagramBytes> data{};
  std::uint16_t size = 0;
  bool truncated = false;
  double arrival_s = 0.0;  // loop clock
};

/// "HOST:PORT" (IPv4) into `addr`; false with `err` naming the option and the text.
bool parse_ipv4(const std::string& option, const std::string& text, void* sockaddr_in_out, std::string& err);

/// The cue socket: bound, with SO_RXQ_OVFL (the kernel's drops), SO_TIMESTAMPNS and a 4 MiB receive buffer.
class CueSocket {
 public:
  ~CueSocket();
  bool open(const std::string& listen, std::string& err);
  /// Waits up to timeout_ms for one datagram; false on timeout. kernel_drops takes the socket's drop count, and
  /// arrival_monotonic_s the kernel's receive time on CLOCK_MONOTONIC (SO_TIMESTAMPNS; the read time without it).
  bool receive(Datagram& d, int timeout_ms, std::uint32_t& kernel_drops, double& arrival_monotonic_s);
  /// Reads, without waiting, what is left in the socket; returns how many datagrams.
  std::uint64_t drain();

 private:
  int fd_ = -1;
};

/// The telemetry sender: a connected UDP socket; a send never blocks, and each failure is counted.
class UdpSender {
 public:
  ~UdpSender();
  bool open(const std::string& to, std::string& err);
  bool send(const char* data, std::size_t size);
  void count_failure() { ++failed_; }
  std::uint64_t sent() const { return sent_; }
  std::uint64_t failed() const { return failed_; }

 private:
  int fd_ = -1;
  std::uint64_t sent_ = 0, failed_ = 0;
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

/// The CSV log, rotated by size: out, out.1, out.2, … each with the header. A failed write is remembered.
class LogFile {
 public:
  LogFile(std::string path, double rotate_mb, std::string header);
  ~LogFile();
  bool open_first(std::string& err) { return open_next(err); }
  bool write(const LogRow& r);
  bool close();
  bool failed() const { return failed_; }
  std::uint64_t rows() const { return rows_; }
  int files() const { return index_; }

 private:
  bool open_next(std::string& err);
  std::string path_, header_, current_;
  std::FILE* f_ = nullptr;
  std::uint64_t rotate_bytes_ = 0, bytes_ = 0, rows_ = 0;
  int index_ = 0;
  bool failed_ = false;
};

std::string log_header(const std::string& config, const LiveArgs& a, double rate_hz);

}  // namespace loadersim::cli
