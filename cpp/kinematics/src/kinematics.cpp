// Position level of the 2-DOF cab platform in closed form: the forward and inverse problems, then the inverse
// velocity problem and the Jacobians' views. See docs/kinematics.md. The position chain is in chain.hpp; the
// analytic rate analysis that fills the Jacobians (jacobians(), with motion and dynamics) is in dynamics.cpp.
#include <Eigen/LU>
#include <cmath>

#include "chain.hpp"
#include "loadersim/kinematics/mechanism.hpp"

namespace loadersim {
namespace {

using detail::Chain;
using detail::cross;
using detail::dot;
using detail::rotate;
using detail::scale;
using detail::solve_chain;
using detail::triangle;
using detail::V2;
using detail::write_pose;

bool finite(double a) { return std::isfinite(a); }

Eigen::Matrix3d skew(const Eigen::Vector3d& w) {
  Eigen::Matrix3d S;
  S << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return S;
}

}  // namespace

Status forward(const Mechanism& model, MechanismData& data, const Vector2& s) noexcept {
  if (!s.allFinite()) return Status::kNonFiniteInput;
  Chain<double> c;
  const Status st = solve_chain(model, s.x(), s.y(), c);
  if (st != Status::kOk) return st;
  data.s = s;
  write_pose(c, data, true);
  return Status::kOk;
}

Status inverse(const Mechanism& model, MechanismData& data, double roll_rad, double pitch_rad) noexcept {
  if (!finite(roll_rad) || !finite(pitch_rad)) return Status::kNonFiniteInput;
  const Mechanism::Planar& g = model.planar();
  const V2<double> a2{g.a2.x(), g.a2.y()}, a3{g.a3.x(), g.a3.y()}, a4{g.a4.x(), g.a4.y()};
  const V2<double> b2_0{g.b2_0.x(), g.b2_0.y()}, c4_0{g.c4_0.x(), g.c4_0.y()};
  const double cr = std::cos(roll_rad), sr = std::sin(roll_rad);
  const double cp = std::cos(pitch_rad), sp = std::sin(pitch_rad);
  const V2<double> e{cr, sr};  // y_p
  // Four-bar: B2 on the circle (A2, d2) and, since B3 = B2 − b23·e, on the circle (A3 + b23·e, d3).
  V2<double> b2{0, 0};
  if (!triangle(a2, a3 + scale(g.b23, e), g.d2, g.d3, g.side_b2_ik, b2)) return Status::kPoseNotReachable;
  const V2<double> r0 = b2_0 - a2, r = b2 - a2;
  const double c2 = dot(r0, r) * g.inv_d2sq, s2 = cross(r0, r) * g.inv_d2sq;
  const V2<double> c4 = a2 + rotate(c2, s2, c4_0 - a2);
  // The pose must be on the branch the forward problem follows: C4 on the same side of A2→A4 as in the
  // middle position (else actuator 4 would have to pass through its dead point to get there).
  if (!(g.side_c4 * cross(a4 - a2, c4 - a2) > 0.0)) return Status::kPoseBeyondActuator4DeadPoint;
  const V2<double> b3 = b2 - scale(g.b23, e);
  const V2<double> op = scale(0.5, b2 + b3);
  // R = Rx(roll)·Ry(pitch)
  Matrix3 R;
  R << cp, 0.0, sp, sr * sp, cr, -sr * cp, -cr * sp, sr, cr * cp;
  const Vector3 origin(0.0, op.y, op.z);
  const Vector3 B1 = origin + R * model.b1_p();
  // Same for actuator 1: the closure's branch indicator r = sin p·P − cos p·Q (see solve_chain) keeps its sign.
  {
    const Vector3 d1 = model.a1() - origin;
    const Vector3 u_rolled(d1.x(), cr * d1.y() + sr * d1.z(), -sr * d1.y() + cr * d1.z());  // in (x_r, y_p, z')
    const Vector3& b = model.b1_p();
    const double P = u_rolled.x() * b.x() + u_rolled.z() * b.z();
    const double Q = u_rolled.x() * b.z() - u_rolled.z() * b.x();
    if (!(model.side_pitch() * (sp * P - cp * Q) > 0.0)) return Status::kPoseBeyondActuator1DeadPoint;
  }
  const V2<double> d4 = a4 - c4;
  data.s = Vector2((B1 - model.a1()).norm(), std::sqrt(dot(d4, d4)));
  // Reported in (−π, π], as forward() would report them.
  constexpr double kPi = 3.141592653589793;
  data.roll_rad = std::abs(roll_rad) > kPi ? std::remainder(roll_rad, 2.0 * kPi) : roll_rad;
  data.pitch_rad = std::abs(pitch_rad) > kPi ? std::remainder(pitch_rad, 2.0 * kPi) : pitch_rad;
  data.R = R;
  data.origin = origin;
  data.B1 = B1;
  data.B2 = {0.0, b2.y, b2.z};
  data.B3 = {0.0, b3.y, b3.z};
  data.C4 = {0.0, c4.y, c4.z};
  data.rocker2_cs = Vector2(c2, s2);
  const V2<double> r3_0{g.b3_0.x() - a3.y, g.b3_0.y() - a3.z}, r3 = b3 - a3;
  data.rocker3_cs = Vector2(dot(r3_0, r3) * g.inv_d3sq, cross(r3_0, r3) * g.inv_d3sq);
  return Status::kOk;
}

Status inverse_velocity(const Mechanism& model, MechanismData& data, const Vector2& s, const Vector2& omega_xy,
                        Frame frame) noexcept {
  if (!omega_xy.allFinite()) return Status::kNonFiniteInput;
  const Status st = jacobians(model, data, s);
  if (st != Status::kOk) return st;
  const Matrix32 J = angular_jacobian(data, frame);
  const Matrix2 A = J.topRows<2>();
  const double det = A.determinant();
  const double scale_sq = A.squaredNorm();
  if (!(std::abs(det) > 1e-12 * scale_sq)) return Status::kSingular;
  data.s_dot = A.inverse() * omega_xy;
  return Status::kOk;
}

Status integrate_inverse_velocity(const Mechanism& model, MechanismData& data, const Vector2& s0, int n,
                                  const double* omega_xy, double dt_s, Frame frame, double* s_out, double* s_dot_out,
                                  int* failed_at, Vector2* failed_s) noexcept {
  if (failed_at) *failed_at = -1;
  auto rate = [&](const Vector2& at, const Vector2& om, Vector2& out) {
    const Status st = inverse_velocity(model, data, at, om, frame);
    out = data.s_dot;
    return st;
  };
  Vector2 x = s0;
  for (int k = 0; k < n; ++k) {
    s_out[2 * k] = x.x(), s_out[2 * k + 1] = x.y();
    const Vector2 w0(omega_xy[2 * k], omega_xy[2 * k + 1]);
    const Vector2 w1 = k + 1 < n ? Vector2(omega_xy[2 * (k + 1)], omega_xy[2 * (k + 1) + 1]) : w0;
    const Vector2 wm = 0.5 * (w0 + w1);
    Vector2 k1, k2, k3, k4;
    Status st = rate(x, w0, k1);
    s_dot_out[2 * k] = k1.x(), s_dot_out[2 * k + 1] = k1.y();
    if (st == Status::kOk) st = rate(x + 0.5 * dt_s * k1, wm, k2);
    if (st == Status::kOk) st = rate(x + 0.5 * dt_s * k2, wm, k3);
    if (st == Status::kOk) st = rate(x + dt_s * k3, w1, k4);
    if (st != Status::kOk) {
      if (failed_at) *failed_at = k;
      if (failed_s) *failed_s = x;
      return st;
    }
    x += dt_s / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  return Status::kOk;
}

Matrix32 point_jacobian(const MechanismData& data, const Vector3& r_p) noexcept {
  const Vector3 r = data.R * r_p;
  return data.J_origin - skew(r) * data.J_omega;
}

Matrix32 angular_jacobian(const MechanismData& data, Frame frame) noexcept {
  if (frame == Frame::kPlatform) return data.R.transpose() * data.J_omega;
  return data.J_omega;
}

}  // namespace loadersim
