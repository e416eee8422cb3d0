// The simulator's deterministic random numbers: splitmix64 for uniform bits (small, fast, passes BigCrush), and
// Gaussian samples by Marsaglia and Tsang's ziggurat (J. Stat. Software 5(8), 2000) with 128 layers: almost
// every sample costs one table lookup and one multiply, where Box–Muller costs a logarithm and a sine/cosine per
// pair. The layer index and the sample's value are drawn from separate bits of one 64-bit word (Doornik's
// correction of the original's correlation, 2005). Real-time safe: noexcept, no allocation (the tables are
// built once, on first use: `normal_tables()`; the Simulator calls it in configure()).
#pragma once

#include <cmath>
#include <cstdint>

namespace loadersim {

/// The ziggurat's tables (128 layers).
struct NormalTables {
  std::uint32_t kn[128];  // acceptance bounds of |j| (j a 32-bit signed draw), per layer
  double wn[128];         // layer widths per unit j
  double fn[128];         // the density exp(−x²/2) at each layer's edge
  NormalTables() noexcept {
    const double m1 = 2147483648.0;                           // 2^31
    double dn = 3.442619855899, tn = dn;                      // the base strip's edge, r
    const double vn = 9.91256303526217e-3;                    // each layer's area
    const double q = vn / std::exp(-0.5 * dn * dn);
    kn[0] = static_cast<std::uint32_t>((dn / q) * m1);
    kn[1] = 0;
    wn[0] = q / m1;
    wn[127] = dn / m1;
    fn[0] = 1.0;
    fn[127] = std::exp(-0.5 * dn * dn);
    for (int i = 126; i >= 1; --i) {
      dn = std::sqrt(-2.0 * std::log(vn / dn + std::exp(-0.5 * dn * dn)));
      kn[i + 1] = static_cast<std::uint32_t>((dn / tn) * m1);
      tn = dn;
      fn[i] = std::exp(-0.5 * dn * dn);
      wn[i] = dn / m1;
    }
  }
};

/// The tables, built on the first call (thread-safe static initialisation).
inline const NormalTables& normal_tables() noexcept {
  static const NormalTables t;
  return t;
}

struct Rng {
  std::uint64_t x = 1;
  std::uint64_t next() noexcept {  // splitmix64
    std::uint64_t z = (x += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  /// Uniform in (0, 1), 53 bits.
  double uniform() noexcept { return (static_cast<double>(next() >> 11) + 0.5) * (1.0 / 9007199254740992.0); }
  /// Standard normal sample.
  double gauss() noexcept {
    const NormalTables& t = normal_tables();
    constexpr double r = 3.442620;  // the base strip's edge: beyond it, the tail
    for (;;) {
      const std::uint64_t bits = next();
      const int iz = static_cast<int>(bits & 127u);
      const auto j = static_cast<std::int32_t>(static_cast<std::uint32_t>(bits >> 32));
      const std::uint32_t aj = j < 0 ? 0u - static_cast<std::uint32_t>(j) : static_cast<std::uint32_t>(j);
      const double xs = j * t.wn[iz];
      if (aj < t.kn[iz]) return xs;  // inside the layer's rectangle: accepted (≈ 99 % of draws)
      if (iz == 0) {                 // the tail beyond r, by Marsaglia's exponential method
        double a, b;
        do {
          a = -std::log(uniform()) / r;
          b = -std::log(uniform());
        } while (b + b < a * a);
        return j > 0 ? r + a : -r - a;
      }
      if (t.fn[iz] + uniform() * (t.fn[iz - 1] - t.fn[iz]) < std::exp(-0.5 * xs * xs)) return xs;  // the wedge
    }
  }
};

}  // namespace loadersim
