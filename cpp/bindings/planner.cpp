// Bindings of cpp/planner: the planner's limits and the causal planning chain (Planner, plan_sequence), which
// Python's plan() runs for its reference layer. The loop runs in C++ without the GIL.
#include "common.hpp"

#include "loadersim/planner/planner.hpp"
#include "loadersim/sim/simulator.hpp"

namespace loadersim::bindings {
namespace {

const char* kLimitKeys[] = {"s_min_m", "s_max_m", "v_max_mps", "a_max_mps2", "a_rest_mps2", "a_drop_mps2_per_mps2"};

double GovernorLimits::*limit_member(int i) {
  static double GovernorLimits::*const m[] = {&GovernorLimits::s_min_m,     &GovernorLimits::s_max_m,
                                              &GovernorLimits::v_max_mps,   &GovernorLimits::a_max_mps2,
                                              &GovernorLimits::a_rest_mps2, &GovernorLimits::a_drop_mps2_per_mps2};
  return m[i];
}

py::dict limits_dict(const std::array<GovernorLimits, 2>& lim) {
  py::dict d;
  for (int i = 0; i < 6; ++i) {
    py::list pair;
    for (const GovernorLimits& l : lim) pair.append(l.*limit_member(i));
    d[kLimitKeys[i]] = pair;
  }
  return d;
}

std::array<GovernorLimits, 2> limits_of(const py::dict& d) {
  std::array<GovernorLimits, 2> lim{};
  for (int i = 0; i < 6; ++i) {
    if (!d.contains(kLimitKeys[i])) throw py::value_error(std::string("limits: missing '") + kLimitKeys[i] + "'");
    const std::vector<double> v = d[kLimitKeys[i]].cast<std::vector<double>>();
    if (v.size() != 2) throw py::value_error(std::string("limits: '") + kLimitKeys[i] + "' needs 2 numbers");
    lim[0].*limit_member(i) = v[0];
    lim[1].*limit_member(i) = v[1];
  }
  return lim;
}

py::dict counters_dict(const PlannerCounters& c) {
  auto pair = [](const auto& a) { return py::make_tuple(a[0], a[1]); };
  py::dict d;
  d["samples"] = c.samples;
  d["workspace_roll_samples"] = c.workspace_roll_samples;
  d["workspace_pitch_samples"] = c.workspace_pitch_samples;
  d["workspace_clamp_max_rad"] = pair(c.workspace_clamp_max_rad);
  d["position_samples"] = pair(c.position);
  d["velocity_samples"] = pair(c.velocity);
  d["acceleration_samples"] = pair(c.acceleration);
  d["jump_samples"] = pair(c.jump);
  d["limited_samples"] = pair(c.limited);
  d["max_deviation_m"] = pair(c.max_deviation_m);
  return d;
}

py::dict run_planner(const Planner& planner, const Array& omega) {
  const py::ssize_t n = count(omega);
  const double* w = rows(omega, n, 2, "omega");
  Array s({n, py::ssize_t{2}}), sd({n, py::ssize_t{2}}), sdd({n, py::ssize_t{2}}), req({n, py::ssize_t{2}});
  Array sp({n, py::ssize_t{2}}), spd({n, py::ssize_t{2}}), wf({n, py::ssize_t{2}}), roll({n}), pitch({n});
  py::array_t<std::int32_t> acted({n, py::ssize_t{2}});
  PlanOutputs out{s.mutable_data(),  sd.mutable_data(), sdd.mutable_data(),  req.mutable_data(), sp.mutable_data(),
                  spd.mutable_data(), wf.mutable_data(), roll.mutable_data(), pitch.mutable_data(), acted.mutable_data()};
  PlannerData data;
  Status st;
  int failed_at = -1;
  {
    py::gil_scoped_release release;
    reset(planner, data);
    st = plan_sequence(planner, data, static_cast<int>(n), w, out, &failed_at);
  }
  if (st != Status::kOk)
    throw py::value_error("sample " + std::to_string(failed_at) + ": " + to_string(st));
  py::dict d;
  d["s"] = s, d["s_dot"] = sd, d["s_ddot"] = sdd, d["s_requested"] = req, d["s_paper"] = sp;
  d["s_paper_dot"] = spd, d["omega_filtered"] = wf, d["roll_paper_rad"] = roll, d["pitch_paper_rad"] = pitch;
  d["acted"] = acted;
  d["counters"] = counters_dict(data.counters);
  return d;
}

}  // namespace

void bind_planner(py::module_& mod) {
  mod.def(
      "planner_limits",
      [](const Simulator& sim, const PlanParams& plan, int grid) {
        std::array<GovernorLimits, 2> lim{};
        if (const ConfigError e = planner_limits(sim.controller().model(), sim.supervisor().params(), plan, lim, grid))
          throw py::value_error(e.what());
        return limits_dict(lim);
      },
      py::arg("simulator"), py::arg("plan"), py::arg("grid") = 5,
      "C++ planner_limits (cpp/planner/planner.hpp) from the simulator's controller model and configured "
      "supervisor: s_min_m, s_max_m, v_max_mps, a_max_mps2, a_rest_mps2, a_drop_mps2_per_mps2 (2 each).");
  py::class_<Planner>(mod, "Planner", "C++ Planner (cpp/planner/planner.hpp): the causal planning chain")
      .def(py::init<>())
      .def(
          "configure",
          [](Planner& p, const Mechanism& m, const PlanParams& plan, double rate_hz, const py::dict& limits) {
            if (const ConfigError e = p.configure(m, plan, rate_hz, limits_of(limits))) throw py::value_error(e.what());
          },
          py::arg("mechanism"), py::arg("plan"), py::arg("rate_hz"), py::arg("limits"))
      .def_property_readonly("dt_s", &Planner::dt_s)
      .def_property_readonly("limits", [](const Planner& p) { return limits_dict(p.limits()); })
      .def("run", &run_planner, py::arg("omega"),
           "plan_sequence from rest over the loader's rates omega (N, 2), rad/s: every output as (N, 2) arrays "
           "(acted int32; roll_paper_rad, pitch_paper_rad (N,)) and the counters. Raises ValueError naming the "
           "sample where a kinematic problem fails.");
}

}  // namespace loadersim::bindings
