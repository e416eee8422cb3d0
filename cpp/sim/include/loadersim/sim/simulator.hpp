// Fixed-step closed-loop simulation: sensors → controller → (one-sample delay) → plant, everything logged per
// controller sample into buffers the caller owns. Deterministic: the sensor noise comes from a seeded
// generator, so two runs with the same inputs are bit-identical.
//
// The Simulator owns the true Plant and the Supervisor (with its Controller and ServoModel) side by side. They
// share nothing: the controller acts on the plant only through the sensor model and the valve commands, and
// its model may differ from the plant by the [truth] factors (plant/truth.hpp).
#pragma once

#include <cstdint>

#include "loadersim/controller/supervisor.hpp"
#include "loadersim/plant/plant.hpp"
#include "loadersim/plant/truth.hpp"

namespace loadersim {

/// The simulated transducers. The length reading is quantise(s + displacement_offset_m + noise); the I/O layer then
/// subtracts the calibration (Simulator::calibration_m) before the controller sees it.
struct SensorParams {
  double displacement_resolution_m = 1e-6;       // quantisation step of the length transducers
  double displacement_noise_m = 2e-6;            // standard deviation, white
  Vector2 displacement_offset_m = Vector2::Zero();  // the transducers' zero: what they read at the true length 0, m
  double pressure_resolution_pa = 100.0;
  double pressure_noise_pa = 0.1e5;              // 0.1 bar standard deviation
  Eigen::Vector4d pressure_offset_pa = Eigen::Vector4d::Zero();
};

struct SimulationParams {
  int plant_substeps = 1;   // RK4 sub-steps per controller sample, at least (more where stiff: plant.hpp)
  MechanismUpdate mechanism_update = MechanismUpdate::kEveryStep;  // see plant.hpp; kEveryStage = reference
  Integrator integrator = Integrator::kRk3ExactSpool;         // see plant.hpp; kRk4 = reference
  std::uint64_t seed = 1;   // sensor noise
};

/// Buffers for N samples; each pointer is row-major with the shape given, or null to skip that channel.
struct SimulationLog {
  double* s_m = nullptr;                         // (N, 2) actual lengths, m
  double* s_dot_mps = nullptr;                   // (N, 2), m/s
  double* s_measured_m = nullptr;                // (N, 2) the length readings the controller works on (calibrated), m
  double* force_n = nullptr;                     // (N, 2) A1·p1 − A2·p2, N
  double* force_demand_n = nullptr;              // (N, 2), N
  double* force_ff_n = nullptr;                  // (N, 2) the controller's inverse-dynamics feed-forward k_id·F_id, N
  double* valve = nullptr;                       // (N, 2) commands applied, −1..1
  double* pressure_pa = nullptr;                 // (N, 4) chamber pressures, Pa
  double* pressure_measured_pa = nullptr;        // (N, 4) what the chamber pressure transducers read, Pa
  double* supply_pressure_measured_pa = nullptr; // (N) what the supply pressure transducer reads, Pa
  double* supply_power_w = nullptr;              // (N) W
  double* supply_flow_m3ps = nullptr;            // (N) drawn from the supply line, m³/s
  double* roll_rad = nullptr;                    // (N) rad, forward problem of the actual s
  double* pitch_rad = nullptr;                   // (N) rad
  double* s_ref_applied_m = nullptr;             // (N, 2) the reference after the supervisor's limits, m
  std::uint8_t* state = nullptr;                 // (N) MotionState
  std::uint32_t* faults = nullptr;               // (N) latched fault word
};

/// Commands and injected faults at given samples (−1: never), for tests and studies.
struct Scenario {
  MotionState start = MotionState::kEngaged;  // kEngaged: at rest at s_ref[0]; kParked: at park, engage needed
  bool start_where_read = false;  // kEngaged: at rest where the calibrated readings are s_ref[0] (the true
                                  // lengths s_ref[0] − zero error), as a loop that has been following
  int engage_at = -1, park_at = -1, off_at = -1, reset_at = -1, hold_at = -1;
  int supply_lost_at = -1;                 // the pump stops
  int sensor_stuck_at = -1, stuck_axis = 0;  // a length reading freezes
  int sensor_jump_at = -1, jump_axis = 0;    // a length reading jumps
  double sensor_jump_m = 0.05;
  int overrun_at = -1;                     // one step reports twice its budget
  int sensor_nan_at = -1;                  // actuator 1's length reading is NaN from this sample on
  int valve_nan_at = -1;                   // the command reaching actuator 1's valve is NaN from this sample on
                                           // (a corrupted output stage): the plant's step fails there
};

/// What a run ends with, and its figures reduced in the loop (what a Monte-Carlo sweep keeps without a log).
struct SimulationSummary {
  SupervisorReport report;
  int failed_at = -1;   // sample of a non-ok status, or −1
  int samples = 0;      // samples run
  double dt_s = 0.0;    // their step, s
  int engaged_samples = 0;                          // samples that ended in ENGAGED
  Vector2 tracking_sq_sum_m2 = Vector2::Zero();     // Σ (s − s_ref)² over the ENGAGED samples, true lengths, m²
  Vector2 tracking_max_m = Vector2::Zero();         // max |s − s_ref| over them, m
  // The same for the loop's own error, s + zero error − s_ref: what the controller works on, without the
  // transducers' noise and quantisation. It differs from the tracking error by the zero error alone
  // (Simulator::zero_error_m).
  Vector2 servo_sq_sum_m2 = Vector2::Zero();
  Vector2 servo_max_m = Vector2::Zero();
  double peak_pressure_pa = 0.0;                    // highest true chamber pressure of any sample, Pa
  double supply_energy_j = 0.0;                     // Σ supply power · dt, J

  /// RMS tracking error over the ENGAGED samples, m (NaN if there were none).
  Vector2 tracking_rms_m() const noexcept;
  /// RMS of the loop's own error over the ENGAGED samples, m (NaN if there were none).
  Vector2 servo_rms_m() const noexcept;
  /// Mean power the supply delivered over the samples run, W (NaN if none ran).
  double mean_supply_power_w() const noexcept;
};

/// Everything a run is configured from: the rig as described (what the controller's model is built from), the
/// factors by which the true plant differs from it, and the controller, sensor, supervisor and simulation
/// settings. The TOML file's sections map onto these one to one.
struct SystemParams {
  MechanismParams mechanism = MechanismParams::defaults();
  HydraulicParams hydraulics;
  PlantTruth truth;
  ControllerParams controller = ControllerParams::defaults();
  SensorParams sensors;
  SupervisorParams supervisor;
  SimulationParams simulation;
};

class Simulator {
 public:
  Simulator();
  /// Adopts a plant (the truth) and a controller (with its own model); validates the rest. `sensors` are the true
  /// transducers; `calibration_m` the length zero the I/O layer subtracts from their readings (what commissioning
  /// found), so that the loop sees an error of sensors.displacement_offset_m − calibration_m. Not real-time.
  ConfigError configure(const Plant& plant, const Controller& controller, const SensorParams& sensors,
                        const SimulationParams& sim, const SupervisorParams& supervisor = SupervisorParams{},
                        const Vector2& calibration_m = Vector2::Zero());
  /// Builds both sides from one description: the ServoModel and the Controller from the nominal mechanism and
  /// hydraulics, the Plant from the same scaled by `truth`. The [sensors] offsets are the commissioned zero: the
  /// simulated transducers read with those plus truth.displacement_offset_m, and the I/O layer subtracts the
  /// [sensors] offsets. Errors name the TOML field ("truth.payload", …).
  ConfigError configure(const SystemParams& params);
  const Plant& plant() const noexcept { return plant_; }
  const Controller& controller() const noexcept { return supervisor_.controller(); }
  const Supervisor& supervisor() const noexcept { return supervisor_; }
  const SensorParams& sensors() const noexcept { return sensors_; }
  const SimulationParams& params() const noexcept { return sim_; }
  const Vector2& calibration_m() const noexcept { return calibration_m_; }
  /// The zero error the loop sees: the transducers' offsets less the calibration, m.
  Vector2 zero_error_m() const noexcept { return sensors_.displacement_offset_m - calibration_m_; }

 private:
  Plant plant_;
  Supervisor supervisor_;
  SensorParams sensors_;
  Vector2 calibration_m_ = Vector2::Zero();
  SimulationParams sim_;
};

struct Rng;

/// The simulated transducers read the plant state x: lengths (quantise(s + offset + noise) − calibration), the four
/// chamber pressures and the supply pressure, drawing the noise from `rng` in that order. simulate() and the live
/// controller's simulated I/O (cpp/live) read through this one function, so that the same seed reads the same.
/// Real-time safe.
void measure(const Simulator& sim, const PlantState& x, bool supply_on, Rng& rng, Vector2& s_meas,
             Eigen::Vector4d& p_meas, double& supply_pa) noexcept;

/// Runs n samples at the controller rate starting at rest at s_ref[0] (consistent pressures), the reference
/// given as (n, 2) arrays of s, ṡ, s̈. Returns the first non-ok status (and the sample it happened at in
/// *failed_at) or kOk. Real-time-shaped: no allocation inside the loop.
/// Every row of every channel given is written. A controller failure is held by the supervisor and the run goes
/// on. A plant failure at sample k ends the run: rows k … n−1 of the numeric channels are NaN, and their state and
/// faults rows repeat the supervisor's state and latched word at k. Roll and pitch are NaN where the forward
/// kinematics of the true lengths fails.
Status simulate(const Simulator& sim, int n, const double* s_ref, const double* s_ref_dot, const double* s_ref_ddot,
                const SimulationLog& log, int* failed_at, const Scenario& scenario = Scenario{},
                SimulationSummary* summary = nullptr) noexcept;

/// Buffers of an open-loop run, N samples; null skips a channel. Row k is the state after sample k's step.
struct OpenLoopLog {
  double* s_m = nullptr;                         // (N, 2) lengths, m
  double* s_dot_mps = nullptr;                   // (N, 2) m/s
  double* force_n = nullptr;                     // (N, 2) A1·p1 − A2·p2, N
  double* pressure_pa = nullptr;                 // (N, 4) chamber pressures, Pa
  double* supply_power_w = nullptr;              // (N) W
  double* supply_flow_m3ps = nullptr;            // (N) m³/s
};

/// The true plant alone under n samples of valve commands (an (n, 2) array, −1..1), from rest at lengths s0, at
/// the simulator's controller rate, sub-steps and integrator: what a valve-stepping test on the rig does without
/// the controller. Returns kOk, or the first failing status (the pose s0 that cannot be held at rest: sample 0)
/// with its sample in *failed_at; the rows from there on are NaN. Real-time-shaped after the rest state.
Status simulate_open_loop(const Simulator& sim, int n, const double* valve, const Vector2& s0, const OpenLoopLog& log,
                          int* failed_at) noexcept;

/// A batch of closed-loop runs on one reference, kept as their summaries: run i is `systems[i]` (its truth,
/// sensor offsets and noise seed are what usually differ). Each is configured (not real-time: this allocates) and
/// run from rest where its transducers read s_ref[0] (Scenario::start_where_read); its loop allocates nothing. On return errors[i] is the run's configuration error:
/// if set, the run did not happen (statuses[i] kOk, summaries[i] default); if not, statuses[i] is its status (kOk,
/// or the first non-ok one) and summaries[i] its summary. One call per Monte-Carlo task, so that the GIL is released once for the whole batch.
void simulate_batch(const SystemParams* systems, int count, int n, const double* s_ref, const double* s_ref_dot,
                    const double* s_ref_ddot, SimulationSummary* summaries, Status* statuses, ConfigError* errors);

}  // namespace loadersim
