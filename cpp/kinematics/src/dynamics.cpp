// Analytic rate analysis and virtual-power dynamics of the 2-DOF cab platform: the hot path. See
// docs/kinematics.md. One pass (evaluate) solves the position chain (chain.hpp), then the loop-closure
// equations differentiated once (velocities, linear in ṡ: the Jacobians) and twice (accelerations) by hand,
// then the virtual-power balance over every body with mass; jacobians(), motion() and inverse_dynamics() stop it
// at their level. The test oracle (tests/cpp/oracle.cpp) computes the same quantities by Taylor arithmetic
// through the same chain, which is about twice as slow; the tests hold the two to 1e-12.
#include <Eigen/Geometry>
#include <cmath>
#include <utility>

#include "chain.hpp"
#include "loadersim/kinematics/mechanism.hpp"

namespace loadersim {
namespace {

using detail::accumulate;
using detail::BodyMotion;
using detail::Chain;
using detail::Level;
using detail::solve_chain;
using detail::V2;
using detail::write_pose;

// ======================================================================================================
// Analytic rate analysis: the loop-closure equations of the chain, differentiated once (velocities, linear in
// ṡ) and twice (accelerations) by hand; docs/kinematics.md derives each line.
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

}  // namespace loadersim
