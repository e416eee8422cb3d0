// Links loadersim::kinematics from an installed package and checks one reference value (docs/kinematics.md).
#include <cmath>
#include <cstdio>
#include <loadersim/kinematics/mechanism.hpp>

int main() {
  const loadersim::Mechanism model;
  loadersim::MechanismData data;
  const double deg = 3.141592653589793 / 180.0;
  if (loadersim::inverse(model, data, 6.3 * deg, 5.3 * deg) != loadersim::Status::kOk) return 1;
  const bool ok = std::abs(data.s.x() - 0.55755) < 5e-6 && std::abs(data.s.y() - 0.53492) < 5e-6;
  std::printf("s = (%.5f, %.5f) %s\n", data.s.x(), data.s.y(), ok ? "ok" : "WRONG");
  return ok ? 0 : 1;
}
