// Butterworth filters as cascades of biquads, designed by the bilinear transform with a pre-warped cut-off (the
// design scipy.signal.butter makes), run in transposed direct form II (as scipy.signal.sosfilt). One sample per
// call, noexcept, no allocation: the motion planner's low-pass, drift high-pass and washout.
#pragma once

#include <array>

#include "loadersim/kinematics/status.hpp"

namespace loadersim {

/// One second-order section: y = (b0 + b1 z⁻¹ + b2 z⁻²) / (1 + a1 z⁻¹ + a2 z⁻²) x.
struct Biquad {
  double b0 = 1, b1 = 0, b2 = 0, a1 = 0, a2 = 0;
};

constexpr int kMaxFilterOrder = 8;
constexpr int kMaxSections = kMaxFilterOrder / 2;

/// A Butterworth low- or high-pass of order 1..8: ⌈order/2⌉ sections (a first-order one last when the order is
/// odd), each of unity gain in its pass band. An empty filter (sections = 0) passes its input through.
struct Butterworth {
  int sections = 0;
  std::array<Biquad, kMaxSections> section;
};

/// The state of one channel of a Butterworth filter (its sections' two delays each), zero at rest.
struct FilterState {
  std::array<double, 2 * kMaxSections> z{};
};

/// Designs the filter. Not real-time. Errors (order outside 1..8, cut-off not in (0, rate/2)) name `field`.
ConfigError design_butterworth(int order, double cutoff_hz, double rate_hz, bool highpass, Butterworth& out,
                               const char* field);

/// One sample through the filter, transposed direct form II per section. Real-time safe.
inline double filter_step(const Butterworth& f, FilterState& st, double x) noexcept {
  for (int i = 0; i < f.sections; ++i) {
    const Biquad& q = f.section[static_cast<std::size_t>(i)];
    double& z1 = st.z[static_cast<std::size_t>(2 * i)];
    double& z2 = st.z[static_cast<std::size_t>(2 * i + 1)];
    const double y = q.b0 * x + z1;
    z1 = q.b1 * x - q.a1 * y + z2;
    z2 = q.b2 * x - q.a2 * y;
    x = y;
  }
  return x;
}

}  // namespace loadersim
