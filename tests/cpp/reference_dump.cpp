// Prints, as JSON, what the C++ library computes at a fixed set of states, so that tests/python can check
// that the bindings return the same numbers (tests/python/test_bindings_vs_cpp.py).
#include <cstdio>

#include "loadersim/kinematics/mechanism.hpp"

namespace {
void vec(const char* name, const double* v, int n, bool comma = true) {
  std::printf("\"%s\": [", name);
  for (int i = 0; i < n; ++i) std::printf("%s%.17g", i ? ", " : "", v[i]);
  std::printf("]%s", comma ? ", " : "");
}
}  // namespace

int main() {
  using namespace loadersim;
  const Mechanism m;
  const double q[][2] = {{0.0, 0.0}, {0.11, 0.09}, {-0.11, -0.05}, {0.03, -0.092}};
  const double sd[2] = {0.31, -0.22}, sdd[2] = {-2.5, 4.0};
  std::printf("[\n");
  for (int k = 0; k < 4; ++k) {
    MechanismData d;
    if (inverse(m, d, q[k][0], q[k][1]) != Status::kOk) return 1;
    const Vector2 s = d.s;
    std::printf("{");
    vec("roll_pitch", q[k], 2);
    vec("s", s.data(), 2);
    vec("s_dot", sd, 2);
    vec("s_ddot", sdd, 2);
    if (inverse_dynamics(m, d, s, Vector2(sd[0], sd[1]), Vector2(sdd[0], sdd[1])) != Status::kOk) return 1;
    vec("F", d.F.data(), 2);
    const Eigen::Matrix<double, 2, 2, Eigen::RowMajor> M = d.M;
    vec("M", M.data(), 4);
    const Eigen::Matrix<double, 3, 2, Eigen::RowMajor> J = d.J_omega;
    vec("J_omega", J.data(), 6);
    vec("omega", d.omega.data(), 3);
    vec("a_com", d.a_com.data(), 3);
    if (forward(m, d, s) != Status::kOk) return 1;
    const Eigen::Matrix<double, 3, 3, Eigen::RowMajor> R = d.R;
    vec("R", R.data(), 9);
    vec("origin", d.origin.data(), 3, false);
    std::printf("}%s\n", k < 3 ? "," : "");
  }
  std::printf("]\n");
  return 0;
}
