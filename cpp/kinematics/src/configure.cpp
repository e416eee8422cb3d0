// The constant model of the 2-DOF cab platform: validation of the parameters and the constants derived from
// them (Mechanism::configure, not real-time), the cache of validated models and the default model. Each
// validation step checks one group of parameters and names the TOML field of what it refuses;
// validate_and_adopt runs them in a fixed order, and the first refusal is the one reported.
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <string>
#include <utility>

#include "loadersim/kinematics/mechanism.hpp"
#include "lru_cache.hpp"

namespace loadersim {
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

// ---- validation steps: each checks one group of parameters and names the field it refuses ----------------

// Finite numbers: every point.
ConfigError check_points_finite(const MechanismParams& p) {
  const std::pair<const char*, const Eigen::Vector3d*> points[] = {
      {"A1", &p.A1}, {"B1", &p.B1}, {"A2", &p.A2}, {"A3", &p.A3},
      {"B2", &p.B2}, {"B3", &p.B3}, {"C4", &p.C4}, {"A4", &p.A4}};
  for (const auto& [name, v] : points)
    if (!v->allFinite()) return err(std::string("mechanism.points.") + name, "has a non-finite coordinate");
  return {};
}

// Frame convention: O_p = midpoint of B2B3 = origin, y_p along B3→B2.
ConfigError check_frame_convention(const MechanismParams& p) {
  const Eigen::Vector3d mid = 0.5 * (p.B2 + p.B3);
  if (mid.norm() > 1e-9)
    return err("mechanism.points.B3",
               "B2 and B3 must be symmetric about the base origin (the origin is O_p, the midpoint of B2B3, in "
               "the middle position); their midpoint is " + fmt(mid) + " m");
  const Eigen::Vector3d b23v = p.B2 - p.B3;
  if (!(b23v.y() > 1e-3) || std::abs(b23v.x()) > 1e-9 || std::abs(b23v.z()) > 1e-9)
    return err("mechanism.points.B2", "B3→B2 must point along +y_r in the middle position (the platform frame "
                                      "coincides with the base frame there); B2 − B3 = " + fmt(b23v) + " m");
  return {};
}

// Planar four-bar: A2, A3, B2, B3, C4, A4 in the plane x = 0, normal to the rocker axes (x_r).
ConfigError check_four_bar_plane(const MechanismParams& p) {
  const std::pair<const char*, const Eigen::Vector3d*> planar_pts[] = {
      {"A2", &p.A2}, {"A3", &p.A3}, {"C4", &p.C4}, {"A4", &p.A4}};
  for (const auto& [name, v] : planar_pts)
    if (std::abs(v->x()) > 1e-9)
      return err(std::string("mechanism.points.") + name,
                 "is not in the four-bar plane x = 0 (x = " + fmt(v->x()) +
                     " m): A2, A3, B2, B3, C4 and A4 must lie in one plane normal to the rocker axes, which the "
                     "closed-form kinematics relies on");
  return {};
}

// The links' lengths in the middle position, m.
struct MiddleLengths {
  double d2, d3, a23;  // |A2B2|, |A3B3|, |A2A3|: rockers 2 and 3, the frame between their axes
  double c2, s4, s1;   // |A2C4| (rocker 2's lever), |A4C4| and |A1B1| (actuators 4 and 1)
};

MiddleLengths middle_lengths(const MechanismParams& p) {
  const double d2 = (p.A2 - p.B2).norm(), d3 = (p.A3 - p.B3).norm(), a23 = (p.A2 - p.A3).norm();
  const double c2 = (p.C4 - p.A2).norm(), s4 = (p.A4 - p.C4).norm(), s1 = (p.B1 - p.A1).norm();
  return {d2, d3, a23, c2, s4, s1};
}

// Lengths: every link has one, and actuators 4 and 1 can turn what they drive in the middle position.
ConfigError check_lengths(const MechanismParams& p, const MiddleLengths& l) {
  if (!(l.d2 > 1e-3)) return err("mechanism.points.B2", "rocker 2 has no length: |A2B2| = " + fmt(l.d2) + " m");
  if (!(l.d3 > 1e-3)) return err("mechanism.points.B3", "rocker 3 has no length: |A3B3| = " + fmt(l.d3) + " m");
  if (!(l.a23 > 1e-3)) return err("mechanism.points.A3", "A2 and A3 coincide");
  if (!(l.c2 > 1e-3))
    return err("mechanism.points.C4",
               "C4 is not on a lever rigid with rocker 2: |A2C4| = " + fmt(l.c2) + " m (it must be off the axis A2)");
  if (!(l.s4 > 1e-3)) return err("mechanism.points.A4", "actuator 4 has no length: |A4C4| = " + fmt(l.s4) + " m");
  if (!(l.s1 > 1e-3)) return err("mechanism.points.A1", "actuator 1 has no length: |A1B1| = " + fmt(l.s1) + " m");
  const Eigen::Vector2d lever(p.C4.y() - p.A2.y(), p.C4.z() - p.A2.z());
  const Eigen::Vector2d base4(p.A4.y() - p.A2.y(), p.A4.z() - p.A2.z());
  const double sin_c4 = (base4.x() * lever.y() - base4.y() * lever.x()) / (base4.norm() * lever.norm());
  if (!(std::abs(sin_c4) > 1e-3))
    return err("mechanism.points.C4", "A2, C4 and A4 are collinear: actuator 4 cannot turn rocker 2 in the "
                                      "middle position (a singular border of the assemblable set)");
  const Eigen::Vector3d b1_p = p.B1;  // platform frame = base frame in the middle position
  if (!(std::hypot(b1_p.x(), b1_p.z()) > 1e-3))
    return err("mechanism.points.B1", "B1 lies on the B2B3 axis: actuator 1 cannot pitch the platform");
  return {};
}

// Mass properties: the platform, the optional rockers, cylinders and pistons, gravity.
ConfigError check_mass_properties(const MechanismParams& p) {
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
  return {};
}

// Sets: the workspace box's bounds and the end stops' order (whether they enclose the workspace and stay away
// from singular borders is checked on the derived model: check_end_stops_enclose, check_stroke_box).
ConfigError check_sets(const MechanismParams& p) {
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
  return {};
}

// ---- derived constants and the checks that need them ------------------------------------------------------

// The planar constants of the four-bar and its branches in the middle position; refuses a flat four-bar.
ConfigError derive_planar(const MechanismParams& p, const MiddleLengths& l, Mechanism::Planar& g) {
  const Eigen::Vector3d b23v = p.B2 - p.B3;
  auto yz = [](const Eigen::Vector3d& v) { return Eigen::Vector2d(v.y(), v.z()); };
  auto cross2 = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); };
  g.a2 = yz(p.A2);
  g.a3 = yz(p.A3);
  g.a4 = yz(p.A4);
  g.b2_0 = yz(p.B2);
  g.b3_0 = yz(p.B3);
  g.c4_0 = yz(p.C4);
  g.c2 = l.c2;
  g.d2 = l.d2;
  g.d3 = l.d3;
  g.b23 = b23v.norm();
  g.inv_c2sq = 1.0 / (l.c2 * l.c2);
  g.inv_d2sq = 1.0 / (l.d2 * l.d2);
  g.inv_d3sq = 1.0 / (l.d3 * l.d3);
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
  return {};
}

// Workspace box: every sampled pose reachable, non-singular, inside the end stops. Length range (column 0 min,
// column 1 max, 2x2, m) by sampling the box's edges densely (the extremes of s1 and s4 lie on its boundary) and
// its interior coarsely.
ConfigError sample_workspace(const Mechanism& m, Matrix2& range) {
  const MechanismParams& p = m.params();
  MechanismData d;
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
  return {};
}

// End stops: they enclose the workspace's length range (2x2, m).
ConfigError check_end_stops_enclose(const MechanismParams& p, const Matrix2& range) {
  for (int i = 0; i < 2; ++i) {
    const std::string f = i == 0 ? "mechanism.actuators.s1_end_stops_m" : "mechanism.actuators.s4_end_stops_m";
    if (p.end_stop_min_m(i) > range(i, 0) || p.end_stop_max_m(i) < range(i, 1))
      return err(f, "[" + fmt(p.end_stop_min_m(i)) + ", " + fmt(p.end_stop_max_m(i)) +
                        "] m does not enclose the workspace, which needs [" + fmt(range(i, 0)) + ", " +
                        fmt(range(i, 1)) + "] m");
  }
  return {};
}

// Stroke box: every sampled length pair up to the end stops must assemble, away from singularities, so that
// the platform can never be driven into a singular border before it meets an end stop. "Away" means a
// transmission 1/‖∂ω_xy/∂s‖₂ (m/rad; the smallest gain from rotation to actuator length) of at least
// kMinTransmissionFraction of its middle-position value.
ConfigError check_stroke_box(const Mechanism& m, const Vector2& s0) {
  const MechanismParams& p = m.params();
  MechanismData d;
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
      const Status st = jacobians(m, d, s);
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
  return {};
}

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

// The default parameters' model, validated once per process: the first default construction configures it
// (a function-local static is initialised once, thread-safely); every later one copies it, with neither
// validation, lock nor allocation.
Mechanism::Mechanism() {
  static const Mechanism validated_defaults = [] {
    Mechanism m{Unconfigured{}};
    const ConfigError e = m.configure(MechanismParams::defaults());
    (void)e;  // the defaults are valid (tests/cpp/test_params.cpp checks it)
    return m;
  }();
  *this = validated_defaults;
}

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
  if (ConfigError e = check_points_finite(p)) return e;
  if (ConfigError e = check_frame_convention(p)) return e;
  if (ConfigError e = check_four_bar_plane(p)) return e;
  const MiddleLengths l = middle_lengths(p);
  if (ConfigError e = check_lengths(p, l)) return e;
  if (ConfigError e = check_mass_properties(p)) return e;
  if (ConfigError e = check_sets(p)) return e;

  // ---- derive the constants into a candidate model; commit only when everything passes ----
  Mechanism m{Unconfigured{}};
  m.params_ = p;
  if (ConfigError e = derive_planar(p, l, m.planar_)) return e;
  m.a1_ = p.A1;
  m.b1_p_ = p.B1;  // platform frame = base frame in the middle position
  // Pitch branch: the one giving pitch 0 (cos p = +1) in the middle position.
  m.side_pitch_ = 1.0;
  MechanismData d;
  const Vector2 s0(l.s1, l.s4);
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

  Matrix2 range;
  if (ConfigError e = sample_workspace(m, range)) return e;
  m.workspace_s_ = range;
  if (ConfigError e = check_end_stops_enclose(p, range)) return e;
  if (ConfigError e = check_stroke_box(m, s0)) return e;
  *this = m;
  return {};
}

}  // namespace loadersim
