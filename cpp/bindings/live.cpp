// Bindings of cpp/live's wire formats: the binary cue packet (the sender in Python writes it with the C++ code),
// the datagram parser and its drop reasons, and the CRC-32. Named as in C++.
#include "common.hpp"

#include "loadersim/live/live.hpp"

namespace loadersim::bindings {
namespace {

const char* kind_name(MessageKind k) {
  switch (k) {
    case MessageKind::kCue: return "cue";
    case MessageKind::kPose: return "pose";
    case MessageKind::kCommand: return "command";
    case MessageKind::kInvalid: break;
  }
  return "invalid";
}

const char* command_name(CommandKind c) {
  switch (c) {
    case CommandKind::kEngage: return "ENGAGE";
    case CommandKind::kPark: return "PARK";
    case CommandKind::kReset: return "RESET";
    case CommandKind::kPause: return "PAUSE";
    case CommandKind::kResume: return "RESUME";
    case CommandKind::kIntensity: return "INTENSITY";
  }
  return "?";
}

}  // namespace

void bind_live(py::module_& mod) {
  mod.attr("BINARY_PACKET_MAGIC") = BinaryPacket::kMagic;
  mod.attr("BINARY_PACKET_VERSION") = BinaryPacket::kVersion;
  mod.attr("BINARY_PACKET_SIZE") = BinaryPacket::kSize;
  mod.def(
      "binary_packet",
      [](std::uint32_t seq, double t_s, const std::array<double, 6>& value, bool pose) {
        std::array<unsigned char, BinaryPacket::kSize> b{};
        write_binary_packet(b.data(), seq, t_s, value, pose);
        return py::bytes(reinterpret_cast<const char*>(b.data()), b.size());
      },
      py::arg("seq"), py::arg("t_s"), py::arg("value"), py::arg("pose") = false,
      "C++ write_binary_packet: the 72-byte binary cue packet (cpp/live/cue.hpp), value = ω x, y, z, f x, y, z "
      "(a pose: roll, pitch, then four zeros)");
  mod.def(
      "crc32", [](const py::bytes& data) {
        const std::string s = data;
        return crc32(reinterpret_cast<const unsigned char*>(s.data()), s.size());
      },
      py::arg("data"), "C++ crc32: CRC-32 as zlib.crc32");
  mod.def(
      "parse_message",
      [](const py::bytes& data) {
        const std::string s = data;
        const LiveParams defaults;
        const Message m = parse_message(s.data(), s.size(), defaults.limits);
        py::dict d;
        d["kind"] = kind_name(m.kind);
        if (m.kind == MessageKind::kInvalid) d["reason"] = to_string(m.reason);
        if (m.kind == MessageKind::kCue || m.kind == MessageKind::kPose) {
          d["seq"] = m.seq;
          d["t_s"] = m.t_s;
          d["value"] = m.kind == MessageKind::kCue ? py::list(py::cast(m.value)) : py::list(py::cast(std::array<double, 2>{m.value[0], m.value[1]}));
        }
        if (m.kind == MessageKind::kCommand) {
          d["command"] = command_name(m.command);
          if (m.command == CommandKind::kIntensity) d["intensity"] = m.intensity;
        }
        return d;
      },
      py::arg("data"),
      "C++ parse_message with the default [live] cue limits: {kind, reason | seq, t_s, value | command, intensity}");
  mod.def(
      "drop_reasons",
      [] {
        py::list names;
        for (int i = 0; i < static_cast<int>(Drop::kCount); ++i) names.append(to_string(static_cast<Drop>(i)));
        return names;
      },
      "the cue parser's and stream's drop reasons, as the exit summary and the telemetry spell them");
}

}  // namespace loadersim::bindings
