// The live controller's I/O interface: what it reads from the rig and writes to it, once per loop sample. The
// plant model implements it for software in the loop (SimulatedIo); a hardware driver implements the same
// interface over its fieldbus (docs/live.md has a skeleton). Every call is real-time: noexcept, no allocation,
// no blocking I/O (a driver exchanges its process image with the bus elsewhere, or in a bounded call here).
#pragma once

#include <Eigen/Core>

#include "loadersim/kinematics/mechanism.hpp"
#include "loadersim/plant/plant.hpp"
#include "loadersim/sim/random.hpp"
#include "loadersim/sim/simulator.hpp"

namespace loadersim {

/// What the rig reports, each sample.
struct IoInputs {
  Vector2 s_m = Vector2::Zero();                           // length readings (2), calibrated, m
  Eigen::Vector4d pressure_pa = Eigen::Vector4d::Zero();   // chamber pressures (cap, rod of 1, then of 4), Pa
  double supply_pressure_pa = 0.0;                         // Pa
  Vector2 spool = Vector2::Zero();                         // spool positions (2), −1..1
  bool estop = false;                                      // the e-stop chain is open
  bool door_closed = true, seat_belt = true, operator_present = true;  // operator interlocks
  bool interlocks_ok() const noexcept { return door_closed && seat_belt && operator_present; }
};

/// What the controller commands, each sample.
struct IoOutputs {
  Vector2 valve = Vector2::Zero();  // valve commands (2), −1..1
  bool enable = false;              // the valves' enable (and the pump's run) output: false drops them
};

class IoDriver {
 public:
  virtual ~IoDriver() = default;
  /// The inputs of this sample.
  virtual Status read(IoInputs& in) noexcept = 0;
  /// The outputs computed this sample; they act from the next sample on (the computation delay).
  virtual Status write(const IoOutputs& out) noexcept = 0;
};

/// Software in the loop: the plant model behind the I/O interface, read through the same transducer model as
/// simulate() (measure()), stepped one sample per write with the command of the previous sample. The e-stop and
/// the interlocks are inputs a test sets. Not copyable (it owns the plant state).
class SimulatedIo final : public IoDriver {
 public:
  /// At rest at lengths s0 (consistent pressures), sensor noise seeded from the simulator's seed. Not real-time.
  Status start(const Simulator& sim, const Vector2& s0);
  Status read(IoInputs& in) noexcept override;
  Status write(const IoOutputs& out) noexcept override;

  bool estop = false;
  bool door_closed = true, seat_belt = true, operator_present = true;
  const PlantState& state() const noexcept { return x_; }
  const PlantData& data() const noexcept { return data_; }
  const PlantInputs& applied() const noexcept { return pin_; }  // the command acting during the last sample

 private:
  const Simulator* sim_ = nullptr;
  PlantState x_;
  PlantData data_;
  PlantInputs pin_;
  Rng rng_;
};

}  // namespace loadersim
