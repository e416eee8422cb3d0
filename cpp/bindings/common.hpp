// Shared by the binding's translation units (one per library: kinematics.cpp, plant.cpp, controller.cpp, sim.cpp):
// array checks that name the argument, the per-sample loop without the GIL, and the opaque pairs. The bindings
// only convert: every algorithm they expose lives in the C++ libraries.
#pragma once

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "loadersim/controller/controller.hpp"
#include "loadersim/hydraulics/params.hpp"
#include "loadersim/kinematics/mechanism.hpp"

// The per-actuator pairs cross as objects that write through ("cfg.controller.axis[0].kp = 1" changes the
// gain), not as list copies.
PYBIND11_MAKE_OPAQUE(std::array<loadersim::AxisGains, 2>)
PYBIND11_MAKE_OPAQUE(std::array<loadersim::ValveParams, 2>)
PYBIND11_MAKE_OPAQUE(std::array<loadersim::CylinderParams, 2>)

namespace loadersim::bindings {

namespace py = pybind11;

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

// Shape check of an (N, k) array; `name` appears in the message.
inline const double* rows(const Array& a, py::ssize_t n, py::ssize_t k, const char* name) {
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

inline py::ssize_t count(const Array& s) {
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

inline Frame frame_of(const std::string& f) {
  if (f == "base") return Frame::kBase;
  if (f == "platform") return Frame::kPlatform;
  throw py::value_error("frame must be 'base' or 'platform', got '" + f + "'");
}

inline Vector2 v2(const double* p) { return {p[0], p[1]}; }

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

inline void put(const Matrix32& J, double* o) {  // row-major (3, 2)
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 2; ++c) o[2 * r + c] = J(r, c);
}

inline int axis_index(int i) {
  if (i != 0 && i != 1) throw py::value_error("axis must be 0 (actuator 1) or 1 (actuator 4), got " + std::to_string(i));
  return i;
}

// A per-actuator pair std::array<T, 2> as a Python sequence of two that writes through: items are references
// into the owner (kept alive), item assignment copies in. Members take a list or tuple of two through
// pair_member's setter.
template <class T>
void bind_pair(py::module_& mod, const char* name) {
  using Pair = std::array<T, 2>;
  auto at = [](Pair& p, py::ssize_t i) -> T& {
    if (i < 0) i += 2;
    if (i < 0 || i > 1) throw py::index_error("index out of range: a pair has items 0 and 1 (actuator 1 and 4)");
    return p[static_cast<std::size_t>(i)];
  };
  py::class_<Pair>(mod, name, "Two items, actuator 1 then actuator 4; items write through to their owner")
      .def(py::init([](const std::vector<T>& v) {
             if (v.size() != 2) throw py::value_error("a pair needs exactly 2 items, got " + std::to_string(v.size()));
             return Pair{v[0], v[1]};
           }),
           py::arg("items"))
      .def("__len__", [](const Pair&) { return 2; })
      .def("__getitem__", at, py::return_value_policy::reference_internal)
      .def("__setitem__", [at](Pair& p, py::ssize_t i, const T& v) { at(p, i) = v; })
      .def("__iter__", [](Pair& p) { return py::make_iterator(p.begin(), p.end()); }, py::keep_alive<0, 1>());
}

// A pair member of C as a property: reads give the pair itself (items write through), writes take a pair or any
// sequence of two items; anything else is refused naming the member.
template <class C, class T>
void pair_member(py::class_<C>& cls, const char* name, std::array<T, 2> C::*member, const char* doc) {
  using Pair = std::array<T, 2>;
  const std::string field = name;
  cls.def_property(
      name,
      py::cpp_function([member](C& c) -> Pair& { return c.*member; }, py::return_value_policy::reference_internal,
                       py::is_method(cls)),
      py::cpp_function(
          [member, field](C& c, const py::object& v) {
            if (py::isinstance<Pair>(v)) {
              c.*member = v.cast<const Pair&>();
              return;
            }
            std::vector<T> items;
            try {
              items = v.cast<std::vector<T>>();
            } catch (const py::cast_error&) {
              throw py::type_error(field + ": needs a pair or a sequence of two " +
                                   py::str(py::type::of<T>().attr("__name__")).cast<std::string>() + " items");
            }
            if (items.size() != 2)
              throw py::value_error(field + ": needs exactly 2 items (actuator 1, actuator 4), got " +
                                    std::to_string(items.size()));
            c.*member = Pair{items[0], items[1]};
          },
          py::is_method(cls)),
      doc);
}

void bind_kinematics(py::module_& mod);
void bind_plant(py::module_& mod);
void bind_controller(py::module_& mod);
void bind_sim(py::module_& mod);
void bind_config(py::module_& mod);
void bind_planner(py::module_& mod);
void bind_live(py::module_& mod);

}  // namespace loadersim::bindings
