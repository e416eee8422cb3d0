#include "loadersim/live/cue.hpp"

#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>

namespace loadersim {

const char* to_string(Drop reason) noexcept {
  switch (reason) {
    case Drop::kMalformed: return "malformed";
    case Drop::kNonFinite: return "non_finite";
    case Drop::kOutOfRange: return "out_of_range";
    case Drop::kOutOfOrder: return "out_of_order";
    case Drop::kDuplicate: return "duplicate";
    case Drop::kCount: break;
  }
  return "?";
}

namespace {

constexpr std::size_t kMaxFields = 8;
constexpr double kMaxTime_s = 1e7;  // a sender clock past 116 days is not a simulation's

Message invalid(Drop why) noexcept {
  Message m;
  m.reason = why;
  return m;
}

bool same(const char* p, std::size_t n, const char* word) noexcept {
  return std::strlen(word) == n && std::memcmp(p, word, n) == 0;
}

enum class Number { kBad, kOk, kTooLarge };

// A decimal number filling [p, end) exactly; no hex, no leading '+', no spaces. "inf"/"nan" parse (to be refused
// as non-finite, not as malformed); a number beyond a double (1e400) is kTooLarge (refused as out of range).
Number number(const char* p, const char* end, double& out) noexcept {
  if (p == end) return Number::kBad;
  const auto r = std::from_chars(p, end, out, std::chars_format::general);
  if (r.ptr != end) return Number::kBad;
  if (r.ec == std::errc::result_out_of_range) return Number::kTooLarge;
  return r.ec == std::errc() ? Number::kOk : Number::kBad;
}

}  // namespace

Message parse_message(const char* data, std::size_t size, const CueLimits& lim) noexcept {
  if (data == nullptr || size == 0 || size > 512) return invalid(Drop::kMalformed);
  std::size_t n = size;
  if (data[n - 1] == '\n') {  // one "\n" or "\r\n" may end the line
    --n;
    if (n > 0 && data[n - 1] == '\r') --n;
  }
  if (n == 0) return invalid(Drop::kMalformed);
  for (std::size_t i = 0; i < n; ++i) {  // printable ASCII only: a NUL or a control byte is malformed
    const unsigned char c = static_cast<unsigned char>(data[i]);
    if (c < 0x20 || c > 0x7e) return invalid(Drop::kMalformed);
  }
  // commands
  const char* sp = static_cast<const char*>(std::memchr(data, ' ', n));
  const std::size_t word = sp ? static_cast<std::size_t>(sp - data) : n;
  Message m;
  m.kind = MessageKind::kCommand;
  if (!sp) {
    if (same(data, n, "ENGAGE")) return m.command = CommandKind::kEngage, m;
    if (same(data, n, "PARK")) return m.command = CommandKind::kPark, m;
    if (same(data, n, "RESET")) return m.command = CommandKind::kReset, m;
    if (same(data, n, "PAUSE")) return m.command = CommandKind::kPause, m;
    if (same(data, n, "RESUME")) return m.command = CommandKind::kResume, m;
  } else if (same(data, word, "INTENSITY")) {
    double x = 0;
    const Number got = number(sp + 1, data + n, x);
    if (got == Number::kBad) return invalid(Drop::kMalformed);
    if (got == Number::kOk && !std::isfinite(x)) return invalid(Drop::kNonFinite);
    if (got == Number::kTooLarge || x < 0 || x > 1) return invalid(Drop::kOutOfRange);
    m.command = CommandKind::kIntensity;
    m.intensity = x;
    return m;
  }
  // cues and poses: comma-separated numbers
  const char* fields[kMaxFields + 1];
  const char* ends[kMaxFields + 1];
  std::size_t count = 0;
  const char* p = data;
  const char* const stop = data + n;
  while (true) {
    const char* comma = static_cast<const char*>(std::memchr(p, ',', static_cast<std::size_t>(stop - p)));
    if (count == kMaxFields) return invalid(Drop::kMalformed);
    fields[count] = p;
    ends[count] = comma ? comma : stop;
    ++count;
    if (!comma) break;
    p = comma + 1;
  }
  if (count != 8 && count != 4) return invalid(Drop::kMalformed);
  std::uint32_t seq = 0;
  const auto r = std::from_chars(fields[0], ends[0], seq);
  if (r.ec != std::errc() || r.ptr != ends[0] || fields[0] == ends[0]) return invalid(Drop::kMalformed);
  double v[kMaxFields] = {};
  bool finite = true, huge = false;
  for (std::size_t i = 1; i < count; ++i) {
    const Number got = number(fields[i], ends[i], v[i]);
    if (got == Number::kBad) return invalid(Drop::kMalformed);
    huge = huge || got == Number::kTooLarge;
    finite = finite && (got == Number::kTooLarge || std::isfinite(v[i]));
  }
  if (!finite) return invalid(Drop::kNonFinite);
  if (huge || v[1] < 0 || v[1] > kMaxTime_s) return invalid(Drop::kOutOfRange);
  m.seq = seq;
  m.t_s = v[1];
  if (count == 8) {
    m.kind = MessageKind::kCue;
    for (int i = 0; i < 6; ++i) {
      const double bound = i < 3 ? lim.omega_max_radps : lim.force_max_mps2;
      if (std::abs(v[i + 2]) > bound) return invalid(Drop::kOutOfRange);
      m.value[static_cast<std::size_t>(i)] = v[i + 2];
    }
  } else {
    m.kind = MessageKind::kPose;
    for (int i = 0; i < 2; ++i) {
      if (std::abs(v[i + 2]) > lim.angle_max_rad) return invalid(Drop::kOutOfRange);
      m.value[static_cast<std::size_t>(i)] = v[i + 2];
    }
  }
  return m;
}

bool CueStream::offer(const Message& m, double arrival_s) noexcept {
  ++offered;
  if (m.kind != MessageKind::kCue && m.kind != MessageKind::kPose) {
    ++dropped[static_cast<std::size_t>(m.kind == MessageKind::kInvalid ? m.reason : Drop::kMalformed)];
    return false;
  }
  const bool pose = m.kind == MessageKind::kPose;
  bool reset = false;
  if (count_ > 0) {
    const Point& newest = at(count_ - 1);
    const bool seq_fell = m.seq == 0 || (m.seq < last_seq_ && last_seq_ - m.seq > 1000);
    if (seq_fell && m.seq != last_seq_ && m.t_s < newest.t_s) {  // seq and time both restarted
      reset = true;
      ++sequence_resets;
    } else if (m.seq == last_seq_) {
      ++dropped[static_cast<std::size_t>(Drop::kDuplicate)];
      return false;
    } else if (m.seq < last_seq_ || m.t_s <= newest.t_s) {
      ++dropped[static_cast<std::size_t>(Drop::kOutOfOrder)];
      return false;
    }
  }
  if (count_ == 0 || reset) offset_s_ = arrival_s - m.t_s;
  if (count_ > 0 && (reset || at(count_ - 1).pose != pose)) count_ = 0;  // a new start: no interpolation across it
  head_ = (head_ + 1) % kHistory;
  hist_[static_cast<std::size_t>(head_)] = Point{m.t_s, Vector2(m.value[0], m.value[1]), pose};
  count_ = std::min(count_ + 1, kHistory);
  last_seq_ = m.seq;
  last_arrival_s_ = arrival_s;
  ++valid;
  return true;
}

bool CueStream::sample(double t_s, Vector2& out, bool& pose) noexcept {
  if (count_ == 0) return false;
  const Point& newest = at(count_ - 1);
  pose = newest.pose;
  const double tq = t_s - offset_s_ - params_.playback_delay_s;  // sender time to play
  if (tq <= at(0).t_s) {
    out = at(0).v;
    return true;
  }
  if (tq <= newest.t_s) {  // the pair around the play time, searched from the newest
    int i = count_ - 1;
    while (i > 0 && at(i - 1).t_s >= tq) --i;
    const Point& a = at(i - 1);
    const Point& b = at(i);
    out = a.v + (tq - a.t_s) / (b.t_s - a.t_s) * (b.v - a.v);
    return true;
  }
  double over = tq - newest.t_s;
  if (count_ < 2 || over > params_.horizon_s) {  // past the horizon: held where the extrapolation reached it
    over = params_.horizon_s;
    ++held;
  } else {
    ++extrapolated;
  }
  if (count_ < 2) {
    out = newest.v;  // nothing to extrapolate from: held
  } else {
    const Point& a = at(count_ - 2);
    out = newest.v + over / (newest.t_s - a.t_s) * (newest.v - a.v);
  }
  const double bound = pose ? params_.limits.angle_max_rad : params_.limits.omega_max_radps;
  out = out.cwiseMax(-bound).cwiseMin(bound);  // a wild slope between two close cues stays inside the cue limits
  return true;
}

double CueStream::age_s(double t_s) const noexcept {
  return count_ == 0 ? std::numeric_limits<double>::infinity() : t_s - last_arrival_s_;
}

}  // namespace loadersim
