// The controller binary's reference input: a CSV of lengths (t,s1,s4; s, m) or of poses (t,roll,pitch; s, rad),
// read and checked whole, then resampled to the controller rate. Strict: every field a plain decimal number,
// every line of printable text ending in a newline (the last data line too: without one it may be cut off), time
// strictly increasing, every sample within reach. Sizes and the run length are bounded (ReferenceLimits), so
// an accepted file has a bounded run time. Every refusal is one line "file:line:column: what". Not real-time.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "loadersim/kinematics/mechanism.hpp"

namespace loadersim {

struct Reference {
  bool lengths = true;          // t,s1,s4 (else t,roll,pitch)
  std::vector<double> t, a, b;  // the columns: t (s); s1, s4 (m) or roll, pitch (rad)
};

struct ReferenceLimits {
  std::uint64_t max_bytes = 1ull << 30;     // a file larger than 1 GiB is refused before it is read
  std::uint64_t max_rows = 10'000'000;      // samples
  std::uint64_t max_samples = 3'600'000;    // controller samples of the run: 30 min at 2 kHz, 3 min at 20 kHz
};

enum class ReadStatus { kOk = 0, kBadInput, kIoError };

/// Parses the reference in `text`; `name` (the file) starts every message. `overtravel_m` > 0 (the
/// supervisor's end_stop_overtravel_m, for commissioning) lets lengths reach that far past the end stops instead
/// of staying inside the workspace box.
ReadStatus parse_reference(std::string_view text, const std::string& name, const Mechanism& mech, double overtravel_m,
                           Reference& ref, std::string& err, const ReferenceLimits& limits = {});

/// Reads the file at `path` (its size checked first) and parses it.
ReadStatus read_reference(const std::string& path, const Mechanism& mech, double overtravel_m, Reference& ref,
                          std::string& err, const ReferenceLimits& limits = {});

/// The reference at the controller rate: lengths (n, 2), m, and their derivatives by central differences.
struct Trajectory {
  int n = 0;
  double t0_s = 0.0, dt_s = 0.0;
  std::vector<double> s, s_dot, s_ddot;  // (n, 2) row-major
};

/// Linear interpolation onto t0 + k·dt_s (poses through the inverse problem). Refuses a span shorter than two
/// periods, or longer than limits.max_samples periods.
bool resample(const Reference& ref, const Mechanism& mech, double dt_s, const std::string& name, Trajectory& out,
              std::string& err, const ReferenceLimits& limits = {});

}  // namespace loadersim
