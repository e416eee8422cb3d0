// Python bindings: loadersim._core. Thin: every loop over samples runs in the C++ libraries, called here with the
// GIL released; statuses become ValueError at this boundary only, with the sample index and the reason. One
// translation unit per library (kinematics.cpp, plant.cpp, controller.cpp, sim.cpp, config.cpp, planner.cpp, live.cpp); the names are the C++
// ones. The Python package (python/harness/loadersim) wraps these in the public API.
#include "common.hpp"

PYBIND11_MODULE(_core, mod) {
  mod.doc() = "loadersim C++ core: kinematics, hydraulic plant, servo controller and closed-loop simulation";
  mod.attr("__version__") = LOADERSIM_VERSION;
  loadersim::bindings::bind_kinematics(mod);
  loadersim::bindings::bind_plant(mod);
  loadersim::bindings::bind_controller(mod);
  loadersim::bindings::bind_sim(mod);
  loadersim::bindings::bind_config(mod);
  loadersim::bindings::bind_planner(mod);
  loadersim::bindings::bind_live(mod);
}
