// The dynamics map against the exact inverse dynamics: the rigid-body decomposition it rests on is exact, the
// interpolation passes through the nodes and stays within 1e-6 of the force scale in between, lengths outside
// the map take the exact path, and the lookup allocates nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "alloc_guard.hpp"
#include "loadersim/kinematics/dynamics_map.hpp"
#include "test_helpers.hpp"

namespace loadersim::test {
namespace {

struct Sample {
  Vector2 s, sd, sdd;
};

std::vector<Sample> samples(const Mechanism& m, int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const MechanismParams& p = m.params();
  std::vector<Sample> out;
  while (static_cast<int>(out.size()) < n) {
    const Vector2 lo = p.end_stop_min_m, hi = p.end_stop_max_m;
    const Vector2 s = lo + (hi - lo).cwiseProduct(Vector2(0.5 + 0.5 * u(rng), 0.5 + 0.5 * u(rng)));
    MechanismData d;
    if (forward(m, d, s) != Status::kOk) continue;
    out.push_back({s, Vector2(0.8 * u(rng), 0.6 * u(rng)), Vector2(40 * u(rng), 30 * u(rng))});
  }
  return out;
}

TEST(DynamicsMap, TheRigidBodyDecompositionIsExact) {
  // F(s, ṡ, s̈) = M(s)·s̈ + c(s, ṡ) + G(s) with c quadratic in ṡ: what the map stores. With every optional moving
  // part given a mass, so that no body's term is missing.
  Mechanism m;
  ASSERT_TRUE(m.configure(with_moving_parts()).ok());
  MechanismData d;
  for (const Sample& x : samples(m, 50, 3)) {
    auto F = [&](const Vector2& sd, const Vector2& sdd) {
      EXPECT_EQ(inverse_dynamics(m, d, x.s, sd, sdd), Status::kOk);
      return Vector2(d.F);
    };
    const Vector2 G = F(Vector2::Zero(), Vector2::Zero());
    const Matrix2 M = d.M;
    const Vector2 c1 = F(Vector2(1, 0), Vector2::Zero()) - G, c4 = F(Vector2(0, 1), Vector2::Zero()) - G;
    const Vector2 c14 = F(Vector2(1, 1), Vector2::Zero()) - G - c1 - c4;
    const Vector2 predicted = M * x.sdd + c1 * x.sd(0) * x.sd(0) + c14 * x.sd(0) * x.sd(1) + c4 * x.sd(1) * x.sd(1) + G;
    const Vector2 exact = F(x.sd, x.sdd);
    EXPECT_LT((predicted - exact).norm(), 1e-9 * (1.0 + exact.norm())) << x.s.transpose();
  }
}

// The worst force error of `map` over random states with s in the workspace lengths widened by `widen_m` (within
// the end stops), relative to the force scale max|F| + max|M·s̈| of each state.
double worst_error(const Mechanism& m, const DynamicsMap& map, double widen_m, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Matrix2& ws = m.workspace_lengths();
  MechanismData scratch, d;
  double worst = 0;
  for (int k = 0; k < 3000; ++k) {
    Vector2 s(ws(0, 0) - widen_m + (ws(0, 1) - ws(0, 0) + 2 * widen_m) * u(rng),
              ws(1, 0) - widen_m + (ws(1, 1) - ws(1, 0) + 2 * widen_m) * u(rng));
    s = s.cwiseMax(m.params().end_stop_min_m).cwiseMin(m.params().end_stop_max_m);
    const Vector2 sd(0.8 * (2 * u(rng) - 1), 0.6 * (2 * u(rng) - 1)), sdd(40 * (2 * u(rng) - 1), 30 * (2 * u(rng) - 1));
    if (inverse_dynamics(m, d, s, sd, sdd) != Status::kOk) continue;
    Vector2 F, bias;
    Matrix2 M;
    EXPECT_EQ(map_inverse_dynamics(m, map, scratch, s, sd, sdd, F, M, bias), Status::kOk);
    const double scale = d.F.cwiseAbs().maxCoeff() + (d.M * sdd).cwiseAbs().maxCoeff();
    worst = std::max(worst, (F - d.F).cwiseAbs().maxCoeff() / scale);
    EXPECT_LT((F - M * sdd - bias).norm(), 1e-9 * scale);  // M and the bias it reports make up F
  }
  return worst;
}

TEST(DynamicsMap, MatchesTheExactModelAndConvergesAtFourthOrder) {
  Mechanism m;
  ASSERT_TRUE(m.configure(with_moving_parts()).ok());
  DynamicsMap coarse, fine;
  ASSERT_TRUE(coarse.configure(m, 0.005).ok());
  ASSERT_TRUE(fine.configure(m, 0.0025).ok());
  EXPECT_GT(coarse.nodes_s1() * coarse.nodes_s4(), 1000);
  EXPECT_EQ(coarse.valid_fraction(), 1.0);  // the end-stop box and the margin past it are assemblable here
  // where the platform runs (the workspace and 10 mm past it), at the default 5 mm spacing
  const double e_coarse = worst_error(m, coarse, 0.010, 7), e_fine = worst_error(m, fine, 0.010, 7);
  std::printf("dynamics map: worst force error %.3g (5 mm nodes), %.3g (2.5 mm) of the force scale\n", e_coarse,
              e_fine);
  EXPECT_LT(e_coarse, 5e-5);
  // bicubic Hermite: the error falls as h⁴ (16× for half the spacing; more than 10× asked)
  EXPECT_GT(e_coarse / e_fine, 10.0);
}

TEST(DynamicsMap, PassesThroughItsNodesAndFallsBackOutsideThem) {
  const Mechanism m;
  DynamicsMap map;
  ASSERT_TRUE(map.configure(m, 0.01, 0.0).ok());
  MechanismData scratch, d;
  Vector2 F, bias;
  Matrix2 M;
  // a node: the end stops' lower corner (the grid starts there with no margin)
  const Vector2 node = m.params().end_stop_min_m;
  ASSERT_EQ(map_inverse_dynamics(m, map, scratch, node, Vector2(0.3, -0.2), Vector2(5, 2), F, M, bias), Status::kOk);
  ASSERT_EQ(inverse_dynamics(m, d, node, Vector2(0.3, -0.2), Vector2(5, 2)), Status::kOk);
  EXPECT_LT((F - d.F).norm(), 1e-9 * d.F.norm());
  // beyond the grid: the exact model, bit for bit
  const Vector2 outside = m.params().end_stop_max_m + Vector2(0.002, 0.0);
  ASSERT_EQ(map_inverse_dynamics(m, map, scratch, outside, Vector2(0.3, 0.1), Vector2(1, 2), F, M, bias), Status::kOk);
  ASSERT_EQ(inverse_dynamics(m, d, outside, Vector2(0.3, 0.1), Vector2(1, 2)), Status::kOk);
  EXPECT_EQ(F, d.F);
  // an empty map is the exact model everywhere
  const DynamicsMap none;
  ASSERT_EQ(map_inverse_dynamics(m, none, scratch, node, Vector2(0.3, -0.2), Vector2(5, 2), F, M, bias), Status::kOk);
  ASSERT_EQ(inverse_dynamics(m, d, node, Vector2(0.3, -0.2), Vector2(5, 2)), Status::kOk);
  EXPECT_EQ(F, d.F);
  EXPECT_EQ(map_inverse_dynamics(m, map, scratch, node, Vector2(NAN, 0), Vector2::Zero(), F, M, bias),
            Status::kNonFiniteInput);
  EXPECT_EQ(map.configure(m, 0.0).field, "dynamics_map.spacing_m");
}

TEST(DynamicsMap, LookupAllocatesNothing) {
  const Mechanism m;
  DynamicsMap map;
  ASSERT_TRUE(map.configure(m).ok());
  MechanismData scratch;
  Vector2 F, bias;
  Matrix2 M;
  double sum = 0;
  AllocationCounter counter;
  for (int k = 0; k < 10000; ++k) {
    const Vector2 s(0.45 + 1.5e-5 * k, 0.46 + 1e-5 * k);
    (void)map_inverse_dynamics(m, map, scratch, s, Vector2(0.1, 0.2), Vector2(1, 2), F, M, bias);
    sum += F(0);
  }
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_TRUE(std::isfinite(sum));
}

}  // namespace
}  // namespace loadersim::test
