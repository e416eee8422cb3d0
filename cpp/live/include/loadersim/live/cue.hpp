// Cue input of the live controller: the datagrams a vehicle simulation sends, parsed without allocation, and the
// stream that orders, times, interpolates and watches them. Real-time safe: noexcept, no allocation.
//
// A datagram that starts with the binary magic is a binary packet, 72 bytes, little-endian (BinaryPacket below):
// a cue or a pose. Any other is one text line of printable ASCII (a trailing "\n" or "\r\n" allowed):
//   cue      seq,t_s,omega_x,omega_y,omega_z,f_x,f_y,f_z   rad/s and m/s² at the IMU point, loader frame
//   pose     seq,t_s,roll_rad,pitch_rad                     bypasses the cue chain (Moog's DOF mode)
//   command  ENGAGE | PARK | RESET | PAUSE | RESUME | INTENSITY x   (0 ≤ x ≤ 1)
// seq is an unsigned 32-bit counter, t_s the sender's clock. Anything else is dropped and counted by reason.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "loadersim/kinematics/mechanism.hpp"

namespace loadersim {

enum class MessageKind : std::uint8_t { kInvalid = 0, kCue, kPose, kCommand };
enum class CommandKind : std::uint8_t { kEngage = 0, kPark, kReset, kPause, kResume, kIntensity };

/// Why a datagram was dropped. The stream counts each.
enum class Drop : std::uint8_t {
  kMalformed = 0,  // not one of the forms (field count, a field that is no number, a byte that is not printable)
  kNonFinite,      // a NaN or infinite field
  kOutOfRange,     // a rate, force, angle or intensity beyond CueLimits, or a negative time
  kOutOfOrder,     // older than the last valid cue (seq and time behind it)
  kDuplicate,      // the same seq as the last valid cue
  kBadMagic,       // a datagram of the packet's size, not text, that does not start with BinaryPacket::kMagic
  kBadVersion,     // a binary packet of another version
  kBadLength,      // a datagram with the magic but not the packet's size
  kBadCrc,         // a binary packet whose CRC-32 does not match its bytes
  kCount,
};
const char* to_string(Drop reason) noexcept;

/// What a cue may hold; beyond it, the datagram is dropped (kOutOfRange).
struct CueLimits {
  double omega_max_radps = 10.0;   // |ω| of each axis
  double force_max_mps2 = 100.0;   // |f| of each axis (10 g)
  double angle_max_rad = 1.0;      // |roll|, |pitch| of a pose
};

struct Message {
  MessageKind kind = MessageKind::kInvalid;
  Drop reason = Drop::kMalformed;      // kInvalid only
  std::uint32_t seq = 0;
  double t_s = 0.0;
  std::array<double, 6> value{};       // cue: ω x, y, z, f x, y, z; pose: roll, pitch
  CommandKind command = CommandKind::kEngage;
  double intensity = 0.0;              // INTENSITY x
};

/// The binary cue packet, little-endian, packed, in this order (72 bytes):
///   u32 magic 0x4C534D31 ("1MSL" as bytes) · u16 version (1) · u16 flags (0 cue, 1 pose) · u32 seq · f64 t_s ·
///   f64 × 6: ω x, y, z (rad/s), f x, y, z (m/s²); a pose uses the first two for roll, pitch (rad), and the other
///   four are ignored but must be finite · u32 CRC-32 (zlib's crc32) over the 68 bytes before it.
/// The checks, in order: magic, version, length, CRC, flags (malformed), then finite and in range as a text cue.
/// A 72-byte datagram that is not text and lacks the magic is kBadMagic; any shorter or longer one, kMalformed.
struct BinaryPacket {
  static constexpr std::uint32_t kMagic = 0x4C534D31u;
  static constexpr std::uint16_t kVersion = 1;
  static constexpr std::size_t kSize = 72;
  static constexpr std::size_t kCrcOffset = 68;
  static constexpr std::uint16_t kFlagPose = 1;
};

/// CRC-32 (IEEE 802.3, reflected polynomial 0xEDB88320, initial and final XOR 0xFFFFFFFF): zlib's crc32(0, …).
std::uint32_t crc32(const unsigned char* data, std::size_t size) noexcept;

/// Writes a binary packet into `out` (BinaryPacket::kSize bytes): what a C++ sender calls, and the tests.
void write_binary_packet(unsigned char* out, std::uint32_t seq, double t_s, const std::array<double, 6>& value,
                         bool pose) noexcept;

/// Parses one datagram of `size` bytes.
Message parse_message(const char* data, std::size_t size, const CueLimits& limits) noexcept;

/// Timing of the stream (the [live] section).
struct CueStreamParams {
  double playback_delay_s = 0.02;  // cues play this much after they arrive: room to interpolate between two
  double horizon_s = 0.05;         // beyond the newest cue, extrapolate at most this far, then hold (counted)
  CueLimits limits;                // an extrapolated value stays inside these
};

/// The cue stream: accepts valid cues and poses in order, maps the sender's clock onto the loop's, and
/// interpolates to any loop time between the newest kHistory points. Counters say what happened to every
/// datagram it was given.
class CueStream {
 public:
  static constexpr int kHistory = 16;  // points kept: 160 ms at 100 Hz, far more than any playback delay needs

  explicit CueStream(const CueStreamParams& params = {}) : params_(params) {}

  /// Offers a parsed message (cue or pose) that arrived at loop time `arrival_s`. False (and counted) when it is
  /// invalid, out of order or a duplicate. A seq that falls back to 0, or by more than 1000, with a time that
  /// falls back too, is a sequence reset (the sender restarted): accepted, the clock mapping re-made, counted.
  bool offer(const Message& m, double arrival_s) noexcept;
  /// The stream's value at loop time t_s: ω_x, ω_y of a cue (rad/s), or roll, pitch of a pose (rad), in `out`;
  /// `pose` says which. Linear between the two points around the play time; before the oldest point held, past
  /// the newest extrapolated up to the horizon (within CueLimits), then held. False before the first valid cue.
  bool sample(double t_s, Vector2& out, bool& pose) noexcept;
  /// Loop time since the newest valid cue arrived (infinite before the first).
  double age_s(double t_s) const noexcept;
  /// The loop time a sender time plays at (without the playback delay).
  double loop_time_of(double sender_t_s) const noexcept { return sender_t_s + offset_s_; }
  bool started() const noexcept { return count_ > 0; }
  /// The sender time of the newest valid point (0 before the first).
  double newest_t_s() const noexcept { return count_ > 0 ? at(count_ - 1).t_s : 0.0; }
  /// The arrival (loop time) of the newest point the last sample() used: the upper one of the pair it
  /// interpolated, or the newest when it extrapolated or held; −1 before the first sample. A value that moves on
  /// marks the first sample, and so the first valve command, that a newly arrived cue reaches.
  double used_arrival_s() const noexcept { return used_arrival_s_; }

  // ---- counters ----
  std::uint64_t offered = 0;                                   // every message given to offer()
  std::uint64_t valid = 0;                                     // accepted
  std::array<std::uint64_t, static_cast<int>(Drop::kCount)> dropped{};
  std::uint64_t sequence_resets = 0;
  std::uint64_t extrapolated = 0;   // samples past the newest cue, within the horizon
  std::uint64_t held = 0;           // samples past the horizon: the value held

 private:
  struct Point {
    double t_s = 0;  // sender time
    double arrival_s = 0;  // loop time
    Vector2 v = Vector2::Zero();
    bool pose = false;
  };
  const Point& at(int i) const noexcept { return hist_[static_cast<std::size_t>((head_ - count_ + 1 + i + kHistory) % kHistory)]; }
  CueStreamParams params_;
  std::array<Point, kHistory> hist_{};  // a ring of the newest points; at(count_ − 1) is the newest
  int head_ = kHistory - 1;
  int count_ = 0;
  std::uint32_t last_seq_ = 0;
  double offset_s_ = 0;  // loop time − sender time, set at the first cue and at each sequence reset
  double last_arrival_s_ = 0;
  double used_arrival_s_ = -1;
};

}  // namespace loadersim
