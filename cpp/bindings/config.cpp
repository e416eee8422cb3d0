// Bindings of cpp/config: the configuration table, its reader and writer, and the plan section's parameters. A
// Python dict crosses as a config::Node tree (and back); the checks and the messages are the C++ reader's, the
// same ones the controller binary gives for a TOML file.
#include "common.hpp"

#include "loadersim/config/schema.hpp"

namespace loadersim::bindings {
namespace {

using config::ConfigParams;
using config::Field;
using config::FieldType;
using config::Node;

constexpr int kMaxDepth = 16;  // a configuration nests four tables deep; deeper is refused, not recursed into

struct ConfigFileError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::string join(const std::string& prefix, const std::string& key) { return prefix.empty() ? key : prefix + "." + key; }

// A Python value as a document node; `path` names it in errors.
Node to_node(const py::handle& obj, const std::string& path, int depth) {
  if (depth > kMaxDepth) throw ConfigFileError(path + ": nested deeper than " + std::to_string(kMaxDepth) + " levels");
  py::handle v = obj;
  py::object listed;
  if (py::hasattr(v, "tolist") && !py::isinstance<py::str>(v)) {  // numpy arrays and scalars
    listed = v.attr("tolist")();
    v = listed;
  }
  if (py::isinstance<py::bool_>(v)) return Node::of_bool(v.cast<bool>());
  if (py::isinstance<py::int_>(v)) {
    try {
      return Node::of_integer(v.cast<std::int64_t>());
    } catch (const py::cast_error&) {
      return Node::other("an integer beyond 64 bits");  // no TOML file can hold it either
    }
  }
  if (py::isinstance<py::float_>(v)) return Node::of(v.cast<double>());
  if (py::isinstance<py::str>(v)) return Node::of_text(v.cast<std::string>());
  if (py::isinstance<py::dict>(v)) {
    Node t = Node::table();
    for (auto item : v.cast<py::dict>()) {
      if (!py::isinstance<py::str>(item.first))
        throw ConfigFileError(path + ": keys must be strings, got " + py::repr(item.first).cast<std::string>());
      const std::string key = item.first.cast<std::string>();
      t.keys.push_back(key);
      t.items.push_back(to_node(item.second, join(path, key), depth + 1));
    }
    return t;
  }
  if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
    Node a = Node::array();
    std::size_t i = 0;
    for (auto item : v) a.items.push_back(to_node(item, path + "[" + std::to_string(i++) + "]", depth + 1));
    return a;
  }
  static const py::object datetime = py::module_::import("datetime");
  if (py::isinstance(v, datetime.attr("date")) || py::isinstance(v, datetime.attr("time")))
    return Node::other("a date or time");  // as the binary says of a TOML date
  return Node::other(py::repr(v).cast<std::string>().substr(0, 60));
}

py::object to_python(const Node& n) {
  switch (n.type) {
    case Node::Type::kBoolean: return py::bool_(n.boolean);
    case Node::Type::kInteger: return py::int_(n.integer);
    case Node::Type::kReal: return py::float_(n.real);
    case Node::Type::kString: return py::str(n.text);
    case Node::Type::kOther: return py::none();
    case Node::Type::kArray: {
      py::list l;
      for (const Node& x : n.items) l.append(to_python(x));
      return std::move(l);
    }
    case Node::Type::kTable: {
      py::dict d;
      for (std::size_t i = 0; i < n.keys.size(); ++i) d[py::str(n.keys[i])] = to_python(n.items[i]);
      return std::move(d);
    }
  }
  return py::none();
}

void raise(const ConfigError& e) {
  if (e) throw ConfigFileError(e.what());
}

const char* type_name(FieldType t) {
  switch (t) {
    case FieldType::kReal: return "real";
    case FieldType::kReals: return "reals";
    case FieldType::kMatrix3: return "matrix3";
    case FieldType::kInteger: return "integer";
    case FieldType::kBoolean: return "boolean";
    case FieldType::kChoice: return "choice";
  }
  return "?";
}

// A section of ConfigParams as a property that writes through (reads give a reference into the owner).
template <class T>
void section(py::class_<ConfigParams>& cls, const char* name, T& (*member)(ConfigParams&)) {
  cls.def_property(
      name, py::cpp_function([member](ConfigParams& c) -> T& { return member(c); }, py::return_value_policy::reference_internal,
                             py::is_method(cls)),
      py::cpp_function([member](ConfigParams& c, const T& v) { member(c) = v; }, py::is_method(cls)));
}

}  // namespace

void bind_config(py::module_& mod) {
  py::register_exception<ConfigFileError>(mod, "ConfigFileError", PyExc_ValueError);

  py::class_<PlanParams>(mod, "PlanParams", "C++ PlanParams (cpp/planner/params.hpp): the [plan] section")
      .def(py::init([](const py::kwargs& kw) {  // PlanParams(f_gr_hz=6.0, ...): each key checked by the table
             ConfigParams c;
             for (auto item : kw) {
               const std::string key = "plan." + item.first.cast<std::string>();
               raise(config::assign(c, key, to_node(item.second, key, 0)));
             }
             return c.plan;
           }))
      .def_readwrite("f_gr_hz", &PlanParams::f_gr_hz)
      .def_readwrite("filter_order", &PlanParams::filter_order)
      .def_readwrite("zero_phase", &PlanParams::zero_phase)
      .def_readwrite("drift_hz", &PlanParams::drift_hz)
      .def_readwrite("washout_hz", &PlanParams::washout_hz)
      .def_readwrite("roll_scale", &PlanParams::roll_scale)
      .def_readwrite("pitch_scale", &PlanParams::pitch_scale)
      .def_readwrite("velocity_fraction", &PlanParams::velocity_fraction)
      .def_readwrite("accel_fraction", &PlanParams::accel_fraction)
      .def_readwrite("force_fraction", &PlanParams::force_fraction)
      .def_readwrite("lead_in_s", &PlanParams::lead_in_s)
      .def("__copy__", [](const PlanParams& p) { return p; })
      .def(
          "validate", [](const PlanParams& p) { raise(config::validate(p)); },
          "Checks the ranges of the configuration table; raises ConfigFileError naming the key (plan.…).");

  py::class_<LiveParams>(mod, "LiveParams", "C++ LiveParams (cpp/live/live.hpp): the [live] section")
      .def(py::init<>())
      .def("__copy__", [](const LiveParams& p) { return p; })
      .def_readwrite("cue_timeout_s", &LiveParams::cue_timeout_s)
      .def_readwrite("playback_delay_s", &LiveParams::playback_delay_s)
      .def_readwrite("extrapolation_horizon_s", &LiveParams::extrapolation_horizon_s)
      .def_readwrite("fade_time_s", &LiveParams::fade_time_s)
      .def_readwrite("estop_enable_delay_s", &LiveParams::estop_enable_delay_s)
      .def_readwrite("overrun_consecutive", &LiveParams::overrun_consecutive)
      .def_readwrite("stall_limit_s", &LiveParams::stall_limit_s)
      .def_readwrite("telemetry_rate_hz", &LiveParams::telemetry_rate_hz)
      .def_property(
          "cue_omega_max_radps", [](const LiveParams& p) { return p.limits.omega_max_radps; },
          [](LiveParams& p, double v) { p.limits.omega_max_radps = v; })
      .def_property(
          "cue_force_max_mps2", [](const LiveParams& p) { return p.limits.force_max_mps2; },
          [](LiveParams& p, double v) { p.limits.force_max_mps2 = v; })
      .def_property(
          "cue_angle_max_rad", [](const LiveParams& p) { return p.limits.angle_max_rad; },
          [](LiveParams& p, double v) { p.limits.angle_max_rad = v; });

  py::class_<ConfigParams> cls(mod, "ConfigParams",
                               "C++ config::ConfigParams (cpp/config/schema.hpp): every section of a configuration");
  cls.def(py::init<>());
  section<MechanismParams>(cls, "mechanism", [](ConfigParams& c) -> MechanismParams& { return c.system.mechanism; });
  section<HydraulicParams>(cls, "hydraulics", [](ConfigParams& c) -> HydraulicParams& { return c.system.hydraulics; });
  section<PlantTruth>(cls, "truth", [](ConfigParams& c) -> PlantTruth& { return c.system.truth; });
  section<SensorParams>(cls, "sensors", [](ConfigParams& c) -> SensorParams& { return c.system.sensors; });
  section<ControllerParams>(cls, "controller", [](ConfigParams& c) -> ControllerParams& { return c.system.controller; });
  section<SupervisorParams>(cls, "supervisor", [](ConfigParams& c) -> SupervisorParams& { return c.system.supervisor; });
  section<SimulationParams>(cls, "simulation", [](ConfigParams& c) -> SimulationParams& { return c.system.simulation; });
  section<PlanParams>(cls, "plan", [](ConfigParams& c) -> PlanParams& { return c.plan; });
  section<LiveParams>(cls, "live", [](ConfigParams& c) -> LiveParams& { return c.live; });

  py::class_<Field>(mod, "ConfigField", "One key of the configuration table (C++ config::Field)")
      .def_readonly("key", &Field::key)
      .def_property_readonly("name", &Field::name)
      .def_property_readonly("table", &Field::table)
      .def_property_readonly("type", [](const Field& f) { return std::string(type_name(f.type)); })
      .def_readonly("size", &Field::size)
      .def_readonly("unit", &Field::unit)
      .def_property_readonly("lo", [](const Field& f) { return f.range.lo; })
      .def_property_readonly("hi", [](const Field& f) { return f.range.hi; })
      .def_property_readonly("lo_open", [](const Field& f) { return f.range.lo_open; })
      .def_property_readonly("hi_open", [](const Field& f) { return f.range.hi_open; })
      .def_property_readonly("range", [](const Field& f) { return f.range.text(); })
      .def_readonly("choices", &Field::choices)
      .def_readonly("doc", &Field::doc)
      .def_readonly("all_or_none", &Field::all_or_none)
      .def_readonly("written_if", &Field::written_if)
      .def_readonly("required_if_nonzero", &Field::required_if_nonzero)
      .def_property_readonly("default", [](const Field& f) { return to_python(f.get(ConfigParams{})); })
      .def("get", [](const Field& f, const ConfigParams& p) { return to_python(f.get(p)); }, py::arg("params"))
      .def("__repr__", [](const Field& f) { return "<ConfigField " + f.key + ">"; });

  mod.def(
      "config_fields", []() { return &config::config_fields(); }, py::return_value_policy::reference,
      "The configuration table, in document order (C++ config::config_fields()).");
  mod.def(
      "read_config",
      [](const py::dict& doc, ConfigParams& params, const std::vector<std::string>& sections,
         const std::string& sections_message) {
        const Node node = to_node(doc, "", 0);
        config::ReadOptions options{sections, sections_message};
        raise(config::read(node, params, options));
      },
      py::arg("doc"), py::arg("params"), py::arg("sections") = std::vector<std::string>{},
      py::arg("sections_message") = std::string(),
      "Applies a parsed document over `params` (C++ config::read): absent keys keep their values; a bad key or value "
      "raises ConfigFileError \"field: message\". `sections` limits the top-level tables allowed.");
  mod.def(
      "write_config", [](const ConfigParams& p) { return to_python(config::write(p)); }, py::arg("params"),
      "The complete document for `params` as a dict (C++ config::write).");
  mod.def(
      "validate_config", [](const ConfigParams& p, const std::string& prefix) { raise(config::validate(p, prefix)); },
      py::arg("params"), py::arg("prefix") = std::string(),
      "The ranges of the table checked on `params` (keys starting with `prefix`); raises ConfigFileError.");
  mod.def("config_markdown", &config::markdown, "docs/configuration.md, generated from the table.");
}

}  // namespace loadersim::bindings
