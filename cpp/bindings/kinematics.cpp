// Bindings of cpp/kinematics: the mechanism's parameters and its kinematics and dynamics over sample arrays.
#include "common.hpp"

namespace loadersim::bindings {

namespace {

void bind_params(py::module_& mod) {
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

}

// forward and inverse kinematics (3.2), over sample arrays
void bind_mechanism_kinematics(py::class_<Mechanism>& cls) {
  cls.def("forward",
           [](Mechanism& m, const Array& s) {
             const py::ssize_t n = count(s);
             Array roll(n), pitch(n), R({n, py::ssize_t(3), py::ssize_t(3)}), origin({n, py::ssize_t(3)});
             double *pr = roll.mutable_data(), *pp = pitch.mutable_data(), *pR = R.mutable_data(),
                    *po = origin.mutable_data();
             const double* sp = s.data();
             MechanismData data;
             for_each_sample(n, sp, [&](py::ssize_t i) {
               const Status st = forward(m, data, v2(sp + 2 * i));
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
           [](Mechanism& m, const Array& s) {
             // (N, 4, 3): B1, B2, B3, C4 in the base frame, for drawings
             return per_sample(s, {4, 3}, [&](py::ssize_t, const Vector2& si, double* o, MechanismData& data) {
               const Status st = forward(m, data, si);
               const Vector3* pts[] = {&data.B1, &data.B2, &data.B3, &data.C4};
               for (int k = 0; k < 4; ++k)
                 for (int r = 0; r < 3; ++r) o[3 * k + r] = (*pts[k])(r);
               return st;
             });
           })
      .def("inverse",
           [](Mechanism& m, const Array& roll, const Array& pitch) {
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
                 const Status st = inverse(m, data, pr[i], pp[i]);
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
           });
}

// the Jacobians (3.2), (3.4)–(3.5), the inverse velocity (3.3) and its integration
void bind_mechanism_rates(py::class_<Mechanism>& cls) {
  cls.def("angular_jacobian",
           [](Mechanism& m, const Array& s, const std::string& frame) {
             const Frame f = frame_of(frame);
             return per_sample(s, {3, 2}, [&](py::ssize_t, const Vector2& si, double* o, MechanismData& data) {
               const Status st = jacobians(m, data, si);
               put(angular_jacobian(data, f), o);
               return st;
             });
           })
      .def("point_jacobian",
           [](Mechanism& m, const Array& s, const Vector3& r_p) {
             if (!r_p.allFinite()) throw py::value_error("r_p must be finite");
             return per_sample(s, {3, 2}, [&](py::ssize_t, const Vector2& si, double* o, MechanismData& data) {
               const Status st = jacobians(m, data, si);
               put(point_jacobian(data, r_p), o);
               return st;
             });
           })
      .def("inverse_velocity",
           [](Mechanism& m, const Array& s, const Array& w, const std::string& frame) {
             const Frame f = frame_of(frame);
             const double* wp = rows(w, count(s), 2, "omega_xy");
             return per_sample(s, {2}, [&](py::ssize_t i, const Vector2& si, double* o, MechanismData& data) {
               const Status st = inverse_velocity(m, data, si, v2(wp + 2 * i), f);
               o[0] = data.s_dot.x();
               o[1] = data.s_dot.y();
               return st;
             });
           })
      .def(
          "integrate_inverse_velocity",
          [](Mechanism& m, const Vector2& s0, const Array& w, double dt, const std::string& frame) {
            const Frame f = frame_of(frame);
            if (!s0.allFinite()) throw py::value_error("s0 must be finite");
            if (!(std::isfinite(dt) && dt > 0)) throw py::value_error("dt_s must be positive");
            if (w.ndim() != 2 || w.shape(1) != 2) throw py::value_error("omega_xy must have shape (N, 2)");
            const py::ssize_t n = w.shape(0);
            const double* wp = rows(w, n, 2, "omega_xy");
            Array s({n, py::ssize_t{2}}), sd({n, py::ssize_t{2}});
            int bad = -1;
            Vector2 bad_s = s0;
            Status st;
            double *ps = s.mutable_data(), *psd = sd.mutable_data();
            {
              py::gil_scoped_release release;
              MechanismData data;
              st = integrate_inverse_velocity(m, data, s0, static_cast<int>(n), wp, dt, f, ps, psd, &bad, &bad_s);
            }
            if (st != Status::kOk) {
              std::ostringstream o;
              o.precision(10);
              o << "sample " << bad << " (s = [" << bad_s.x() << ", " << bad_s.y() << "] m): " << to_string(st);
              throw py::value_error(o.str());
            }
            return py::make_tuple(s, sd);
          },
          py::arg("s0"), py::arg("omega_xy"), py::arg("dt_s"), py::arg("frame") = "platform");
}

// inverse and forward dynamics by virtual work (3.6–3.7), the mass matrix and the motion of the platform
void bind_mechanism_dynamics(py::class_<Mechanism>& cls) {
  cls.def("inverse_dynamics",
           [](Mechanism& m, const Array& s, const Array& sd, const Array& sdd) {
             const double* a = rows(sd, count(s), 2, "s_dot");
             const double* b = rows(sdd, count(s), 2, "s_ddot");
             return per_sample(s, {2}, [&](py::ssize_t i, const Vector2& si, double* o, MechanismData& data) {
               const Status st = inverse_dynamics(m, data, si, v2(a + 2 * i), v2(b + 2 * i));
               o[0] = data.F.x();
               o[1] = data.F.y();
               return st;
             });
           })
      .def("forward_dynamics",
           [](Mechanism& m, const Array& s, const Array& sd, const Array& F) {
             const double* a = rows(sd, count(s), 2, "s_dot");
             const double* b = rows(F, count(s), 2, "F");
             return per_sample(s, {2}, [&](py::ssize_t i, const Vector2& si, double* o, MechanismData& data) {
               const Status st = forward_dynamics(m, data, si, v2(a + 2 * i), v2(b + 2 * i));
               o[0] = data.s_ddot.x();
               o[1] = data.s_ddot.y();
               return st;
             });
           })
      .def("mass_matrix",
           [](Mechanism& m, const Array& s) {
             return per_sample(s, {2, 2}, [&](py::ssize_t, const Vector2& si, double* o, MechanismData& data) {
               const Status st = inverse_dynamics(m, data, si, Vector2::Zero(), Vector2::Zero());
               o[0] = data.M(0, 0);
               o[1] = data.M(0, 1);
               o[2] = data.M(1, 0);
               o[3] = data.M(1, 1);
               return st;
             });
           })
      .def("motion",
           [](Mechanism& m, const Array& s, const Array& sd, const Array& sdd) {
             // (N, 6, 3): omega, epsilon, v_origin, a_origin, v_com, a_com (base frame)
             const double* a = rows(sd, count(s), 2, "s_dot");
             const double* b = rows(sdd, count(s), 2, "s_ddot");
             return per_sample(s, {6, 3}, [&](py::ssize_t i, const Vector2& si, double* o, MechanismData& data) {
               const Status st = motion(m, data, si, v2(a + 2 * i), v2(b + 2 * i));
               const Vector3* v[] = {&data.omega,    &data.epsilon, &data.v_origin,
                                     &data.a_origin, &data.v_com,   &data.a_com};
               for (int k = 0; k < 6; ++k)
                 for (int r = 0; r < 3; ++r) o[3 * k + r] = (*v[k])(r);
               return st;
             });
           });
}

}  // namespace

void bind_kinematics(py::module_& mod) {
  bind_params(mod);
  py::class_<Mechanism> cls(mod, "Mechanism", "C++ Mechanism (cpp/kinematics/mechanism.hpp): validated, constant; each "
                                        "call uses its own MechanismData, so calls from several threads share no scratch");
  cls.def(py::init<>())
      .def(
          "configure",
          [](Mechanism& m, const MechanismParams& p) -> py::object {
            const ConfigError e = m.configure(p);
            if (e.ok()) return py::none();
            return py::make_tuple(e.field, e.message);
          },
          "Validate and adopt params. Returns None, or (field, message) and leaves the model unchanged.")
      .def_property_readonly("params", [](const Mechanism& m) { return m.params(); })
      .def_property_readonly("neutral_lengths", [](const Mechanism& m) { return m.neutral_lengths(); })
      .def_property_readonly("workspace_lengths", [](const Mechanism& m) { return m.workspace_lengths(); });
  bind_mechanism_kinematics(cls);
  bind_mechanism_rates(cls);
  bind_mechanism_dynamics(cls);
}

}  // namespace loadersim::bindings
