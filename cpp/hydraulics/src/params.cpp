// Validation of the hydraulic parameters (params.hpp). Not real-time.
#include "loadersim/hydraulics/params.hpp"

#include <cmath>
#include <sstream>
#include <string>
#include <utility>

namespace loadersim {
namespace {

std::string num(double v) {
  std::ostringstream o;
  o.precision(6);
  o << v;
  return o.str();
}

}  // namespace

ConfigError validate(const HydraulicParams& p, const MechanismParams& mechanism) {
  auto err = [](std::string f, std::string m) { return ConfigError{std::move(f), std::move(m)}; };
  auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  const SupplyParams& sp = p.supply;
  if (!positive(sp.supply_pressure_pa)) return err("hydraulics.supply.supply_pressure_pa", "must be positive");
  if (!positive(sp.tank_pressure_pa) || !(sp.tank_pressure_pa < sp.supply_pressure_pa))
    return err("hydraulics.supply.tank_pressure_pa", "must be positive and below the supply pressure");
  if (!(std::isfinite(sp.relief_pressure_pa) && sp.relief_pressure_pa > sp.supply_pressure_pa))
    return err("hydraulics.supply.relief_pressure_pa", "must be above the supply pressure");
  if (!(std::isfinite(sp.relief_gain_m3ps_pa) && sp.relief_gain_m3ps_pa >= 0))
    return err("hydraulics.supply.relief_gain_m3ps_pa", "must be >= 0");
  if (!(std::isfinite(sp.vapour_pressure_pa) && sp.vapour_pressure_pa >= 0 &&
        sp.vapour_pressure_pa < sp.tank_pressure_pa))
    return err("hydraulics.supply.vapour_pressure_pa", "must be in [0, tank pressure)");
  if (!positive(sp.bulk_modulus_pa)) return err("hydraulics.supply.bulk_modulus_pa", "must be positive");
  for (int i = 0; i < 2; ++i) {
    const std::string act = i == 0 ? "actuator1" : "actuator4";
    const ValveParams& v = p.valve[static_cast<std::size_t>(i)];
    const CylinderParams& c = p.cylinder[static_cast<std::size_t>(i)];
    const std::string fv = "hydraulics." + act + ".valve.", fc = "hydraulics." + act + ".cylinder.";
    if (!positive(v.rated_flow_m3ps)) return err(fv + "rated_flow_m3ps", "must be positive");
    if (!positive(v.rated_drop_pa)) return err(fv + "rated_drop_pa", "must be positive");
    if (!positive(v.bandwidth_hz)) return err(fv + "bandwidth_hz", "must be positive");
    if (!positive(v.damping)) return err(fv + "damping", "must be positive");
    if (!(std::isfinite(v.lap) && std::abs(v.lap) < 0.5)) return err(fv + "lap", "must be within ±0.5");
    if (!(std::isfinite(v.null_leakage_m3ps_pa) && v.null_leakage_m3ps_pa >= 0))
      return err(fv + "null_leakage_m3ps_pa", "must be >= 0");
    if (!positive(v.laminar_drop_pa)) return err(fv + "laminar_drop_pa", "must be positive");
    if (!positive(c.bore_m)) return err(fc + "bore_m", "must be positive");
    if (!(std::isfinite(c.rod_m) && c.rod_m > 0 && c.rod_m < c.bore_m))
      return err(fc + "rod_m", "must be positive and smaller than the bore (" + num(c.bore_m) + " m)");
    if (!positive(c.dead_volume_cap_m3)) return err(fc + "dead_volume_cap_m3", "must be positive");
    if (!positive(c.dead_volume_rod_m3)) return err(fc + "dead_volume_rod_m3", "must be positive");
    const std::pair<const char*, double> nonneg[] = {
        {"internal_leakage_m3ps_pa", c.internal_leakage_m3ps_pa}, {"viscous_nspm", c.viscous_nspm},
        {"coulomb_n", c.coulomb_n}, {"static_n", c.static_n}, {"end_stop_damping_nspm", c.end_stop_damping_nspm},
        {"cushion_length_m", c.cushion_length_m}, {"cushion_damping_nspm", c.cushion_damping_nspm}};
    for (const auto& [name, value] : nonneg)
      if (!(std::isfinite(value) && value >= 0)) return err(fc + name, "must be >= 0");
    if (c.static_n < c.coulomb_n) return err(fc + "static_n", "must be >= coulomb_n (Stribeck peak)");
    if (!positive(c.stribeck_velocity_mps)) return err(fc + "stribeck_velocity_mps", "must be positive");
    if (!positive(c.friction_smoothing_mps)) return err(fc + "friction_smoothing_mps", "must be positive");
    if (!positive(c.end_stop_stiffness_npm)) return err(fc + "end_stop_stiffness_npm", "must be positive");
    const double stroke = mechanism.end_stop_max_m(i) - mechanism.end_stop_min_m(i);
    if (!(c.cushion_length_m < 0.5 * stroke))
      return err(fc + "cushion_length_m", "must be shorter than half the stroke (" + num(stroke) + " m)");
    if (!(hydraulics::stall_pull_n(hydraulics::cap_area_m2(c), hydraulics::rod_area_m2(c), sp.supply_pressure_pa,
                                   sp.tank_pressure_pa) > 0))
      return err(fc + "rod_m", "leaves no pulling force at the supply pressure (rod-side area too small)");
  }
  return {};
}

}  // namespace loadersim
