#include "loadersim/kinematics/dynamics_map.hpp"

#include "lru_cache.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>
#include <map>
#include <mutex>
#include <string>
#include <utility>

namespace loadersim {
namespace {

using Values = std::array<double, DynamicsMap::kFunctions>;
// Functions per node and term in storage: kFunctions padded to an even count, so that the lookup's inner loop
// runs on whole vector registers.
constexpr int kStride = 12;
static_assert(kStride >= DynamicsMap::kFunctions, "padding");

// The eleven functions at s from the exact inverse dynamics: M and G at rest, Γ from three unit rates.
Status exact_values(const Mechanism& m, MechanismData& d, const Vector2& s, Values& v) {
  const Vector2 zero = Vector2::Zero();
  Status st = inverse_dynamics(m, d, s, zero, zero);
  if (st != Status::kOk) return st;
  const Vector2 G = d.F;
  v[0] = d.M(0, 0), v[1] = d.M(0, 1), v[2] = d.M(1, 1), v[3] = G(0), v[4] = G(1);
  Vector2 c[3];
  const Vector2 rates[3] = {Vector2(1, 0), Vector2(1, 1), Vector2(0, 1)};
  for (int k = 0; k < 3; ++k) {
    if ((st = inverse_dynamics(m, d, s, rates[k], zero)) != Status::kOk) return st;
    c[k] = d.F - G;
  }
  for (int i = 0; i < 2; ++i) {
    const double g11 = c[0](i), g44 = c[2](i);
    v[5 + 3 * i] = g11, v[6 + 3 * i] = c[1](i) - g11 - g44, v[7 + 3 * i] = g44;
  }
  return Status::kOk;
}

// Hermite basis on [0, 1]: value weights (A0, A1) and slope weights (B0, B1).
inline void hermite(double t, double& a0, double& a1, double& b0, double& b1) noexcept {
  const double t2 = t * t, t3 = t2 * t;
  a0 = 2 * t3 - 3 * t2 + 1, a1 = -2 * t3 + 3 * t2, b0 = t3 - 2 * t2 + t, b1 = t3 - t2;
}

}  // namespace

namespace {
// Tables already built, by the bytes of the mechanism's parameters and the grid: a mechanism configured twice (the
// plant and the controller's model of a nominal rig; every Simulator of one configuration) shares one table. The
// last 32 tables are kept (about 0.4 MB each). Not real-time (configure() only).
detail::LruCache<std::shared_ptr<const void>>& table_cache() {
  static detail::LruCache<std::shared_ptr<const void>> c(32);
  return c;
}
std::string cache_key(const MechanismParams& p, double spacing, double margin) {
  return detail::key_bytes(p) + detail::key_bytes(spacing) + detail::key_bytes(margin);
}
}  // namespace

ConfigError DynamicsMap::configure(const Mechanism& mech, double spacing, double margin) {
  if (!(std::isfinite(spacing) && spacing > 1e-4 && spacing < 0.1))
    return {"dynamics_map.spacing_m", "must be in (0.1 mm, 100 mm)"};
  if (!(std::isfinite(margin) && margin >= 0 && margin < 0.1)) return {"dynamics_map.margin_m", "must be in [0, 100 mm)"};
  const std::string key = cache_key(mech.params(), spacing, margin);
  if (std::shared_ptr<const void> hit; table_cache().find(key, &hit)) {
    table_ = std::static_pointer_cast<const Table>(hit);
    return {};
  }
  const MechanismParams& p = mech.params();
  const double lo1 = p.end_stop_min_m(0) - margin, hi1 = p.end_stop_max_m(0) + margin;
  const double lo4 = p.end_stop_min_m(1) - margin, hi4 = p.end_stop_max_m(1) + margin;
  const int n1 = static_cast<int>(std::ceil((hi1 - lo1) / spacing)) + 1;
  const int n4 = static_cast<int>(std::ceil((hi4 - lo4) / spacing)) + 1;
  const double h1 = (hi1 - lo1) / (n1 - 1), h4 = (hi4 - lo4) / (n4 - 1);
  std::vector<double> nodes(static_cast<std::size_t>(n1 * n4 * kStride * 4), 0.0);
  std::vector<std::uint8_t> node_ok(static_cast<std::size_t>(n1 * n4), 0);
  MechanismData d;
  const double e = 1e-5;  // central-difference step, m: truncation ~e²·f''' and rounding ~1e-16/e, both negligible
  for (int i = 0; i < n1; ++i)
    for (int j = 0; j < n4; ++j) {
      const Vector2 s(lo1 + i * h1, lo4 + j * h4);
      Values f, pp, pm, mp, mm, xp, xm, yp, ym;
      const bool ok = exact_values(mech, d, s, f) == Status::kOk &&
                      exact_values(mech, d, s + Vector2(e, 0), xp) == Status::kOk &&
                      exact_values(mech, d, s - Vector2(e, 0), xm) == Status::kOk &&
                      exact_values(mech, d, s + Vector2(0, e), yp) == Status::kOk &&
                      exact_values(mech, d, s - Vector2(0, e), ym) == Status::kOk &&
                      exact_values(mech, d, s + Vector2(e, e), pp) == Status::kOk &&
                      exact_values(mech, d, s + Vector2(e, -e), pm) == Status::kOk &&
                      exact_values(mech, d, s + Vector2(-e, e), mp) == Status::kOk &&
                      exact_values(mech, d, s + Vector2(-e, -e), mm) == Status::kOk;
      if (!ok) continue;
      node_ok[static_cast<std::size_t>(i * n4 + j)] = 1;
      // term-major per node (all functions' values, then all ∂/∂s1, …): the lookup's inner loop is contiguous
      double* out = &nodes[static_cast<std::size_t>((i * n4 + j) * kStride * 4)];
      for (int k = 0; k < kFunctions; ++k) {
        out[k] = f[k];
        out[kStride + k] = h1 * (xp[k] - xm[k]) / (2 * e);
        out[2 * kStride + k] = h4 * (yp[k] - ym[k]) / (2 * e);
        out[3 * kStride + k] = h1 * h4 * (pp[k] - pm[k] - mp[k] + mm[k]) / (4 * e * e);
      }
    }
  std::vector<std::uint8_t> cells(static_cast<std::size_t>((n1 - 1) * (n4 - 1)), 0);
  for (int i = 0; i + 1 < n1; ++i)
    for (int j = 0; j + 1 < n4; ++j)
      cells[static_cast<std::size_t>(i * (n4 - 1) + j)] =
          node_ok[static_cast<std::size_t>(i * n4 + j)] && node_ok[static_cast<std::size_t>((i + 1) * n4 + j)] &&
          node_ok[static_cast<std::size_t>(i * n4 + j + 1)] && node_ok[static_cast<std::size_t>((i + 1) * n4 + j + 1)];
  auto t = std::make_shared<Table>();
  t->nodes = std::move(nodes);
  t->cell_ok = std::move(cells);
  t->n1 = n1, t->n4 = n4, t->s1_0 = lo1, t->s4_0 = lo4, t->h1 = h1, t->h4 = h4;
  table_ = std::move(t);
  table_cache().insert(key, std::static_pointer_cast<const void>(table_));
  return {};
}

double DynamicsMap::valid_fraction() const noexcept {
  if (!table_ || table_->cell_ok.empty()) return 0.0;
  return static_cast<double>(std::count(table_->cell_ok.begin(), table_->cell_ok.end(), std::uint8_t{1})) /
         static_cast<double>(table_->cell_ok.size());
}

bool DynamicsMap::lookup(const Vector2& s, double* out) const noexcept {
  if (!table_) return false;
  const Table& t = *table_;
  const double x = (s(0) - t.s1_0) / t.h1, y = (s(1) - t.s4_0) / t.h4;
  if (!(x >= 0 && y >= 0 && x <= t.n1 - 1 && y <= t.n4 - 1)) return false;  // also refuses NaN
  const int i = std::min(static_cast<int>(x), t.n1 - 2), j = std::min(static_cast<int>(y), t.n4 - 2);
  if (!t.cell_ok[static_cast<std::size_t>(i * (t.n4 - 1) + j)]) return false;
  double au[2], bu[2], av[2], bv[2];
  hermite(x - i, au[0], au[1], bu[0], bu[1]);
  hermite(y - j, av[0], av[1], bv[0], bv[1]);
  double acc[kStride] = {};
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b) {
      const double* n = &t.nodes[static_cast<std::size_t>(((i + a) * t.n4 + (j + b)) * kStride * 4)];
      const double w[4] = {au[a] * av[b], bu[a] * av[b], au[a] * bv[b], bu[a] * bv[b]};
      for (int term = 0; term < 4; ++term)
        for (int k = 0; k < kStride; ++k) acc[k] += w[term] * n[term * kStride + k];  // padded: vectorises
    }
  for (int k = 0; k < kFunctions; ++k) out[k] = acc[k];
  return true;
}

Status map_inverse_dynamics(const Mechanism& model, const DynamicsMap& map, MechanismData& scratch, const Vector2& s,
                            const Vector2& sd, const Vector2& sdd, Vector2& F, Matrix2& M, Vector2& bias) noexcept {
  double v[DynamicsMap::kFunctions];
  if (!sd.allFinite() || !sdd.allFinite()) return Status::kNonFiniteInput;
  if (!map.lookup(s, v)) {  // outside the tabulated cells: the exact model
    const Status st = inverse_dynamics(model, scratch, s, sd, sdd);
    if (st != Status::kOk) return st;
    F = scratch.F;
    M = scratch.M;
    bias = F - M * sdd;
    return Status::kOk;
  }
  M << v[0], v[1], v[1], v[2];
  const double q11 = sd(0) * sd(0), q14 = sd(0) * sd(1), q44 = sd(1) * sd(1);
  bias(0) = v[3] + v[5] * q11 + v[6] * q14 + v[7] * q44;
  bias(1) = v[4] + v[8] * q11 + v[9] * q14 + v[10] * q44;
  F = M * sdd + bias;
  return F.allFinite() ? Status::kOk : Status::kNonFiniteResult;
}

}  // namespace loadersim
