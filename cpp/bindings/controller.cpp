// Bindings of cpp/controller: the PID, the controller's and the supervisor's parameters, the governor, the ServoModel and the Controller.
#include "common.hpp"

#include "loadersim/config/schema.hpp"

#include "loadersim/controller/governor.hpp"
#include "loadersim/controller/linearize.hpp"
#include "loadersim/controller/pid.hpp"
#include "loadersim/controller/servo_model.hpp"
#include "loadersim/controller/supervisor.hpp"

namespace loadersim::bindings {

namespace {

// the PID value type, its linear form and its response (cpp/controller/pid.hpp)
void bind_pid(py::module_& mod) {
  py::class_<PidGains>(mod, "PidGains")
      .def(py::init<>())
      .def_readwrite("kp", &PidGains::kp)
      .def_readwrite("ki", &PidGains::ki)
      .def_readwrite("kd", &PidGains::kd)
      .def_readwrite("tau_s", &PidGains::tau_s)
      .def_readwrite("kt", &PidGains::kt)
      .def_readwrite("u_min", &PidGains::u_min)
      .def_readwrite("u_max", &PidGains::u_max);
  py::class_<PidLinear>(mod, "PidLinear", "pid_linear(): the unsaturated PID as a discrete state space, state "
                                         "[I, D[k-1], y[k-1]], inputs (r, y, ff), output v")
      .def_readonly("A", &PidLinear::A)
      .def_readonly("B", &PidLinear::B)
      .def_readonly("C", &PidLinear::C)
      .def_readonly("D", &PidLinear::D);
  mod.def(
      "pid_linear",
      [](const PidGains& g, double dt_s) {
        if (!g.valid()) throw py::value_error("gains: not valid (finite, kp/ki/kd/kt >= 0, tau_s > 0, u_min < u_max)");
        if (!(std::isfinite(dt_s) && dt_s > 0)) throw py::value_error("dt_s must be positive and finite");
        return pid_linear(g, dt_s);
      },
      py::arg("gains"), py::arg("dt_s"));
  mod.def(
      "pid_response",
      [](const PidGains& g, const Array& r, const Array& y, double dt_s, const Array& ff) {
        if (!g.valid()) throw py::value_error("gains: not valid (finite, kp/ki/kd/kt >= 0, tau_s > 0, u_min < u_max)");
        if (!(std::isfinite(dt_s) && dt_s > 0)) throw py::value_error("dt_s must be positive and finite");
        if (r.ndim() != 1 || y.ndim() != 1 || ff.ndim() != 1 || y.shape(0) != r.shape(0) ||
            ff.shape(0) != r.shape(0))
          throw py::value_error("r, y and ff must be 1-D arrays of the same length");
        const py::ssize_t n = r.shape(0);
        Array u(n), v(n);
        int bad = -1;
        double *pu = u.mutable_data(), *pv = v.mutable_data();
        {
          py::gil_scoped_release release;
          bad = pid_response(g, static_cast<int>(n), r.data(), y.data(), ff.data(), dt_s, pu, pv);
        }
        if (bad >= 0) throw py::value_error("sample " + std::to_string(bad) + ": non-finite input refused");
        return py::make_tuple(u, v);
      },
      py::arg("gains"), py::arg("r"), py::arg("y"), py::arg("dt_s"), py::arg("ff"),
      "C++ pid_response: pid_update over r[k], y[k], ff[k] from a fresh state; returns (u, v), the saturated and "
      "unsaturated outputs.");
}

// the controller's and the supervisor's parameters
void bind_params(py::module_& mod) {
  py::class_<AxisGains>(mod, "AxisGains")
      .def(py::init<>())
      .def_readwrite("position", &AxisGains::position)
      .def_readwrite("force_gain_per_n", &AxisGains::force_gain_per_n)
      .def_readwrite("flow_ff_gain", &AxisGains::flow_ff_gain)
      .def_readwrite("id_ff_gain", &AxisGains::id_ff_gain);
  bind_pair<AxisGains>(mod, "AxisPair");
  auto controller_params = py::class_<ControllerParams>(mod, "ControllerParams")
                               .def(py::init<>())
                               .def_static("defaults", &ControllerParams::defaults)
                               .def_readwrite("rate_hz", &ControllerParams::rate_hz)
                               .def_readwrite("feedforward", &ControllerParams::feedforward)
                               .def_readwrite("flow_feedforward", &ControllerParams::flow_feedforward)
                               .def_readwrite("id_feedforward", &ControllerParams::id_feedforward)
                               .def_readwrite("force_limit_fraction", &ControllerParams::force_limit_fraction)
                               .def_readwrite("min_valve_drop_pa", &ControllerParams::min_valve_drop_pa);
  pair_member(controller_params, "axis", &ControllerParams::axis, "the two axes' gains (items write through)");
  py::class_<SupervisorParams>(mod, "SupervisorParams")
      .def(py::init<>())
      .def_property(
          "soft_limits",
          [](const SupervisorParams& p) {  // spelled as the configuration table spells it
            config::ConfigParams c;
            c.system.supervisor = p;
            return config::find_field("supervisor.soft_limits")->get(c).text;
          },
          [](SupervisorParams& p, const std::string& v) {
            config::ConfigParams c;
            c.system.supervisor = p;
            if (const ConfigError e = config::assign(c, "supervisor.soft_limits", config::Node::of_text(v)))
              throw py::value_error(e.what());
            p = c.system.supervisor;
          })
      .def_readwrite("soft_margin_m", &SupervisorParams::soft_margin_m)
      .def_readwrite("soft_min_m", &SupervisorParams::soft_min_m)
      .def_readwrite("soft_max_m", &SupervisorParams::soft_max_m)
      .def_readwrite("velocity_limit_mps", &SupervisorParams::velocity_limit_mps)
      .def_readwrite("accel_limit_mps2", &SupervisorParams::accel_limit_mps2)
      .def_readwrite("park_accel_at_com_g", &SupervisorParams::park_accel_at_com_g)
      .def_readwrite("park_velocity_mps", &SupervisorParams::park_velocity_mps)
      .def_readwrite("park_jerk_mps3", &SupervisorParams::park_jerk_mps3)
      .def_readwrite("engage_pressure_time_s", &SupervisorParams::engage_pressure_time_s)
      .def_readwrite("engage_speed_mps", &SupervisorParams::engage_speed_mps)
      .def_readwrite("following_error_m", &SupervisorParams::following_error_m)
      .def_readwrite("pressure_limit_pa", &SupervisorParams::pressure_limit_pa)
      .def_readwrite("pressure_max_pa", &SupervisorParams::pressure_max_pa)
      .def_readwrite("pressure_min_pa", &SupervisorParams::pressure_min_pa)
      .def_readwrite("supply_min_pa", &SupervisorParams::supply_min_pa)
      .def_readwrite("displacement_margin_m", &SupervisorParams::displacement_margin_m)
      .def_readwrite("displacement_rate_max_mps", &SupervisorParams::displacement_rate_max_mps)
      .def_readwrite("stuck_samples", &SupervisorParams::stuck_samples)
      .def_readwrite("stuck_valve_min", &SupervisorParams::stuck_valve_min)
      .def_readwrite("overrun_budget_s", &SupervisorParams::overrun_budget_s)
      .def_readwrite("end_stop_overtravel_m", &SupervisorParams::end_stop_overtravel_m);
}

// the reference governor over whole sequences (cpp/controller/governor.hpp)
void bind_governor(py::module_& mod) {
  mod.def(
      "govern_reference",
      [](const Array& s_d, const Array& v_d, const Array& a_d, const Vector2& s_min, const Vector2& s_max,
         const Vector2& v_max, const Vector2& a_max, double dt, const Vector2& a_rest, const Vector2& a_drop) {
        // C++ govern_sequence per axis (its first-sample rule). Returns (s, v, a (N, 2), acted (N, 2) masks).
        const py::ssize_t n = count(s_d);
        const double* ps = rows(s_d, n, 2, "s_d");
        const double* pv = rows(v_d, n, 2, "v_d");
        const double* pa = rows(a_d, n, 2, "a_d");
        if (!(std::isfinite(dt) && dt > 0)) throw py::value_error("dt_s must be positive");
        for (int i = 0; i < 2; ++i)
          if (!(s_min(i) < s_max(i) && v_max(i) > 0 && a_max(i) > 0 && a_drop(i) >= 0 &&
                a_rest(i) - a_drop(i) * v_max(i) * v_max(i) > 0))
            throw py::value_error("governor limits of axis " + std::to_string(i) +
                                  ": need s_min < s_max, positive v_max and a_max, a_drop >= 0 and a positive "
                                  "acceleration envelope at v_max");
        Array s({n, py::ssize_t{2}}), v({n, py::ssize_t{2}}), a({n, py::ssize_t{2}});
        py::array_t<std::int32_t> acted({n, py::ssize_t{2}});
        double *os = s.mutable_data(), *ov = v.mutable_data(), *oa = a.mutable_data();
        std::int32_t* oc = acted.mutable_data();
        {
          py::gil_scoped_release release;
          for (int i = 0; i < 2; ++i)
            govern_sequence(static_cast<int>(n), ps + i, pv + i, pa + i, 2,
                            GovernorLimits{s_min(i), s_max(i), v_max(i), a_max(i), a_rest(i), a_drop(i)}, dt,
                            os + i, ov + i, oa + i, oc + i);
        }
        return py::make_tuple(s, v, a, acted);
      },
      py::arg("s_d"), py::arg("v_d"), py::arg("a_d"), py::arg("s_min"), py::arg("s_max"), py::arg("v_max"),
      py::arg("a_max"), py::arg("dt_s"),
      py::arg("a_rest") = Vector2::Constant(std::numeric_limits<double>::infinity()),
      py::arg("a_drop") = Vector2::Zero(),
      "Pass-through reference governor (cpp/controller/governor.hpp) over N samples of both axes.");
}

// what the controller knows (ServoModel) and the cascade on it (Controller)
void bind_model_and_controller(py::module_& mod) {
  py::class_<ServoAxisModel>(mod, "ServoAxisModel", "What the controller knows of one actuator (servo_model.hpp)")
      .def_readonly("area_cap_m2", &ServoAxisModel::area_cap_m2)
      .def_readonly("area_rod_m2", &ServoAxisModel::area_rod_m2)
      .def_readonly("dead_volume_cap_m3", &ServoAxisModel::dead_volume_cap_m3)
      .def_readonly("dead_volume_rod_m3", &ServoAxisModel::dead_volume_rod_m3)
      .def_readonly("retracted_length_m", &ServoAxisModel::retracted_length_m)
      .def_readonly("stroke_m", &ServoAxisModel::stroke_m)
      .def_readonly("valve_gain", &ServoAxisModel::valve_gain)
      .def_readonly("valve_lap", &ServoAxisModel::valve_lap)
      .def_readonly("valve_bandwidth_hz", &ServoAxisModel::valve_bandwidth_hz)
      .def_readonly("valve_damping", &ServoAxisModel::valve_damping)
      .def_readonly("coulomb_n", &ServoAxisModel::coulomb_n)
      .def_readonly("static_n", &ServoAxisModel::static_n)
      .def_readonly("viscous_nspm", &ServoAxisModel::viscous_nspm)
      .def_readonly("cushion_length_m", &ServoAxisModel::cushion_length_m)
      .def_readonly("stall_push_n", &ServoAxisModel::stall_push_n)
      .def_readonly("stall_pull_n", &ServoAxisModel::stall_pull_n);
  py::class_<ServoModel>(mod, "ServoModel", "What the controller knows of the rig (cpp/controller/servo_model.hpp).")
      .def(py::init([](const MechanismParams& mp, const HydraulicParams& hp) {
             Mechanism mech;
             if (ConfigError e = mech.configure(mp)) throw py::value_error(e.what());
             ServoModel m;
             if (ConfigError e = m.configure(mech, hp)) throw py::value_error(e.what());
             return m;
           }),
           py::arg("mechanism"), py::arg("hydraulics"))
      .def("axis", [](const ServoModel& m, int i) { return m.axis(axis_index(i)); }, py::arg("axis"))
      .def_property_readonly("mechanism_params", [](const ServoModel& m) { return m.mechanism().params(); })
      .def_property_readonly("supply_pressure_pa", &ServoModel::supply_pressure_pa)
      .def_property_readonly("tank_pressure_pa", &ServoModel::tank_pressure_pa)
      .def_property_readonly("bulk_modulus_pa", &ServoModel::bulk_modulus_pa)
      .def("volumes", [](const ServoModel& m, int i, double s) { return m.volumes(axis_index(i), s); },
           py::arg("axis"), py::arg("s_m"), "(cap, rod) chamber volumes at length s, m³")
      .def("natural_frequency_rad",
           [](const ServoModel& m, int i, double s, double mass) { return m.natural_frequency_rad(axis_index(i), s, mass); },
           py::arg("axis"), py::arg("s_m"), py::arg("mass_kg"), "ωh² = βe/m·(A1²/V1 + A2²/V2), rad/s")
      .def(
          "force_capability_n",
          [](const ServoModel& m, int i, const Array& force_sign, const Array& v) {
            axis_index(i);
            if (force_sign.ndim() != 1 || v.ndim() != 1 || force_sign.shape(0) != v.shape(0))
              throw py::value_error("force_sign and v must be 1-D arrays of the same length");
            const py::ssize_t n = v.shape(0);
            Array out(n);
            const double *f = force_sign.data(), *vp = v.data();
            double* o = out.mutable_data();
            for (py::ssize_t k = 0; k < n; ++k) o[k] = m.force_capability_n(i, f[k], vp[k]);
            return out;
          },
          py::arg("axis"), py::arg("force_sign"), py::arg("v_mps"),
          "Force the actuator can give in the direction of force_sign at velocity v, valve fully open, N");

  py::class_<ControllerLinearization>(mod, "ControllerLinearization", "The controller's linear form at rest "
                                                                      "(cpp/controller/linearize.hpp)")
      .def_readonly("dt_s", &ControllerLinearization::dt_s)
      .def_property_readonly("pid", [](const ControllerLinearization& l) { return py::make_tuple(l.pid[0], l.pid[1]); })
      .def_readonly("force_gain_per_n", &ControllerLinearization::force_gain_per_n)
      .def_readonly("id_position", &ControllerLinearization::id_position)
      .def_readonly("id_velocity", &ControllerLinearization::id_velocity)
      .def_readonly("id_acceleration", &ControllerLinearization::id_acceleration)
      .def_readonly("flow_velocity", &ControllerLinearization::flow_velocity)
      .def_readonly("flow_force_rate", &ControllerLinearization::flow_force_rate);
  py::class_<Controller>(mod, "Controller", "The cascade on its ServoModel (cpp/controller/controller.hpp).")
      .def_property_readonly("model", &Controller::model, py::return_value_policy::reference_internal)
      .def_property_readonly("dt_s", &Controller::dt_s)
      .def(
          "linearize",
          [](const Controller& c, const Vector2& s, const Eigen::Vector4d& p) {
            ControllerLinearization l;
            const Status st = linearize(c, s, p, l);
            if (st != Status::kOk) throw py::value_error(std::string("linearize: ") + to_string(st));
            return l;
          },
          py::arg("s_m"), py::arg("p_meas_pa"), "The linear form at rest at lengths s with measured pressures p (4)");
}

}  // namespace

void bind_controller(py::module_& mod) {
  mod.def(
      "fault_names",
      []() {
        std::vector<std::string> v;
        for (int b = 0; b < kFaultBits; ++b) v.emplace_back(fault_name(b));
        return v;
      },
      "The names of the fault word's bits, bit 0 first (C++ fault_name, supervisor.hpp).");
  bind_pid(mod);
  bind_params(mod);
  bind_governor(mod);
  bind_model_and_controller(mod);
}

}  // namespace loadersim::bindings
