// Closed-form kinematics and virtual-power dynamics of the 2-DOF cab platform. See docs/kinematics.md.
//
// The position chain is written once, as a template on the scalar type: with double it is the forward
// problem; with detail::Jet it also yields every Jacobian and the exact velocity and acceleration terms (the
// oracle, oracle.hpp). The hot path differentiates the loop closures by hand (the "Analytic rate analysis"
// section below), which is about twice as fast; the tests hold the two to 1e-12.
#include "loadersim/kinematics/mechanism.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include "loadersim/kinematics/jet.hpp"
#include "lru_cache.hpp"
#include "loadersim/kinematics/oracle.hpp"

namespace loadersim {
namespace {

using detail::Jet;
using detail::value;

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

Eigen::Vector3d val(const V3<Jet>& p) { return {p.x.v, p.y.v, p.z.v}; }
Eigen::Vector3d rate(const V3<Jet>& p) { return {p.x.d, p.y.d, p.z.d}; }
Eigen::Vector3d accel(const V3<Jet>& p) { return {p.x.dd, p.y.dd, p.z.dd}; }
Matrix32 jac(const V3<Jet>& p) {
  Matrix32 J;
  J << p.x.g0, p.x.g1, p.y.g0, p.y.g1, p.z.g0, p.z.g1;
  return J;
}
RowVector2 grad(const Jet& a) { return {a.g0, a.g1}; }

bool finite(double a) { return std::isfinite(a); }

// The second relationship of the paper's Fig. 2 in the plane: the point X at distance a from P and b from Q,
// on the side `side` of the directed line P→Q (+1: left, i.e. cross(Q−P, X−P) > 0). False when the triangle
// does not close (or closes flat, which is the singular border of the assemblable set).
// X = P + k_along·PQ + k_normal·n(PQ), n(v) = x_r × v = (−v.z, v.y), with k_along = α/L, k_normal = β/L:
// written with 1/L² so that it costs one reciprocal and one square root.
template <class TP, class TQ, class Ta, class Tb, class TX>
bool triangle(const V2<TP>& P, const V2<TQ>& Q, const Ta& a, const Tb& b, double side, V2<TX>& X) {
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
  using detail::sqrt;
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
  using detail::sqrt;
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
  using detail::sqrt;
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

Eigen::Matrix3d skew(const Eigen::Vector3d& w) {
  Eigen::Matrix3d S;
  S << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return S;
}

// Kinematic quantities of one body with mass, in the base frame.
struct BodyMotion {
  Matrix32 Jv, Jw;           // velocity of the mass centre, angular velocity (3x2 each)
  Eigen::Vector3d a, w, e;   // acceleration of the mass centre, angular velocity, angular acceleration
  Eigen::Matrix3d I;         // inertia about the mass centre, base axes
};

// Adds the body's share of the virtual-power balance (3.6) to F and of the kinetic energy to M.
void accumulate(const BodyMotion& b, double mass, const Eigen::Vector3d& gravity, Vector2& F, Matrix2& M) {
  const Eigen::Vector3d torque = b.I.lazyProduct(b.e) + b.w.cross(b.I.lazyProduct(b.w));
  const Matrix32 IJw = b.I.lazyProduct(b.Jw);
  F.noalias() += b.Jv.transpose().lazyProduct(mass * (b.a - gravity)) + b.Jw.transpose().lazyProduct(torque);
  M.noalias() += mass * b.Jv.transpose().lazyProduct(b.Jv) + b.Jw.transpose().lazyProduct(IJw);
}

// Body swinging with an actuator line A→B of length s: u = (B − A)/s; ω = u × u̇ (no spin), I = I_t(1 − uuᵀ).
void actuator_body(const V3<Jet>& A, const V3<Jet>& B, const Jet& s, const ActuatorBodyParams& p, bool piston,
                   const Eigen::Vector3d& gravity, Vector2& F, Matrix2& M) {
  const V3<Jet> u = scale(1.0 / s, B - A);
  const V3<Jet> com = piston ? B - scale(p.com_offset_m, u) : A + scale(p.com_offset_m, u);
  const Eigen::Vector3d uv = val(u);
  const Matrix32 Ju = jac(u);
  BodyMotion b;
  b.Jv = jac(com);
  b.a = accel(com);
  b.Jw.col(0) = uv.cross(Ju.col(0));
  b.Jw.col(1) = uv.cross(Ju.col(1));
  b.w = uv.cross(rate(u));
  b.e = uv.cross(accel(u));
  b.I = p.transverse_inertia_kgm2 * (Eigen::Matrix3d::Identity() - uv * uv.transpose());
  accumulate(b, p.mass_kg, gravity, F, M);
}

void rocker_body(const Eigen::Vector3d& A, const Jet& c, const Jet& s, const RockerBodyParams& p,
                 const Eigen::Vector3d& gravity, Vector2& F, Matrix2& M) {
  const V2<double> a{A.y(), A.z()};
  const V2<double> r0{p.com_m.y() - A.y(), p.com_m.z() - A.z()};
  const V2<Jet> com2 = a + rotate(c, s, r0);
  const V3<Jet> com{Jet(p.com_m.x()), com2.y, com2.z};
  Eigen::Matrix3d Rx = Eigen::Matrix3d::Identity();
  Rx(1, 1) = c.v;
  Rx(1, 2) = -s.v;
  Rx(2, 1) = s.v;
  Rx(2, 2) = c.v;
  BodyMotion b;
  b.Jv = jac(com);
  b.a = accel(com);
  // θ̇ = c·(sin θ)˙ − s·(cos θ)˙ ; θ̈ = c·(sin θ)¨ − s·(cos θ)¨
  b.Jw.setZero();
  b.Jw.row(0) = c.v * grad(s) - s.v * grad(c);
  b.w = Eigen::Vector3d(c.v * s.d - s.v * c.d, 0, 0);
  b.e = Eigen::Vector3d(c.v * s.dd - s.v * c.dd, 0, 0);
  b.I = Rx * p.inertia_kgm2 * Rx.transpose();
  accumulate(b, p.mass_kg, gravity, F, M);
}

enum class Level { kJacobians, kMotion, kDynamics };

// The Jet path (test oracle): pose, Jacobians, motion and dynamics by Taylor arithmetic through the chain.
Status evaluate_jet(const Mechanism& m, MechanismData& d, const Vector2& s, const Vector2& s_dot,
                const Vector2& s_ddot, Level level) {
  if (!s.allFinite() || !s_dot.allFinite() || !s_ddot.allFinite()) return Status::kNonFiniteInput;
  const Jet s1(s.x(), 1.0, 0.0, s_dot.x(), s_ddot.x());
  const Jet s4(s.y(), 0.0, 1.0, s_dot.y(), s_ddot.y());
  Chain<Jet> c;
  const Status st = solve_chain(m, s1, s4, c);
  if (st != Status::kOk) return st;
  d.s = s;
  write_pose(c, d, false);

  // Angular velocity: R = Rx(roll)·Ry(pitch) ⇒ ω = roll˙·x_r + pitch˙·y_p.
  // roll˙ = y_p × y_p˙ (planar), pitch˙ = cos p·(sin p)˙ − sin p·(cos p)˙.
  const Eigen::Vector3d yp(0.0, c.yp.y.v, c.yp.z.v);
  const Eigen::Vector3d zr(0.0, -c.yp.z.v, c.yp.y.v);  // z' = x_r × y_p
  const RowVector2 g_roll = c.yp.y.v * grad(c.yp.z) - c.yp.z.v * grad(c.yp.y);
  const RowVector2 g_pitch = c.cp.v * grad(c.sp) - c.sp.v * grad(c.cp);
  d.J_omega = Eigen::Vector3d::UnitX() * g_roll + yp * g_pitch;

  const V3<Jet> op = lift(c.op);
  const V3<Jet> yp3 = lift(c.yp);
  const Eigen::Vector3d& rk = m.params().platform_com_m;
  const V3<Jet> com = op + scale(rk.x(), c.xp) + scale(rk.y(), yp3) + scale(rk.z(), c.zp);
  d.J_origin = jac(op);
  d.J_com = jac(com);
  d.J_rocker2 = c.rot2_c.v * grad(c.rot2_s) - c.rot2_s.v * grad(c.rot2_c);
  d.J_rocker3 = c.rot3_c.v * grad(c.rot3_s) - c.rot3_s.v * grad(c.rot3_c);
  if (level == Level::kJacobians) return Status::kOk;

  d.s_dot = s_dot;
  d.s_ddot = s_ddot;
  const double roll_d = c.yp.y.v * c.yp.z.d - c.yp.z.v * c.yp.y.d;
  const double roll_dd = c.yp.y.v * c.yp.z.dd - c.yp.z.v * c.yp.y.dd;
  const double pitch_d = c.cp.v * c.sp.d - c.sp.v * c.cp.d;
  const double pitch_dd = c.cp.v * c.sp.dd - c.sp.v * c.cp.dd;
  d.omega = roll_d * Eigen::Vector3d::UnitX() + pitch_d * yp;
  // ε = roll¨·x_r + pitch¨·y_p + pitch˙·y_p˙, with y_p˙ = roll˙·z'
  d.epsilon = roll_dd * Eigen::Vector3d::UnitX() + pitch_dd * yp + (pitch_d * roll_d) * zr;
  d.v_origin = rate(op);
  d.a_origin = accel(op);
  d.v_com = rate(com);
  d.a_com = accel(com);
  if (level == Level::kMotion) return Status::kOk;

  const MechanismParams& p = m.params();
  const Eigen::Vector3d gravity(0.0, 0.0, -p.gravity_mps2);
  Vector2 F = Vector2::Zero();
  Matrix2 M = Matrix2::Zero();
  {
    BodyMotion b;
    b.Jv = d.J_com;
    b.a = d.a_com;
    b.Jw = d.J_omega;
    b.w = d.omega;
    b.e = d.epsilon;
    b.I = d.R * p.platform_inertia_kgm2 * d.R.transpose();
    accumulate(b, p.platform_mass_kg, gravity, F, M);
  }
  if (p.rocker2.mass_kg > 0) rocker_body(p.A2, c.rot2_c, c.rot2_s, p.rocker2, gravity, F, M);
  if (p.rocker3.mass_kg > 0) rocker_body(p.A3, c.rot3_c, c.rot3_s, p.rocker3, gravity, F, M);
  const V3<Jet> A1 = v3<Jet>(p.A1), A4 = v3<Jet>(p.A4);
  const V3<Jet> C4 = lift(c.c4);
  if (p.cylinder1.mass_kg > 0) actuator_body(A1, c.b1, s1, p.cylinder1, false, gravity, F, M);
  if (p.piston1.mass_kg > 0) actuator_body(A1, c.b1, s1, p.piston1, true, gravity, F, M);
  if (p.cylinder4.mass_kg > 0) actuator_body(A4, C4, s4, p.cylinder4, false, gravity, F, M);
  if (p.piston4.mass_kg > 0) actuator_body(A4, C4, s4, p.piston4, true, gravity, F, M);
  d.F = F;
  d.M = 0.5 * (M + M.transpose());
  return Status::kOk;
}


// ======================================================================================================
// Analytic rate analysis: the hot path. The loop-closure equations of the chain, differentiated once
// (velocities, linear in ṡ) and twice (accelerations) by hand; docs/kinematics.md derives each line. The
// Jet path above computes the same quantities by Taylor arithmetic and is kept as the tests' oracle.
// ======================================================================================================
using P2 = Eigen::Vector2d;  // planar (y, z) in the four-bar plane
P2 perp(const P2& v) { return {-v.y(), v.x()}; }  // x_r × v
double cross2(const P2& a, const P2& b) { return a.x() * b.y() - a.y() * b.x(); }
Vector3 lift3(const P2& v) { return {0.0, v.x(), v.y()}; }
P2 planar(const V2<double>& v) { return {v.y, v.z}; }

// Position-level quantities the rate analysis needs. The actuator lines are kept unnormalised
// (d = B − A, |d| = s) so that the analysis needs three divisions only.
struct Geometry {
  P2 c;           // C4 − A2 (rocker 2's lever)
  P2 d4;          // C4 − A4 (actuator 4's line, length s4)
  double s4, K2;  // K2 = d4·(x_r × c): s4·ṡ4 = K2·θ̇2 (K2/s4 is the paper's r2)
  P2 b2v, b3v;    // B2 − A2, B3 − A3
  P2 e;           // B2 − B3 (coupler)
  double k3;      // e·(x_r × b3v): rigidity of the coupler gives θ̇3
  double inv_b23sq;  // 1/|B2B3|²
  Vector3 yp, zr; // y_p and z' = x_r × y_p
  Vector3 r1;     // B1 − O_p
  Vector3 d1;     // B1 − A1 (actuator 1's line, length s1)
  double s1, K1;  // K1 = d1·(y_p × r1): s1·ṡ1 = K1·ṗ + (terms of the four-bar)
  double T1;      // d1·(x_r × r1)
  double inv_K1, inv_K2, inv_k3;  // the three divisions
};

// Velocity level, for one ṡ (each quantity is linear in ṡ).
struct Rates {
  double w2, w3, roll, pitch;  // rocker rates θ̇2, θ̇3; roll˙; pitch˙ (about y_p)
  P2 c4, b2, b3;               // Ċ4, Ḃ2, Ḃ3
  Vector3 v_op, omega, b1;     // v(O_p), ω_p, Ḃ1
};

struct Accels {
  double a2, a3, roll, pitch;  // θ̈2, θ̈3, roll¨, pitch¨
  P2 c4, b2, b3;               // C̈4, B̈2, B̈3
  Vector3 a_op, eps, b1;       // a(O_p), ε_p, B̈1
};

Geometry geometry(const Mechanism& m, const Chain<double>& c, const Vector2& s) {
  const Mechanism::Planar& pl = m.planar();
  Geometry g;
  g.c = planar(c.c4) - pl.a2;
  g.s4 = s.y();
  g.d4 = planar(c.c4) - pl.a4;
  g.K2 = g.d4.dot(perp(g.c));
  g.b2v = planar(c.b2) - pl.a2;
  g.b3v = planar(c.b3) - pl.a3;
  g.e = planar(c.b2) - planar(c.b3);
  g.k3 = g.e.dot(perp(g.b3v));
  g.inv_b23sq = pl.inv_b23 * pl.inv_b23;
  g.yp = lift3(planar(c.yp));
  g.zr = Vector3(0.0, -c.yp.z, c.yp.y);
  const Vector3 b1(c.b1.x, c.b1.y, c.b1.z);
  g.r1 = b1 - lift3(planar(c.op));
  g.s1 = s.x();
  g.d1 = b1 - m.a1();
  g.K1 = g.d1.dot(g.yp.cross(g.r1));
  g.T1 = g.d1.dot(Vector3::UnitX().cross(g.r1));
  g.inv_K1 = 1.0 / g.K1;
  g.inv_K2 = 1.0 / g.K2;
  g.inv_k3 = 1.0 / g.k3;
  return g;
}

// Rates produced by ṡ4 = 1 alone (the four-bar moves; actuator 1 holds its length).
Rates rates_s4(const Geometry& g) {
  Rates r;
  r.w2 = g.s4 * g.inv_K2;                    // s4·ṡ4 = d4·Ċ4, Ċ4 = θ̇2·(x_r × c)
  r.c4 = r.w2 * perp(g.c);
  r.b2 = r.w2 * perp(g.b2v);
  r.w3 = g.e.dot(r.b2) * g.inv_k3;           // e·(Ḃ2 − Ḃ3) = 0
  r.b3 = r.w3 * perp(g.b3v);
  r.roll = cross2(g.e, r.b2 - r.b3) * g.inv_b23sq;
  r.v_op = lift3(0.5 * (r.b2 + r.b3));
  r.pitch = -(g.d1.dot(r.v_op) + r.roll * g.T1) * g.inv_K1;  // s1·ṡ1 = d1·(v_op + ω × r1) = 0
  r.omega = r.roll * Vector3::UnitX() + r.pitch * g.yp;
  r.b1 = r.v_op + r.omega.cross(g.r1);
  return r;
}

// Rates produced by ṡ1 = 1 alone: the four-bar is still, the platform turns about y_p (h1 ∥ y_p in (3.2)).
Rates rates_s1(const Geometry& g) {
  Rates r;
  r.w2 = r.w3 = r.roll = 0.0;
  r.c4 = r.b2 = r.b3 = P2::Zero();
  r.v_op = Vector3::Zero();
  r.pitch = g.s1 * g.inv_K1;
  r.omega = r.pitch * g.yp;
  r.b1 = r.omega.cross(g.r1);
  return r;
}

// Rates for any ṡ: they are linear in ṡ.
Rates combine(const Rates& r1, const Rates& r4, const Vector2& sd) {
  Rates r;
  r.w2 = sd.y() * r4.w2;
  r.w3 = sd.y() * r4.w3;
  r.roll = sd.y() * r4.roll;
  r.pitch = sd.x() * r1.pitch + sd.y() * r4.pitch;
  r.c4 = sd.y() * r4.c4;
  r.b2 = sd.y() * r4.b2;
  r.b3 = sd.y() * r4.b3;
  r.v_op = sd.y() * r4.v_op;
  r.omega = sd.x() * r1.omega + sd.y() * r4.omega;
  r.b1 = sd.x() * r1.b1 + sd.y() * r4.b1;
  return r;
}

Accels accels(const Geometry& g, const Rates& v, const Vector2& sd, const Vector2& sdd) {
  Accels a;
  const double w2sq = v.w2 * v.w2, w3sq = v.w3 * v.w3;
  // ½|d4|² = ½s4² differentiated twice: d4·C̈4 = s4·s̈4 + ṡ4² − |Ċ4|², with C̈4 = θ̈2·(x_r × c) − θ̇2²·c
  a.a2 = (g.s4 * sdd.y() + sd.y() * sd.y() - v.c4.squaredNorm() + w2sq * g.d4.dot(g.c)) * g.inv_K2;
  a.c4 = a.a2 * perp(g.c) - w2sq * g.c;
  a.b2 = a.a2 * perp(g.b2v) - w2sq * g.b2v;
  // coupler rigidity differentiated twice: e·ë + |ė|² = 0
  const P2 ed = v.b2 - v.b3;
  a.a3 = (g.e.dot(a.b2) + w3sq * g.e.dot(g.b3v) + ed.squaredNorm()) * g.inv_k3;
  a.b3 = a.a3 * perp(g.b3v) - w3sq * g.b3v;
  a.roll = cross2(g.e, a.b2 - a.b3) * g.inv_b23sq;
  a.a_op = lift3(0.5 * (a.b2 + a.b3));
  // ε = roll¨·x_r + pitch¨·y_p + pitch˙·roll˙·z';  B̈1 = a_op + ε × r1 + ω × (ω × r1);
  // d1·B̈1 = s1·s̈1 + ṡ1² − |Ḃ1|², solved for pitch¨.
  const Vector3 eps_known = a.roll * Vector3::UnitX() + (v.pitch * v.roll) * g.zr;
  const Vector3 b1_known = a.a_op + eps_known.cross(g.r1) + v.omega.cross(v.omega.cross(g.r1));
  a.pitch = (g.s1 * sdd.x() + sd.x() * sd.x() - v.b1.squaredNorm() - g.d1.dot(b1_known)) * g.inv_K1;
  a.eps = eps_known + a.pitch * g.yp;
  a.b1 = b1_known + a.pitch * g.yp.cross(g.r1);
  return a;
}

// Body on a rocker pivoting about x_r through A: rotation (cos, sin) from the middle, rate w, acceleration al.
BodyMotion rocker_motion(const Eigen::Vector3d& A, const Vector2& cs, double w, double al, const RowVector2& J,
                         const RockerBodyParams& p) {
  const P2 r0(p.com_m.y() - A.y(), p.com_m.z() - A.z());
  const P2 q(cs.x() * r0.x() - cs.y() * r0.y(), cs.y() * r0.x() + cs.x() * r0.y());  // com − A, now
  Eigen::Matrix3d Rx = Eigen::Matrix3d::Identity();
  Rx(1, 1) = cs.x();
  Rx(1, 2) = -cs.y();
  Rx(2, 1) = cs.y();
  Rx(2, 2) = cs.x();
  BodyMotion b;
  b.Jv = lift3(perp(q)) * J;
  b.a = lift3(al * perp(q) - w * w * q);
  b.Jw.setZero();
  b.Jw.row(0) = J;
  b.w = Vector3(w, 0, 0);
  b.e = Vector3(al, 0, 0);
  b.I = Rx * p.inertia_kgm2 * Rx.transpose();
  return b;
}

// Body on an actuator line from the fixed joint A to the moving joint B (length s).
BodyMotion actuator_motion(const Vector3& A, const Vector3& B, const Matrix32& JB, const Vector3& Bd,
                           const Vector3& Bdd, int slot, double s, double sd, double sdd,
                           const ActuatorBodyParams& p, bool piston) {
  const Vector3 u = (B - A) / s;
  Matrix32 Ju = JB;
  Ju.col(slot) -= u;
  Ju /= s;                                        // ∂u/∂s = (∂B/∂s − e_slot·u)/s
  const Vector3 ud = (Bd - sd * u) / s;
  const Vector3 udd = (Bdd - sdd * u - 2.0 * sd * ud) / s;
  BodyMotion b;
  b.Jv = piston ? Matrix32(JB - p.com_offset_m * Ju) : Matrix32(p.com_offset_m * Ju);
  b.a = piston ? Vector3(Bdd - p.com_offset_m * udd) : Vector3(p.com_offset_m * udd);
  b.Jw.col(0) = u.cross(Ju.col(0));
  b.Jw.col(1) = u.cross(Ju.col(1));
  b.w = u.cross(ud);
  b.e = u.cross(udd);
  b.I = p.transverse_inertia_kgm2 * (Eigen::Matrix3d::Identity() - u * u.transpose());
  return b;
}

Status evaluate(const Mechanism& m, MechanismData& d, const Vector2& s, const Vector2& s_dot,
                const Vector2& s_ddot, Level level) {
  if (!s.allFinite() || !s_dot.allFinite() || !s_ddot.allFinite()) return Status::kNonFiniteInput;
  Chain<double> c;
  const Status st = solve_chain(m, s.x(), s.y(), c);
  if (st != Status::kOk) return st;
  d.s = s;
  write_pose(c, d, false);
  const Geometry g = geometry(m, c, s);
  if (!(std::abs(g.K1) > 0.0) || !(std::abs(g.K2) > 0.0) || !(std::abs(g.k3) > 0.0)) return Status::kSingular;
  const Rates r1 = rates_s1(g), r4 = rates_s4(g);
  const Vector3 rk = d.R * m.params().platform_com_m;  // O_p→O_k, base frame
  d.J_omega << r1.omega, r4.omega;
  d.J_origin << r1.v_op, r4.v_op;
  d.J_com << r1.v_op + r1.omega.cross(rk), r4.v_op + r4.omega.cross(rk);
  d.J_rocker2 = RowVector2(r1.w2, r4.w2);
  d.J_rocker3 = RowVector2(r1.w3, r4.w3);
  if (level == Level::kJacobians) return Status::kOk;

  const Rates v = combine(r1, r4, s_dot);
  const Accels a = accels(g, v, s_dot, s_ddot);
  d.s_dot = s_dot;
  d.s_ddot = s_ddot;
  d.omega = v.omega;
  d.epsilon = a.eps;
  d.v_origin = v.v_op;
  d.a_origin = a.a_op;
  d.v_com = v.v_op + v.omega.cross(rk);
  d.a_com = a.a_op + a.eps.cross(rk) + v.omega.cross(v.omega.cross(rk));
  // Finite inputs can still overflow (|ṡ| ~ 1e160 squared): say so rather than return Inf or NaN.
  if (!d.epsilon.allFinite() || !d.a_com.allFinite() || !d.a_origin.allFinite()) return Status::kNonFiniteResult;
  if (level == Level::kMotion) return Status::kOk;

  const MechanismParams& p = m.params();
  const Vector3 gravity(0.0, 0.0, -p.gravity_mps2);
  Vector2 F = Vector2::Zero();
  Matrix2 M = Matrix2::Zero();
  {
    // Platform, with its rotation written in platform axes (I is constant there): ω_p = Rᵀω, ε_p = Rᵀε.
    const Matrix32 Jw_p = d.R.transpose() * d.J_omega;
    const Vector3 w_p = d.R.transpose() * d.omega, e_p = d.R.transpose() * d.epsilon;
    const Matrix3& I = p.platform_inertia_kgm2;
    const double mass = p.platform_mass_kg;
    const Matrix32 IJw = I.lazyProduct(Jw_p);
    F.noalias() += d.J_com.transpose().lazyProduct(mass * (d.a_com - gravity)) +
                   Jw_p.transpose().lazyProduct(I.lazyProduct(e_p) + w_p.cross(I.lazyProduct(w_p)));
    M.noalias() += mass * d.J_com.transpose().lazyProduct(d.J_com) + Jw_p.transpose().lazyProduct(IJw);
  }
  if (p.rocker2.mass_kg > 0)
    accumulate(rocker_motion(p.A2, d.rocker2_cs, v.w2, a.a2, d.J_rocker2, p.rocker2), p.rocker2.mass_kg, gravity, F, M);
  if (p.rocker3.mass_kg > 0)
    accumulate(rocker_motion(p.A3, d.rocker3_cs, v.w3, a.a3, d.J_rocker3, p.rocker3), p.rocker3.mass_kg, gravity, F, M);
  if (p.cylinder1.mass_kg > 0 || p.piston1.mass_kg > 0) {
    Matrix32 JB;
    JB << r1.b1, r4.b1;
    for (const auto& [body, piston] : {std::pair{&p.cylinder1, false}, std::pair{&p.piston1, true}})
      if (body->mass_kg > 0)
        accumulate(actuator_motion(p.A1, d.B1, JB, v.b1, a.b1, 0, s.x(), s_dot.x(), s_ddot.x(), *body, piston),
                   body->mass_kg, gravity, F, M);
  }
  if (p.cylinder4.mass_kg > 0 || p.piston4.mass_kg > 0) {
    Matrix32 JB;
    JB << lift3(r1.c4), lift3(r4.c4);
    for (const auto& [body, piston] : {std::pair{&p.cylinder4, false}, std::pair{&p.piston4, true}})
      if (body->mass_kg > 0)
        accumulate(actuator_motion(p.A4, d.C4, JB, lift3(v.c4), lift3(a.c4), 1, s.y(), s_dot.y(), s_ddot.y(), *body,
                                   piston),
                   body->mass_kg, gravity, F, M);
  }
  d.F = F;
  d.M = 0.5 * (M + M.transpose());
  if (!d.F.allFinite() || !d.M.allFinite()) return Status::kNonFiniteResult;
  return Status::kOk;
}

}  // namespace

// ======================================================================================================
// Algorithms
// ======================================================================================================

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

Status jacobians(const Mechanism& model, MechanismData& data, const Vector2& s) noexcept {
  return evaluate(model, data, s, Vector2::Zero(), Vector2::Zero(), Level::kJacobians);
}

Status motion(const Mechanism& model, MechanismData& data, const Vector2& s, const Vector2& s_dot,
              const Vector2& s_ddot) noexcept {
  return evaluate(model, data, s, s_dot, s_ddot, Level::kMotion);
}

Status inverse_dynamics(const Mechanism& model, MechanismData& data, const Vector2& s, const Vector2& s_dot,
                        const Vector2& s_ddot) noexcept {
  return evaluate(model, data, s, s_dot, s_ddot, Level::kDynamics);
}

Status forward_dynamics(const Mechanism& model, MechanismData& data, const Vector2& s, const Vector2& s_dot,
                        const Vector2& F) noexcept {
  if (!F.allFinite()) return Status::kNonFiniteInput;
  const Status st = evaluate(model, data, s, s_dot, Vector2::Zero(), Level::kDynamics);
  if (st != Status::kOk) return st;
  data.bias = data.F;  // forces needed at zero actuator acceleration: gravity and velocity terms
  // 2x2 Cholesky in closed form: M = L·Lᵀ
  const double m00 = data.M(0, 0), m01 = data.M(0, 1), m11 = data.M(1, 1);
  if (!(m00 > 0.0)) return Status::kSingular;
  const double l00 = std::sqrt(m00), l10 = m01 / l00, l11sq = m11 - l10 * l10;
  if (!(l11sq > 1e-12 * m11)) return Status::kSingular;
  const double l11 = std::sqrt(l11sq);
  const Vector2 rhs = F - data.bias;
  const double y0 = rhs.x() / l00, y1 = (rhs.y() - l10 * y0) / l11;
  const double x1 = y1 / l11, x0 = (y0 - l10 * x1) / l00;
  data.s_ddot = Vector2(x0, x1);
  if (!data.s_ddot.allFinite()) return Status::kNonFiniteResult;
  data.F = F;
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

namespace oracle {
Status jacobians(const Mechanism& model, MechanismData& data, const Vector2& s) noexcept {
  return evaluate_jet(model, data, s, Vector2::Zero(), Vector2::Zero(), Level::kJacobians);
}
Status motion(const Mechanism& model, MechanismData& data, const Vector2& s, const Vector2& s_dot,
              const Vector2& s_ddot) noexcept {
  return evaluate_jet(model, data, s, s_dot, s_ddot, Level::kMotion);
}
Status inverse_dynamics(const Mechanism& model, MechanismData& data, const Vector2& s, const Vector2& s_dot,
                        const Vector2& s_ddot) noexcept {
  return evaluate_jet(model, data, s, s_dot, s_ddot, Level::kDynamics);
}
}  // namespace oracle

Matrix32 point_jacobian(const MechanismData& data, const Vector3& r_p) noexcept {
  const Vector3 r = data.R * r_p;
  return data.J_origin - skew(r) * data.J_omega;
}

Matrix32 angular_jacobian(const MechanismData& data, Frame frame) noexcept {
  if (frame == Frame::kPlatform) return data.R.transpose() * data.J_omega;
  return data.J_omega;
}

// ======================================================================================================
// Model: validation and derived constants
// ======================================================================================================
namespace {

std::string fmt(const Eigen::Vector3d& v) {
  std::ostringstream o;
  o.precision(6);
  o << "[" << v.x() << ", " << v.y() << ", " << v.z() << "]";
  return o.str();
}
std::string fmt(double v) {
  std::ostringstream o;
  o.precision(6);
  o << v;
  return o.str();
}
// Minimum transmission over the stroke box, as a fraction of the middle position's (see configure()).
constexpr double kMinTransmissionFraction = 0.2;
// Plausibility bound on the platform's mass centre, m from O_p (catches unit slips such as mm for m).
constexpr double kMaxComDistance = 3.0;

ConfigError err(std::string field, std::string message) { return {std::move(field), std::move(message)}; }

ConfigError check_inertia(const std::string& field, const Eigen::Matrix3d& I, bool strictly_positive) {
  if (!I.allFinite()) return err(field, "has a non-finite entry");
  if ((I - I.transpose()).cwiseAbs().maxCoeff() > 1e-9 * std::max(1.0, I.cwiseAbs().maxCoeff()))
    return err(field, "is not symmetric");
  const Eigen::Vector3d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I).eigenvalues();
  const double tol = 1e-12 * std::max(1.0, ev.cwiseAbs().maxCoeff());
  if (strictly_positive ? !(ev.minCoeff() > tol) : (ev.minCoeff() < -tol))
    return err(field, std::string("is not ") + (strictly_positive ? "positive definite" : "positive semi-definite") +
                          " (eigenvalues " + fmt(ev) + " kg m^2)");
  // A real body's principal moments satisfy the triangle inequality I1 + I2 >= I3.
  if (ev(0) + ev(1) < ev(2) * (1.0 - 1e-9))
    return err(field, "is not the inertia of a real body: principal moments " + fmt(ev) +
                          " violate I1 + I2 >= I3");
  return {};
}

}  // namespace

Mechanism::Mechanism() {
  const ConfigError e = configure(MechanismParams::defaults());
  (void)e;  // the defaults are valid (tests/cpp/test_params.cpp checks it)
}

namespace {
// Models already validated, by the bytes of their parameters. Validation samples the workspace and the stroke box
// (~6 ms); a Simulator configures several mechanisms from one description (the nominal one, the controller's
// model, the supervisor's, the plant's), and a Monte-Carlo batch configures thousands that share a geometry. A
// hit returns the very model a validation gives (a copy: the parameters are the key), so the cache changes
// nothing but time. The last 64 are kept.
detail::LruCache<Mechanism>& mechanism_cache() {
  static detail::LruCache<Mechanism> c(64);
  return c;
}
}  // namespace

ConfigError Mechanism::configure(const MechanismParams& p) {
  const std::string key = detail::key_bytes(p);
  if (mechanism_cache().find(key, this)) return {};
  Mechanism m(Unconfigured{});
  if (ConfigError e = m.validate_and_adopt(p)) return e;
  mechanism_cache().insert(key, m);
  *this = m;
  return {};
}

ConfigError Mechanism::validate_and_adopt(const MechanismParams& p) {
  // ---- finite numbers ----
  const std::pair<const char*, const Eigen::Vector3d*> points[] = {
      {"A1", &p.A1}, {"B1", &p.B1}, {"A2", &p.A2}, {"A3", &p.A3},
      {"B2", &p.B2}, {"B3", &p.B3}, {"C4", &p.C4}, {"A4", &p.A4}};
  for (const auto& [name, v] : points)
    if (!v->allFinite()) return err(std::string("mechanism.points.") + name, "has a non-finite coordinate");

  // ---- frame convention: O_p = midpoint of B2B3 = origin, y_p along B3→B2 ----
  const Eigen::Vector3d mid = 0.5 * (p.B2 + p.B3);
  if (mid.norm() > 1e-9)
    return err("mechanism.points.B3",
               "B2 and B3 must be symmetric about the base origin (the origin is O_p, the midpoint of B2B3, in "
               "the middle position); their midpoint is " + fmt(mid) + " m");
  const Eigen::Vector3d b23v = p.B2 - p.B3;
  if (!(b23v.y() > 1e-3) || std::abs(b23v.x()) > 1e-9 || std::abs(b23v.z()) > 1e-9)
    return err("mechanism.points.B2", "B3→B2 must point along +y_r in the middle position (the platform frame "
                                      "coincides with the base frame there); B2 − B3 = " + fmt(b23v) + " m");

  // ---- planar four-bar: A2, A3, B2, B3, C4, A4 in the plane x = 0, normal to the rocker axes (x_r) ----
  const std::pair<const char*, const Eigen::Vector3d*> planar_pts[] = {
      {"A2", &p.A2}, {"A3", &p.A3}, {"C4", &p.C4}, {"A4", &p.A4}};
  for (const auto& [name, v] : planar_pts)
    if (std::abs(v->x()) > 1e-9)
      return err(std::string("mechanism.points.") + name,
                 "is not in the four-bar plane x = 0 (x = " + fmt(v->x()) +
                     " m): A2, A3, B2, B3, C4 and A4 must lie in one plane normal to the rocker axes, which the "
                     "closed-form kinematics relies on");

  // ---- lengths ----
  const double d2 = (p.A2 - p.B2).norm(), d3 = (p.A3 - p.B3).norm(), a23 = (p.A2 - p.A3).norm();
  const double c2 = (p.C4 - p.A2).norm(), s4 = (p.A4 - p.C4).norm(), s1 = (p.B1 - p.A1).norm();
  if (!(d2 > 1e-3)) return err("mechanism.points.B2", "rocker 2 has no length: |A2B2| = " + fmt(d2) + " m");
  if (!(d3 > 1e-3)) return err("mechanism.points.B3", "rocker 3 has no length: |A3B3| = " + fmt(d3) + " m");
  if (!(a23 > 1e-3)) return err("mechanism.points.A3", "A2 and A3 coincide");
  if (!(c2 > 1e-3))
    return err("mechanism.points.C4",
               "C4 is not on a lever rigid with rocker 2: |A2C4| = " + fmt(c2) + " m (it must be off the axis A2)");
  if (!(s4 > 1e-3)) return err("mechanism.points.A4", "actuator 4 has no length: |A4C4| = " + fmt(s4) + " m");
  if (!(s1 > 1e-3)) return err("mechanism.points.A1", "actuator 1 has no length: |A1B1| = " + fmt(s1) + " m");
  const Eigen::Vector2d lever(p.C4.y() - p.A2.y(), p.C4.z() - p.A2.z());
  const Eigen::Vector2d base4(p.A4.y() - p.A2.y(), p.A4.z() - p.A2.z());
  const double sin_c4 = (base4.x() * lever.y() - base4.y() * lever.x()) / (base4.norm() * lever.norm());
  if (!(std::abs(sin_c4) > 1e-3))
    return err("mechanism.points.C4", "A2, C4 and A4 are collinear: actuator 4 cannot turn rocker 2 in the "
                                      "middle position (a singular border of the assemblable set)");
  const Eigen::Vector3d b1_p = p.B1;  // platform frame = base frame in the middle position
  if (!(std::hypot(b1_p.x(), b1_p.z()) > 1e-3))
    return err("mechanism.points.B1", "B1 lies on the B2B3 axis: actuator 1 cannot pitch the platform");

  // ---- mass properties ----
  if (!std::isfinite(p.platform_mass_kg) || !(p.platform_mass_kg > 0))
    return err("mechanism.platform.mass_kg", "must be positive, got " + fmt(p.platform_mass_kg));
  if (!p.platform_com_m.allFinite()) return err("mechanism.platform.com_m", "has a non-finite coordinate");
  if (p.platform_com_m.norm() > kMaxComDistance)
    return err("mechanism.platform.com_m", "is implausible: " + fmt(p.platform_com_m.norm()) +
                                               " m from O_p (a cab's mass centre is within " +
                                               fmt(kMaxComDistance) + " m of its floor origin)");
  if (ConfigError e = check_inertia("mechanism.platform.inertia_kgm2", p.platform_inertia_kgm2, true)) return e;
  const std::pair<const char*, const RockerBodyParams*> rockers[] = {{"rocker2", &p.rocker2}, {"rocker3", &p.rocker3}};
  for (const auto& [name, r] : rockers) {
    const std::string f = std::string("mechanism.") + name;
    if (!std::isfinite(r->mass_kg) || r->mass_kg < 0) return err(f + ".mass_kg", "must be >= 0, got " + fmt(r->mass_kg));
    if (!r->com_m.allFinite()) return err(f + ".com_m", "has a non-finite coordinate");
    if (ConfigError e = check_inertia(f + ".inertia_kgm2", r->inertia_kgm2, false)) return e;
    if (r->mass_kg == 0 && r->inertia_kgm2.cwiseAbs().maxCoeff() > 0)
      return err(f + ".inertia_kgm2", "is given for a body of zero mass (it would be ignored); give mass_kg too");
  }
  const std::pair<const char*, const ActuatorBodyParams*> rods[] = {
      {"cylinder1", &p.cylinder1}, {"piston1", &p.piston1}, {"cylinder4", &p.cylinder4}, {"piston4", &p.piston4}};
  for (const auto& [name, r] : rods) {
    const std::string f = std::string("mechanism.") + name;
    if (!std::isfinite(r->mass_kg) || r->mass_kg < 0) return err(f + ".mass_kg", "must be >= 0, got " + fmt(r->mass_kg));
    if (!std::isfinite(r->com_offset_m) || r->com_offset_m < 0)
      return err(f + ".com_offset_m", "must be >= 0, got " + fmt(r->com_offset_m));
    if (!std::isfinite(r->transverse_inertia_kgm2) || r->transverse_inertia_kgm2 < 0)
      return err(f + ".transverse_inertia_kgm2", "must be >= 0, got " + fmt(r->transverse_inertia_kgm2));
    if (r->mass_kg == 0 && r->transverse_inertia_kgm2 > 0)
      return err(f + ".transverse_inertia_kgm2",
                 "is given for a body of zero mass (it would be ignored); give mass_kg too");
  }
  if (!std::isfinite(p.gravity_mps2) || p.gravity_mps2 < 0)
    return err("mechanism.gravity_mps2", "must be >= 0, got " + fmt(p.gravity_mps2));

  // ---- sets ----
  const double kHalfPi = 1.5707963267948966;
  if (!std::isfinite(p.workspace_roll_max_rad) || !(p.workspace_roll_max_rad > 0) ||
      !(p.workspace_roll_max_rad < kHalfPi))
    return err("mechanism.workspace.roll_max_deg", "must be in (0, 90) degrees");
  if (!std::isfinite(p.workspace_pitch_max_rad) || !(p.workspace_pitch_max_rad > 0) ||
      !(p.workspace_pitch_max_rad < kHalfPi))
    return err("mechanism.workspace.pitch_max_deg", "must be in (0, 90) degrees");
  if (!p.end_stop_min_m.allFinite() || !p.end_stop_max_m.allFinite())
    return err("mechanism.actuators", "end stops must be finite");
  for (int i = 0; i < 2; ++i) {
    const std::string f = i == 0 ? "mechanism.actuators.s1_end_stops_m" : "mechanism.actuators.s4_end_stops_m";
    if (!(p.end_stop_min_m(i) > 0) || !(p.end_stop_max_m(i) > p.end_stop_min_m(i)))
      return err(f, "must be [min, max] with 0 < min < max, got [" + fmt(p.end_stop_min_m(i)) + ", " +
                        fmt(p.end_stop_max_m(i)) + "]");
  }

  // ---- derive the constants into a candidate model; commit only when everything passes ----
  Mechanism m{Unconfigured{}};
  m.params_ = p;
  Planar& g = m.planar_;
  auto yz = [](const Eigen::Vector3d& v) { return Eigen::Vector2d(v.y(), v.z()); };
  auto cross2 = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); };
  g.a2 = yz(p.A2);
  g.a3 = yz(p.A3);
  g.a4 = yz(p.A4);
  g.b2_0 = yz(p.B2);
  g.b3_0 = yz(p.B3);
  g.c4_0 = yz(p.C4);
  g.c2 = c2;
  g.d2 = d2;
  g.d3 = d3;
  g.b23 = b23v.norm();
  g.inv_c2sq = 1.0 / (c2 * c2);
  g.inv_d2sq = 1.0 / (d2 * d2);
  g.inv_d3sq = 1.0 / (d3 * d3);
  g.inv_b23 = 1.0 / g.b23;
  g.l24sq = (g.a4 - g.a2).squaredNorm();
  g.inv_l24sq = 1.0 / g.l24sq;
  g.side_c4 = cross2(g.a4 - g.a2, g.c4_0 - g.a2) > 0 ? 1.0 : -1.0;
  const double side_b3 = cross2(g.a3 - g.b2_0, g.b3_0 - g.b2_0);
  const Eigen::Vector2d q_ik = g.a3 + (g.b2_0 - g.b3_0);
  const double side_b2 = cross2(q_ik - g.a2, g.b2_0 - g.a2);
  if (!(std::abs(side_b3) > 1e-9) || !(std::abs(side_b2) > 1e-9))
    return err("mechanism.points.A3", "the four-bar A2-B2-B3-A3 is flat (a rocker is collinear with the "
                                      "coupler B2B3) in the middle position: singular");
  g.side_b3 = side_b3 > 0 ? 1.0 : -1.0;
  g.side_b2_ik = side_b2 > 0 ? 1.0 : -1.0;
  m.a1_ = p.A1;
  m.b1_p_ = b1_p;
  // Pitch branch: the one giving pitch 0 (cos p = +1) in the middle position.
  m.side_pitch_ = 1.0;
  MechanismData d;
  const Vector2 s0(s1, s4);
  Status st = forward(m, d, s0);
  if (st != Status::kOk || d.R.col(0).x() < 0.0) {
    m.side_pitch_ = -1.0;
    st = forward(m, d, s0);
  }
  if (st != Status::kOk)
    return err("mechanism.points.A1", std::string("actuator 1 cannot hold the middle position: ") + to_string(st));
  if ((d.R - Matrix3::Identity()).norm() > 1e-9 || d.origin.norm() > 1e-9)
    return err("mechanism.points", "the forward problem at the middle-position lengths does not return the middle "
                                   "position (branch ambiguity); check the points");
  m.neutral_s_ = s0;

  // Workspace box: every sampled pose reachable, non-singular, inside the end stops. Length range by sampling
  // the box's edges densely (the extremes of s1 and s4 lie on its boundary) and its interior coarsely.
  Matrix2 range;
  range.col(0).setConstant(1e300);
  range.col(1).setConstant(-1e300);
  const double rmax = p.workspace_roll_max_rad, pmax = p.workspace_pitch_max_rad;
  auto visit = [&](double roll, double pitch) -> ConfigError {
    const Status si = inverse(m, d, roll, pitch);
    if (si != Status::kOk) {
      // The axes are walked first (see below): a failure with pitch 0 is the roll bound's, with roll 0 the
      // pitch bound's; elsewhere it is the combination.
      const std::string f = pitch == 0.0 ? "mechanism.workspace.roll_max_deg"
                            : roll == 0.0 ? "mechanism.workspace.pitch_max_deg"
                                          : "mechanism.workspace";
      return err(f, "pose (roll " + fmt(roll * 57.29577951308232) + " deg, pitch " +
                        fmt(pitch * 57.29577951308232) + " deg) is not reachable: " + to_string(si));
    }
    range.col(0) = range.col(0).cwiseMin(d.s);
    range.col(1) = range.col(1).cwiseMax(d.s);
    return {};
  };
  const int n_edge = 2001;
  for (int i = 0; i < n_edge; ++i) {  // the two axes of the box first, so a failure names its bound
    const double t = -1.0 + 2.0 * i / (n_edge - 1);
    if (ConfigError e = visit(t * rmax, 0.0)) return e;
  }
  for (int i = 0; i < n_edge; ++i) {
    const double t = -1.0 + 2.0 * i / (n_edge - 1);
    if (ConfigError e = visit(0.0, t * pmax)) return e;
  }
  for (int i = 0; i < n_edge; ++i) {
    const double t = -1.0 + 2.0 * i / (n_edge - 1);
    for (const auto& rp : {std::pair{t * rmax, -pmax}, std::pair{t * rmax, pmax}, std::pair{-rmax, t * pmax},
                           std::pair{rmax, t * pmax}})
      if (ConfigError e = visit(rp.first, rp.second)) return e;
  }
  const int n_in = 41;
  for (int i = 0; i < n_in; ++i)
    for (int j = 0; j < n_in; ++j)
      if (ConfigError e = visit(rmax * (-1.0 + 2.0 * i / (n_in - 1)), pmax * (-1.0 + 2.0 * j / (n_in - 1))))
        return e;
  m.workspace_s_ = range;
  for (int i = 0; i < 2; ++i) {
    const std::string f = i == 0 ? "mechanism.actuators.s1_end_stops_m" : "mechanism.actuators.s4_end_stops_m";
    if (p.end_stop_min_m(i) > range(i, 0) || p.end_stop_max_m(i) < range(i, 1))
      return err(f, "[" + fmt(p.end_stop_min_m(i)) + ", " + fmt(p.end_stop_max_m(i)) +
                        "] m does not enclose the workspace, which needs [" + fmt(range(i, 0)) + ", " +
                        fmt(range(i, 1)) + "] m");
  }
  // Stroke box: every sampled length pair up to the end stops must assemble, away from singularities, so that
  // the platform can never be driven into a singular border before it meets an end stop. "Away" means a
  // transmission 1/‖∂ω_xy/∂s‖₂ (m/rad; the smallest gain from rotation to actuator length) of at least
  // kMinTransmissionFraction of its middle-position value.
  if (jacobians(m, d, s0) != Status::kOk)
    return err("mechanism.points", "the Jacobians cannot be computed in the middle position");
  const auto transmission = [](const MechanismData& dd) {
    return 1.0 / Eigen::JacobiSVD<Matrix2>(dd.J_omega.topRows<2>()).singularValues()(0);
  };
  const double tr_min = kMinTransmissionFraction * transmission(d);
  const int n_box = 61;
  std::array<Vector2, 2 * n_box + n_box * n_box> samples;
  int n_samples = 0;
  for (int i = 0; i < n_box; ++i)
    samples[n_samples++] = Vector2(p.end_stop_min_m(0) + (p.end_stop_max_m(0) - p.end_stop_min_m(0)) * i / (n_box - 1), s0.y());
  for (int j = 0; j < n_box; ++j)
    samples[n_samples++] = Vector2(s0.x(), p.end_stop_min_m(1) + (p.end_stop_max_m(1) - p.end_stop_min_m(1)) * j / (n_box - 1));
  for (int i = 0; i < n_box; ++i)
    for (int j = 0; j < n_box; ++j)
      samples[n_samples++] =
          Vector2(p.end_stop_min_m(0) + (p.end_stop_max_m(0) - p.end_stop_min_m(0)) * i / (n_box - 1),
                  p.end_stop_min_m(1) + (p.end_stop_max_m(1) - p.end_stop_min_m(1)) * j / (n_box - 1));
  {
    for (const Vector2& s : samples) {
      st = jacobians(m, d, s);
      const double tr = st == Status::kOk && d.J_omega.allFinite() ? transmission(d) : 0.0;
      if (!(tr >= tr_min)) {
        // Each actuator's stroke is walked first with the other at its neutral length: a failure there is that
        // end stop's; elsewhere it is the combination of the two.
        const bool combination = s.y() != s0.y() && s.x() != s0.x();
        const char* f = s.y() == s0.y()   ? "mechanism.actuators.s1_end_stops_m"
                        : s.x() == s0.x() ? "mechanism.actuators.s4_end_stops_m"
                                          : "mechanism.actuators";
        return err(f,
                   "the stroke box (end stops) reaches lengths s = (" + fmt(s.x()) + ", " + fmt(s.y()) +
                       ") m where " +
                       (st != Status::kOk ? std::string(to_string(st))
                                          : "the mechanism is near a singular border (transmission " + fmt(tr) +
                                                " m/rad < " + fmt(tr_min) + ")") +
                       (combination ? "; the combination of the s1 and s4 end stops reaches it: shorten one"
                                    : "; shorten the stroke"));
      }
    }
  }
  *this = m;
  return {};
}

}  // namespace loadersim
