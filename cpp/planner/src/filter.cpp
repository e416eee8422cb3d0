#include "loadersim/planner/filter.hpp"

#include <cmath>
#include <string>

namespace loadersim {

ConfigError design_butterworth(int order, double cutoff_hz, double rate_hz, bool highpass, Butterworth& out,
                               const char* field) {
  constexpr double kPi = 3.141592653589793;
  if (order < 1 || order > kMaxFilterOrder)
    return {field, "filter order must be in [1, " + std::to_string(kMaxFilterOrder) + "], got " + std::to_string(order)};
  if (!(std::isfinite(cutoff_hz) && std::isfinite(rate_hz) && cutoff_hz > 0 && cutoff_hz < 0.5 * rate_hz))
    return {field, "must be in (0, " + std::to_string(0.5 * rate_hz) + ") Hz at " + std::to_string(rate_hz) + " Hz"};
  const double K = 2.0 * rate_hz;                           // bilinear: s = K (1 − z⁻¹) / (1 + z⁻¹)
  const double wc = K * std::tan(kPi * cutoff_hz / rate_hz);  // the cut-off pre-warped, rad/s
  Butterworth f;
  const int pairs = order / 2;
  for (int i = 0; i < pairs; ++i) {
    // the conjugate pole pair at angle θ from the negative real axis: s² + 2 sin((2i+1)π/(2N)) wc s + wc²
    const double c = 2.0 * std::sin((2 * i + 1) * kPi / (2.0 * order)) * wc;
    const double a0 = K * K + c * K + wc * wc;
    Biquad q;
    q.a1 = (2.0 * wc * wc - 2.0 * K * K) / a0;
    q.a2 = (K * K - c * K + wc * wc) / a0;
    if (highpass) {  // s² / (…)
      q.b0 = K * K / a0, q.b1 = -2.0 * K * K / a0, q.b2 = K * K / a0;
    } else {  // wc² / (…)
      q.b0 = wc * wc / a0, q.b1 = 2.0 * wc * wc / a0, q.b2 = wc * wc / a0;
    }
    f.section[static_cast<std::size_t>(f.sections++)] = q;
  }
  if (order % 2 == 1) {  // the real pole: s / (s + wc) or wc / (s + wc)
    const double a0 = K + wc;
    Biquad q;
    q.a1 = (wc - K) / a0;
    q.a2 = 0.0;
    if (highpass) q.b0 = K / a0, q.b1 = -K / a0;
    else q.b0 = wc / a0, q.b1 = wc / a0;
    q.b2 = 0.0;
    f.section[static_cast<std::size_t>(f.sections++)] = q;
  }
  out = f;
  return {};
}

}  // namespace loadersim
