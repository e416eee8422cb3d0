// Telemetry of the live controller: one flat JSON object per UDP datagram, which PlotJuggler's UDP server (JSON
// protocol) plots, and `loadersim monitor` shows. The real-time loop copies a TelemetrySample into a ring every
// few samples; a non-real-time thread fills in what costs time (the attitude, the percentiles) and formats it
// here. docs/live.md lists the keys; their names are the exit summary's where the two share a figure.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "loadersim/kinematics/mechanism.hpp"
#include "loadersim/live/cue.hpp"

namespace loadersim {

/// The counters the telemetry and the exit summary share.
struct LiveTotals {
  std::uint64_t datagrams = 0;       // datagrams read from the socket
  std::uint64_t unread_at_exit = 0;  // datagrams that arrived after the loop's last sample (counted, not read)
  std::uint64_t valid = 0;           // cues and poses the stream accepted
  std::array<std::uint64_t, static_cast<int>(Drop::kCount)> dropped{};  // by reason
  std::uint64_t sequence_resets = 0;
  std::uint64_t commands = 0;
  std::uint64_t kernel_drops = 0;    // the socket's (SO_RXQ_OVFL)
  std::uint64_t ring_drops = 0;      // datagrams the receiver could not hand to the loop
  std::array<std::int64_t, 2> governed_samples{};  // samples the governor limited, actuator 1, 4
  std::uint64_t late_steps = 0;      // steps longer than the overrun budget
  std::uint64_t missed_periods = 0;  // whole periods the loop woke up late by
  std::uint64_t log_drops = 0;       // rows the log ring could not take
  std::uint64_t telemetry_drops = 0; // samples the telemetry ring could not take
  std::uint64_t extrapolated = 0;    // samples past the newest cue, within the horizon
  std::uint64_t held = 0;            // samples past the horizon
  std::uint64_t engage_refused = 0;
};

struct TelemetrySample {
  double t_s = 0;                    // loop time, s (k / rate)
  std::uint8_t state = 0;            // MotionState
  std::uint32_t faults = 0;          // the latched fault word
  Vector2 s = Vector2::Zero();       // measured lengths (2), m
  Vector2 s_ref = Vector2::Zero();   // the planner's reference (2), m
  Vector2 valve = Vector2::Zero();   // valve commands (2), 1
  std::array<double, 4> pressure_pa{};  // measured chamber pressures: 1 cap, 1 rod, 4 cap, 4 rod, Pa
  double supply_pa = 0;              // measured supply pressure, Pa
  double roll_rad = 0, pitch_rad = 0;  // the platform's attitude from the measured lengths (the sender side fills)
  double intensity = 1, cue_gain = 0, cue_age_s = -1;  // cue age −1 before the first cue
  bool paused = false, enable = false, final = false;  // final: the last datagram, after the loop ended
  LiveTotals totals;
  std::array<double, 4> jitter_us{};   // wake-up lateness p50, p99, p99.9, max (the sender side fills)
  std::array<double, 3> latency_us{};  // datagram arrival → first valve command using it: p50, p99, max
};

/// Formats `t` as one JSON object into `out` (at most `capacity` bytes, no terminating NUL counted); returns the
/// length, or 0 when it does not fit. Non-finite numbers are written as null (JSON has no NaN, and PlotJuggler
/// stops its server on a parse error). No allocation.
std::size_t format_telemetry(const TelemetrySample& t, char* out, std::size_t capacity) noexcept;

/// The largest datagram format_telemetry writes, bytes: below PlotJuggler's 2048-byte limit. A typical one is about
/// 850 bytes; with every fault latched and counters below 10^10 (58 days of samples at 2 kHz) it stays within 1472,
/// the UDP payload of one Ethernet frame. Only longer runs and extreme exponents could make it longer.
constexpr std::size_t kTelemetryMaxBytes = 2000;

}  // namespace loadersim
