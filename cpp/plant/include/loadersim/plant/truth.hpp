// How the true plant differs from the rig as described. A configuration describes the rig once, by its nominal
// parameters ([mechanism], [hydraulics]); the controller's model (cpp/controller/servo_model.hpp) is built from
// those, and the plant from those scaled by the factors below (the TOML [truth] section). Every factor is 1 by
// default: the plant is then exactly the machine described. The factors stand for what a real rig does not
// state on its datasheet: the operator's and the seat's mass, oil temperature and entrained air, valve
// tolerance, seal wear, the pump's compensator setting.
#pragma once

#include <Eigen/Core>

#include "loadersim/hydraulics/params.hpp"
#include "loadersim/kinematics/params.hpp"
#include "loadersim/kinematics/status.hpp"

namespace loadersim {

struct PlantTruth {
  double payload = 1.0;          // platform mass and inertia together (mass centre kept), in (0.2, 5]
  double bulk_modulus = 1.0;     // effective βe, in [0.1, 10]
  double valve_gain = 1.0;       // rated flow of both valves (Kv), in [0.2, 5]
  double friction = 1.0;         // Coulomb, static and viscous friction of both cylinders, in [0, 10]
  double supply_pressure = 1.0;  // supply pressure; must stay between the tank and the relief pressure
  double valve_bandwidth = 1.0;  // spool bandwidth of both valves, in [0.1, 10]
  // Not a factor: the length transducers' zero error beyond the [sensors] offsets the rig is commissioned with
  // (additive, m; |value| <= 0.05). The controller subtracts the [sensors] offsets; this much is left over.
  Eigen::Vector2d displacement_offset_m = Eigen::Vector2d::Zero();

  /// The mechanism and hydraulics are as described (every factor 1); the sensor offset aside.
  bool plant_nominal() const noexcept {
    return payload == 1.0 && bulk_modulus == 1.0 && valve_gain == 1.0 && friction == 1.0 && supply_pressure == 1.0 &&
           valve_bandwidth == 1.0;
  }
  bool nominal() const noexcept { return plant_nominal() && displacement_offset_m.isZero(0.0); }
};

/// Checks the factors (finite, within their ranges; the true supply between the nominal tank and relief
/// pressures) and, when they pass, scales `mechanism` and `hydraulics` (the nominal description) in place into
/// the true plant's parameters. Not real-time. The error names the key ("truth.payload") and the value.
ConfigError apply_truth(const PlantTruth& truth, MechanismParams& mechanism, HydraulicParams& hydraulics);

}  // namespace loadersim
