// Bindings of cpp/hydraulics and cpp/plant: the hydraulic parameters, the truth factors and the true plant.
#include "common.hpp"

#include "loadersim/plant/linearize.hpp"
#include "loadersim/plant/plant.hpp"
#include "loadersim/plant/truth.hpp"

namespace loadersim::bindings {

void bind_plant(py::module_& mod) {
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
  bind_pair<ValveParams>(mod, "ValvePair");
  bind_pair<CylinderParams>(mod, "CylinderPair");
  auto hydraulics = py::class_<HydraulicParams>(mod, "HydraulicParams")
                        .def(py::init<>())
                        .def_readwrite("supply", &HydraulicParams::supply);
  pair_member(hydraulics, "valve", &HydraulicParams::valve, "the two servo valves (items write through)");
  pair_member(hydraulics, "cylinder", &HydraulicParams::cylinder, "the two cylinders (items write through)");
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
  py::class_<Plant>(mod, "Plant", "The true plant (cpp/plant/plant.hpp) as the Simulator holds it.")
      .def_property_readonly("hydraulics", [](const Plant& p) { return p.params(); })
      .def_property_readonly("mechanism_params", [](const Plant& p) { return p.mechanism().params(); })
      .def_property_readonly("area_cap_m2", [](const Plant& p) { return p.area_cap_m2(); })
      .def_property_readonly("area_rod_m2", [](const Plant& p) { return p.area_rod_m2(); })
      .def_property_readonly("stroke_m", [](const Plant& p) { return p.stroke_m(); })
      .def_property_readonly("retracted_length_m", [](const Plant& p) { return p.retracted_length_m(); })
      .def_property_readonly("valve_gain", [](const Plant& p) { return p.valve_gain(); },
                             "Kv per metering land (2), m³/(s·√Pa)")
      .def("volumes", [](const Plant& p, int i, double s) { return p.volumes(axis_index(i), s); },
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
}

}  // namespace loadersim::bindings
