#include "loadersim/sim/simulator.hpp"

#include "loadersim/sim/random.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace loadersim {
namespace {

// The nearest multiple of step (ties to even), without a library call: adding and subtracting 1.5·2^52 rounds a
// double below 2^51 in magnitude to an integer in the default rounding mode.
double quantise(double v, double step) noexcept {
  if (!(step > 0)) return v;
  const double q = v / step;
  if (!(std::abs(q) < 2251799813685248.0)) return v;  // 2^51: a reading that large is left as it is
  constexpr double kShift = 6755399441055744.0;        // 1.5·2^52
  const double r = q >= 0 ? (q + kShift) - kShift : -((-q + kShift) - kShift);
  return step * r;
}

// Rows [from, n) of a channel `width` numbers wide, NaN (a channel the caller did not ask for: nothing).
void fill_nan(double* p, int width, int from, int n) noexcept {
  if (p)
    std::fill(p + static_cast<std::ptrdiff_t>(width) * from, p + static_cast<std::ptrdiff_t>(width) * n,
              std::numeric_limits<double>::quiet_NaN());
}

// Rows [from, n) of a run the plant could not go on with: the numeric channels NaN, the state and fault word as
// they were when it stopped.
void fill_stopped_rows(const SimulationLog& log, int from, int n, std::uint8_t state, std::uint32_t faults) noexcept {
  auto fill = [&](double* p, int width) { fill_nan(p, width, from, n); };
  for (double* p : {log.s_m, log.s_dot_mps, log.s_measured_m, log.force_n, log.force_demand_n, log.force_ff_n, log.valve,
                    log.s_ref_applied_m})
    fill(p, 2);
  fill(log.pressure_pa, 4);
  fill(log.pressure_measured_pa, 4);
  for (double* p : {log.supply_pressure_measured_pa, log.supply_power_w, log.supply_flow_m3ps, log.roll_rad, log.pitch_rad}) fill(p, 1);
  if (log.state) std::fill(log.state + from, log.state + n, state);
  if (log.faults) std::fill(log.faults + from, log.faults + n, faults);
}

// Row k of every channel the caller asked for: what the plant is after this sample, and what the servo saw and did.
void log_row(const SimulationLog& log, int k, const Plant& plant, const PlantState& x, const PlantData& pdata,
             const ServoInputs& sin, const ServoOutputs& sout, const SupervisorReport& report,
             MechanismData& pose) noexcept {
  const ControllerInputs& cin = sin.controller;
  if (log.s_m) for (int i = 0; i < 2; ++i) log.s_m[2 * k + i] = x(state::kS + i);
  if (log.s_dot_mps) for (int i = 0; i < 2; ++i) log.s_dot_mps[2 * k + i] = x(state::kSDot + i);
  if (log.s_measured_m) for (int i = 0; i < 2; ++i) log.s_measured_m[2 * k + i] = cin.s_meas(i);
  if (log.force_n) for (int i = 0; i < 2; ++i) log.force_n[2 * k + i] = pdata.force_hydraulic(i);
  if (log.force_demand_n) for (int i = 0; i < 2; ++i) log.force_demand_n[2 * k + i] = sout.controller.force_demand(i);
  if (log.force_ff_n) for (int i = 0; i < 2; ++i) log.force_ff_n[2 * k + i] = sout.controller.force_ff(i);
  if (log.s_ref_applied_m) for (int i = 0; i < 2; ++i) log.s_ref_applied_m[2 * k + i] = sout.s_ref_applied(i);
  if (log.pressure_pa) for (int j = 0; j < 4; ++j) log.pressure_pa[4 * k + j] = x(state::kP + j);
  if (log.pressure_measured_pa) for (int j = 0; j < 4; ++j) log.pressure_measured_pa[4 * k + j] = cin.p_meas(j);
  if (log.supply_pressure_measured_pa) log.supply_pressure_measured_pa[k] = sin.supervisor.supply_pressure_pa;
  if (log.supply_power_w) log.supply_power_w[k] = pdata.supply_power_w;
  if (log.supply_flow_m3ps) log.supply_flow_m3ps[k] = pdata.supply_flow_m3ps;
  if (log.state) log.state[k] = static_cast<std::uint8_t>(report.state);
  if (log.faults) log.faults[k] = report.faults;
  if (log.roll_rad || log.pitch_rad) {
    const bool assembled = forward(plant.mechanism(), pose, x.segment<2>(state::kS)) == Status::kOk;
    constexpr double nan = std::numeric_limits<double>::quiet_NaN();
    if (log.roll_rad) log.roll_rad[k] = assembled ? pose.roll_rad : nan;
    if (log.pitch_rad) log.pitch_rad[k] = assembled ? pose.pitch_rad : nan;
  }
}

}  // namespace

Simulator::Simulator() { (void)configure(Plant(), Controller(), SensorParams{}, SimulationParams{}); }

ConfigError Simulator::configure(const Plant& plant, const Controller& controller, const SensorParams& sensors,
                                 const SimulationParams& sim, const SupervisorParams& supervisor,
                                 const Vector2& calibration_m) {
  auto nonneg = [](double v) { return std::isfinite(v) && v >= 0; };
  if (!nonneg(sensors.displacement_resolution_m)) return {"sensors.displacement_resolution_m", "must be >= 0"};
  if (!nonneg(sensors.displacement_noise_m)) return {"sensors.displacement_noise_m", "must be >= 0"};
  if (!sensors.displacement_offset_m.allFinite()) return {"sensors.displacement_offset_m", "must be finite"};
  if (!calibration_m.allFinite()) return {"sensors.displacement_offset_m", "the calibration must be finite"};
  if (!nonneg(sensors.pressure_resolution_pa)) return {"sensors.pressure_resolution_pa", "must be >= 0"};
  if (!nonneg(sensors.pressure_noise_pa)) return {"sensors.pressure_noise_pa", "must be >= 0"};
  if (!sensors.pressure_offset_pa.allFinite()) return {"sensors.pressure_offset_pa", "must be finite"};
  if (sim.plant_substeps < 1 || sim.plant_substeps > 1000) return {"simulation.plant_substeps", "must be in [1, 1000]"};
  Supervisor sup;
  if (ConfigError e = sup.configure(controller, supervisor)) return e;
  (void)normal_tables();  // built here, not in the first real-time step
  plant_ = plant;
  supervisor_ = sup;
  sensors_ = sensors;
  calibration_m_ = calibration_m;
  sim_ = sim;
  return {};
}

ConfigError Simulator::configure(const SystemParams& p) {
  Mechanism nominal;
  if (ConfigError e = nominal.configure(p.mechanism)) return e;
  ServoModel model;
  if (ConfigError e = model.configure(nominal, p.hydraulics)) return e;
  Controller controller;
  if (ConfigError e = controller.configure(model, p.controller)) return e;
  MechanismParams true_mechanism = p.mechanism;
  HydraulicParams true_hydraulics = p.hydraulics;
  if (ConfigError e = apply_truth(p.truth, true_mechanism, true_hydraulics)) return e;
  Plant plant;
  if (p.truth.plant_nominal()) {
    if (ConfigError e = plant.configure(nominal, true_hydraulics)) return e;
  } else {
    // The true machine must itself be valid; a factor that breaks it is reported against [truth].
    Mechanism mechanism;
    if (ConfigError e = mechanism.configure(true_mechanism)) return {"truth", "gives an invalid plant: " + e.what()};
    if (ConfigError e = plant.configure(mechanism, true_hydraulics)) return {"truth", "gives an invalid plant: " + e.what()};
  }
  SensorParams true_sensors = p.sensors;
  true_sensors.displacement_offset_m += p.truth.displacement_offset_m;
  return configure(plant, controller, true_sensors, p.simulation, p.supervisor, p.sensors.displacement_offset_m);
}

void measure(const Simulator& sim, const PlantState& x, bool supply_on, Rng& rng, Vector2& s_meas,
             Eigen::Vector4d& p_meas, double& supply_pa) noexcept {
  const SensorParams& sp = sim.sensors();
  const Vector2& calibration = sim.calibration_m();
  for (int i = 0; i < 2; ++i)
    s_meas(i) = quantise(x(state::kS + i) + sp.displacement_offset_m(i) + sp.displacement_noise_m * rng.gauss(),
                         sp.displacement_resolution_m) -
                calibration(i);
  for (int j = 0; j < 4; ++j)
    p_meas(j) = quantise(x(state::kP + j) + sp.pressure_offset_pa(j) + sp.pressure_noise_pa * rng.gauss(),
                         sp.pressure_resolution_pa);
  const HydraulicParams& hp = sim.plant().params();
  supply_pa = (supply_on ? hp.supply.supply_pressure_pa : hp.supply.tank_pressure_pa) + sp.pressure_noise_pa * rng.gauss();
}

Status simulate(const Simulator& sim, int n, const double* s_ref, const double* s_ref_dot, const double* s_ref_ddot,
                const SimulationLog& log, int* failed_at, const Scenario& sc, SimulationSummary* summary) noexcept {
  if (failed_at) *failed_at = -1;
  if (n <= 0) return Status::kOk;
  const Supervisor& sup = sim.supervisor();
  const Controller& ctl = sup.controller();
  const Plant& plant = sim.plant();
  const double dt = ctl.dt_s();
  Rng rng{sim.params().seed};
  const Vector2 zero_error = sim.zero_error_m();
  const Vector2 s0 = sc.start != MotionState::kEngaged ? sup.park_lengths()
                     : sc.start_where_read       ? Vector2(Vector2(s_ref[0], s_ref[1]) - zero_error)
                                                 : Vector2(s_ref[0], s_ref[1]);
  PlantState x;
  const Status st0 = plant.rest_state(s0, x);  // not real-time, once before the loop
  if (st0 != Status::kOk) {
    if (failed_at) *failed_at = 0;
    return st0;
  }
  PlantData pdata;
  PlantInputs pin;
  pin.valve = x.segment<2>(state::kSpool);  // the valve starts where the rest state holds it
  ServoState servo;
  // the controller starts from what its transducers read (noise aside), not from the true lengths
  servo_reset(sup, servo, sc.start, Vector2(s0 + zero_error));
  ServoInputs sin;
  ServoOutputs sout;
  MechanismData scratch, pose;
  double stuck_value = 0.0;
  Status result = Status::kOk;
  SimulationSummary acc;  // the reduced figures, kept whether or not the caller asked for them
  acc.dt_s = dt;
  for (int k = 0; k < n; ++k) {
    if (k == sc.supply_lost_at) pin.supply_on = false;
    // measure
    ControllerInputs& cin = sin.controller;
    measure(sim, x, pin.supply_on, rng, cin.s_meas, cin.p_meas, sin.supervisor.supply_pressure_pa);
    if (sc.sensor_stuck_at >= 0 && k >= sc.sensor_stuck_at) {
      if (k == sc.sensor_stuck_at) stuck_value = cin.s_meas(sc.stuck_axis);
      cin.s_meas(sc.stuck_axis) = stuck_value;
    }
    if (sc.sensor_jump_at >= 0 && k >= sc.sensor_jump_at) cin.s_meas(sc.jump_axis) += sc.sensor_jump_m;
    if (sc.sensor_nan_at >= 0 && k >= sc.sensor_nan_at) cin.s_meas(0) = std::numeric_limits<double>::quiet_NaN();
    sin.supervisor.engage = k == sc.engage_at;
    sin.supervisor.park = k == sc.park_at;
    sin.supervisor.off = k == sc.off_at;
    sin.supervisor.reset = k == sc.reset_at;
    sin.supervisor.hold = k == sc.hold_at;
    sin.supervisor.last_step_duration_s = k == sc.overrun_at ? 2.0 * dt : 0.0;
    cin.s_ref = Vector2(s_ref[2 * k], s_ref[2 * k + 1]);
    cin.s_ref_dot = Vector2(s_ref_dot[2 * k], s_ref_dot[2 * k + 1]);
    cin.s_ref_ddot = Vector2(s_ref_ddot[2 * k], s_ref_ddot[2 * k + 1]);
    const Status sc_st = servo_step(sup, servo, scratch, sin, sout);
    // log what the plant sees during this sample: the command of the previous sample (one-sample delay)
    if (log.valve) {
      log.valve[2 * k] = pin.valve(0);
      log.valve[2 * k + 1] = pin.valve(1);
    }
    if (sc.valve_nan_at >= 0 && k >= sc.valve_nan_at) pin.valve(0) = std::numeric_limits<double>::quiet_NaN();
    const Status sp_st =
        step(plant, pdata, x, pin, dt, sim.params().plant_substeps, sim.params().mechanism_update, sim.params().integrator);
    if (sp_st != Status::kOk || (sc_st != Status::kOk && result == Status::kOk)) {
      if (failed_at && *failed_at < 0) *failed_at = k;
      result = sp_st != Status::kOk ? sp_st : sc_st;
      if (sp_st != Status::kOk) {  // the plant cannot go on; a controller failure is held by the supervisor
        fill_stopped_rows(log, k, n, static_cast<std::uint8_t>(servo.report.state), servo.report.faults);
        break;
      }
    }
    pin.valve = sout.controller.valve;
    ++acc.samples;
    if (servo.report.state == MotionState::kEngaged) {
      ++acc.engaged_samples;
      for (int i = 0; i < 2; ++i) {
        const double e = x(state::kS + i) - s_ref[2 * k + i];
        acc.tracking_sq_sum_m2(i) += e * e;
        acc.tracking_max_m(i) = std::max(acc.tracking_max_m(i), std::abs(e));
        const double es = e + zero_error(i);
        acc.servo_sq_sum_m2(i) += es * es;
        acc.servo_max_m(i) = std::max(acc.servo_max_m(i), std::abs(es));
      }
    }
    acc.peak_pressure_pa = std::max(acc.peak_pressure_pa, x.segment<4>(state::kP).maxCoeff());
    acc.supply_energy_j += pdata.supply_power_w * dt;
    log_row(log, k, plant, x, pdata, sin, sout, servo.report, pose);
  }
  if (summary) {
    acc.report = servo.report;
    acc.failed_at = failed_at ? *failed_at : -1;
    *summary = acc;
  }
  return result;
}

Status simulate_open_loop(const Simulator& sim, int n, const double* valve, const Vector2& s0, const OpenLoopLog& log,
                          int* failed_at) noexcept {
  if (failed_at) *failed_at = -1;
  if (n <= 0) return Status::kOk;
  auto stop = [&](Status st, int k) {
    if (failed_at) *failed_at = k;
    for (double* p : {log.s_m, log.s_dot_mps, log.force_n}) fill_nan(p, 2, k, n);
    fill_nan(log.pressure_pa, 4, k, n);
    fill_nan(log.supply_power_w, 1, k, n);
    fill_nan(log.supply_flow_m3ps, 1, k, n);
    return st;
  };
  const Plant& plant = sim.plant();
  PlantState x;
  if (const Status st = plant.rest_state(s0, x); st != Status::kOk) return stop(st, 0);
  PlantData data;
  PlantInputs in;
  const SimulationParams& sp = sim.params();
  const double dt = sim.controller().dt_s();
  for (int k = 0; k < n; ++k) {
    in.valve = Vector2(valve[2 * k], valve[2 * k + 1]);
    const Status st = step(plant, data, x, in, dt, sp.plant_substeps, sp.mechanism_update, sp.integrator);
    if (st != Status::kOk) return stop(st, k);
    for (int i = 0; i < 2; ++i) {
      if (log.s_m) log.s_m[2 * k + i] = x(state::kS + i);
      if (log.s_dot_mps) log.s_dot_mps[2 * k + i] = x(state::kSDot + i);
      if (log.force_n) log.force_n[2 * k + i] = data.force_hydraulic(i);
    }
    if (log.pressure_pa) for (int j = 0; j < 4; ++j) log.pressure_pa[4 * k + j] = x(state::kP + j);
    if (log.supply_power_w) log.supply_power_w[k] = data.supply_power_w;
    if (log.supply_flow_m3ps) log.supply_flow_m3ps[k] = data.supply_flow_m3ps;
  }
  return Status::kOk;
}

Vector2 SimulationSummary::tracking_rms_m() const noexcept {
  if (engaged_samples <= 0) return Vector2::Constant(std::numeric_limits<double>::quiet_NaN());
  return (tracking_sq_sum_m2 / static_cast<double>(engaged_samples)).cwiseSqrt();
}

Vector2 SimulationSummary::servo_rms_m() const noexcept {
  if (engaged_samples <= 0) return Vector2::Constant(std::numeric_limits<double>::quiet_NaN());
  return (servo_sq_sum_m2 / static_cast<double>(engaged_samples)).cwiseSqrt();
}

double SimulationSummary::mean_supply_power_w() const noexcept {
  return samples > 0 && dt_s > 0 ? supply_energy_j / (samples * dt_s) : std::numeric_limits<double>::quiet_NaN();
}

void simulate_batch(const SystemParams* systems, int count, int n, const double* s_ref, const double* s_ref_dot,
                    const double* s_ref_ddot, SimulationSummary* summaries, Status* statuses, ConfigError* errors) {
  Simulator sim;
  for (int i = 0; i < count; ++i) {
    summaries[i] = SimulationSummary{};
    errors[i] = sim.configure(systems[i]);
    statuses[i] = Status::kOk;
    if (errors[i]) continue;
    int failed = -1;
    Scenario sc;
    sc.start_where_read = true;
    statuses[i] = simulate(sim, n, s_ref, s_ref_dot, s_ref_ddot, SimulationLog{}, &failed, sc, &summaries[i]);
  }
}

}  // namespace loadersim
