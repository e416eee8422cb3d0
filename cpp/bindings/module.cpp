// Python bindings: loadersim._core. Thin: every loop over samples runs here, in C++, with the GIL released;
// statuses become ValueError at this boundary only, with the sample index and the reason.
// The Python package (python/harness/loadersim) wraps these in the public API.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cstdint>
#include <limits>

#include <cmath>
#include <sstream>
#include <string>

#include "loadersim/controller/governor.hpp"
#include "loadersim/controller/linearize.hpp"
#include "loadersim/kinematics/mechanism.hpp"
#include "loadersim/plant/linearize.hpp"
#include "loadersim/sim/simulator.hpp"

namespace py = pybind11;
using namespace loadersim;

namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

// Shape check of an (N, k) array; `name` appears in the message.
const double* rows(const Array& a, py::ssize_t n, py::ssize_t k, const char* name) {
  if (a.ndim() != 2 || a.shape(0) != n || a.shape(1) != k) {
    std::ostringstream o;
    o << name << " must have shape (" << n << ", " << k << "), got (";
    for (py::ssize_t i = 0; i < a.ndim(); ++i) o << (i ? ", " : "") << a.shape(i);
    o << ")";
    throw py::value_error(o.str());
  }
  const double* p = a.data();
  for (py::ssize_t i = 0; i < n * k; ++i)
    if (!std::isfinite(p[i])) {
      std::ostringstream o;
      o << name << ": sample " << i / k << " is not finite (" << p[i] << ")";
      throw py::value_error(o.str());
    }
  return p;
}

py::ssize_t count(const Array& s) {
  if (s.ndim() != 2 || s.shape(1) != 2) throw py::value_error("s must have shape (N, 2)");
  return s.shape(0);
}

// Runs body(i) for i in [0, n) without the GIL; stops at the first failing sample and raises.
template <class Body>
void for_each_sample(py::ssize_t n, const double* s, Body&& body) {
  py::ssize_t bad = -1;
  Status bad_status = Status::kOk;
  {
    py::gil_scoped_release release;
    for (py::ssize_t i = 0; i < n; ++i) {
      const Status st = body(i);
      if (st != Status::kOk) {
        bad = i;
        bad_status = st;
        break;
      }
    }
  }
  if (bad >= 0) {
    std::ostringstream o;
    o.precision(10);
    o << "sample " << bad;
    if (s != nullptr) o << " (s = [" << s[2 * bad] << ", " << s[2 * bad + 1] << "] m)";
    o << ": " << to_string(bad_status);
    throw py::value_error(o.str());
  }
}

Frame frame_of(const std::string& f) {
  if (f == "base") return Frame::kBase;
  if (f == "platform") return Frame::kPlatform;
  throw py::value_error("frame must be 'base' or 'platform', got '" + f + "'");
}

Vector2 v2(const double* p) { return {p[0], p[1]}; }

// The C++ model. Each call uses its own MechanismData on the stack, so concurrent calls from several Python
// threads (the GIL is released inside) never share scratch memory.
struct Model {
  Mechanism model;
};

template <class Fn>
Array per_sample(const Array& s, std::vector<py::ssize_t> shape, Fn&& fn) {
  const py::ssize_t n = count(s);
  shape.insert(shape.begin(), n);
  Array out(shape);
  const double* sp = s.data();
  double* o = out.mutable_data();
  const py::ssize_t stride = out.size() / std::max<py::ssize_t>(n, 1);
  MechanismData data;
  for_each_sample(n, sp, [&](py::ssize_t i) { return fn(i, v2(sp + 2 * i), o + stride * i, data); });
  return out;
}

void put(const Matrix32& J, double* o) {  // row-major (3, 2)
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 2; ++c) o[2 * r + c] = J(r, c);
}

// The SystemParams a Simulator is configured from, out of the seven sections the bindings receive.
SystemParams system_of(const MechanismParams& mp, const HydraulicParams& hp, const PlantTruth& truth,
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

}  // namespace

PYBIND11_MODULE(_core, mod) {
  mod.doc() = "loadersim C++ core (kinematics and dynamics of the 2-DOF cab platform)";
  mod.attr("__version__") = LOADERSIM_VERSION;

  py::class_<RockerBodyParams>(mod, "RockerBodyParams")
      .def(py::init<>())
      .def_readwrite("mass_kg", &RockerBodyParams::mass_kg)
      .def_readwrite("com_m", &RockerBodyParams::com_m)
      .def_readwrite("inertia_kgm2", &RockerBodyParams::inertia_kgm2);
  py::class_<ActuatorBodyParams>(mod, "ActuatorBodyParams")
      .def(py::init<>())
      .def_readwrite("mass_kg", &ActuatorBodyParams::mass_kg)
      .def_readwrite("com_offset_m", &ActuatorBodyParams::com_offset_m)
      .def_readwrite("transverse_inertia_kgm2", &ActuatorBodyParams::transverse_inertia_kgm2);

  py::class_<MechanismParams>(mod, "MechanismParams")
      .def(py::init<>())
      .def_static("defaults", &MechanismParams::defaults)
      .def_readwrite("A1", &MechanismParams::A1)
      .def_readwrite("B1", &MechanismParams::B1)
      .def_readwrite("A2", &MechanismParams::A2)
      .def_readwrite("A3", &MechanismParams::A3)
      .def_readwrite("B2", &MechanismParams::B2)
      .def_readwrite("B3", &MechanismParams::B3)
      .def_readwrite("C4", &MechanismParams::C4)
      .def_readwrite("A4", &MechanismParams::A4)
      .def_readwrite("platform_mass_kg", &MechanismParams::platform_mass_kg)
      .def_readwrite("platform_com_m", &MechanismParams::platform_com_m)
      .def_readwrite("platform_inertia_kgm2", &MechanismParams::platform_inertia_kgm2)
      .def_readwrite("rocker2", &MechanismParams::rocker2)
      .def_readwrite("rocker3", &MechanismParams::rocker3)
      .def_readwrite("cylinder1", &MechanismParams::cylinder1)
      .def_readwrite("piston1", &MechanismParams::piston1)
      .def_readwrite("cylinder4", &MechanismParams::cylinder4)
      .def_readwrite("piston4", &MechanismParams::piston4)
      .def_readwrite("gravity_mps2", &MechanismParams::gravity_mps2)
      .def_readwrite("workspace_roll_max_rad", &MechanismParams::workspace_roll_max_rad)
      .def_readwrite("workspace_pitch_max_rad", &MechanismParams::workspace_pitch_max_rad)
      .def_readwrite("end_stop_min_m", &MechanismParams::end_stop_min_m)
      .def_readwrite("end_stop_max_m", &MechanismParams::end_stop_max_m);

  py::class_<Model>(mod, "Model", "C++ Mechanism (validated, constant) with its preallocated MechanismData.")
      .def(py::init<>())
      .def(
          "configure",
          [](Model& m, const MechanismParams& p) -> py::object {
            const ConfigError e = m.model.configure(p);
            if (e.ok()) return py::none();
            return py::make_tuple(e.field, e.message);
          },
          "Validate and adopt params. Returns None, or (field, message) and leaves the model unchanged.")
      .def_property_readonly("params", [](const Model& m) { return m.model.params(); })
      .def_property_readonly("neutral_lengths", [](const Model& m) { return m.model.neutral_lengths(); })
      .def_property_readonly("workspace_lengths", [](const Model& m) { return m.model.workspace_lengths(); })
      .def("forward",
           [](Model& m, const Array& s) {
             const py::ssize_t n = count(s);
             Array roll(n), pitch(n), R({n, py::ssize_t(3), py::ssize_t(3)}), origin({n, py::ssize_t(3)});
             double *pr = roll.mutable_data(), *pp = pitch.mutable_data(), *pR = R.mutable_data(),
                    *po = origin.mutable_data();
             const double* sp = s.data();
             MechanismData data;
             for_each_sample(n, sp, [&](py::ssize_t i) {
               const Status st = forward(m.model, data, v2(sp + 2 * i));
               if (st != Status::kOk) return st;
               pr[i] = data.roll_rad;
               pp[i] = data.pitch_rad;
               for (int r = 0; r < 3; ++r) {
                 for (int c = 0; c < 3; ++c) pR[9 * i + 3 * r + c] = data.R(r, c);
                 po[3 * i + r] = data.origin(r);
               }
               return st;
             });
             return py::make_tuple(roll, pitch, R, origin);
           })
      .def("joints",
           [](Model& m, const Array& s) {
             // (N, 4, 3): B1, B2, B3, C4 in the base frame, for drawings
             return per_sample(s, {4, 3}, [&](py::ssize_t, const Vector2& si, double* o, MechanismData& data) {
               const Status st = forward(m.model, data, si);
               const Vector3* pts[] = {&data.B1, &data.B2, &data.B3, &data.C4};
               for (int k = 0; k < 4; ++k)
                 for (int r = 0; r < 3; ++r) o[3 * k + r] = (*pts[k])(r);
               return st;
             });
           })
      .def("inverse",
           [](Model& m, const Array& roll, const Array& pitch) {
             if (roll.ndim() != 1 || pitch.ndim() != 1 || roll.shape(0) != pitch.shape(0))
               throw py::value_error("roll and pitch must be 1-D arrays of the same length");
             const py::ssize_t n = roll.shape(0);
             Array out({n, py::ssize_t(2)});
             const double *pr = roll.data(), *pp = pitch.data();
             double* o = out.mutable_data();
             py::ssize_t bad = -1;
             Status bad_st = Status::kOk;
             MechanismData data;
             {
               py::gil_scoped_release release;
               for (py::ssize_t i = 0; i < n; ++i) {
                 const Status st = inverse(m.model, data, pr[i], pp[i]);
                 if (st != Status::kOk) {
                   bad = i;
                   bad_st = st;
                   break;
                 }
                 o[2 * i] = data.s.x();
                 o[2 * i + 1] = data.s.y();
               }
             }
             if (bad >= 0) {
               std::ostringstream e;
               e.precision(10);
               e << "sample " << bad << " (roll = " << pr[bad] << " rad, pitch = " << pp[bad]
                 << " rad): " << to_string(bad_st);
               throw py::value_error(e.str());
             }
             return out;
           })
      .def("angular_jacobian",
           [](Model& m, const Array& s, const std::string& frame) {
             const Frame f = frame_of(frame);
             return per_sample(s, {3, 2}, [&](py::ssize_t, const Vector2& si, double* o, MechanismData& data) {
               const Status st = jacobians(m.model, data, si);
               put(angular_jacobian(data, f), o);
               return st;
             });
           })
      .def("point_jacobian",
           [](Model& m, const Array& s, const Vector3& r_p) {
             if (!r_p.allFinite()) throw py::value_error("r_p must be finite");
             return per_sample(s, {3, 2}, [&](py::ssize_t, const Vector2& si, double* o, MechanismData& data) {
               const Status st = jacobians(m.model, data, si);
               put(point_jacobian(data, r_p), o);
               return st;
             });
           })
      .def("inverse_velocity",
           [](Model& m, const Array& s, const Array& w, const std::string& frame) {
             const Frame f = frame_of(frame);
             const double* wp = rows(w, count(s), 2, "omega_xy");
             return per_sample(s, {2}, [&](py::ssize_t i, const Vector2& si, double* o, MechanismData& data) {
               const Status st = inverse_velocity(m.model, data, si, v2(wp + 2 * i), f);
               o[0] = data.s_dot.x();
               o[1] = data.s_dot.y();
               return st;
             });
           })
      .def(
          "integrate_inverse_velocity",
          [](Model& m, const Vector2& s0, const Array& w, double dt, const std::string& frame) {
            // s(t) from s0 under the prescribed platform rates (omega_x, omega_y) of (3.3): classical RK4 per
            // step, the rates linear between samples. Returns (s (N, 2), s_dot (N, 2)); s_dot[k] = (3.3) at s[k].
            const Frame f = frame_of(frame);
            if (!s0.allFinite()) throw py::value_error("s0 must be finite");
            if (!(std::isfinite(dt) && dt > 0)) throw py::value_error("dt_s must be positive");
            if (w.ndim() != 2 || w.shape(1) != 2) throw py::value_error("omega_xy must have shape (N, 2)");
            const py::ssize_t n = w.shape(0);
            const double* wp = rows(w, n, 2, "omega_xy");
            Array s({n, py::ssize_t{2}}), sd({n, py::ssize_t{2}});
            double* ps = s.mutable_data();
            double* pd = sd.mutable_data();
            py::ssize_t bad = -1;
            Status bad_st = Status::kOk;
            Vector2 bad_s = s0;
            {
              py::gil_scoped_release release;
              MechanismData data;
              Vector2 x = s0;
              auto rate = [&](const Vector2& at, const Vector2& om, Vector2& out) {
                const Status st = inverse_velocity(m.model, data, at, om, f);
                out = data.s_dot;
                return st;
              };
              for (py::ssize_t k = 0; k < n && bad < 0; ++k) {
                ps[2 * k] = x.x(), ps[2 * k + 1] = x.y();
                const Vector2 w0 = v2(wp + 2 * k);
                const Vector2 w1 = k + 1 < n ? v2(wp + 2 * (k + 1)) : w0;
                const Vector2 wm = 0.5 * (w0 + w1);
                Vector2 k1, k2, k3, k4;
                Status st = rate(x, w0, k1);
                pd[2 * k] = k1.x(), pd[2 * k + 1] = k1.y();
                if (st == Status::kOk) st = rate(x + 0.5 * dt * k1, wm, k2);
                if (st == Status::kOk) st = rate(x + 0.5 * dt * k2, wm, k3);
                if (st == Status::kOk) st = rate(x + dt * k3, w1, k4);
                if (st != Status::kOk) {
                  bad = k, bad_st = st, bad_s = x;
                  break;
                }
                x += dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
              }
            }
            if (bad >= 0) {
              std::ostringstream o;
              o.precision(10);
              o << "sample " << bad << " (s = [" << bad_s.x() << ", " << bad_s.y() << "] m): " << to_string(bad_st);
              throw py::value_error(o.str());
            }
            return py::make_tuple(s, sd);
          },
          py::arg("s0"), py::arg("omega_xy"), py::arg("dt_s"), py::arg("frame") = "platform")
      .def("inverse_dynamics",
           [](Model& m, const Array& s, const Array& sd, const Array& sdd) {
             const double* a = rows(sd, count(s), 2, "s_dot");
             const double* b = rows(sdd, count(s), 2, "s_ddot");
             return per_sample(s, {2}, [&](py::ssize_t i, const Vector2& si, double* o, MechanismData& data) {
               const Status st = inverse_dynamics(m.model, data, si, v2(a + 2 * i), v2(b + 2 * i));
               o[0] = data.F.x();
               o[1] = data.F.y();
               return st;
             });
           })
      .def("forward_dynamics",
           [](Model& m, const Array& s, const Array& sd, const Array& F) {
             const double* a = rows(sd, count(s), 2, "s_dot");
             const double* b = rows(F, count(s), 2, "F");
             return per_sample(s, {2}, [&](py::ssize_t i, const Vector2& si, double* o, MechanismData& data) {
               const Status st = forward_dynamics(m.model, data, si, v2(a + 2 * i), v2(b + 2 * i));
               o[0] = data.s_ddot.x();
               o[1] = data.s_ddot.y();
               return st;
             });
           })
      .def("mass_matrix",
           [](Model& m, const Array& s) {
             return per_sample(s, {2, 2}, [&](py::ssize_t, const Vector2& si, double* o, MechanismData& data) {
               const Status st = inverse_dynamics(m.model, data, si, Vector2::Zero(), Vector2::Zero());
               o[0] = data.M(0, 0);
               o[1] = data.M(0, 1);
               o[2] = data.M(1, 0);
               o[3] = data.M(1, 1);
               return st;
             });
           })
      .def("motion",
           [](Model& m, const Array& s, const Array& sd, const Array& sdd) {
             // (N, 6, 3): omega, epsilon, v_origin, a_origin, v_com, a_com (base frame)
             const double* a = rows(sd, count(s), 2, "s_dot");
             const double* b = rows(sdd, count(s), 2, "s_ddot");
             return per_sample(s, {6, 3}, [&](py::ssize_t i, const Vector2& si, double* o, MechanismData& data) {
               const Status st = motion(m.model, data, si, v2(a + 2 * i), v2(b + 2 * i));
               const Vector3* v[] = {&data.omega,    &data.epsilon, &data.v_origin,
                                     &data.a_origin, &data.v_com,   &data.a_com};
               for (int k = 0; k < 6; ++k)
                 for (int r = 0; r < 3; ++r) o[3 * k + r] = (*v[k])(r);
               return st;
             });
           });

  // ---- hydraulics, controller, supervisor, sensors, simulation ----------------------------------------------
  py::class_<ValveParams>(mod, "ValveParams")
      .def(py::init<>())
      .def_readwrite("rated_flow_m3ps", &ValveParams::rated_flow_m3ps)
      .def_readwrite("rated_drop_pa", &ValveParams::rated_drop_pa)
      .def_readwrite("bandwidth_hz", &ValveParams::bandwidth_hz)
      .def_readwrite("damping", &ValveParams::damping)
      .def_readwrite("lap", &ValveParams::lap)
      .def_readwrite("null_leakage_m3ps_pa", &ValveParams::null_leakage_m3ps_pa)
      .def_readwrite("laminar_drop_pa", &ValveParams::laminar_drop_pa);
  py::class_<CylinderParams>(mod, "CylinderParams")
      .def(py::init<>())
      .def_readwrite("bore_m", &CylinderParams::bore_m)
      .def_readwrite("rod_m", &CylinderParams::rod_m)
      .def_readwrite("dead_volume_cap_m3", &CylinderParams::dead_volume_cap_m3)
      .def_readwrite("dead_volume_rod_m3", &CylinderParams::dead_volume_rod_m3)
      .def_readwrite("internal_leakage_m3ps_pa", &CylinderParams::internal_leakage_m3ps_pa)
      .def_readwrite("viscous_nspm", &CylinderParams::viscous_nspm)
      .def_readwrite("coulomb_n", &CylinderParams::coulomb_n)
      .def_readwrite("static_n", &CylinderParams::static_n)
      .def_readwrite("stribeck_velocity_mps", &CylinderParams::stribeck_velocity_mps)
      .def_readwrite("friction_smoothing_mps", &CylinderParams::friction_smoothing_mps)
      .def_readwrite("end_stop_stiffness_npm", &CylinderParams::end_stop_stiffness_npm)
      .def_readwrite("end_stop_damping_nspm", &CylinderParams::end_stop_damping_nspm)
      .def_readwrite("cushion_length_m", &CylinderParams::cushion_length_m)
      .def_readwrite("cushion_damping_nspm", &CylinderParams::cushion_damping_nspm);
  py::class_<SupplyParams>(mod, "SupplyParams")
      .def(py::init<>())
      .def_readwrite("supply_pressure_pa", &SupplyParams::supply_pressure_pa)
      .def_readwrite("tank_pressure_pa", &SupplyParams::tank_pressure_pa)
      .def_readwrite("relief_pressure_pa", &SupplyParams::relief_pressure_pa)
      .def_readwrite("relief_gain_m3ps_pa", &SupplyParams::relief_gain_m3ps_pa)
      .def_readwrite("vapour_pressure_pa", &SupplyParams::vapour_pressure_pa)
      .def_readwrite("bulk_modulus_pa", &SupplyParams::bulk_modulus_pa);
  py::class_<HydraulicParams>(mod, "HydraulicParams")
      .def(py::init<>())
      .def_readwrite("valve", &HydraulicParams::valve)
      .def_readwrite("cylinder", &HydraulicParams::cylinder)
      .def_readwrite("supply", &HydraulicParams::supply);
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
  py::class_<PlantTruth>(mod, "PlantTruth", "How the true plant differs from the rig described (plant/truth.hpp)")
      .def(py::init<>())
      .def_readwrite("payload", &PlantTruth::payload)
      .def_readwrite("bulk_modulus", &PlantTruth::bulk_modulus)
      .def_readwrite("valve_gain", &PlantTruth::valve_gain)
      .def_readwrite("friction", &PlantTruth::friction)
      .def_readwrite("supply_pressure", &PlantTruth::supply_pressure)
      .def_readwrite("valve_bandwidth", &PlantTruth::valve_bandwidth)
      .def_readwrite("displacement_offset_m", &PlantTruth::displacement_offset_m)
      .def("plant_nominal", &PlantTruth::plant_nominal)
      .def("nominal", &PlantTruth::nominal);
  mod.def(
      "apply_truth",
      [](const PlantTruth& t, MechanismParams m, HydraulicParams h) {
        if (ConfigError e = apply_truth(t, m, h)) throw py::value_error(e.what());
        return py::make_tuple(m, h);
      },
      py::arg("truth"), py::arg("mechanism"), py::arg("hydraulics"),
      "The true plant's (MechanismParams, HydraulicParams): the nominal ones scaled by the truth's factors.");
  // The C++ pid_update run over sequences, for checking the python-control model against the real code.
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
        const double *pr = r.data(), *py_ = y.data(), *pf = ff.data();
        double *pu = u.mutable_data(), *pv = v.mutable_data();
        py::ssize_t bad = -1;
        {
          py::gil_scoped_release release;
          PidState st;
          for (py::ssize_t k = 0; k < n; ++k) {
            const PidOutput o = pid_update(g, st, pr[k], py_[k], dt_s, pf[k]);
            if (!o.ok) {
              bad = k;
              break;
            }
            pu[k] = o.u;
            pv[k] = o.v;
          }
        }
        if (bad >= 0) throw py::value_error("sample " + std::to_string(bad) + ": non-finite input refused");
        return py::make_tuple(u, v);
      },
      py::arg("gains"), py::arg("r"), py::arg("y"), py::arg("dt_s"), py::arg("ff"),
      "Runs pid_update over r[k], y[k], ff[k] from a fresh state; returns (u, v): saturated and unsaturated "
      "outputs.");
  py::class_<AxisGains>(mod, "AxisGains")
      .def(py::init<>())
      .def_readwrite("position", &AxisGains::position)
      .def_readwrite("force_gain_per_n", &AxisGains::force_gain_per_n)
      .def_readwrite("flow_ff_gain", &AxisGains::flow_ff_gain)
      .def_readwrite("id_ff_gain", &AxisGains::id_ff_gain);
  py::class_<ControllerParams>(mod, "ControllerParams")
      .def(py::init<>())
      .def_static("defaults", &ControllerParams::defaults)
      .def_readwrite("rate_hz", &ControllerParams::rate_hz)
      .def_readwrite("axis", &ControllerParams::axis)
      .def_readwrite("feedforward", &ControllerParams::feedforward)
      .def_readwrite("flow_feedforward", &ControllerParams::flow_feedforward)
      .def_readwrite("id_feedforward", &ControllerParams::id_feedforward)
      .def_readwrite("force_limit_fraction", &ControllerParams::force_limit_fraction)
      .def_readwrite("min_valve_drop_pa", &ControllerParams::min_valve_drop_pa);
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
      .def_property(
          "mechanism_update",
          [](const SimulationParams& p) {
            return std::string(p.mechanism_update == MechanismUpdate::kEveryStage ? "every_stage" : "every_step");
          },
          [](SimulationParams& p, const std::string& v) {
            if (v == "every_stage") p.mechanism_update = MechanismUpdate::kEveryStage;
            else if (v == "every_step") p.mechanism_update = MechanismUpdate::kEveryStep;
            else throw py::value_error("simulation.mechanism_update: must be 'every_step' or 'every_stage', got '" + v + "'");
          })
      .def_property(
          "integrator",
          [](const SimulationParams& p) {
            return std::string(p.integrator == Integrator::kRk4 ? "rk4" : "rk3_exact_spool");
          },
          [](SimulationParams& p, const std::string& v) {
            if (v == "rk4") p.integrator = Integrator::kRk4;
            else if (v == "rk3_exact_spool") p.integrator = Integrator::kRk3ExactSpool;
            else throw py::value_error("simulation.integrator: must be 'rk3_exact_spool' or 'rk4', got '" + v + "'");
          });
  py::class_<SupervisorParams>(mod, "SupervisorParams")
      .def(py::init<>())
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

  mod.def(
      "govern_reference",
      [](const Array& s_d, const Array& v_d, const Array& a_d, const Vector2& s_min, const Vector2& s_max,
         const Vector2& v_max, const Vector2& a_max, double dt, const Vector2& a_rest, const Vector2& a_drop) {
        // The supervisor's pass-through governor (governor.hpp) over a whole reference, both axes. It starts on
        // the first sample, passing it through, when that sample is inside the limits; otherwise at rest on it
        // (clamped into the stroke), governing. Returns (s, v, a (N, 2), acted (N, 2) GovernorActed masks).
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
        if (n == 0) return py::make_tuple(s, v, a, acted);
        double *os = s.mutable_data(), *ov = v.mutable_data(), *oa = a.mutable_data();
        std::int32_t* oc = acted.mutable_data();
        {
          py::gil_scoped_release release;
          for (int i = 0; i < 2; ++i) {
            const GovernorLimits lim{s_min(i), s_max(i), v_max(i), a_max(i), a_rest(i), a_drop(i)};
            const int broken = limits_broken(ps[i], pv[i], pa[i], lim);  // track_reference's own test
            TrackState st = broken == 0 ? TrackState{ps[i], pv[i], pa[i], true}
                                        : TrackState{std::clamp(ps[i], s_min(i), s_max(i)), 0.0, 0.0, false};
            os[i] = st.s, ov[i] = st.v, oa[i] = st.a;
            oc[i] = broken == 0 ? 0 : kGoverning | broken;
            for (py::ssize_t k = 1; k < n; ++k) {
              const py::ssize_t j = 2 * k + i;
              oc[j] = track_reference(st, ps[j], pv[j], pa[j], lim, dt);
              os[j] = st.s, ov[j] = st.v, oa[j] = st.a;
            }
          }
        }
        return py::make_tuple(s, v, a, acted);
      },
      py::arg("s_d"), py::arg("v_d"), py::arg("a_d"), py::arg("s_min"), py::arg("s_max"), py::arg("v_max"),
      py::arg("a_max"), py::arg("dt_s"),
      py::arg("a_rest") = Vector2::Constant(std::numeric_limits<double>::infinity()),
      py::arg("a_drop") = Vector2::Zero(),
      "Pass-through reference governor (cpp/controller/governor.hpp) over N samples of both axes.");

  // ---- the true plant and the controller's model, side by side ---------------------------------------------
  auto axis_index = [](int i) {
    if (i != 0 && i != 1) throw py::value_error("axis must be 0 (actuator 1) or 1 (actuator 4), got " + std::to_string(i));
    return i;
  };
  py::class_<Plant>(mod, "Plant", "The true plant (cpp/plant/plant.hpp) as the Simulator holds it.")
      .def_property_readonly("hydraulics", [](const Plant& p) { return p.params(); })
      .def_property_readonly("mechanism_params", [](const Plant& p) { return p.mechanism().params(); })
      .def_property_readonly("area_cap_m2", [](const Plant& p) { return p.area_cap_m2(); })
      .def_property_readonly("area_rod_m2", [](const Plant& p) { return p.area_rod_m2(); })
      .def_property_readonly("stroke_m", [](const Plant& p) { return p.stroke_m(); })
      .def_property_readonly("retracted_length_m", [](const Plant& p) { return p.retracted_length_m(); })
      .def_property_readonly("valve_gain", [](const Plant& p) { return p.valve_gain(); },
                             "Kv per metering land (2), m³/(s·√Pa)")
      .def("volumes", [=](const Plant& p, int i, double s) { return p.volumes(axis_index(i), s); },
           py::arg("axis"), py::arg("s_m"), "(cap, rod) chamber volumes of actuator `axis` at length s, m³")
      .def(
          "rest_state",
          [](const Plant& p, const Vector2& s) {
            PlantState x;
            const Status st = p.rest_state(s, x);
            if (st != Status::kOk) throw py::value_error(std::string("s: the pose cannot be held at rest: ") + to_string(st));
            return x;
          },
          py::arg("s_m"), "The state (12) at rest at lengths s: s, ṡ, pressures (4), spool positions, spool rates")
      .def(
          "derivatives",
          [](const Plant& p, const PlantState& x, const Vector2& valve, bool supply_on) {
            PlantData data;
            PlantInputs in;
            in.valve = valve;
            in.supply_on = supply_on;
            PlantState xd;
            const Status st = derivatives(p, data, x, in, xd);
            if (st != Status::kOk) throw py::value_error(std::string("derivatives: ") + to_string(st));
            return xd;
          },
          py::arg("x"), py::arg("valve"), py::arg("supply_on") = true, "ẋ (12) of the continuous model")
      .def(
          "linearize",
          [](const Plant& p, const PlantState& x, const Vector2& valve, bool supply_on, const std::string& friction,
             bool spool_at_null) {
            LinearizeOptions o;
            o.spool_at_null = spool_at_null;
            if (friction == "full") o.friction = FrictionModel::kFull;
            else if (friction != "viscous") throw py::value_error("friction must be 'viscous' or 'full', got '" + friction + "'");
            PlantInputs in;
            in.valve = valve;
            in.supply_on = supply_on;
            PlantLinearization l;
            const Status st = linearize(p, x, in, o, l);
            if (st != Status::kOk) throw py::value_error(std::string("linearize: ") + to_string(st));
            return py::make_tuple(l.A, l.B, l.C, l.D);
          },
          py::arg("x"), py::arg("valve"), py::arg("supply_on") = true, py::arg("friction") = "viscous",
          py::arg("spool_at_null") = true,
          "(A (12x12), B (12x2), C (4x12), D (4x2)) about state x: outputs s1, s4, F_m1, F_m4 (plant/linearize.hpp)");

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
      .def("axis", [=](const ServoModel& m, int i) { return m.axis(axis_index(i)); }, py::arg("axis"))
      .def_property_readonly("mechanism_params", [](const ServoModel& m) { return m.mechanism().params(); })
      .def_property_readonly("supply_pressure_pa", &ServoModel::supply_pressure_pa)
      .def_property_readonly("tank_pressure_pa", &ServoModel::tank_pressure_pa)
      .def_property_readonly("bulk_modulus_pa", &ServoModel::bulk_modulus_pa)
      .def("volumes", [=](const ServoModel& m, int i, double s) { return m.volumes(axis_index(i), s); },
           py::arg("axis"), py::arg("s_m"), "(cap, rod) chamber volumes at length s, m³")
      .def("natural_frequency_rad",
           [=](const ServoModel& m, int i, double s, double mass) { return m.natural_frequency_rad(axis_index(i), s, mass); },
           py::arg("axis"), py::arg("s_m"), py::arg("mass_kg"), "ωh² = βe/m·(A1²/V1 + A2²/V2), rad/s")
      .def(
          "force_capability_n",
          [=](const ServoModel& m, int i, const Array& force_sign, const Array& v) {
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

  py::class_<Simulator>(mod, "SimulatorCore", "The true plant and the supervised controller on its own model, "
                                              "validated together.")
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
      .def("run",
           [](const Simulator& sim, const Array& s_ref, const Array& sd, const Array& sdd, const std::string& start) {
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
             log.s = s.mutable_data();
             log.s_dot = sdot.mutable_data();
             log.s_measured = sm.mutable_data();
             log.force = force.mutable_data();
             log.force_demand = fd.mutable_data();
             log.force_ff = fff.mutable_data();
             log.valve = valve.mutable_data();
             log.pressure = pressure.mutable_data();
             log.pressure_measured = pm.mutable_data();
             log.supply_pressure_measured = psm.mutable_data();
             log.supply_power = power.mutable_data();
             log.supply_flow = flow.mutable_data();
             log.roll = roll.mutable_data();
             log.pitch = pitch.mutable_data();
             log.s_ref_applied = applied.mutable_data();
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
             out["s"] = s;
             out["s_dot"] = sdot;
             out["s_measured"] = sm;
             out["force"] = force;
             out["force_demand"] = fd;
             out["force_ff"] = fff;
             out["valve"] = valve;
             out["pressure"] = pressure;
             out["pressure_measured"] = pm;
             out["supply_pressure_measured"] = psm;
             out["supply_power"] = power;
             out["supply_flow"] = flow;
             out["roll"] = roll;
             out["pitch"] = pitch;
             out["s_ref_applied"] = applied;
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
           })
      .def("run_open_loop", [](const Simulator& sim, const Array& valve, const Vector2& s0) {
        const py::ssize_t n = count(valve);
        const double* u = valve.data();
        const Plant& plant = sim.plant();
        PlantState x;
        if (plant.rest_state(s0, x) != Status::kOk) throw py::value_error("s0: the pose cannot be held at rest");
        Array s({n, py::ssize_t(2)}), force({n, py::ssize_t(2)}), pressure({n, py::ssize_t(4)}), power(n);
        double *ps = s.mutable_data(), *pf = force.mutable_data(), *pp = pressure.mutable_data(), *pw = power.mutable_data();
        Status st = Status::kOk;
        py::ssize_t failed = -1;
        {
          py::gil_scoped_release release;
          PlantData data;
          PlantInputs in;
          for (py::ssize_t k = 0; k < n; ++k) {
            in.valve = Vector2(u[2 * k], u[2 * k + 1]);
            st = step(plant, data, x, in, sim.controller().dt_s(), sim.params().plant_substeps, sim.params().mechanism_update,
                      sim.params().integrator);
            if (st != Status::kOk) {
              failed = k;
              break;
            }
            for (int i = 0; i < 2; ++i) ps[2 * k + i] = x(state::kS + i), pf[2 * k + i] = data.force_hydraulic(i);
            for (int j = 0; j < 4; ++j) pp[4 * k + j] = x(state::kP + j);
            pw[k] = data.supply_power_w;
          }
        }
        if (failed >= 0) throw py::value_error("sample " + std::to_string(failed) + ": " + to_string(st));
        py::dict out;
        out["s"] = s;
        out["force"] = force;
        out["pressure"] = pressure;
        out["supply_power"] = power;
        return out;
      });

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
