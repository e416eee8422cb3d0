// Fuzz target: the live controller's datagram parser and cue stream (cpp/live/cue.hpp). The input is a sequence
// of datagrams, each one length byte then that many bytes; each arrives 0–25.5 ms after the one before (the byte
// after it), and the stream is sampled at 2 kHz up to its arrival. An odd gap byte after a 72-byte datagram with
// the magic makes its CRC right, so that mutations get past it. What must hold for any input:
//   - a cue or pose parsed is finite and inside the cue limits, an intensity in [0, 1];
//   - the stream counts every datagram it is offered: offered = valid + the drops by reason;
//   - a sample is finite and inside the cue limits, and never older than what was accepted.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "loadersim/live/cue.hpp"

namespace {
void require(bool ok) {
  if (!ok) std::abort();  // a broken invariant is a crash the fuzzer keeps
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace loadersim;
  const CueLimits limits;
  CueStream stream(CueStreamParams{0.02, 0.05, limits});
  double t = 0.0, loop_t = 0.0;
  std::size_t i = 0;
  while (i < size) {
    const std::size_t n = data[i++];
    const std::size_t take = n < size - i ? n : size - i;
    unsigned char buf[512];
    std::memcpy(buf, data + i, take);
    // a 72-byte packet with the magic gets its CRC made right when the gap byte is odd: a mutation then reaches
    // the checks behind the CRC (flags, finiteness, ranges) instead of stopping at kBadCrc
    const bool fix_crc = take == BinaryPacket::kSize && i + take < size && (data[i + take] & 1);
    if (fix_crc && buf[0] == 0x31 && buf[1] == 0x4D && buf[2] == 0x53 && buf[3] == 0x4C) {
      const std::uint32_t c = crc32(buf, BinaryPacket::kCrcOffset);
      for (int b = 0; b < 4; ++b) buf[BinaryPacket::kCrcOffset + b] = static_cast<unsigned char>(c >> (8 * b));
    }
    const Message m = parse_message(reinterpret_cast<const char*>(buf), take, limits);
    i += take;
    if (m.kind == MessageKind::kCue || m.kind == MessageKind::kPose) {
      require(std::isfinite(m.t_s) && m.t_s >= 0 && m.t_s <= 1e7);
      for (int k = 0; k < (m.kind == MessageKind::kCue ? 6 : 2); ++k) {
        const double bound = m.kind == MessageKind::kPose ? limits.angle_max_rad
                             : k < 3                      ? limits.omega_max_radps
                                                          : limits.force_max_mps2;
        require(std::isfinite(m.value[k]) && std::abs(m.value[k]) <= bound);
      }
    }
    if (m.kind == MessageKind::kCommand && m.command == CommandKind::kIntensity)
      require(m.intensity >= 0 && m.intensity <= 1);
    if (i < size) t += 1e-4 * data[i++];
    if (m.kind != MessageKind::kCommand) stream.offer(m, t);
    std::uint64_t dropped = 0;
    for (std::uint64_t d : stream.dropped) dropped += d;
    require(stream.offered == stream.valid + dropped);
    for (; loop_t <= t; loop_t += 5e-4) {
      Vector2 v;
      bool pose = false;
      if (!stream.sample(loop_t, v, pose)) continue;
      // interpolation between two values inside the limits may round one ulp past them
      const double bound = (pose ? limits.angle_max_rad : limits.omega_max_radps) * (1 + 4e-16);
      require(std::isfinite(v(0)) && std::isfinite(v(1)) && std::abs(v(0)) <= bound && std::abs(v(1)) <= bound);
      require(stream.used_arrival_s() <= t);
    }
  }
  return 0;
}
