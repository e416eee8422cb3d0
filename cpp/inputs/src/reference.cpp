#include "loadersim/inputs/reference.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

namespace loadersim {
namespace {

constexpr double kDegPerRad = 57.29577951308232;  // 180/π

std::string_view trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

/// "file:line:column: ", where a message about a field starts.
struct Where {
  const std::string& name;
  std::uint64_t line = 0;
  std::string operator()(std::size_t col) const {
    return name + ":" + std::to_string(line) + ":" + std::to_string(col) + ": ";
  }
};

/// The comma-separated, trimmed fields of a line, at most `cap` + 1 of them (enough to tell "too many").
void split_fields(std::string_view l, std::vector<std::string_view>& out, std::size_t cap) {
  out.clear();
  while (out.size() <= cap) {
    const auto comma = l.find(',');
    out.push_back(trim(l.substr(0, comma)));
    if (comma == std::string_view::npos) return;
    l.remove_prefix(comma + 1);
  }
}

/// A plain decimal number filling `f` exactly: no hex, no leading '+', no inner spaces ("inf" and "nan" parse, to
/// be refused as not finite). False otherwise.
bool decimal(std::string_view f, double& v) {
  if (f.empty()) return false;
  const auto r = std::from_chars(f.data(), f.data() + f.size(), v, std::chars_format::general);
  if (r.ptr != f.data() + f.size()) return false;
  if (r.ec == std::errc::result_out_of_range) {  // past a double (±HUGE_VAL: not finite), or below one (≈ 0)
    const std::string copy(f);
    v = std::strtod(copy.c_str(), nullptr);
    return true;
  }
  return r.ec == std::errc();
}

std::string quoted(std::string_view f) {
  std::string q(f.substr(0, 40));
  while (f.size() > 40 && !q.empty() && (static_cast<unsigned char>(q.back()) & 0xC0) == 0x80) q.pop_back();
  if (f.size() > 40 && !q.empty() && static_cast<unsigned char>(q.back()) >= 0xC0) q.pop_back();  // a lead byte
  return "'" + q + (f.size() > 40 ? "…'" : "'");
}

/// Checks that one sample is within reach: lengths within `overtravel_m` of the end stops when that is > 0 (the
/// lengths header only), else the pose (roll, pitch, rad) inside the workspace box.
bool check_reach(const Mechanism& mech, double overtravel_m, bool lengths, const double v[3], double roll, double pitch,
                 const Where& where, const char* const names[3], std::string& err) {
  const MechanismParams& mp = mech.params();
  const double tol = 1e-9;
  std::ostringstream o;
  if (lengths && overtravel_m > 0) {
    for (int i = 0; i < 2; ++i) {
      const double lo = mp.end_stop_min_m(i), hi = mp.end_stop_max_m(i);
      if (v[i + 1] < lo - overtravel_m - tol || v[i + 1] > hi + overtravel_m + tol) {
        o << where(static_cast<std::size_t>(i + 2)) << names[i + 1] << " = " << v[i + 1]
          << " m lies more than end_stop_overtravel_m (" << overtravel_m << " m) past the end stops [" << lo << ", "
          << hi << "] m";
        return err = o.str(), false;
      }
    }
    return true;
  }
  const double rmax = mp.workspace_roll_max_rad, pmax = mp.workspace_pitch_max_rad;
  if (std::abs(roll) <= rmax + tol && std::abs(pitch) <= pmax + tol) return true;
  o << where(2) << "outside the workspace: roll " << roll * kDegPerRad << " deg, pitch " << pitch * kDegPerRad
    << " deg (limits ±" << rmax * kDegPerRad << " × ±" << pmax * kDegPerRad << " deg)";
  return err = o.str(), false;
}

/// The first byte of `line` that is not printable text (tab allowed), or npos.
std::size_t control_byte(std::string_view line) {
  for (std::size_t i = 0; i < line.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(line[i]);
    if ((c < 0x20 && c != '\t' && c != '\r') || c == 0x7f) return i;
  }
  return std::string_view::npos;
}

/// One data line into `v`; false with `err` set.
bool parse_row(std::string_view l, const Where& where, const char* const names[3], std::vector<std::string_view>& f,
               double v[3], std::string& err) {
  split_fields(l, f, 3);
  if (f.size() != 3)
    return err = where(1) + "expected 3 columns (" + names[0] + "," + names[1] + "," + names[2] + "), got " +
                 (f.size() > 3 ? "more" : std::to_string(f.size())), false;
  for (std::size_t c = 0; c < 3; ++c) {
    if (!decimal(f[c], v[c]))
      return err = where(c + 1) + "column '" + names[c] + "' is not a decimal number: " + quoted(f[c]), false;
    if (!std::isfinite(v[c])) return err = where(c + 1) + "column '" + names[c] + "' is not finite", false;
  }
  return true;
}

}  // namespace

ReadStatus parse_reference(std::string_view text, const std::string& name, const Mechanism& mech, double overtravel_m,
                           Reference& ref, std::string& err, const ReferenceLimits& limits) {
  ref = Reference{};
  if (text.size() > limits.max_bytes)
    return err = name + ": " + std::to_string(text.size()) + " bytes; the limit is " +
                 std::to_string(limits.max_bytes), ReadStatus::kBadInput;
  Where where{name};
  bool header = false;
  const char* names[3] = {"t", "s1", "s4"};
  std::vector<std::string_view> f;
  MechanismData d;
  std::size_t pos = 0;
  while (pos < text.size()) {
    const std::size_t nl = text.find('\n', pos);
    ++where.line;
    const std::string_view line = text.substr(pos, nl == std::string_view::npos ? std::string_view::npos : nl - pos);
    pos = nl == std::string_view::npos ? text.size() : nl + 1;
    if (const std::size_t c = control_byte(line); c != std::string_view::npos) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "0x%02x", static_cast<unsigned char>(line[c]));
      const std::size_t field = 1 + static_cast<std::size_t>(std::count(line.begin(), line.begin() + c, ','));
      return err = where(field) + "a control byte (" + hex + ") at byte " + std::to_string(c + 1) + " of the line",
             ReadStatus::kBadInput;
    }
    const std::string_view l = trim(line);
    if (l.empty() || l[0] == '#') continue;  // a blank or comment line may end the file without a newline
    if (nl == std::string_view::npos)
      return err = where(1) + "no newline at the end of the file: it may be cut off (every line ends with one)",
             ReadStatus::kBadInput;
    if (!header) {
      split_fields(l, f, 3);
      const bool lengths = f.size() == 3 && f[0] == "t" && f[1] == "s1" && f[2] == "s4";
      const bool poses = f.size() == 3 && f[0] == "t" && f[1] == "roll" && f[2] == "pitch";
      if (!lengths && !poses)
        return err = where(1) + "header must be 't,s1,s4' (s, m) or 't,roll,pitch' (s, rad), got " + quoted(l),
               ReadStatus::kBadInput;
      ref.lengths = lengths;
      names[1] = lengths ? "s1" : "roll";
      names[2] = lengths ? "s4" : "pitch";
      header = true;
      continue;
    }
    double v[3];
    if (!parse_row(l, where, names, f, v, err)) return ReadStatus::kBadInput;
    if (!ref.t.empty() && !(v[0] > ref.t.back())) {
      std::ostringstream o;
      o.precision(17);
      o << where(1) << "time must increase strictly (" << v[0] << " after " << ref.t.back() << ")";
      return err = o.str(), ReadStatus::kBadInput;
    }
    if (ref.t.size() >= limits.max_rows)
      return err = where(1) + "more than " + std::to_string(limits.max_rows) + " samples", ReadStatus::kBadInput;
    double roll = v[1], pitch = v[2];
    if (ref.lengths) {
      if (forward(mech, d, Vector2(v[1], v[2])) != Status::kOk)
        return err = where(2) + "lengths (" + std::string(f[1]) + ", " + std::string(f[2]) + ") cannot be assembled",
               ReadStatus::kBadInput;
      roll = d.roll_rad, pitch = d.pitch_rad;
    }
    if (!check_reach(mech, overtravel_m, ref.lengths, v, roll, pitch, where, names, err)) return ReadStatus::kBadInput;
    ref.t.push_back(v[0]);
    ref.a.push_back(ref.lengths ? v[1] : roll);
    ref.b.push_back(ref.lengths ? v[2] : pitch);
  }
  if (!header)
    return err = name + ":" + std::to_string(std::max<std::uint64_t>(where.line, 1)) +
                 ":1: no header line (expected 't,s1,s4' or 't,roll,pitch')", ReadStatus::kBadInput;
  if (ref.t.size() < 2)
    return err = name + ":" + std::to_string(where.line) + ":1: needs at least 2 samples", ReadStatus::kBadInput;
  return ReadStatus::kOk;
}

ReadStatus read_reference(const std::string& path, const Mechanism& mech, double overtravel_m, Reference& ref,
                          std::string& err, const ReferenceLimits& limits) {
  struct stat st {};
  errno = 0;
  if (::stat(path.c_str(), &st) != 0) return err = path + ": cannot read (" + std::strerror(errno) + ")", ReadStatus::kBadInput;
  if (S_ISDIR(st.st_mode)) return err = path + ": is a directory", ReadStatus::kBadInput;
  if (static_cast<std::uint64_t>(st.st_size) > limits.max_bytes)
    return err = path + ": " + std::to_string(st.st_size) + " bytes; the limit is " + std::to_string(limits.max_bytes),
           ReadStatus::kBadInput;
  std::ifstream in(path, std::ios::binary);
  if (!in) return err = path + ": cannot read", ReadStatus::kBadInput;
  std::string bytes;
  if (S_ISREG(st.st_mode)) bytes.reserve(static_cast<std::size_t>(st.st_size));
  char buf[1 << 16];  // a pipe or a FIFO (no size) too: read to the end, and stop past the limit
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    bytes.append(buf, static_cast<std::size_t>(in.gcount()));
    if (bytes.size() > limits.max_bytes)
      return err = path + ": more than " + std::to_string(limits.max_bytes) + " bytes", ReadStatus::kBadInput;
  }
  if (in.bad()) return err = path + ": cannot read (the read failed)", ReadStatus::kIoError;
  return parse_reference(bytes, path, mech, overtravel_m, ref, err, limits);
}

namespace {

/// Central differences of an (n, 2) array, one-sided at the ends.
std::vector<double> derivative(const std::vector<double>& x, int n, double dt) {
  std::vector<double> dx(x.size());
  for (int k = 0; k < n; ++k)
    for (int i = 0; i < 2; ++i) {
      const int km = std::max(k - 1, 0), kp = std::min(k + 1, n - 1);
      dx[static_cast<std::size_t>(2 * k + i)] =
          (x[static_cast<std::size_t>(2 * kp + i)] - x[static_cast<std::size_t>(2 * km + i)]) / ((kp - km) * dt);
    }
  return dx;
}

}  // namespace

bool resample(const Reference& ref, const Mechanism& mech, double dt, const std::string& name, Trajectory& tr,
              std::string& err, const ReferenceLimits& limits) {
  std::ostringstream o;
  if (ref.t.size() < 2 || !(dt > 0)) return err = name + ": needs at least 2 samples", false;
  const double span = ref.t.back() - ref.t.front();
  const double periods = span / dt;
  const double cap = std::min(static_cast<double>(limits.max_samples), 2.0e9);  // Trajectory::n is an int
  if (!(periods >= 2.0) || periods > cap) {
    o << name << ": the time column spans " << span << " s; it must cover at least two controller periods ("
      << 2.0 * dt << " s) and at most " << limits.max_samples << " of them (" << static_cast<double>(limits.max_samples) * dt
      << " s at this rate)";
    return err = o.str(), false;
  }
  const int n = static_cast<int>(std::floor(periods + 1e-9)) + 1;
  tr.n = n, tr.t0_s = ref.t.front(), tr.dt_s = dt;
  tr.s.assign(2 * static_cast<std::size_t>(n), 0.0);
  std::size_t j = 0;
  MechanismData d;
  for (int k = 0; k < n; ++k) {
    const double t = ref.t.front() + k * dt;
    while (j + 2 < ref.t.size() && ref.t[j + 1] < t) ++j;
    const double w = std::clamp((t - ref.t[j]) / (ref.t[j + 1] - ref.t[j]), 0.0, 1.0);
    const double a = ref.a[j] + w * (ref.a[j + 1] - ref.a[j]), b = ref.b[j] + w * (ref.b[j + 1] - ref.b[j]);
    const auto at = static_cast<std::size_t>(2 * k);
    if (ref.lengths) {
      tr.s[at] = a, tr.s[at + 1] = b;
    } else {
      if (inverse(mech, d, a, b) != Status::kOk) {
        o << name << ": pose not reachable at t = " << t;
        return err = o.str(), false;
      }
      tr.s[at] = d.s.x(), tr.s[at + 1] = d.s.y();
    }
  }
  tr.s_dot = derivative(tr.s, n, dt);
  tr.s_ddot = derivative(tr.s_dot, n, dt);
  return true;
}

}  // namespace loadersim
