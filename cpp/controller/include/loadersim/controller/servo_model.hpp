// ServoModel: what the controller knows of the rig. A constant model built by a non-real-time configure() from
// the rig as described (the nominal mechanism and hydraulic parameters); the controller's feed-forwards and the
// supervisor read it, and nothing else of the machine. The true plant (cpp/plant) is a separate object the
// controller never sees: in simulation the Simulator owns both, side by side, and the plant may differ from
// this model by the [truth] factors (plant/truth.hpp), so that every robustness figure is earned against a
// plant the controller does not know exactly.
//
// Per actuator it holds the cylinder's areas, dead volumes and stroke, the valve's gain, lap, bandwidth and
// damping, a friction estimate, the cushion length and the stall forces; for the supply, its pressures and the
// nominal bulk modulus; and the mechanism with the nominal payload, for the inverse-dynamics feed-forward.
// The formulas (areas, valve gain, volumes, capability) are those of cpp/hydraulics, shared with the plant.
#pragma once

#include <array>

#include "loadersim/hydraulics/params.hpp"
#include "loadersim/kinematics/dynamics_map.hpp"
#include "loadersim/kinematics/mechanism.hpp"

namespace loadersim {

/// The model of one actuator (0 = actuator 1, 1 = actuator 4).
struct ServoAxisModel {
  double area_cap_m2 = 0;          // A1
  double area_rod_m2 = 0;          // A2
  double dead_volume_cap_m3 = 0;   // V01, with the line
  double dead_volume_rod_m3 = 0;   // V02
  double retracted_length_m = 0;   // s at full retraction (the end stop), m
  double stroke_m = 0;             // L
  double valve_gain = 0;           // Kv per metering land, m³/(s·√Pa)
  double valve_lap = 0;            // fraction of full opening
  double valve_bandwidth_hz = 0;   // −90° frequency of the spool
  double valve_damping = 0;        // ζv
  double coulomb_n = 0;            // friction estimate: F_C, F_S, b
  double static_n = 0;
  double viscous_nspm = 0;
  double cushion_length_m = 0;     // cushioning zone inside each stroke end
  double stall_push_n = 0;         // A1·PS − A2·PT
  double stall_pull_n = 0;         // A2·PS − A1·PT (a magnitude)
};

class ServoModel {
 public:
  ServoModel();  // the default rig, nominal
  /// Validates the description (the same checks as the plant's: hydraulics/params.hpp) and adopts it. Not
  /// real-time. On error the model is unchanged and the error names the TOML field.
  ConfigError configure(const Mechanism& mechanism, const HydraulicParams& nominal);

  const Mechanism& mechanism() const noexcept { return mechanism_; }
  /// The model mechanism's dynamics tabulated: what the inverse-dynamics feed-forward reads every sample.
  const DynamicsMap& dynamics_map() const noexcept { return map_; }
  const ServoAxisModel& axis(int i) const noexcept { return axis_[static_cast<std::size_t>(i)]; }
  double supply_pressure_pa() const noexcept { return supply_pressure_pa_; }
  double tank_pressure_pa() const noexcept { return tank_pressure_pa_; }
  double bulk_modulus_pa() const noexcept { return bulk_modulus_pa_; }

  /// Chamber volumes (cap, rod) of actuator i at length s, m³. Real-time safe.
  Eigen::Vector2d volumes(int i, double s) const noexcept;
  /// Force actuator i can give in the direction `force_sign` at velocity v, valve fully open, N (magnitude;
  /// hydraulics::force_capability_n). Real-time safe.
  double force_capability_n(int i, double force_sign, double v) const noexcept;
  /// Hydraulic natural frequency of actuator i at length s on mass m, rad/s. Real-time safe.
  double natural_frequency_rad(int i, double s, double mass_kg) const noexcept;

 private:
  Mechanism mechanism_;
  DynamicsMap map_;
  std::array<ServoAxisModel, 2> axis_{};
  double supply_pressure_pa_ = 0, tank_pressure_pa_ = 0, bulk_modulus_pa_ = 0;
};

}  // namespace loadersim
