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
    case Drop::kBadMagic: return "bad_magic";
    case Drop::kBadVersion: return "bad_version";
    case Drop::kBadLength: return "bad_length";
    case Drop::kBadCrc: return "bad_crc";
    case Drop::kCount: break;
  }
  return "?";
}

namespace {

constexpr std::size_t kMaxFields = 8;
constexpr double kMaxTime_s = 1e7;  // a sender clock past 116 days is not a simulation's
// Two cues closer than this give no slope to extrapolate with (found by fuzz_cue: 1e-320 s apart, the slope was
// infinite and the extrapolated value NaN)
constexpr double kMinExtrapolationSpan_s = 1e-9;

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

// The table of the reflected CRC-32, built at compile time.
constexpr std::array<std::uint32_t, 256> crc_table() {
  std::array<std::uint32_t, 256> t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    t[i] = c;
  }
  return t;
}
constexpr std::array<std::uint32_t, 256> kCrcTable = crc_table();

// Little-endian fields at byte offsets, whatever the host's order.
std::uint32_t u32_at(const unsigned char* p) noexcept {
  return static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
         static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24;
}
std::uint16_t u16_at(const unsigned char* p) noexcept {
  return static_cast<std::uint16_t>(p[0] | p[1] << 8);
}
double f64_at(const unsigned char* p) noexcept {
  std::uint64_t u = 0;
  for (int i = 7; i >= 0; --i) u = u << 8 | p[i];
  double x = 0;
  std::memcpy(&x, &u, sizeof x);
  return x;
}
void put_u32(unsigned char* p, std::uint32_t v) noexcept {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<unsigned char>(v >> (8 * i));
}
void put_f64(unsigned char* p, double x) noexcept {
  std::uint64_t u = 0;
  std::memcpy(&u, &x, sizeof u);
  for (int i = 0; i < 8; ++i) p[i] = static_cast<unsigned char>(u >> (8 * i));
}

bool is_text(const char* data, std::size_t n) noexcept {
  for (std::size_t i = 0; i < n; ++i) {
    const unsigned char c = static_cast<unsigned char>(data[i]);
    if (c < 0x20 || c > 0x7e) return false;
  }
  return true;
}

// The range checks a text and a binary cue share; v = {t_s, six values}.
Message checked(MessageKind kind, std::uint32_t seq, const double* v, const CueLimits& lim) noexcept {
  if (v[0] < 0 || v[0] > kMaxTime_s) return invalid(Drop::kOutOfRange);
  Message m;
  m.kind = kind;
  m.seq = seq;
  m.t_s = v[0];
  const int n = kind == MessageKind::kCue ? 6 : 2;
  for (int i = 0; i < n; ++i) {
    const double bound = kind == MessageKind::kPose ? lim.angle_max_rad : (i < 3 ? lim.omega_max_radps : lim.force_max_mps2);
    if (std::abs(v[i + 1]) > bound) return invalid(Drop::kOutOfRange);
    m.value[static_cast<std::size_t>(i)] = v[i + 1];
  }
  return m;
}

// A datagram that starts with the magic.
Message parse_binary(const unsigned char* p, std::size_t size, const CueLimits& lim) noexcept {
  if (size < 6) return invalid(Drop::kBadLength);
  if (u16_at(p + 4) != BinaryPacket::kVersion) return invalid(Drop::kBadVersion);
  if (size != BinaryPacket::kSize) return invalid(Drop::kBadLength);
  if (crc32(p, BinaryPacket::kCrcOffset) != u32_at(p + BinaryPacket::kCrcOffset)) return invalid(Drop::kBadCrc);
  const std::uint16_t flags = u16_at(p + 6);
  if (flags > BinaryPacket::kFlagPose) return invalid(Drop::kMalformed);
  double v[7];
  for (int i = 0; i < 7; ++i) {
    v[i] = f64_at(p + 12 + 8 * i);
    if (!std::isfinite(v[i])) return invalid(Drop::kNonFinite);
  }
  return checked(flags == BinaryPacket::kFlagPose ? MessageKind::kPose : MessageKind::kCue, u32_at(p + 8), v, lim);
}

}  // namespace

std::uint32_t crc32(const unsigned char* data, std::size_t size) noexcept {
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < size; ++i) c = kCrcTable[(c ^ data[i]) & 0xFFu] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

void write_binary_packet(unsigned char* out, std::uint32_t seq, double t_s, const std::array<double, 6>& value,
                         bool pose) noexcept {
  put_u32(out, BinaryPacket::kMagic);
  out[4] = static_cast<unsigned char>(BinaryPacket::kVersion & 0xFF);
  out[5] = static_cast<unsigned char>(BinaryPacket::kVersion >> 8);
  out[6] = pose ? 1 : 0;
  out[7] = 0;
  put_u32(out + 8, seq);
  put_f64(out + 12, t_s);
  for (std::size_t i = 0; i < 6; ++i) put_f64(out + 20 + 8 * i, value[i]);
  put_u32(out + BinaryPacket::kCrcOffset, crc32(out, BinaryPacket::kCrcOffset));
}

Message parse_message(const char* data, std::size_t size, const CueLimits& lim) noexcept {
  if (data == nullptr || size == 0 || size > 512) return invalid(Drop::kMalformed);
  const auto* bytes = reinterpret_cast<const unsigned char*>(data);
  // the magic makes a binary packet; a datagram of the packet's size that is not text is a packet whose magic broke
  if (size >= 4 && u32_at(bytes) == BinaryPacket::kMagic) return parse_binary(bytes, size, lim);
  std::size_t n = size;
  if (data[n - 1] == '\n') {  // one "\n" or "\r\n" may end the line
    --n;
    if (n > 0 && data[n - 1] == '\r') --n;
  }
  if (n == 0) return invalid(Drop::kMalformed);
  if (!is_text(data, n)) return invalid(size == BinaryPacket::kSize ? Drop::kBadMagic : Drop::kMalformed);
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
  if (huge) return invalid(Drop::kOutOfRange);
  return checked(count == 8 ? MessageKind::kCue : MessageKind::kPose, seq, v + 1, lim);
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
  hist_[static_cast<std::size_t>(head_)] = Point{m.t_s, arrival_s, Vector2(m.value[0], m.value[1]), pose};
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
    used_arrival_s_ = at(0).arrival_s;
    return true;
  }
  if (tq <= newest.t_s) {  // the pair around the play time, searched from the newest
    int i = count_ - 1;
    while (i > 0 && at(i - 1).t_s >= tq) --i;
    const Point& a = at(i - 1);
    const Point& b = at(i);
    out = a.v + (tq - a.t_s) / (b.t_s - a.t_s) * (b.v - a.v);
    used_arrival_s_ = b.arrival_s;
    return true;
  }
  used_arrival_s_ = newest.arrival_s;
  double over = tq - newest.t_s;
  if (count_ < 2 || over > params_.horizon_s) {  // past the horizon: held where the extrapolation reached it
    over = params_.horizon_s;
    ++held;
  } else {
    ++extrapolated;
  }
  const double span = count_ < 2 ? 0.0 : newest.t_s - at(count_ - 2).t_s;
  if (span < kMinExtrapolationSpan_s) {
    out = newest.v;  // nothing to extrapolate from (one point, or two closer than a nanosecond): held
  } else {
    out = newest.v + over / span * (newest.v - at(count_ - 2).v);
  }
  const double bound = pose ? params_.limits.angle_max_rad : params_.limits.omega_max_radps;
  out = out.cwiseMax(-bound).cwiseMin(bound);  // a wild slope between two close cues stays inside the cue limits
  return true;
}

double CueStream::age_s(double t_s) const noexcept {
  return count_ == 0 ? std::numeric_limits<double>::infinity() : t_s - last_arrival_s_;
}

}  // namespace loadersim
