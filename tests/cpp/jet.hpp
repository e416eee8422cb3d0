// Exact first and second derivatives along a path, by the chain rule (forward-mode Taylor arithmetic): the
// scalar of the test oracle (oracle.hpp), which runs the library's position chain (cpp/kinematics/src/chain.hpp)
// on it.
//
// A Jet carries a quantity f evaluated along the actuator path s(t) = s + ṡ·t + ½·s̈·t² at t = 0:
//   v  = f                     value
//   g  = ∂f/∂s (2)             gradient with respect to (s1, s4): one column of a Jacobian each
//   d  = df/dt  = g·ṡ          first time derivative
//   dd = d²f/dt²               second time derivative (contains the ṡᵀ·H·ṡ term and g·s̈)
// Every operation propagates all four exactly; there is no step size and no truncation error, only rounding.
// The kinematics uses only + − × ÷ and sqrt (the paper's successive-unit-vector construction needs no
// trigonometry), so these few operations are all a Jet needs.
#pragma once

#include <cmath>

namespace loadersim::detail {

struct Jet {
  double v = 0.0;   // value
  double g0 = 0.0;  // ∂/∂s1
  double g1 = 0.0;  // ∂/∂s4
  double d = 0.0;   // d/dt
  double dd = 0.0;  // d²/dt²

  constexpr Jet() = default;
  constexpr Jet(double value) : v(value) {}  // NOLINT: a constant is a Jet with zero derivatives
  constexpr Jet(double value, double grad0, double grad1, double rate, double accel)
      : v(value), g0(grad0), g1(grad1), d(rate), dd(accel) {}
};

// f(a) with f' = f1 and f'' = f2 evaluated at a.v.
inline Jet chain(const Jet& a, double f, double f1, double f2) noexcept {
  return {f, f1 * a.g0, f1 * a.g1, f1 * a.d, f2 * a.d * a.d + f1 * a.dd};
}

inline Jet operator+(const Jet& a, const Jet& b) noexcept {
  return {a.v + b.v, a.g0 + b.g0, a.g1 + b.g1, a.d + b.d, a.dd + b.dd};
}
inline Jet operator-(const Jet& a, const Jet& b) noexcept {
  return {a.v - b.v, a.g0 - b.g0, a.g1 - b.g1, a.d - b.d, a.dd - b.dd};
}
inline Jet operator-(const Jet& a) noexcept { return {-a.v, -a.g0, -a.g1, -a.d, -a.dd}; }
inline Jet operator*(const Jet& a, const Jet& b) noexcept {
  return {a.v * b.v, a.g0 * b.v + a.v * b.g0, a.g1 * b.v + a.v * b.g1, a.d * b.v + a.v * b.d,
          a.dd * b.v + 2.0 * a.d * b.d + a.v * b.dd};
}
inline Jet operator*(const Jet& a, double k) noexcept { return {a.v * k, a.g0 * k, a.g1 * k, a.d * k, a.dd * k}; }
inline Jet operator*(double k, const Jet& a) noexcept { return a * k; }
inline Jet operator+(const Jet& a, double k) noexcept { return {a.v + k, a.g0, a.g1, a.d, a.dd}; }
inline Jet operator+(double k, const Jet& a) noexcept { return a + k; }
inline Jet operator-(const Jet& a, double k) noexcept { return {a.v - k, a.g0, a.g1, a.d, a.dd}; }
inline Jet operator-(double k, const Jet& a) noexcept { return {k - a.v, -a.g0, -a.g1, -a.d, -a.dd}; }

inline Jet reciprocal(const Jet& a) noexcept {
  const double r = 1.0 / a.v;
  return chain(a, r, -r * r, 2.0 * r * r * r);
}
inline Jet operator/(const Jet& a, const Jet& b) noexcept { return a * reciprocal(b); }
inline Jet operator/(const Jet& a, double k) noexcept { return a * (1.0 / k); }
inline Jet operator/(double k, const Jet& a) noexcept { return k * reciprocal(a); }

inline Jet sqrt(const Jet& a) noexcept {
  const double r = std::sqrt(a.v);
  const double f1 = 0.5 / r;
  return chain(a, r, f1, -f1 / (2.0 * a.v));
}

inline double value(const Jet& a) noexcept { return a.v; }  // value(double) is chain.hpp's

}  // namespace loadersim::detail
