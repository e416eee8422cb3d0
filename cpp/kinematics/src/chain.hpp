// Private to cpp/kinematics (and the test oracle, tests/cpp/oracle.cpp): the closed-form position chain of the
// paper's Fig. 2, written once as a template on the scalar type, and what the two rate analyses share.
//
// With double the chain is the forward problem (kinematics.cpp) and the position level of the analytic rate
// analysis (dynamics.cpp); with the test oracle's Jet (tests/cpp/jet.hpp) it also yields every Jacobian and the
// exact velocity and acceleration terms. A Jet's sqrt and value() are found by argument-dependent lookup.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <limits>

#include "loadersim/kinematics/mechanism.hpp"

namespace loadersim::detail {

inline double value(double a) noexcept { return a; }

// ---- tiny vector types over a scalar T (double or Jet) ---------------------------------------------------
template <class T>
struct V2 {  // (y, z) in the four-bar plane
  T y, z;
};
template <class T>
struct V3 {
  T x, y, z;
};

template <class T>
V2<T> v2(const Eigen::Vector2d& p) {
  return {T(p.x()), T(p.y())};
}
template <class A, class B>
auto operator+(const V2<A>& a, const V2<B>& b) {
  return V2<decltype(a.y + b.y)>{a.y + b.y, a.z + b.z};
}
template <class A, class B>
auto operator-(const V2<A>& a, const V2<B>& b) {
  return V2<decltype(a.y - b.y)>{a.y - b.y, a.z - b.z};
}
template <class T, class K>
auto scale(const K& k, const V2<T>& a) {
  return V2<decltype(k * a.y)>{k * a.y, k * a.z};
}
template <class A, class B>
auto dot(const V2<A>& a, const V2<B>& b) {
  return a.y * b.y + a.z * b.z;
}
template <class A, class B>
auto cross(const V2<A>& a, const V2<B>& b) {  // x-component of (0,a) × (0,b)
  return a.y * b.z - a.z * b.y;
}
// Rotation about +x by the angle whose cosine and sine are (c, s).
template <class T, class B>
auto rotate(const T& c, const T& s, const V2<B>& v) {
  return V2<decltype(c * v.y)>{c * v.y - s * v.z, s * v.y + c * v.z};
}
template <class A, class B>
auto operator+(const V3<A>& a, const V3<B>& b) {
  return V3<decltype(a.x + b.x)>{a.x + b.x, a.y + b.y, a.z + b.z};
}
template <class A, class B>
auto operator-(const V3<A>& a, const V3<B>& b) {
  return V3<decltype(a.x - b.x)>{a.x - b.x, a.y - b.y, a.z - b.z};
}
template <class T, class K>
auto scale(const K& k, const V3<T>& a) {
  return V3<decltype(k * a.x)>{k * a.x, k * a.y, k * a.z};
}
template <class T>
V3<T> v3(const Eigen::Vector3d& p) {
  return {T(p.x()), T(p.y()), T(p.z())};
}
template <class T>
V3<T> lift(const V2<T>& p) {  // a point of the four-bar plane x = 0
  return {T(0.0), p.y, p.z};
}

// The second relationship of the paper's Fig. 2 in the plane: the point X at distance a from P and b from Q,
// on the side `side` of the directed line P→Q (+1: left, i.e. cross(Q−P, X−P) > 0). False when the triangle
// does not close (or closes flat, which is the singular border of the assemblable set).
// X = P + k_along·PQ + k_normal·n(PQ), n(v) = x_r × v = (−v.z, v.y), with k_along = α/L, k_normal = β/L:
// written with 1/L² so that it costs one reciprocal and one square root.
template <class TP, class TQ, class Ta, class Tb, class TX>
bool triangle(const V2<TP>& P, const V2<TQ>& Q, const Ta& a, const Tb& b, double side, V2<TX>& X) {
  using std::sqrt;
  const auto PQ = Q - P;
  const auto L2 = dot(PQ, PQ);
  if (!(value(L2) > 0.0)) return false;
  const auto inv_L2 = 1.0 / L2;
  const auto a2 = a * a;
  const auto k_along = 0.5 * (a2 + L2 - b * b) * inv_L2;
  const auto kn2 = a2 * inv_L2 - k_along * k_along;  // (β/L)²
  if (!(value(kn2) > 0.0)) return false;
  const auto k_normal = side * sqrt(kn2);
  X.y = P.y + k_along * PQ.y - k_normal * PQ.z;
  X.z = P.z + k_along * PQ.z + k_normal * PQ.y;
  return true;
}

// triangle() with a fixed side P→Q whose |PQ|² and 1/|PQ|² are known: no division at run time.
template <class Tb, class TX>
bool triangle_fixed(const V2<double>& P, const V2<double>& PQ, double L2, double inv_L2, double a, const Tb& b,
                    double side, V2<TX>& X) {
  using std::sqrt;
  const double a2 = a * a;
  const auto k_along = (0.5 * inv_L2) * ((a2 + L2) - b * b);
  const auto kn2 = a2 * inv_L2 - k_along * k_along;
  if (!(value(kn2) > 0.0)) return false;
  const auto k_normal = side * sqrt(kn2);
  X.y = P.y + k_along * PQ.y - k_normal * PQ.z;
  X.z = P.z + k_along * PQ.z + k_normal * PQ.y;
  return true;
}

// The planar part of the chain: everything actuator 4 sets (it depends on s4 alone).
template <class T>
struct FourBar {
  V2<T> c4, b2, b3, op;  // C4, B2, B3, O_p in the four-bar plane
  V2<T> yp;              // y_p (its x component is 0)
  T rot2_c, rot2_s;      // rocker 2 rotation from the middle position (cos, sin)
  T rot3_c, rot3_s;      // rocker 3 rotation
};

// Every point of the mechanism for lengths (s1, s4), by successive unit vectors.
template <class T>
struct Chain : FourBar<T> {
  T cp, sp;      // cos, sin of pitch about y_p
  V3<T> xp, zp;  // platform axes x_p, z_p
  V3<T> b1;      // B1
};

template <class T>
Status solve_fourbar(const Mechanism& m, const T& s4, FourBar<T>& c) {
  using std::sqrt;
  const Mechanism::Planar& g = m.planar();
  const V2<double> a2{g.a2.x(), g.a2.y()}, a3{g.a3.x(), g.a3.y()}, a4{g.a4.x(), g.a4.y()};
  const V2<double> b2_0{g.b2_0.x(), g.b2_0.y()}, b3_0{g.b3_0.x(), g.b3_0.y()}, c4_0{g.c4_0.x(), g.c4_0.y()};
  if (!(value(s4) > 0.0)) return Status::kActuator4NotAssemblable;  // a length is positive
  // 1. Triangle A2-A4-C4: |A2C4| = c2 (lever), |A4C4| = s4.
  if (!triangle_fixed(a2, a4 - a2, g.l24sq, g.inv_l24sq, g.c2, s4, g.side_c4, c.c4))
    return Status::kActuator4NotAssemblable;
  // 2. Rocker 2 turns as a rigid body: the rotation that takes A2C4 (middle) to A2C4 (now) also takes A2B2.
  const V2<double> lever0 = c4_0 - a2;
  const auto lever = c.c4 - a2;
  c.rot2_c = dot(lever0, lever) * g.inv_c2sq;
  c.rot2_s = cross(lever0, lever) * g.inv_c2sq;
  c.b2 = a2 + rotate(c.rot2_c, c.rot2_s, b2_0 - a2);
  // 3. Four-bar closure: |B2B3| = b23, |A3B3| = d3.
  if (!triangle(c.b2, a3, g.b23, g.d3, g.side_b3, c.b3)) return Status::kFourBarNotAssemblable;
  const V2<double> r3_0 = b3_0 - a3;
  const auto r3 = c.b3 - a3;
  c.rot3_c = dot(r3_0, r3) * g.inv_d3sq;
  c.rot3_s = cross(r3_0, r3) * g.inv_d3sq;
  c.yp = scale(g.inv_b23, c.b2 - c.b3);
  c.op = scale(0.5, c.b2 + c.b3);
  return Status::kOk;
}

template <class T>
Status solve_pitch(const Mechanism& m, const T& s1, Chain<T>& c) {
  using std::sqrt;
  if (!(value(s1) > 0.0)) return Status::kActuator1NotAssemblable;  // a length is positive
  // 4. Actuator 1: pitch about y_p such that |A1B1| = s1. In the rolled frame (x_r, y_p, z'), with
  //    u = A1 − O_p and b = B1 in platform axes: s1² = |b|² + |u|² − 2[P cos p + Q sin p + u_y b_y].
  const Eigen::Vector3d& A1 = m.a1();
  const Eigen::Vector3d& b = m.b1_p();
  const double dx = A1.x();
  const auto dy = A1.y() - c.op.y;
  const auto dz = A1.z() - c.op.z;
  const auto uy = c.yp.y * dy + c.yp.z * dz;
  const auto uz = c.yp.y * dz - c.yp.z * dy;  // z' = x_r × y_p = (0, −y_pz, y_py)
  const auto P = uz * b.z() + dx * b.x();
  const auto Q = dx * b.z() - uz * b.x();
  const auto W = 0.5 * (dy * dy + dz * dz - s1 * s1 + (b.squaredNorm() + dx * dx)) - uy * b.y();
  const auto rho2 = P * P + Q * Q;
  const auto r2 = rho2 - W * W;
  if (!(value(r2) > 0.0)) return Status::kActuator1NotAssemblable;
  const auto r = m.side_pitch() * sqrt(r2);
  const auto inv_rho2 = 1.0 / rho2;
  c.cp = (W * P - r * Q) * inv_rho2;
  c.sp = (W * Q + r * P) * inv_rho2;
  // 5. Platform axes: x_p = cos p·x_r − sin p·z',  z_p = sin p·x_r + cos p·z'.
  const auto zpy = -c.yp.z, zpz = c.yp.y;  // z' (x component 0)
  c.xp = {c.cp, -c.sp * zpy, -c.sp * zpz};
  c.zp = {c.sp, c.cp * zpy, c.cp * zpz};
  const V3<T> yp3 = lift(c.yp);
  c.b1 = lift(c.op) + scale(b.x(), c.xp) + scale(b.y(), yp3) + scale(b.z(), c.zp);
  return Status::kOk;
}

template <class T>
Status solve_chain(const Mechanism& m, const T& s1, const T& s4, Chain<T>& c) {
  const Status st = solve_fourbar(m, s4, c);
  return st != Status::kOk ? st : solve_pitch(m, s1, c);
}

// ---- pose output shared by forward() and the Jet path ---------------------------------------------------
// Pose output shared by every call. The angles cost two atan2 (a third of the forward problem), so only the
// position-level calls (`with_angles`) compute them; the rate and dynamics calls mark them not computed (NaN).
template <class T>
void write_pose(const Chain<T>& c, MechanismData& d, bool with_angles) {
  d.B2 = {0.0, value(c.b2.y), value(c.b2.z)};
  d.B3 = {0.0, value(c.b3.y), value(c.b3.z)};
  d.C4 = {0.0, value(c.c4.y), value(c.c4.z)};
  d.origin = {0.0, value(c.op.y), value(c.op.z)};
  d.B1 = {value(c.b1.x), value(c.b1.y), value(c.b1.z)};
  const double ypy = value(c.yp.y), ypz = value(c.yp.z);
  d.R.col(0) = Eigen::Vector3d(value(c.xp.x), value(c.xp.y), value(c.xp.z));
  d.R.col(1) = Eigen::Vector3d(0.0, ypy, ypz);
  d.R.col(2) = Eigen::Vector3d(value(c.zp.x), value(c.zp.y), value(c.zp.z));
  d.rocker2_cs = Vector2(value(c.rot2_c), value(c.rot2_s));
  d.rocker3_cs = Vector2(value(c.rot3_c), value(c.rot3_s));
  if (with_angles) {
    d.roll_rad = std::atan2(ypz, ypy);
    d.pitch_rad = std::atan2(value(c.sp), value(c.cp));
  } else {
    d.roll_rad = d.pitch_rad = std::numeric_limits<double>::quiet_NaN();
  }
}

// Kinematic quantities of one body with mass, in the base frame.
struct BodyMotion {
  Matrix32 Jv, Jw;           // velocity of the mass centre, angular velocity (3x2 each)
  Eigen::Vector3d a, w, e;   // acceleration of the mass centre, angular velocity, angular acceleration
  Eigen::Matrix3d I;         // inertia about the mass centre, base axes
};

// Adds the body's share of the virtual-power balance (3.6) to F and of the kinetic energy to M.
inline void accumulate(const BodyMotion& b, double mass, const Eigen::Vector3d& gravity, Vector2& F, Matrix2& M) {
  const Eigen::Vector3d torque = b.I.lazyProduct(b.e) + b.w.cross(b.I.lazyProduct(b.w));
  const Matrix32 IJw = b.I.lazyProduct(b.Jw);
  F.noalias() += b.Jv.transpose().lazyProduct(mass * (b.a - gravity)) + b.Jw.transpose().lazyProduct(torque);
  M.noalias() += mass * b.Jv.transpose().lazyProduct(b.Jv) + b.Jw.transpose().lazyProduct(IJw);
}

// How far an evaluation goes: Jacobians only, plus the motion, plus the dynamics.
enum class Level { kJacobians, kMotion, kDynamics };

}  // namespace loadersim::detail
