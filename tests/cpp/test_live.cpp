// The live controller's core (cpp/live): the cue parser and its drop reasons, the stream's ordering and
// interpolation, the ring, and live_step's states: PARKED at start, the watchdog, the e-stop, the interlocks.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <cstring>
#include <string>

#include "alloc_guard.hpp"
#include "loadersim/live/live.hpp"
#include "loadersim/live/histogram.hpp"
#include "loadersim/live/ring.hpp"
#include "loadersim/live/telemetry.hpp"
#include "../../cpp/live/examples/skeleton_driver.hpp"

namespace loadersim {
namespace {

Message parse(const std::string& s) { return parse_message(s.data(), s.size(), CueLimits{}); }

TEST(CueParser, ReadsCuesPosesAndCommands) {
  const Message c = parse("17,1.25,0.1,-0.2,0.01,0.5,-0.3,9.81\n");
  ASSERT_EQ(c.kind, MessageKind::kCue);
  EXPECT_EQ(c.seq, 17u);
  EXPECT_EQ(c.t_s, 1.25);
  EXPECT_EQ(c.value[1], -0.2);
  EXPECT_EQ(c.value[5], 9.81);
  const Message p = parse("3,0.5,0.02,-0.01\r\n");
  ASSERT_EQ(p.kind, MessageKind::kPose);
  EXPECT_EQ(p.value[0], 0.02);
  EXPECT_EQ(parse("ENGAGE").command, CommandKind::kEngage);
  EXPECT_EQ(parse("RESET\n").command, CommandKind::kReset);
  const Message i = parse("INTENSITY 0.4");
  EXPECT_EQ(i.command, CommandKind::kIntensity);
  EXPECT_EQ(i.intensity, 0.4);
}

TEST(CueParser, RefusesBadInputByReason) {
  auto reason = [](const std::string& s) {
    const Message m = parse(s);
    EXPECT_EQ(m.kind, MessageKind::kInvalid) << s;
    return m.reason;
  };
  for (const char* bad : {"", "1,2,3", "1,0.5,0.1,0.2,0.3,0.4,0.5", "x,0.5,0.1,0.2", "1,0.5,0.1,0.2,", "1,0.5,0x1p-3,0.2",
                          "1,0.5, 0.1,0.2", "-1,0.5,0.1,0.2", "1,0.5,0.1,0.2,0,0,0,0,0", "ENGAGE NOW", "engage",
                          "INTENSITY", "INTENSITY 0.5x", "1,0.5,1e5000x,0.2"})
    EXPECT_EQ(reason(bad), Drop::kMalformed) << bad;
  const std::string nul("1,0.5,0.1\0,0.2", 14);  // a byte that is not printable ASCII
  EXPECT_EQ(reason(nul), Drop::kMalformed);
  EXPECT_EQ(reason("1,0.5,0.1,0.2\n\n"), Drop::kMalformed);  // one newline ends a line; a second is a control byte
  EXPECT_EQ(reason("1,0.5,\t0.1,0.2"), Drop::kMalformed);
  EXPECT_EQ(reason("1,0.5,0.1,0.2\xc2\xb0"), Drop::kMalformed);  // UTF-8
  EXPECT_EQ(reason("1,0.5,nan,0.2"), Drop::kNonFinite);
  EXPECT_EQ(reason("1,0.5,inf,0.2,0,0,0,0"), Drop::kNonFinite);
  EXPECT_EQ(reason("1,0.5,11,0,0,0,0,0"), Drop::kOutOfRange);    // |ω| > 10 rad/s
  EXPECT_EQ(reason("1,0.5,0,0,0,0,0,101"), Drop::kOutOfRange);   // |f| > 100 m/s²
  EXPECT_EQ(reason("1,0.5,1.2,0"), Drop::kOutOfRange);           // a pose past 1 rad
  EXPECT_EQ(reason("1,-0.5,0,0"), Drop::kOutOfRange);            // negative time
  EXPECT_EQ(reason("INTENSITY 1.5"), Drop::kOutOfRange);
  EXPECT_EQ(reason("1,0.5,1e400,0"), Drop::kOutOfRange);  // beyond a double: a number, too large
  EXPECT_EQ(reason("INTENSITY 1e400"), Drop::kOutOfRange);
  const std::string tight = "9,1,0,0";  // one-character fields up to the buffer's end, no newline
  EXPECT_EQ(parse_message(tight.data(), tight.size(), CueLimits{}).kind, MessageKind::kPose);
  EXPECT_EQ(reason(std::string(600, '1')), Drop::kMalformed);    // longer than any valid line
}

std::string packet(std::uint32_t seq, double t, const std::array<double, 6>& v, bool pose = false) {
  std::string b(BinaryPacket::kSize, '\0');
  write_binary_packet(reinterpret_cast<unsigned char*>(b.data()), seq, t, v, pose);
  return b;
}

TEST(BinaryPacket, Crc32IsZlibs) {
  // the check value of CRC-32/ISO-HDLC (zlib.crc32(b"123456789")), and of no bytes
  const std::string nine = "123456789";
  EXPECT_EQ(crc32(reinterpret_cast<const unsigned char*>(nine.data()), nine.size()), 0xCBF43926u);
  EXPECT_EQ(crc32(nullptr, 0), 0u);
}

TEST(BinaryPacket, ReadsCuesAndPosesLittleEndian) {
  const std::string b = packet(0x01020304u, 12.5, {0.1, -0.2, 0.03, 0.5, -0.4, 9.81});
  ASSERT_EQ(b.size(), 72u);
  // the layout, byte by byte: the magic is "1MSL", the version 1, the flags 0, the seq little-endian
  EXPECT_EQ(b.substr(0, 4), "1MSL");
  EXPECT_EQ(b[4], 1);
  EXPECT_EQ(b[5], 0);
  EXPECT_EQ(b[6], 0);
  EXPECT_EQ(b[8], 4);
  EXPECT_EQ(b[11], 1);
  double t = 0;
  std::memcpy(&t, b.data() + 12, 8);  // this host is little-endian (x86-64, aarch64)
  EXPECT_EQ(t, 12.5);
  const Message c = parse(b);
  ASSERT_EQ(c.kind, MessageKind::kCue);
  EXPECT_EQ(c.seq, 0x01020304u);
  EXPECT_EQ(c.t_s, 12.5);
  EXPECT_EQ(c.value[1], -0.2);
  EXPECT_EQ(c.value[5], 9.81);
  const Message p = parse(packet(7, 1.0, {0.02, -0.01, 0, 0, 0, 0}, true));
  ASSERT_EQ(p.kind, MessageKind::kPose);
  EXPECT_EQ(p.value[0], 0.02);
  EXPECT_EQ(p.value[1], -0.01);
}

TEST(BinaryPacket, RefusesBadPacketsByReason) {
  auto reason = [](const std::string& s) {
    const Message m = parse(s);
    EXPECT_EQ(m.kind, MessageKind::kInvalid);
    return m.reason;
  };
  const std::string good = packet(5, 1.0, {0.1, 0.2, 0, 0, 0, 9.81});
  std::string magic = good;
  magic[3] = 'K';
  EXPECT_EQ(reason(magic), Drop::kBadMagic);
  std::string version = good;
  version[4] = 2;
  EXPECT_EQ(reason(version), Drop::kBadVersion);
  EXPECT_EQ(reason(good.substr(0, 71)), Drop::kBadLength);
  EXPECT_EQ(reason(good + '\0'), Drop::kBadLength);
  EXPECT_EQ(reason(good.substr(0, 5)), Drop::kBadLength);  // the magic, and too short to hold the version
  EXPECT_EQ(reason(std::string("\x01\x02", 2)), Drop::kMalformed);  // no magic, not the packet's size: not a packet
  std::string noise(72, '\x07');  // the packet's size, not text, no magic: a packet whose magic broke
  EXPECT_EQ(reason(noise), Drop::kBadMagic);
  EXPECT_EQ(reason(noise.substr(0, 40)), Drop::kMalformed);
  for (std::size_t at : {8u, 12u, 30u, 60u, 68u}) {  // one bit anywhere in the seq, time, values or CRC
    std::string flipped = good;
    flipped[at] = static_cast<char>(flipped[at] ^ 0x10);
    EXPECT_EQ(reason(flipped), Drop::kBadCrc) << at;
  }
  std::string flags(BinaryPacket::kSize, '\0');  // flags 2 with a correct CRC
  write_binary_packet(reinterpret_cast<unsigned char*>(flags.data()), 5, 1.0, {0, 0, 0, 0, 0, 9.81}, false);
  flags[6] = 2;
  const std::uint32_t c = crc32(reinterpret_cast<const unsigned char*>(flags.data()), 68);
  for (int i = 0; i < 4; ++i) flags[68 + i] = static_cast<char>(c >> (8 * i));
  EXPECT_EQ(reason(flags), Drop::kMalformed);
  EXPECT_EQ(reason(packet(5, 1.0, {std::nan(""), 0, 0, 0, 0, 9.81})), Drop::kNonFinite);
  EXPECT_EQ(reason(packet(5, 1.0, {0.1, 0.2, 0, 0, std::nan(""), 0}, true)), Drop::kNonFinite);  // unused, yet finite
  EXPECT_EQ(reason(packet(5, 1.0, {11, 0, 0, 0, 0, 9.81})), Drop::kOutOfRange);
  EXPECT_EQ(reason(packet(5, 1.0, {1.2, 0, 0, 0, 0, 0}, true)), Drop::kOutOfRange);
  EXPECT_EQ(reason(packet(5, -1.0, {0, 0, 0, 0, 0, 9.81})), Drop::kOutOfRange);
  EXPECT_EQ(reason(packet(5, 1e300, {0, 0, 0, 0, 0, 9.81})), Drop::kOutOfRange);
}

TEST(Telemetry, FormatsEveryKeyWithNullForNonFiniteAndFitsOneDatagram) {
  TelemetrySample t;
  t.t_s = 12.5;
  t.state = static_cast<std::uint8_t>(MotionState::kEngaged);
  t.faults = kFaultCueLost | kFaultEstop;
  t.s = Vector2(0.61, 0.62);
  t.roll_rad = std::nan("");
  t.pitch_rad = std::numeric_limits<double>::infinity();
  t.totals.dropped[static_cast<std::size_t>(Drop::kBadCrc)] = 3;
  std::array<char, kTelemetryMaxBytes> buf{};
  std::size_t n = 0;
  {
    test::AllocationCounter guard;
    n = format_telemetry(t, buf.data(), buf.size());
    EXPECT_EQ(guard.count(), 0u);
  }
  ASSERT_GT(n, 0u);
  const std::string j(buf.data(), n);
  EXPECT_EQ(j.front(), '{');
  EXPECT_EQ(j.back(), '}');
  EXPECT_NE(j.find("\"t_s\":12.5"), std::string::npos) << j;
  EXPECT_NE(j.find("\"state\":\"ENGAGED\""), std::string::npos) << j;
  EXPECT_NE(j.find("\"faults\":[\"cue_lost\",\"estop\"]"), std::string::npos) << j;
  EXPECT_NE(j.find("\"dropped_bad_crc\":3"), std::string::npos) << j;
  EXPECT_NE(j.find("\"s\":[0.61,0.62]"), std::string::npos) << j;
  EXPECT_NE(j.find("\"roll_rad\":null"), std::string::npos) << j;
  EXPECT_NE(j.find("\"pitch_rad\":null"), std::string::npos) << j;
  EXPECT_EQ(j.find("nan"), std::string::npos) << j;
  EXPECT_EQ(j.find("inf"), std::string::npos) << j;
  // the largest it can get: every fault, every counter at its maximum, every number at 9 digits
  TelemetrySample big;
  big.faults = (1u << kFaultBits) - 1;
  big.t_s = -1.23456789e-300;
  auto max = std::numeric_limits<std::uint64_t>::max();
  big.totals.datagrams = big.totals.valid = big.totals.sequence_resets = big.totals.commands = max;
  big.totals.kernel_drops = big.totals.ring_drops = big.totals.late_steps = big.totals.missed_periods = max;
  big.totals.log_drops = big.totals.telemetry_drops = big.totals.extrapolated = big.totals.held = max;
  big.totals.engage_refused = max;
  big.totals.dropped.fill(max);
  big.totals.governed_samples = {std::numeric_limits<std::int64_t>::min(), std::numeric_limits<std::int64_t>::min()};
  big.s = big.s_ref = big.valve = Vector2::Constant(-1.23456789e-300);
  big.pressure_pa.fill(-1.23456789e-300);
  big.jitter_us.fill(-1.23456789e-300);
  big.latency_us.fill(-1.23456789e-300);
  big.supply_pa = big.roll_rad = big.pitch_rad = big.intensity = big.cue_gain = big.cue_age_s = -1.23456789e-300;
  const std::size_t most = format_telemetry(big, buf.data(), buf.size());
  EXPECT_GT(most, 0u);  // it fits in kTelemetryMaxBytes: the formatter refuses more whatever the buffer
  EXPECT_EQ(format_telemetry(big, buf.data(), most), 0u);  // one byte short: refused, not cut
  // a long run's (counters below 10^10, 58 days at 2 kHz; every fault latched; numbers of physical size to 7 digits)
  // stays inside
  // one Ethernet frame: 1500 bytes less the IP and UDP headers
  big.t_s = 123456.789;
  big.s = big.s_ref = big.valve = Vector2::Constant(-0.123456789);
  big.pressure_pa.fill(-12345678.9);
  big.jitter_us.fill(12345678.9);
  big.latency_us.fill(12345678.9);
  big.supply_pa = -12345678.9;
  big.roll_rad = big.pitch_rad = big.intensity = big.cue_gain = big.cue_age_s = -0.123456789;
  auto& c = big.totals;
  const std::uint64_t long_run = 9'999'999'999ull;
  c.datagrams = c.valid = c.sequence_resets = c.commands = c.kernel_drops = c.ring_drops = long_run;
  c.late_steps = c.missed_periods = c.log_drops = c.telemetry_drops = c.extrapolated = c.held = long_run;
  c.engage_refused = long_run;
  c.dropped.fill(long_run);
  c.governed_samples = {9'999'999'999ll, 9'999'999'999ll};
  const std::size_t long_run_bytes = format_telemetry(big, buf.data(), buf.size());
  EXPECT_GT(long_run_bytes, 0u);
  EXPECT_LE(long_run_bytes, 1472u);
}

Message cue(std::uint32_t seq, double t, double wx, double wy) {
  Message m;
  m.kind = MessageKind::kCue;
  m.seq = seq;
  m.t_s = t;
  m.value = {wx, wy, 0, 0, 0, 9.81};
  return m;
}

TEST(CueStream, OrdersInterpolatesAndCountsEveryDrop) {
  CueStream s(CueStreamParams{0.02, 0.05, CueLimits{}});
  Vector2 v;
  bool pose = true;
  EXPECT_FALSE(s.sample(0.0, v, pose));
  EXPECT_TRUE(s.offer(cue(1, 10.00, 0.0, 1.0), 0.100));  // arrival 0.100: loop = sender − 9.9
  EXPECT_TRUE(s.offer(cue(2, 10.01, 0.1, 2.0), 0.110));
  EXPECT_FALSE(s.offer(cue(2, 10.01, 0.1, 2.0), 0.111));  // duplicate
  EXPECT_FALSE(s.offer(cue(1, 10.00, 0.0, 1.0), 0.112));  // out of order
  EXPECT_FALSE(s.offer(parse("1,0.5,nan,0.2"), 0.113));
  EXPECT_EQ(s.dropped[static_cast<int>(Drop::kDuplicate)], 1u);
  EXPECT_EQ(s.dropped[static_cast<int>(Drop::kOutOfOrder)], 1u);
  EXPECT_EQ(s.dropped[static_cast<int>(Drop::kNonFinite)], 1u);
  EXPECT_EQ(s.offered, 5u);
  EXPECT_EQ(s.valid, 2u);
  // loop 0.125 plays sender 10.005 (0.02 behind): halfway
  ASSERT_TRUE(s.sample(0.125, v, pose));
  EXPECT_FALSE(pose);
  EXPECT_NEAR(v(0), 0.05, 1e-12);
  EXPECT_NEAR(v(1), 1.5, 1e-12);
  // past the newest: extrapolated up to the horizon, then held
  ASSERT_TRUE(s.sample(0.150, v, pose));  // sender 10.03: 0.02 past
  EXPECT_NEAR(v(1), 4.0, 1e-9);
  ASSERT_TRUE(s.sample(1.000, v, pose));
  EXPECT_NEAR(v(1), 2.0 + 5.0, 1e-9);    // held at the horizon, 0.05 s past
  EXPECT_EQ(s.extrapolated, 1u);
  EXPECT_EQ(s.held, 1u);
  EXPECT_NEAR(s.age_s(0.2), 0.09, 1e-12);
  // a sender that restarts at seq 0 is recognised, not dropped
  EXPECT_TRUE(s.offer(cue(0, 0.0, 0.3, 0.0), 0.300));
  EXPECT_EQ(s.sequence_resets, 1u);
  ASSERT_TRUE(s.sample(0.320, v, pose));
  EXPECT_NEAR(v(0), 0.3, 1e-12);
}

TEST(CueStream, InterpolatesA100HzStreamAtEveryLoopSample) {
  // a ramp sent at 100 Hz and played 20 ms late (two intervals): linear interpolation reproduces it exactly at
  // every 2 kHz sample, with the bracketing pair found in the history, not the newest two
  CueStream s(CueStreamParams{0.02, 0.05, CueLimits{}});
  Vector2 v;
  bool pose = false;
  int checked = 0;
  for (int k = 0; k < 4000; ++k) {
    const double t = k * 5e-4;
    if (k % 20 == 0) {
      ASSERT_TRUE(s.offer(cue(static_cast<std::uint32_t>(k / 20), t, 0.5 * t, -0.25 * t), t));
    }
    if (t < 0.03) continue;
    ASSERT_TRUE(s.sample(t, v, pose));
    ASSERT_NEAR(v(0), 0.5 * (t - 0.02), 1e-12) << t;
    ASSERT_NEAR(v(1), -0.25 * (t - 0.02), 1e-12) << t;
    ++checked;
  }
  EXPECT_GT(checked, 3900);
  EXPECT_EQ(s.extrapolated + s.held, 0u);
}

TEST(CueStream, SaysWhichArrivalEachSampleReached) {
  // cues at 100 Hz arriving 3 ms after their stamp, played 20 ms after arrival: a cue first enters a sample (as the
  // upper point of the pair) once the play time reaches the cue before it, 20 − 10 ms after its arrival: at that
  // 2 kHz sample, or (the tie rounded the other way) the next
  CueStream s(CueStreamParams{0.02, 0.05, CueLimits{}});
  Vector2 v;
  bool pose = false;
  EXPECT_EQ(s.used_arrival_s(), -1.0);
  double last = -1.0;
  int entered = 0;
  for (int k = 0; k < 2000; ++k) {
    const double t = k * 5e-4;
    if (k % 20 == 6) {
      ASSERT_TRUE(s.offer(cue(static_cast<std::uint32_t>(k / 20), (k - 6) * 5e-4, 0, 0), t));
    }
    if (!s.sample(t, v, pose)) continue;
    if (s.used_arrival_s() > last) {
      last = s.used_arrival_s();
      if (last > 0.05) {  // past the start: the stream's steady state
        EXPECT_GE(t - last, 0.02 - 0.01 - 1e-9) << t;
        EXPECT_LE(t - last, 0.02 - 0.01 + 5e-4 + 1e-9) << t;
        ++entered;
      }
    }
  }
  EXPECT_GT(entered, 90);
  // past the newest cue (extrapolated, then held) the newest is the one used: the last offered, at k = 1986
  for (int k = 0; k < 400; ++k) s.sample(1.0 + k * 5e-4, v, pose);
  EXPECT_NEAR(s.used_arrival_s(), 1986 * 5e-4, 1e-12);
  EXPECT_GT(s.held, 0u);
}

TEST(Histogram, PercentilesAreUpperBinEdgesBoundedByTheMaximum) {
  Histogram h(101, 10.0);  // 10 µs bins to 1 ms
  EXPECT_EQ(h.percentile_us(0.5), 0.0);
  for (int i = 1; i <= 1000; ++i) h.add(i * 1e-6);  // 1 … 1000 µs, uniform
  EXPECT_EQ(h.count(), 1000u);
  EXPECT_NEAR(h.percentile_us(0.5), 510.0, 1e-9);   // 500 µs is in [500, 510): the upper edge, ≥ the true value
  EXPECT_NEAR(h.percentile_us(0.99), 1000.0, 1e-9);  // 990 µs in the last bin: the maximum, 1000 µs
  EXPECT_NEAR(h.max_us(), 1000.0, 1e-9);
  h.add(0.25);  // 250 ms, past the bins: kept exactly as the maximum, which the last bin then reports
  EXPECT_NEAR(h.percentile_us(1.0), 250000.0, 1e-6);
  h.add(-1.0);  // negative: counted as 0
  h.add(std::nan(""));
  EXPECT_EQ(h.count(), 1003u);
  EXPECT_NEAR(h.max_us(), 250000.0, 1e-6);
  Histogram one(11, 1.0);
  one.add(3.2e-6);
  EXPECT_NEAR(one.percentile_us(0.5), 3.2, 1e-9);  // the bin's edge (4 µs) is above the only value: its maximum
}

TEST(CueParser, ParsesWithoutAllocating) {
  const std::string text = "17,1.25,0.1,-0.2,0.01,0.5,-0.3,9.81\n";
  const std::string binary = packet(18, 1.26, {0.1, -0.2, 0.01, 0.5, -0.3, 9.81});
  const std::string garbage(72, '\x07');
  test::AllocationCounter guard;
  int kinds = 0;
  for (const std::string* d : {&text, &binary, &garbage})
    kinds += static_cast<int>(parse_message(d->data(), d->size(), CueLimits{}).kind);
  EXPECT_EQ(guard.count(), 0u);
  EXPECT_EQ(kinds, 2 * static_cast<int>(MessageKind::kCue));
}

TEST(CueStream, TwoCuesANanosecondApartOrLessAreHeldNotExtrapolated) {
  // found by fuzz_cue: cues 1e-320 s apart gave an infinite slope, and the extrapolated value was NaN
  CueStream s(CueStreamParams{0.0, 0.05, CueLimits{}});
  ASSERT_TRUE(s.offer(cue(0, 0.0, 0.0, -0.02), 0.0));
  ASSERT_TRUE(s.offer(cue(1, 2.5904e-320, 0.0, 0.0), 0.0));
  Vector2 v;
  bool pose = false;
  ASSERT_TRUE(s.sample(0.01, v, pose));
  EXPECT_EQ(v, Vector2(0.0, 0.0));  // the newest, held
}

TEST(CueStream, ExtrapolationStaysInsideTheCueLimits) {
  CueStream s(CueStreamParams{0.0, 0.05, CueLimits{}});
  ASSERT_TRUE(s.offer(cue(1, 1.000000, 0.0, 0.0), 0.0));
  ASSERT_TRUE(s.offer(cue(2, 1.000001, 9.9, 0.0), 1e-6));  // 1 µs apart: a slope of 1e7 rad/s²
  Vector2 v;
  bool pose = false;
  ASSERT_TRUE(s.sample(0.04, v, pose));
  EXPECT_EQ(v(0), 10.0);  // clamped to omega_max_radps
  EXPECT_EQ(s.extrapolated, 1u);
}

TEST(SpscRing, CountsWhatItCannotHold) {
  SpscRing<int> r(3);  // rounds up to 4
  EXPECT_EQ(r.capacity(), 4u);
  for (int i = 0; i < 6; ++i) r.push(i);
  EXPECT_EQ(r.dropped(), 2u);
  int x = -1, sum = 0;
  while (r.pop(x)) sum += x;
  EXPECT_EQ(sum, 0 + 1 + 2 + 3);
}

struct LiveFixture : ::testing::Test {
  Simulator sim;
  LiveController live;
  SimulatedIo io;
  std::unique_ptr<LiveData> data = std::make_unique<LiveData>();
  double t = 0;
  std::uint32_t seq = 0;

  void SetUp() override {
    std::array<GovernorLimits, 2> lim{};
    ASSERT_TRUE(planner_limits(sim.controller().model(), sim.supervisor().params(), PlanParams{}, lim).ok());
    Planner planner;
    ASSERT_TRUE(planner.configure(sim.controller().model().mechanism(), PlanParams{}, 2000.0, lim).ok());
    ASSERT_TRUE(live.configure(sim.supervisor(), planner, LiveParams{}).ok());
    ASSERT_EQ(io.start(sim, sim.supervisor().park_lengths()), Status::kOk);
    live_reset(live, *data, sim.supervisor().park_lengths());
  }
  MotionState state() const { return data->servo.report.state; }
  // Runs for `seconds`, sending a 100 Hz cue while `cues`; returns the largest |valve| while the enable was off.
  double run(double seconds, bool cues, LiveCommands first = {}) {
    double valve_when_disabled = 0;
    const int n = static_cast<int>(std::lround(seconds * 2000));
    for (int k = 0; k < n; ++k, t += 5e-4) {
      if (cues && k % 20 == 0) data->stream.offer(cue(++seq, t, 0.02 * std::sin(3 * t), 0.01), t);
      IoInputs in;
      io.read(in);
      IoOutputs out;
      live_step(live, *data, t, in, k == 0 ? first : LiveCommands{}, 0.0, 0.0, out);
      io.write(out);
      if (!out.enable) valve_when_disabled = std::max(valve_when_disabled, out.valve.cwiseAbs().maxCoeff());
    }
    return valve_when_disabled;
  }
};

TEST_F(LiveFixture, StartsParkedEngagesOnRequestAndParksWhenTheCuesStop) {
  run(0.5, true);
  EXPECT_EQ(state(), MotionState::kParked);  // cues alone do not engage
  LiveCommands engage;
  engage.engage = true;
  run(3.0, true, engage);
  EXPECT_EQ(state(), MotionState::kEngaged);
  EXPECT_TRUE(data->armed);
  EXPECT_GT(data->gain, 0.9);
  run(0.1 + 0.0015, false);  // the timeout and a few samples
  EXPECT_TRUE(data->servo.report.faults & kFaultCueLost);
  EXPECT_EQ(state(), MotionState::kParking);
  run(5.0, true);  // later cues do not re-engage it
  EXPECT_EQ(state(), MotionState::kParked);
  LiveCommands again;
  again.engage = true;
  run(0.5, true, again);
  EXPECT_EQ(state(), MotionState::kParked);  // a latched fault: no engage
  EXPECT_EQ(data->counters.engage_refused, 1u);
  LiveCommands reset;
  reset.reset = true;
  run(0.01, true, reset);
  EXPECT_EQ(data->servo.report.faults, 0u);
  run(3.0, true, engage);
  EXPECT_EQ(state(), MotionState::kEngaged);
}

TEST_F(LiveFixture, AnEstopParksAndDropsTheEnableWithinASecond) {
  LiveCommands engage;
  engage.engage = true;
  run(3.0, true, engage);
  ASSERT_EQ(state(), MotionState::kEngaged);
  io.estop = true;
  const double at = t;
  run(0.002, true);
  EXPECT_TRUE(data->servo.report.faults & kFaultEstop);
  EXPECT_EQ(state(), MotionState::kParking);
  const double valve_off = run(1.0, true);
  EXPECT_EQ(valve_off, 0.0);  // with the enable dropped, every valve command is null
  EXPECT_GE(data->estop_at_s, at);
  EXPECT_LE(data->estop_at_s - at, 0.001);
}

TEST_F(LiveFixture, AReleasedEstopIsResetAndTheRigEngagesAgain) {
  LiveCommands engage;
  engage.engage = true;
  run(3.0, true, engage);
  ASSERT_EQ(state(), MotionState::kEngaged);
  io.estop = true;
  run(1.5, true);
  EXPECT_EQ(state(), MotionState::kOff);  // the enable dropped: valves null, HOLD then OFF, not a park left running
  LiveCommands reset;
  reset.reset = true;
  run(0.01, true, reset);
  EXPECT_TRUE(data->servo.report.faults & kFaultEstop);  // still pressed: the reset does not take
  io.estop = false;
  run(0.01, true, reset);
  EXPECT_EQ(data->servo.report.faults, 0u);
  EXPECT_LT(data->estop_at_s, 0.0);
  run(4.0, true, engage);
  EXPECT_EQ(state(), MotionState::kEngaged);
  IoInputs in;
  io.read(in);
  IoOutputs out;
  live_step(live, *data, t, in, {}, 0.0, 0.0, out);
  EXPECT_TRUE(out.enable);
}

TEST_F(LiveFixture, AParkAndAQuietStreamDoNotLatchCueLostOnTheNextEngage) {
  LiveCommands engage;
  engage.engage = true;
  run(3.0, true, engage);
  LiveCommands park;
  park.park = true;
  run(3.0, false, park);  // parked, then nothing sent for a while
  ASSERT_EQ(state(), MotionState::kParked);
  run(3.0, false, engage);
  EXPECT_EQ(state(), MotionState::kEngaged);  // holds the middle, waiting for the first cue
  EXPECT_EQ(data->servo.report.faults, 0u);
}

TEST_F(LiveFixture, AnOpenDoorRefusesTheEngageAndParksAMovingPlatform) {
  io.door_closed = false;
  LiveCommands engage;
  engage.engage = true;
  run(1.0, true, engage);
  EXPECT_EQ(state(), MotionState::kParked);
  EXPECT_EQ(data->counters.engage_refused, 1u);
  io.door_closed = true;
  run(3.0, true, engage);
  ASSERT_EQ(state(), MotionState::kEngaged);
  io.door_closed = false;
  run(0.01, true);
  EXPECT_TRUE(data->servo.report.faults & kFaultInterlock);
  EXPECT_EQ(state(), MotionState::kParking);
}

TEST_F(LiveFixture, LateStepsAreCountedAndOnlyARunOfThemLatchesOverrun) {
  LiveCommands engage;
  engage.engage = true;
  run(3.0, true, engage);
  IoInputs in;
  IoOutputs out;
  const double late = 2.0 * sim.controller().dt_s();
  for (int i = 0; i < 4; ++i, t += 5e-4) {  // four late steps, then one on time: counted, not latched
    io.read(in);
    live_step(live, *data, t, in, {}, i < 3 ? late : std::nan(""), 0.0, out);
    io.write(out);
  }
  io.read(in);
  live_step(live, *data, t, in, {}, 0.0, 0.0, out);
  EXPECT_EQ(data->counters.late_steps, 4u);  // NaN is late too
  EXPECT_EQ(data->servo.report.faults & kFaultOverrun, 0u);
  for (int i = 0; i < 5; ++i, t += 5e-4) {
    io.read(in);
    live_step(live, *data, t, in, {}, late, 0.0, out);
    io.write(out);
  }
  EXPECT_TRUE(data->servo.report.faults & kFaultOverrun);
}

TEST_F(LiveFixture, AStalledLoopLatchesOverrunAtOnceAndJitterIsOnlyCounted) {
  LiveCommands engage;
  engage.engage = true;
  run(3.0, true, engage);
  IoInputs in;
  IoOutputs out;
  for (int i = 0; i < 50; ++i, t += 5e-4) {  // woken 1.5 ms late, again and again: counted, not a fault
    io.read(in);
    live_step(live, *data, t, in, {}, 0.0, 1.5e-3, out);
    io.write(out);
  }
  EXPECT_EQ(data->counters.missed_periods, 150u);
  EXPECT_EQ(data->servo.report.faults, 0u);
  io.read(in);
  live_step(live, *data, t, in, {}, 0.0, 0.3, out);  // a 300 ms stall
  EXPECT_TRUE(data->servo.report.faults & kFaultOverrun);
}

TEST_F(LiveFixture, PauseResumeAndIntensityFadeAtTheConfiguredRate) {
  LiveCommands engage;
  engage.engage = true;
  run(3.0, true, engage);
  ASSERT_EQ(data->gain, 1.0);
  LiveCommands pause;
  pause.pause = true;
  run(0.5, true, pause);  // half the fade time: half way down
  EXPECT_NEAR(data->gain, 0.5, 1e-9);
  run(0.6, true);
  EXPECT_EQ(data->gain, 0.0);
  EXPECT_EQ(state(), MotionState::kEngaged);  // a pause is not a stop
  LiveCommands resume;
  resume.resume = true;
  resume.intensity = 0.4;
  run(2.0, true, resume);
  EXPECT_NEAR(data->gain, 0.4, 1e-12);
}

TEST_F(LiveFixture, TheStepDoesNotAllocate) {
  LiveCommands engage;
  engage.engage = true;
  run(3.0, true, engage);
  std::size_t allocations = 0;
  {
    test::AllocationCounter counter;
    run(1.0, true);
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0u);
}

TEST(SkeletonDriver, ReadsNanWhenTheBusIsSilentAndNullsTheValvesWithoutEnable) {
  examples::SkeletonDriver drv;
  IoInputs in;
  EXPECT_EQ(drv.read(in), Status::kNonFiniteInput);
  EXPECT_TRUE(std::isnan(in.s_m(0)) && std::isnan(in.pressure_pa(3)));
  EXPECT_TRUE(in.estop);  // an open chain
  drv.image.fresh = true;
  drv.image.length_counts = {500000, 510000};
  drv.image.digital_in = 0xF;
  drv.zero_m = Vector2(0.001, 0.0);
  ASSERT_EQ(drv.read(in), Status::kOk);
  EXPECT_NEAR(in.s_m(0), 0.499, 1e-12);
  EXPECT_TRUE(!in.estop && in.interlocks_ok());
  IoOutputs out;
  out.valve = Vector2(0.5, -2.0);
  out.enable = true;
  drv.write(out);
  EXPECT_EQ(drv.image.valve_counts[1], -32767);
  out.enable = false;
  drv.write(out);
  EXPECT_EQ(drv.image.valve_counts[0], 0);
  EXPECT_EQ(drv.image.digital_out, 0u);
}

}  // namespace
}  // namespace loadersim
