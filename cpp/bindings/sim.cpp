// Bindings of cpp/sim: the sensor and simulation parameters, the Simulator (closed loop, open loop) and batches.
#include "common.hpp"

#include <functional>

#include "loadersim/config/schema.hpp"
#include "loadersim/sim/simulator.hpp"

namespace loadersim::bindings {

// The SystemParams a Simulator is configured from, out of the seven sections the bindings receive.
inline SystemParams system_of(const MechanismParams& mp, const HydraulicParams& hp, const PlantTruth& truth,
                       const ControllerParams& cp, const SensorParams& sp, const SimulationParams& simp,
                       const SupervisorParams& supp) {
  SystemParams p;
  p.mechanism = mp;
  p.hydraulics = hp;
  p.truth = truth;
  p.controller = cp;
  p.sensors = sp;
  p.simulation = simp;
  p.supervisor = supp;
  return p;
}


namespace {

// Simulator.run: the closed loop over the reference (n, 2) arrays, every channel of SimulationLog as arrays.
py::dict run_closed_loop(const Simulator& sim, const Array& s_ref, const Array& sd, const Array& sdd,
                         const std::string& start) {

  const py::ssize_t n = count(s_ref);
  const double* r = rows(s_ref, n, 2, "s_ref");
  const double* rd = rows(sd, n, 2, "s_ref_dot");
  const double* rdd = rows(sdd, n, 2, "s_ref_ddot");
  Scenario sc;
  if (start == "parked") {
    sc.start = MotionState::kParked;
    sc.engage_at = 0;
  } else if (start != "engaged") {
    throw py::value_error("start must be 'engaged' or 'parked', got '" + start + "'");
  }
  Array s({n, py::ssize_t(2)}), sdot({n, py::ssize_t(2)}), sm({n, py::ssize_t(2)}), force({n, py::ssize_t(2)}),
      fd({n, py::ssize_t(2)}), fff({n, py::ssize_t(2)}), valve({n, py::ssize_t(2)}), pressure({n, py::ssize_t(4)}), power(n),
      flow(n), roll(n), pitch(n), applied({n, py::ssize_t(2)}), pm({n, py::ssize_t(4)}), psm(n);
  py::array_t<std::uint8_t> state(n);
  py::array_t<std::uint32_t> faults(n);
  SimulationLog log;
  log.s_m = s.mutable_data();
  log.s_dot_mps = sdot.mutable_data();
  log.s_measured_m = sm.mutable_data();
  log.force_n = force.mutable_data();
  log.force_demand_n = fd.mutable_data();
  log.force_ff_n = fff.mutable_data();
  log.valve = valve.mutable_data();
  log.pressure_pa = pressure.mutable_data();
  log.pressure_measured_pa = pm.mutable_data();
  log.supply_pressure_measured_pa = psm.mutable_data();
  log.supply_power_w = power.mutable_data();
  log.supply_flow_m3ps = flow.mutable_data();
  log.roll_rad = roll.mutable_data();
  log.pitch_rad = pitch.mutable_data();
  log.s_ref_applied_m = applied.mutable_data();
  log.state = state.mutable_data();
  log.faults = faults.mutable_data();
  int failed = -1;
  SimulationSummary summary;
  Status st;
  {
    py::gil_scoped_release release;
    st = simulate(sim, static_cast<int>(n), r, rd, rdd, log, &failed, sc, &summary);
    // every row is written: a plant failure's rows are NaN from its sample on (simulate())
  }
  py::dict out;
  out["s_m"] = s;
  out["s_dot_mps"] = sdot;
  out["s_measured_m"] = sm;
  out["force_n"] = force;
  out["force_demand_n"] = fd;
  out["force_ff_n"] = fff;
  out["valve"] = valve;
  out["pressure_pa"] = pressure;
  out["pressure_measured_pa"] = pm;
  out["supply_pressure_measured_pa"] = psm;
  out["supply_power_w"] = power;
  out["supply_flow_m3ps"] = flow;
  out["roll_rad"] = roll;
  out["pitch_rad"] = pitch;
  out["s_ref_applied_m"] = applied;
  out["state"] = state;
  out["faults"] = faults;
  out["status"] = std::string(to_string(st));
  out["failed_at"] = failed;
  const SupervisorReport& rep = summary.report;
  py::dict events;
  events["clamp_position"] = py::make_tuple(rep.clamp_position[0], rep.clamp_position[1]);
  events["clamp_velocity"] = py::make_tuple(rep.clamp_velocity[0], rep.clamp_velocity[1]);
  events["clamp_acceleration"] = py::make_tuple(rep.clamp_acceleration[0], rep.clamp_acceleration[1]);
  events["reference_rejected"] = rep.reference_rejected;
  events["final_state"] = std::string(to_string(rep.state));
  events["faults"] = rep.faults;
  out["events"] = events;
  return out;
}

// A choice key of [simulation] as a property: its strings and its check are the configuration table's.
std::function<std::string(const SimulationParams&)> choice_get(const std::string& key) {
  return [key](const SimulationParams& p) {
    config::ConfigParams c;
    c.system.simulation = p;
    return config::find_field(key)->get(c).text;
  };
}
std::function<void(SimulationParams&, const std::string&)> choice_set(const std::string& key) {
  return [key](SimulationParams& p, const std::string& v) {
    config::ConfigParams c;
    c.system.simulation = p;
    if (const ConfigError e = config::assign(c, key, config::Node::of_text(v))) throw py::value_error(e.what());
    p = c.system.simulation;
  };
}

void bind_params(py::module_& mod) {
  py::class_<SensorParams>(mod, "SensorParams")
      .def(py::init<>())
      .def_readwrite("displacement_resolution_m", &SensorParams::displacement_resolution_m)
      .def_readwrite("displacement_noise_m", &SensorParams::displacement_noise_m)
      .def_readwrite("displacement_offset_m", &SensorParams::displacement_offset_m)
      .def_readwrite("pressure_resolution_pa", &SensorParams::pressure_resolution_pa)
      .def_readwrite("pressure_noise_pa", &SensorParams::pressure_noise_pa)
      .def_readwrite("pressure_offset_pa", &SensorParams::pressure_offset_pa);
  py::class_<SimulationParams>(mod, "SimulationParams")
      .def(py::init<>())
      .def_readwrite("plant_substeps", &SimulationParams::plant_substeps)
      .def_readwrite("seed", &SimulationParams::seed)
      .def_property("mechanism_update", choice_get("simulation.mechanism_update"), choice_set("simulation.mechanism_update"))
      .def_property("integrator", choice_get("simulation.integrator"), choice_set("simulation.integrator"));
}

void bind_simulator(py::module_& mod) {
  py::class_<Simulator>(mod, "Simulator", "C++ Simulator (cpp/sim/simulator.hpp): the true plant and the supervised "
                                          "controller on its own model, validated together.")
      .def(py::init([](const MechanismParams& mp, const HydraulicParams& hp, const PlantTruth& truth,
                       const ControllerParams& cp, const SensorParams& sp, const SimulationParams& simp,
                       const SupervisorParams& supp) {
        Simulator sim;
        if (ConfigError e = sim.configure(system_of(mp, hp, truth, cp, sp, simp, supp))) throw py::value_error(e.what());
        return sim;
      }))
      .def_property_readonly("plant", &Simulator::plant, py::return_value_policy::reference_internal)
      .def_property_readonly("controller", &Simulator::controller, py::return_value_policy::reference_internal)
      .def_property_readonly("dt_s", [](const Simulator& s) { return s.controller().dt_s(); })
      .def_property_readonly("park_lengths", [](const Simulator& s) { return s.supervisor().park_lengths(); })
      .def_property_readonly("supervisor_params", [](const Simulator& s) { return s.supervisor().params(); },
                             "The supervisor's parameters as validated (soft limits resolved from the workspace)")
      .def("run", &run_closed_loop, py::arg("s_ref"), py::arg("s_ref_dot"), py::arg("s_ref_ddot"),
           py::arg("start") = "engaged",
           "C++ simulate(): the closed loop on the reference; every row of every channel written")
      .def(
          "run_open_loop",
          [](const Simulator& sim, const Array& valve, const Vector2& s0) {
            const py::ssize_t n = count(valve);
            const double* u = rows(valve, n, 2, "valve");
            if (!s0.allFinite()) throw py::value_error("s0 must be finite");
            Array s({n, py::ssize_t(2)}), sdot({n, py::ssize_t(2)}), force({n, py::ssize_t(2)}),
                pressure({n, py::ssize_t(4)}), power(n), flow(n);
            OpenLoopLog log;
            log.s_m = s.mutable_data(), log.s_dot_mps = sdot.mutable_data(), log.force_n = force.mutable_data();
            log.pressure_pa = pressure.mutable_data(), log.supply_power_w = power.mutable_data();
            log.supply_flow_m3ps = flow.mutable_data();
            int failed = -1;
            Status st;
            {
              py::gil_scoped_release release;
              st = simulate_open_loop(sim, static_cast<int>(n), u, s0, log, &failed);
            }
            py::dict out;
            out["s_m"] = s;
            out["s_dot_mps"] = sdot;
            out["force_n"] = force;
            out["pressure_pa"] = pressure;
            out["supply_power_w"] = power;
            out["supply_flow_m3ps"] = flow;
            out["status"] = std::string(to_string(st));
            out["failed_at"] = failed;
            return out;
          },
          py::arg("valve"), py::arg("s0_m"),
          "C++ simulate_open_loop: the plant alone under valve commands (N, 2) from rest at s0; every row written "
          "(NaN from a failed sample on).");
}

void bind_batch(py::module_& mod) {
  mod.def(
      "simulate_batch",
      [](const MechanismParams& mp, const HydraulicParams& hp, const ControllerParams& cp, const SupervisorParams& supp,
         const SimulationParams& simp, const std::vector<PlantTruth>& truths, const std::vector<SensorParams>& sensors,
         const std::vector<std::uint64_t>& seeds, const Array& s_ref, const Array& sd, const Array& sdd) {
        const std::size_t m = truths.size();
        if (sensors.size() != m || seeds.size() != m)
          throw py::value_error("truths, sensors and seeds must have the same length");
        const py::ssize_t n = count(s_ref);
        const double* r = rows(s_ref, n, 2, "s_ref");
        const double* rd = rows(sd, n, 2, "s_ref_dot");
        const double* rdd = rows(sdd, n, 2, "s_ref_ddot");
        std::vector<SystemParams> systems(m);
        for (std::size_t i = 0; i < m; ++i) {
          systems[i] = system_of(mp, hp, truths[i], cp, sensors[i], simp, supp);
          systems[i].simulation.seed = seeds[i];
        }
        std::vector<SimulationSummary> sum(m);
        std::vector<Status> st(m);
        std::vector<ConfigError> err(m);
        {
          py::gil_scoped_release release;
          simulate_batch(systems.data(), static_cast<int>(m), static_cast<int>(n), r, rd, rdd, sum.data(), st.data(),
                         err.data());
        }
        const auto mm = static_cast<py::ssize_t>(m);
        Array rms({mm, py::ssize_t(2)}), mx({mm, py::ssize_t(2)}), srms({mm, py::ssize_t(2)}), smx({mm, py::ssize_t(2)}),
            peak(mm), power(mm);
        py::array_t<std::int32_t> engaged(mm), failed(mm);
        py::array_t<std::uint32_t> faults(mm);
        py::list status, final_state, error;
        for (std::size_t i = 0; i < m; ++i) {
          const SimulationSummary& u = sum[i];
          const Vector2 e = u.tracking_rms_m();
          rms.mutable_data()[2 * i] = e(0), rms.mutable_data()[2 * i + 1] = e(1);
          mx.mutable_data()[2 * i] = u.tracking_max_m(0), mx.mutable_data()[2 * i + 1] = u.tracking_max_m(1);
          const Vector2 es = u.servo_rms_m();
          srms.mutable_data()[2 * i] = es(0), srms.mutable_data()[2 * i + 1] = es(1);
          smx.mutable_data()[2 * i] = u.servo_max_m(0), smx.mutable_data()[2 * i + 1] = u.servo_max_m(1);
          peak.mutable_data()[i] = u.peak_pressure_pa;
          power.mutable_data()[i] = u.mean_supply_power_w();
          engaged.mutable_data()[i] = u.engaged_samples;
          failed.mutable_data()[i] = u.failed_at;
          faults.mutable_data()[i] = u.report.faults;
          status.append(std::string(to_string(st[i])));
          final_state.append(std::string(to_string(u.report.state)));
          if (err[i]) error.append(err[i].what());
          else error.append(py::none());
        }
        py::dict out;
        out["tracking_rms_m"] = rms;
        out["tracking_max_m"] = mx;
        out["servo_rms_m"] = srms;
        out["servo_max_m"] = smx;
        out["peak_pressure_pa"] = peak;
        out["mean_supply_power_w"] = power;
        out["engaged_samples"] = engaged;
        out["failed_at"] = failed;
        out["faults"] = faults;
        out["status"] = status;
        out["final_state"] = final_state;
        out["error"] = error;
        return out;
      },
      py::arg("mechanism"), py::arg("hydraulics"), py::arg("controller"), py::arg("supervisor"), py::arg("simulation"),
      py::arg("truths"), py::arg("sensors"), py::arg("seeds"), py::arg("s_ref"), py::arg("s_ref_dot"),
      py::arg("s_ref_ddot"),
      "A batch of closed-loop runs on one reference (n, 2) each, run i with truths[i], sensors[i] and noise seed "
      "seeds[i], kept as their reduced figures (C++ simulate_batch; the GIL is released for the whole batch). "
      "Returns a dict of arrays, one row per run.");
}

}  // namespace

void bind_sim(py::module_& mod) {
  bind_params(mod);
  bind_simulator(mod);
  bind_batch(mod);
}

}  // namespace loadersim::bindings
