#include "loadersim/sim/simulator.hpp"

#include <cmath>

namespace loadersim {
namespace {

// splitmix64: small, fast, deterministic; Box–Muller for Gaussian samples.
struct Rng {
  std::uint64_t x;
  std::uint64_t next() noexcept {
    std::uint64_t z = (x += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform() noexcept { return (static_cast<double>(next() >> 11) + 0.5) * (1.0 / 9007199254740992.0); }
  // Box–Muller gives two independent samples per draw; keep the second for the next call.
  double spare = 0.0;
  bool has_spare = false;
  double gauss() noexcept {
    if (has_spare) {
      has_spare = false;
      return spare;
    }
    const double r = std::sqrt(-2.0 * std::log(uniform())), a = 6.283185307179586 * uniform();
    spare = r * std::sin(a);
    has_spare = true;
    return r * std::cos(a);
  }
};

double quantise(double v, double step) noexcept { return step > 0 ? step * std::round(v / step) : v; }

}  // namespace

Simulator::Simulator() { (void)configure(Controller(), SensorParams{}, SimulationParams{}); }

ConfigError Simulator::configure(const Controller& controller, const SensorParams& sensors,
                                 const SimulationParams& sim) {
  auto nonneg = [](double v) { return std::isfinite(v) && v >= 0; };
  if (!nonneg(sensors.displacement_resolution_m)) return {"sensors.displacement_resolution_m", "must be >= 0"};
  if (!nonneg(sensors.displacement_noise_m)) return {"sensors.displacement_noise_m", "must be >= 0"};
  if (!sensors.displacement_offset_m.allFinite()) return {"sensors.displacement_offset_m", "must be finite"};
  if (!nonneg(sensors.pressure_resolution_pa)) return {"sensors.pressure_resolution_pa", "must be >= 0"};
  if (!nonneg(sensors.pressure_noise_pa)) return {"sensors.pressure_noise_pa", "must be >= 0"};
  if (!sensors.pressure_offset_pa.allFinite()) return {"sensors.pressure_offset_pa", "must be finite"};
  if (sim.plant_substeps < 1 || sim.plant_substeps > 1000) return {"simulation.plant_substeps", "must be in [1, 1000]"};
  controller_ = controller;
  sensors_ = sensors;
  sim_ = sim;
  return {};
}

Status simulate(const Simulator& sim, int n, const double* s_ref, const double* s_ref_dot, const double* s_ref_ddot,
                const SimulationLog& log, int* failed_at) noexcept {
  if (failed_at) *failed_at = -1;
  if (n <= 0) return Status::kOk;
  const Controller& ctl = sim.controller();
  const Plant& plant = ctl.plant();
  const SensorParams& sp = sim.sensors();
  const double dt = ctl.dt_s();
  Rng rng{sim.params().seed, 0.0, false};
  PlantState x;
  const Status st0 = plant.rest_state(Vector2(s_ref[0], s_ref[1]), x);  // not real-time, once before the loop
  if (st0 != Status::kOk) {
    if (failed_at) *failed_at = 0;
    return st0;
  }
  PlantData pdata;
  PlantInputs pin;
  pin.valve = x.segment<2>(state::kSpool);  // the valve starts where the rest state holds it
  ControllerState cstate;
  ControllerInputs cin;
  ControllerOutputs cout;
  MechanismData scratch, pose;
  // Pre-load the integrators with the holding force so that the first sample is bumpless.
  for (int i = 0; i < 2; ++i) cstate.pid[i].integral = 0.0;
  for (int k = 0; k < n; ++k) {
    // measure
    for (int i = 0; i < 2; ++i)
      cin.s_meas(i) = quantise(x(state::kS + i) + sp.displacement_offset_m(i) + sp.displacement_noise_m * rng.gauss(),
                               sp.displacement_resolution_m);
    for (int j = 0; j < 4; ++j)
      cin.p_meas(j) = quantise(x(state::kP + j) + sp.pressure_offset_pa(j) + sp.pressure_noise_pa * rng.gauss(),
                               sp.pressure_resolution_pa);
    cin.s_ref = Vector2(s_ref[2 * k], s_ref[2 * k + 1]);
    cin.s_ref_dot = Vector2(s_ref_dot[2 * k], s_ref_dot[2 * k + 1]);
    cin.s_ref_ddot = Vector2(s_ref_ddot[2 * k], s_ref_ddot[2 * k + 1]);
    const Status sc = step(ctl, cstate, scratch, cin, cout);
    // log what the plant sees during this sample: the command of the previous sample (one-sample delay)
    if (log.valve) {
      log.valve[2 * k] = pin.valve(0);
      log.valve[2 * k + 1] = pin.valve(1);
    }
    const Status sp_st = step(plant, pdata, x, pin, dt, sim.params().plant_substeps, sim.params().mechanism_update);
    if (sc != Status::kOk || sp_st != Status::kOk) {
      if (failed_at) *failed_at = k;
      return sc != Status::kOk ? sc : sp_st;
    }
    pin.valve = cout.valve;
    if (log.s) for (int i = 0; i < 2; ++i) log.s[2 * k + i] = x(state::kS + i);
    if (log.s_dot) for (int i = 0; i < 2; ++i) log.s_dot[2 * k + i] = x(state::kSDot + i);
    if (log.s_measured) for (int i = 0; i < 2; ++i) log.s_measured[2 * k + i] = cin.s_meas(i);
    if (log.force) for (int i = 0; i < 2; ++i) log.force[2 * k + i] = pdata.force_hydraulic(i);
    if (log.force_demand) for (int i = 0; i < 2; ++i) log.force_demand[2 * k + i] = cout.force_demand(i);
    if (log.pressure) for (int j = 0; j < 4; ++j) log.pressure[4 * k + j] = x(state::kP + j);
    if (log.supply_power) log.supply_power[k] = pdata.supply_power_w;
    if (log.roll || log.pitch) {
      if (forward(plant.mechanism(), pose, x.segment<2>(state::kS)) == Status::kOk) {
        if (log.roll) log.roll[k] = pose.roll_rad;
        if (log.pitch) log.pitch[k] = pose.pitch_rad;
      }
    }
  }
  return Status::kOk;
}

}  // namespace loadersim
