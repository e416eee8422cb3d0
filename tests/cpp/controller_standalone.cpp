// Links loadersim::controller alone (no plant, no simulator): the controller is built on its ServoModel and
// steps on sensor values, as it would against hardware I/O. tests/CMakeLists.txt builds this with the
// controller library only; a dependency on cpp/plant would fail the link (or the include) here.
#include <cstdio>

#include "loadersim/controller/linearize.hpp"
#include "loadersim/controller/supervisor.hpp"

int main() {
  using namespace loadersim;
  const Supervisor sup;  // default ServoModel and gains
  ServoState st;
  const Vector2 s0 = sup.controller().model().mechanism().neutral_lengths();
  servo_reset(sup, st, MotionState::kEngaged, s0);
  MechanismData scratch;
  ServoInputs in;
  ServoOutputs out;
  in.controller.s_ref = s0 + Vector2(1e-3, 0.0);
  in.controller.s_meas = s0;
  in.controller.p_meas = Eigen::Vector4d(95e5, 110e5, 90e5, 115e5);
  in.supervisor.supply_pressure_pa = sup.controller().model().supply_pressure_pa();
  for (int k = 0; k < 10; ++k)
    if (servo_step(sup, st, scratch, in, out) != Status::kOk) return std::puts("step failed"), 1;
  ControllerLinearization lin;
  if (linearize(sup.controller(), s0, in.controller.p_meas, lin) != Status::kOk) return std::puts("linearize failed"), 1;
  if (!(out.controller.valve.allFinite() && out.controller.valve(0) != 0.0)) return std::puts("no command"), 1;
  std::printf("controller alone: valve %.6f %.6f, state %s\n", out.controller.valve(0), out.controller.valve(1),
              to_string(st.report.state));
  return st.report.state == MotionState::kEngaged ? 0 : 1;
}
