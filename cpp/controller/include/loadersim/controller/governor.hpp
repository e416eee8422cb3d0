#pragma once

#include <cstddef>
#include <cstdint>
// Reference governor: the limiter that keeps a reference inside stroke, velocity and acceleration limits.
// One axis at a time, real-time safe (noexcept, no allocation). The supervisor applies it to the reference it
// passes to the controller; the motion planner applies the same function, with its own limits, to the planned
// reference (python/harness/loadersim/planner.py), so the two count limiting events alike.
#include <algorithm>
#include <cmath>
#include <limits>

namespace loadersim {

/// Bits of the mask that `govern` and `track_reference` return: which limit acted on a sample.
enum GovernorActed : int {
  kGovernedPosition = 1,      // the reference lay outside [s_min, s_max]
  kGovernedVelocity = 2,      // |v| > v_max, or faster than the room to brake before a stroke limit allows
  kGovernedAcceleration = 4,  // |a| > a_max
  kGovernedJump = 8,          // a step the reference's own velocity and acceleration do not explain
  kGoverning = 16,            // track_reference: the governor, not the input, set this sample (limiting or
                              // catching up after a limit)
};

/// Limits of one axis. Lengths in m, velocity in m/s, acceleration in m/s².
struct GovernorLimits {
  double s_min_m = 0, s_max_m = 0;  // stroke window
  double v_max_mps = 0;             // |v| bound
  double a_max_mps2 = 0;            // |a| bound
  // Optional velocity envelope of the acceleration, what a valve-driven cylinder can give at speed: |a| ≤
  // a_rest_mps2 − a_drop_mps2_per_mps2·v² as well (the force lost to the valve drops grows with the flow squared).
  // The defaults leave it out. Braking before a stroke limit uses the envelope's lowest value, at v_max.
  double a_rest_mps2 = std::numeric_limits<double>::infinity();
  double a_drop_mps2_per_mps2 = 0;

  /// The acceleration bound at velocity v (taken at v_max beyond it), m/s².
  double accel_at(double v) const noexcept {
    const double w = std::min(std::abs(v), v_max_mps);
    return std::min(a_max_mps2, a_rest_mps2 - a_drop_mps2_per_mps2 * w * w);
  }
  /// The braking rate used for the room before a stroke limit: the bound at v_max, m/s².
  double braking() const noexcept { return accel_at(v_max_mps); }
};

/// The governor's tracking law: damping ζ (well damped, 1.5 % overshoot on a step) and the default bandwidth, far
/// above the planned reference's content (f_gr ≤ 20 Hz is filtered before it) and far below the sample rate for
/// a stable discrete law (25 Hz at 2 kHz: ω·dt = 0.08).
constexpr double kGovernorDamping = 0.9;
constexpr double kGovernorBandwidthHz = 25.0;

/// Second-order governor for one axis, one sample of dt. (s, v) is the last applied sample; (s_d, v_d, a_d) the
/// input for the new one. It follows the input by a well-damped (ζ = 0.9) tracking law of `bandwidth_hz` on the
/// error at the new sample, predicted from the last one (ŝ = s + v·dt, v̂ = v + a_d·dt),
///   a = a_d + 2ζω (v_d − v̂) + ω² (s_d − ŝ),  clamped to ±a_max (and to a_prev ± j_max·dt when j_max > 0),
/// then held inside the velocity envelope |v| ≤ min(v_max, √(2 a_max · room to the limit)) judged at the
/// predicted next position, and integrated by the trapezoid rule. (s, v) is the governor's state; a_out the
/// acceleration it applied. Returns the mask of GovernorActed bits (position, velocity, acceleration).
/// Stability at the sample rate needs ω·dt well below 1 (25 Hz at 2 kHz: ω·dt = 0.08).
inline int govern(double& s, double& v, double& a_out, double s_d, double v_d, double a_d,
                  const GovernorLimits& lim, double dt, double a_prev = 0.0, double j_max = 0.0,
                  double bandwidth_hz = kGovernorBandwidthHz) noexcept {
  int acted = 0;
  const double vmax = lim.v_max_mps, smin = lim.s_min_m, smax = lim.s_max_m;
  const double amax = lim.accel_at(v), abrake = lim.braking();
  if (s_d > smax) s_d = smax, v_d = std::min(v_d, 0.0), a_d = 0, acted |= kGovernedPosition;
  if (s_d < smin) s_d = smin, v_d = std::max(v_d, 0.0), a_d = 0, acted |= kGovernedPosition;
  const double w = 2.0 * 3.141592653589793 * bandwidth_hz;  // the governor's own tracking bandwidth
  // The error is taken at the sample being computed: on a settled track the output then equals the input at the
  // same sample (not the next one), and the hand-back test of track_reference can pass while the input moves.
  const double s_hat = s + v * dt, v_hat = v + a_d * dt;
  double a = a_d + 2.0 * kGovernorDamping * w * (v_d - v_hat) + w * w * (s_d - s_hat);
  if (a > amax) a = amax, acted |= kGovernedAcceleration;
  if (a < -amax) a = -amax, acted |= kGovernedAcceleration;
  if (j_max > 0) a = std::clamp(a, a_prev - j_max * dt, a_prev + j_max * dt);  // smooth starts of a park or ramp
  // Velocity envelope: |v| ≤ vmax, and room to brake at amax before either limit, judged at the predicted next
  // position so that braking starts in time. The acceleration that reaches the envelope is bounded by amax
  // too: when braking is needed it is −amax, never a jump.
  const double s_next = s + v * dt;
  const double up = std::min(vmax, std::sqrt(2.0 * abrake * std::max(smax - s_next, 0.0)));
  const double down = std::max(-vmax, -std::sqrt(2.0 * abrake * std::max(s_next - smin, 0.0)));
  if (v + a * dt > up) a = std::max((up - v) / dt, -amax), acted |= kGovernedVelocity;
  if (v + a * dt < down) a = std::min((down - v) / dt, amax), acted |= kGovernedVelocity;
  const double vn = v + a * dt;
  const double sn = std::clamp(s + 0.5 * (v + vn) * dt, smin, smax);
  a_out = (vn - v) / dt;
  s = sn;
  v = vn;
  return acted;
}

/// The limits a sample (s_d, v_d, a_d) breaks, as GovernorActed bits: 0 when it lies inside every limit
/// (stroke, velocity, acceleration at v_d, and the room to brake before either stroke limit).
inline int limits_broken(double s_d, double v_d, double a_d, const GovernorLimits& lim) noexcept {
  const double abrake = lim.braking();
  const double room_up = std::sqrt(2.0 * abrake * std::max(lim.s_max_m - s_d, 0.0));
  const double room_down = std::sqrt(2.0 * abrake * std::max(s_d - lim.s_min_m, 0.0));
  int broken = 0;
  if (s_d < lim.s_min_m || s_d > lim.s_max_m) broken |= kGovernedPosition;
  if (std::abs(v_d) > lim.v_max_mps || v_d > room_up || -v_d > room_down) broken |= kGovernedVelocity;
  if (std::abs(a_d) > lim.accel_at(v_d)) broken |= kGovernedAcceleration;
  return broken;
}

/// State of `track_reference` for one axis: the applied reference and whether it is passing the input through.
struct TrackState {
  double s = 0, v = 0, a = 0;  // applied reference: m, m/s, m/s²
  bool tracking = false;       // true: the input is passed through untouched
};

/// One sample of the pass-through governor. While the input (s_d, v_d, a_d) lies inside every limit (stroke,
/// velocity, acceleration, braking room) and follows from the last applied sample, it is passed through
/// untouched; otherwise `govern` takes over, and hands back once it has caught up with the input (1 µm,
/// 0.1 mm/s). Returns the mask of GovernorActed bits: 0 while passing through, kGoverning and the limits that
/// acted otherwise.
inline int track_reference(TrackState& st, double s_d, double v_d, double a_d, const GovernorLimits& lim,
                           double dt) noexcept {
  // ...and only if its position follows from the last applied one (a step that the caller's ṡ, s̈ do not
  // explain is not passed on)
  const double predicted = st.s + st.v * dt;
  const bool consistent = std::abs(s_d - predicted) <= 0.5 * lim.accel_at(v_d) * dt * dt + 1e-7;
  const bool inside = limits_broken(s_d, v_d, a_d, lim) == 0 && (consistent || !st.tracking);
  if (inside && st.tracking) {
    st.s = s_d, st.v = v_d, st.a = a_d;
    return 0;
  }
  int acted = kGoverning | govern(st.s, st.v, st.a, s_d, v_d, a_d, lim, dt);
  if (st.tracking && !consistent) acted |= kGovernedJump;
  st.tracking = inside && std::abs(st.s - s_d) < 1e-6 && std::abs(st.v - v_d) < 1e-4;
  return acted;
}

/// The first-sample rule of a governed sequence: it starts on its first sample, passed through, when that sample
/// is inside the limits; otherwise at rest on it (clamped into the stroke), governing. Returns the sample's mask.
inline int start_track(TrackState& st, double s_d, double v_d, double a_d, const GovernorLimits& lim) noexcept {
  const int broken = limits_broken(s_d, v_d, a_d, lim);  // track_reference's own test
  st = broken == 0 ? TrackState{s_d, v_d, a_d, true}
                   : TrackState{std::clamp(s_d, lim.s_min_m, lim.s_max_m), 0.0, 0.0, false};
  return broken == 0 ? 0 : kGoverning | broken;
}

/// The pass-through governor over a whole sequence of one axis: n samples of the input s_d, v_d, a_d (strided by
/// `stride` doubles, so an (n, 2) row-major array's column is one call) into s, v, a and the GovernorActed masks.
/// The first sample follows start_track's rule. Real-time safe; the caller owns the buffers.
inline void govern_sequence(int n, const double* s_d, const double* v_d, const double* a_d, int stride,
                            const GovernorLimits& lim, double dt, double* s, double* v, double* a,
                            std::int32_t* acted) noexcept {
  if (n <= 0) return;
  TrackState st;
  acted[0] = start_track(st, s_d[0], v_d[0], a_d[0], lim);
  s[0] = st.s, v[0] = st.v, a[0] = st.a;
  for (int k = 1; k < n; ++k) {
    const std::ptrdiff_t j = static_cast<std::ptrdiff_t>(stride) * k;
    acted[j] = track_reference(st, s_d[j], v_d[j], a_d[j], lim, dt);
    s[j] = st.s, v[j] = st.v, a[j] = st.a;
  }
}

}  // namespace loadersim
