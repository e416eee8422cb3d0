// A skeleton hardware driver for the live controller: how a rig's I/O implements IoDriver. It compiles (a gtest
// instantiates it) and does nothing a rig needs until its process image is filled in by a real fieldbus. Copy it,
// and replace the ProcessImage exchange with your bus (EtherCAT, CANopen, an analogue I/O card).
//
// The rules every driver keeps (docs/live.md, "The I/O interface"):
//   - read() and write() run on the real-time thread, once per sample: noexcept, no allocation, no blocking call,
//     no printing. A bus that needs a blocking exchange does it on its own thread and swaps a process image here.
//   - read() returns the lengths already calibrated (the commissioned zero subtracted, as [sensors]
//     displacement_offset_m does for the simulated rig), pressures in Pa, the spools as −1..1.
//   - a reading that cannot be had (a bus timeout, a wire break) is written as NaN: the supervisor then latches
//     input_non_finite and holds. Never repeat an old value silently.
//   - write() sets the enable output as given. Dropping it must null the valves in hardware too; the category 0
//     stop (power off) is wired outside this software.
#pragma once

#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>

#include "loadersim/live/io.hpp"

namespace loadersim::examples {

/// What a bus cycle exchanges: raw counts in, raw outputs out (an example layout).
struct ProcessImage {
  std::array<std::int32_t, 2> length_counts{};    // linear transducers, counts
  std::array<std::int32_t, 5> pressure_counts{};  // four chambers and the supply, counts
  std::array<std::int16_t, 2> spool_counts{};     // spool feedback, counts
  std::uint16_t digital_in = 0;                   // bit 0 e-stop chain closed, 1 door, 2 seat belt, 3 seat switch
  std::array<std::int16_t, 2> valve_counts{};     // valve commands, counts
  std::uint16_t digital_out = 0;                  // bit 0 enable
  bool fresh = false;                             // the bus delivered this cycle
};

class SkeletonDriver final : public IoDriver {
 public:
  double m_per_count = 1e-6;       // transducer scale, m
  Vector2 zero_m = Vector2::Zero();  // the commissioned zero (loadersim zero)
  double pa_per_count = 10.0;
  double spool_per_count = 1.0 / 32767.0;
  double valve_counts_per_unit = 32767.0;

  /// The bus thread hands over the image it last exchanged (lock-free in a real driver: a double buffer).
  ProcessImage image;

  Status read(IoInputs& in) noexcept override {
    const double nan = std::nan("");
    for (int i = 0; i < 2; ++i) {
      const std::size_t k = static_cast<std::size_t>(i);
      in.s_m(i) = image.fresh ? image.length_counts[k] * m_per_count - zero_m(i) : nan;
      in.spool(i) = image.fresh ? image.spool_counts[k] * spool_per_count : nan;
    }
    for (int j = 0; j < 4; ++j) in.pressure_pa(j) = image.fresh ? image.pressure_counts[static_cast<std::size_t>(j)] * pa_per_count : nan;
    in.supply_pressure_pa = image.fresh ? image.pressure_counts[4] * pa_per_count : nan;
    in.estop = !(image.digital_in & 1u);  // a broken chain reads as open
    in.door_closed = image.digital_in & 2u;
    in.seat_belt = image.digital_in & 4u;
    in.operator_present = image.digital_in & 8u;
    return image.fresh ? Status::kOk : Status::kNonFiniteInput;
  }

  Status write(const IoOutputs& out) noexcept override {
    for (int i = 0; i < 2; ++i) {
      const double u = out.enable ? std::fmax(-1.0, std::fmin(1.0, out.valve(i))) : 0.0;
      image.valve_counts[static_cast<std::size_t>(i)] = static_cast<std::int16_t>(std::lround(u * valve_counts_per_unit));
    }
    image.digital_out = out.enable ? 1u : 0u;
    return Status::kOk;
  }
};

}  // namespace loadersim::examples
