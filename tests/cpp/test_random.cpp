// The simulator's Gaussian generator (ziggurat) against the normal distribution: its moments, its CDF
// (Kolmogorov–Smirnov at 1 %), the tail beyond the base strip, and its determinism per seed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "loadersim/sim/random.hpp"

namespace loadersim::test {
namespace {

double normal_cdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

TEST(Random, ZigguratSamplesTheStandardNormal) {
  Rng rng{12345};
  const int n = 400000;
  std::vector<double> x(n);
  for (double& v : x) v = rng.gauss();
  double mean = 0, m2 = 0, m4 = 0;
  for (double v : x) mean += v;
  mean /= n;
  for (double v : x) m2 += (v - mean) * (v - mean), m4 += std::pow(v - mean, 4);
  m2 /= n, m4 /= n;
  EXPECT_LT(std::abs(mean), 4.0 / std::sqrt(n));                // 4 standard errors
  EXPECT_LT(std::abs(m2 - 1.0), 4.0 * std::sqrt(2.0 / n));     // var of the variance: 2/n
  EXPECT_LT(std::abs(m4 / (m2 * m2) - 3.0), 4.0 * std::sqrt(24.0 / n));  // kurtosis 3, its variance 24/n
  std::sort(x.begin(), x.end());
  double d = 0;
  for (int i = 0; i < n; ++i) {
    const double F = normal_cdf(x[static_cast<std::size_t>(i)]);
    d = std::max({d, std::abs(F - static_cast<double>(i) / n), std::abs(F - static_cast<double>(i + 1) / n)});
  }
  EXPECT_LT(d, 1.63 / std::sqrt(n));  // the Kolmogorov–Smirnov statistic's 1 % critical value
  // the tail beyond r = 3.44262, drawn by a separate method: 2·(1 − Φ(r)) of the samples
  const double tail = static_cast<double>(std::count_if(x.begin(), x.end(), [](double v) { return std::abs(v) > 3.44262; }));
  const double expected = 2.0 * (1.0 - normal_cdf(3.44262)) * n;
  EXPECT_LT(std::abs(tail - expected), 4.0 * std::sqrt(expected));
}

TEST(Random, IsDeterministicPerSeed) {
  Rng a{7}, b{7}, c{8};
  bool differs = false;
  for (int k = 0; k < 1000; ++k) {
    const double x = a.gauss();
    EXPECT_EQ(x, b.gauss());
    differs = differs || x != c.gauss();
  }
  EXPECT_TRUE(differs);
}

}  // namespace
}  // namespace loadersim::test
