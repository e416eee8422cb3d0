#include "loadersim/kinematics/params.hpp"

#include "loadersim/kinematics/status.hpp"

namespace loadersim {

MechanismParams MechanismParams::defaults() {
  MechanismParams p;
  const Eigen::Vector3d lever_dir = (p.A2 - p.B2).normalized();  // rocker 2's line, continued above A2
  p.C4 = p.A2 + 0.20 * lever_dir;
  p.A4 = p.C4 + Eigen::Vector3d(0.0, 0.50, 0.0);
  return p;
}

const char* to_string(Status status) noexcept {
  switch (status) {
    case Status::kOk: return "ok";
    case Status::kNonFiniteInput: return "non-finite input (NaN or Inf)";
    case Status::kActuator4NotAssemblable: return "s4 cannot be assembled: triangle A2-A4-C4 does not close";
    case Status::kFourBarNotAssemblable: return "four-bar A2-B2-B3-A3 does not close for this s4";
    case Status::kActuator1NotAssemblable: return "s1 cannot be assembled: no pitch gives |A1B1| = s1";
    case Status::kPoseNotReachable: return "pose not reachable: the four-bar cannot take this roll";
    case Status::kPoseBeyondActuator4DeadPoint:
      return "pose not reachable on this branch: actuator 4 would have to pass its dead point (C4 across A2A4)";
    case Status::kPoseBeyondActuator1DeadPoint:
      return "pose not reachable on this branch: actuator 1 would have to pass its dead point";
    case Status::kSingular: return "singular configuration (Jacobian or mass matrix not invertible)";
    case Status::kNonFiniteResult: return "a result overflowed (inputs finite but too large)";
  }
  return "unknown status";
}

}  // namespace loadersim
