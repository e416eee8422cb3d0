// PID as a small value type (PX4 / control_toolbox style): Gains, State, and a pure update function.
//
// Discrete equations, sample time T (the python-control harness models exactly these):
//   e[k] = r[k] − y[k]
//   P[k] = Kp·e[k]
//   D[k] = a·D[k−1] − (Kd/(τ + T))·(y[k] − y[k−1]),   a = τ/(τ + T)
//          (backward Euler of −Kd·s/(τs + 1) applied to the MEASUREMENT y, so a step in r gives no kick)
//   v[k] = P[k] + I[k] + D[k] + ff[k]                 (unsaturated output; ff is the caller's feed-forward)
//   u[k] = clamp(v[k], u_min, u_max)
//   I[k+1] = I[k] + Ki·T·e[k]·g[k] + Kt·T·(u[k] − v[k])
//     g[k] = 0 when a saturation in the direction of Ki·e[k] is reported (directional clamping: the integral
//            may only shrink towards the unsaturated side), else 1; Kt is the back-calculation gain that
//            bleeds the integral when the own limits clip (Kt = 0: off).
// The state stores the gain-weighted integral I (N or whatever unit u has), so changing Ki leaves the output
// continuous; `retune()` also absorbs a change of Kp, Kd into I (bumpless). A non-finite input leaves the
// state untouched and returns the previous output with `ok = false`.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

namespace loadersim {

struct PidGains {
  double kp = 0.0;            // proportional, [u]/[e]
  double ki = 0.0;            // integral, [u]/([e]·s)
  double kd = 0.0;            // derivative (on the measurement), [u]·s/[e]
  double tau_s = 1e-3;        // derivative filter time constant, s (> 0)
  double kt = 0.0;            // back-calculation gain, 1/s (0: own-limit anti-windup off)
  double u_min = -1e300;      // output limits
  double u_max = 1e300;

  /// True when the gains are usable: finite, non-negative kp/ki/kd/kt, tau_s > 0, u_min < u_max.
  bool valid() const noexcept {
    return std::isfinite(kp) && std::isfinite(ki) && std::isfinite(kd) && std::isfinite(tau_s) &&
           std::isfinite(kt) && kp >= 0 && ki >= 0 && kd >= 0 && kt >= 0 && tau_s > 0 && u_min < u_max;
  }
};

struct PidState {
  double integral = 0.0;          // I, gain-weighted (output units)
  double derivative = 0.0;        // D, filtered
  double y_prev = 0.0;            // previous measurement
  double v = 0.0;                 // last unsaturated output
  double u = 0.0;                 // last saturated output
  bool initialised = false;       // y_prev valid
};

struct PidOutput {
  double u = 0.0;   // saturated output
  double v = 0.0;   // unsaturated output
  bool saturated = false;
  bool ok = true;   // false: a non-finite input was refused, state unchanged
};

/// One update. `external_saturation` > 0 reports that a downstream limit is clipping upwards (u too high for
/// it), < 0 downwards, 0 none. Real-time safe.
inline PidOutput pid_update(const PidGains& g, PidState& s, double r, double y, double dt_s, double ff = 0.0,
                            int external_saturation = 0) noexcept {
  PidOutput out;
  if (!std::isfinite(r) || !std::isfinite(y) || !std::isfinite(ff) || !(dt_s > 0) || !std::isfinite(dt_s)) {
    out.u = s.u;
    out.v = s.v;
    out.ok = false;
    return out;
  }
  const double e = r - y;
  const double y_prev = s.initialised ? s.y_prev : y;  // first sample: no derivative kick
  const double a = g.tau_s / (g.tau_s + dt_s);
  const double d = a * s.derivative - g.kd / (g.tau_s + dt_s) * (y - y_prev);
  const double v = g.kp * e + s.integral + d + ff;
  const double u = std::clamp(v, g.u_min, g.u_max);
  const double di = g.ki * dt_s * e;
  const int own = u < v ? 1 : (u > v ? -1 : 0);
  const int sat = own != 0 ? own : external_saturation;
  const bool freeze = (sat > 0 && di > 0) || (sat < 0 && di < 0);
  const double integral = s.integral + (freeze ? 0.0 : di) + g.kt * dt_s * (u - v);
  if (!std::isfinite(integral) || !std::isfinite(d)) {
    out.u = s.u;
    out.v = s.v;
    out.ok = false;
    return out;
  }
  s.integral = integral;
  s.derivative = d;
  s.y_prev = y;
  s.initialised = true;
  s.v = v;
  s.u = u;
  out.u = u;
  out.v = v;
  out.saturated = u != v;
  return out;
}

/// pid_update over n samples r[k], y[k], ff[k] from a fresh state, the saturated output into u[k] and the
/// unsaturated into v[k] (what the python-control model of this PID is checked against). Returns −1, or the
/// first sample whose input was refused (non-finite), where it stops. Real-time safe; the caller owns the buffers.
inline int pid_response(const PidGains& g, int n, const double* r, const double* y, const double* ff, double dt_s,
                        double* u, double* v) noexcept {
  PidState st;
  for (int k = 0; k < n; ++k) {
    const PidOutput o = pid_update(g, st, r[k], y[k], dt_s, ff[k]);
    if (!o.ok) return k;
    u[k] = o.u;
    v[k] = o.v;
  }
  return -1;
}

/// Changes gains without a bump: the integral absorbs the change of the P and D terms so that the next
/// update, at the last error and an unchanged measurement, returns the output the old gains would have:
///   I' = I + (Kp − Kp')·e + a·D − a'·D',   D' = D·Kd'/Kd,  a = τ/(τ + T), a' = τ'/(τ' + T).
/// Real-time safe. Invalid new gains are ignored (returns false).
inline bool pid_retune(const PidGains& old_gains, const PidGains& new_gains, PidState& s, double last_error,
                       double dt_s) noexcept {
  if (!new_gains.valid() || !(dt_s > 0) || !std::isfinite(last_error)) return false;
  const double a = old_gains.tau_s / (old_gains.tau_s + dt_s), a_new = new_gains.tau_s / (new_gains.tau_s + dt_s);
  const double d_new = old_gains.kd > 0 ? s.derivative * new_gains.kd / old_gains.kd : 0.0;
  s.integral += (old_gains.kp - new_gains.kp) * last_error + a * s.derivative - a_new * d_new;
  s.derivative = d_new;
  return true;
}

/// The PID's update in its unsaturated range as a discrete state space, the form the python-control harness
/// uses (python/harness/loadersim/harness/pid_model.py):
///   state z = [I, D[k−1], y[k−1]], inputs w = (r, y, ff), output v;  z[k+1] = A·z[k] + B·w[k], v = C·z + D·w,
/// with a = τ/(τ + T), c = Kd/(τ + T):
///   A = [[1, 0, 0], [0, a, c], [0, 0, 0]],  B = [[Ki·T, −Ki·T, 0], [0, −c, 0], [0, 1, 0]],
///   C = [1, a, c],  D = [Kp, −Kp − c, 1].
/// The saturation, the directional integrator clamp and the back-calculation term act only when the output
/// clips; the linear form is the update whenever it does not. Real-time safe.
struct PidLinear {
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d B = Eigen::Matrix3d::Zero();
  Eigen::RowVector3d C = Eigen::RowVector3d::Zero();
  Eigen::RowVector3d D = Eigen::RowVector3d::Zero();
};

inline PidLinear pid_linear(const PidGains& g, double dt_s) noexcept {
  const double a = g.tau_s / (g.tau_s + dt_s), c = g.kd / (g.tau_s + dt_s), kit = g.ki * dt_s;
  PidLinear l;
  l.A << 1.0, 0.0, 0.0, 0.0, a, c, 0.0, 0.0, 0.0;
  l.B << kit, -kit, 0.0, 0.0, -c, 0.0, 0.0, 1.0, 0.0;
  l.C << 1.0, a, c;
  l.D << g.kp, -g.kp - c, 1.0;
  return l;
}

}  // namespace loadersim
