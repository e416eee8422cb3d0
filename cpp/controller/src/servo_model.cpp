#include "loadersim/controller/servo_model.hpp"

#include <utility>

namespace loadersim {

ServoModel::ServoModel() {
  const ConfigError e = configure(Mechanism(), HydraulicParams{});
  (void)e;  // the defaults are valid (tests/cpp/test_servo_model.cpp checks it)
}

ConfigError ServoModel::configure(const Mechanism& mechanism, const HydraulicParams& p) {
  if (ConfigError e = validate(p, mechanism.params())) return e;
  DynamicsMap map;
  if (ConfigError e = map.configure(mechanism)) return e;
  std::array<ServoAxisModel, 2> axes{};
  const double ps = p.supply.supply_pressure_pa, pt = p.supply.tank_pressure_pa;
  for (int i = 0; i < 2; ++i) {
    const std::size_t ui = static_cast<std::size_t>(i);
    const CylinderParams& c = p.cylinder[ui];
    const ValveParams& v = p.valve[ui];
    ServoAxisModel& a = axes[ui];
    a.area_cap_m2 = hydraulics::cap_area_m2(c);
    a.area_rod_m2 = hydraulics::rod_area_m2(c);
    a.dead_volume_cap_m3 = c.dead_volume_cap_m3;
    a.dead_volume_rod_m3 = c.dead_volume_rod_m3;
    a.retracted_length_m = mechanism.params().end_stop_min_m(i);
    a.stroke_m = mechanism.params().end_stop_max_m(i) - a.retracted_length_m;
    a.valve_gain = hydraulics::valve_gain(v);
    a.valve_lap = v.lap;
    a.valve_bandwidth_hz = v.bandwidth_hz;
    a.valve_damping = v.damping;
    a.coulomb_n = c.coulomb_n;
    a.static_n = c.static_n;
    a.viscous_nspm = c.viscous_nspm;
    a.cushion_length_m = c.cushion_length_m;
    a.stall_push_n = hydraulics::stall_push_n(a.area_cap_m2, a.area_rod_m2, ps, pt);
    a.stall_pull_n = hydraulics::stall_pull_n(a.area_cap_m2, a.area_rod_m2, ps, pt);
  }
  mechanism_ = mechanism;
  map_ = std::move(map);
  axis_ = axes;
  supply_pressure_pa_ = ps;
  tank_pressure_pa_ = pt;
  bulk_modulus_pa_ = p.supply.bulk_modulus_pa;
  return {};
}

Eigen::Vector2d ServoModel::volumes(int i, double s) const noexcept {
  const ServoAxisModel& a = axis(i);
  return hydraulics::chamber_volumes_m3(a.dead_volume_cap_m3, a.dead_volume_rod_m3, a.area_cap_m2, a.area_rod_m2, a.stroke_m, s - a.retracted_length_m);
}

double ServoModel::force_capability_n(int i, double force_sign, double v) const noexcept {
  const ServoAxisModel& a = axis(i);
  return hydraulics::force_capability_n(a.area_cap_m2, a.area_rod_m2, a.valve_gain, supply_pressure_pa_,
                                        tank_pressure_pa_, force_sign, v);
}

double ServoModel::natural_frequency_rad(int i, double s, double mass_kg) const noexcept {
  const ServoAxisModel& a = axis(i);
  const Eigen::Vector2d V = volumes(i, s);
  return hydraulics::natural_frequency_rad(bulk_modulus_pa_, a.area_cap_m2, a.area_rod_m2, V.x(), V.y(), mass_kg);
}

}  // namespace loadersim
