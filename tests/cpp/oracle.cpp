// The Taylor-arithmetic oracle (oracle.hpp): pose, Jacobians, motion and dynamics by Jet arithmetic through the
// library's own position chain (cpp/kinematics/src/chain.hpp, instantiated here with Jet). It contains no
// hand-derived derivative, which is what makes it an independent check of the analytic path.
#include "oracle.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "chain.hpp"
#include "jet.hpp"

namespace loadersim {
namespace {

using detail::accumulate;
using detail::BodyMotion;
using detail::Chain;
using detail::Jet;
using detail::Level;
using detail::lift;
using detail::rotate;
using detail::scale;
using detail::solve_chain;
using detail::V2;
using detail::V3;
using detail::v3;
using detail::write_pose;

Eigen::Vector3d val(const V3<Jet>& p) { return {p.x.v, p.y.v, p.z.v}; }
Eigen::Vector3d rate(const V3<Jet>& p) { return {p.x.d, p.y.d, p.z.d}; }
Eigen::Vector3d accel(const V3<Jet>& p) { return {p.x.dd, p.y.dd, p.z.dd}; }
Matrix32 jac(const V3<Jet>& p) {
  Matrix32 J;
  J << p.x.g0, p.x.g1, p.y.g0, p.y.g1, p.z.g0, p.z.g1;
  return J;
}
RowVector2 grad(const Jet& a) { return {a.g0, a.g1}; }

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


}  // namespace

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

}  // namespace loadersim
