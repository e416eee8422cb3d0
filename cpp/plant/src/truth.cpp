#include "loadersim/plant/truth.hpp"

#include <cmath>
#include <sstream>
#include <string>

namespace loadersim {
namespace {

std::string range_error(double value, const char* range) {
  std::ostringstream o;
  o.precision(6);
  o << "must be in " << range << ", got " << value;
  return o.str();
}

}  // namespace

ConfigError apply_truth(const PlantTruth& t, MechanismParams& m, HydraulicParams& h) {
  struct Check {
    const char* key;
    double value, lo, hi;
    bool lo_open;
    const char* range;
  };
  const Check checks[] = {{"payload", t.payload, 0.2, 5.0, true, "(0.2, 5]"},
                          {"bulk_modulus", t.bulk_modulus, 0.1, 10.0, false, "[0.1, 10]"},
                          {"valve_gain", t.valve_gain, 0.2, 5.0, false, "[0.2, 5]"},
                          {"friction", t.friction, 0.0, 10.0, false, "[0, 10]"},
                          {"valve_bandwidth", t.valve_bandwidth, 0.1, 10.0, false, "[0.1, 10]"}};
  for (const Check& c : checks) {
    const bool ok = std::isfinite(c.value) && (c.lo_open ? c.value > c.lo : c.value >= c.lo) && c.value <= c.hi;
    if (!ok) return {std::string("truth.") + c.key, range_error(c.value, c.range)};
  }
  for (int i = 0; i < 2; ++i)
    if (!(std::isfinite(t.displacement_offset_m(i)) && std::abs(t.displacement_offset_m(i)) <= 0.05))
      return {std::string(i == 0 ? "truth.displacement_offset_m[0]" : "truth.displacement_offset_m[1]"),
              range_error(t.displacement_offset_m(i), "[-0.05, 0.05] m")};
  const double ps = h.supply.supply_pressure_pa * t.supply_pressure;
  if (!(std::isfinite(t.supply_pressure) && ps > h.supply.tank_pressure_pa && ps < h.supply.relief_pressure_pa)) {
    std::ostringstream o;
    o.precision(6);
    o << "must keep the true supply pressure (" << ps << " Pa) above the tank (" << h.supply.tank_pressure_pa
      << " Pa) and below the relief pressure (" << h.supply.relief_pressure_pa << " Pa), got " << t.supply_pressure;
    return {"truth.supply_pressure", o.str()};
  }
  m.platform_mass_kg *= t.payload;
  m.platform_inertia_kgm2 *= t.payload;
  h.supply.bulk_modulus_pa *= t.bulk_modulus;
  h.supply.supply_pressure_pa = ps;
  for (int i = 0; i < 2; ++i) {
    ValveParams& v = h.valve[static_cast<std::size_t>(i)];
    CylinderParams& c = h.cylinder[static_cast<std::size_t>(i)];
    v.rated_flow_m3ps *= t.valve_gain;
    v.bandwidth_hz *= t.valve_bandwidth;
    c.coulomb_n *= t.friction;
    c.static_n *= t.friction;
    c.viscous_nspm *= t.friction;
  }
  return {};
}

}  // namespace loadersim
