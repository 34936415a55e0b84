// SPDX-License-Identifier: Apache-2.0
#include "constraints.hpp"

#include <algorithm>
#include <cmath>

#include "duet/cfg/yaml_proto.hpp"
#include "duet/dq/hamilton.hpp"
#include "duet/error.hpp"
#include "task_names.hpp"

namespace duet::plan::detail {
namespace {

using Index = std::map<std::string, int>;

/// A 3-vector field: empty → `fallback`; else 3 finite numbers (a unit length wanted for an axis).
Vector3d vector3(const google::protobuf::RepeatedField<double>& v, const Vector3d& fallback, const std::string& where, bool unit) {
  if (v.empty()) return fallback;
  DUET_THROW_UNLESS(ConfigError, v.size() == 3, where, ": ", v.size(), " numbers, expected 3 (x y z, m)");
  const Vector3d out{v[0], v[1], v[2]};
  DUET_THROW_UNLESS(ConfigError, out.allFinite() && out.norm() <= 1e3, where, ": [", out.x(), ", ", out.y(), ", ", out.z(),
                    "], expected finite numbers within 1 km");
  if (unit) {
    DUET_THROW_UNLESS(ConfigError, out.norm() > 1e-9, where, ": a zero vector, expected a direction");
    return out.normalized();
  }
  return out;
}

void check_frame(const config::ConstraintFrame& f, const std::string& w, const Index& subsystems, bool robot) {
  DUET_THROW_UNLESS(ConfigError, f.subsystem().empty() || f.person().empty(), w, ": give subsystem or person, not both");
  if (robot) DUET_THROW_UNLESS(ConfigError, !f.subsystem().empty(), w, ".subsystem: missing (the robot's side is a point on a subsystem)");
  DUET_THROW_UNLESS(ConfigError, f.subsystem().empty() || subsystems.count(f.subsystem()), w, ".subsystem: '", f.subsystem(),
                    "' is not one of the planner's subsystems");
  if (!f.person().empty()) cfg::check_name(f.person(), w, "person");
  DUET_THROW_UNLESS(ConfigError, f.part().empty() || !f.person().empty(), w, ".part: needs person (a tracked person's hand, wrist or elbow)");
  part_of(f.part(), w + ".part");
  DUET_THROW_UNLESS(ConfigError, f.to_part().empty() || !f.person().empty(), w, ".to_part: needs person (a segment between two of her parts)");
  part_of(f.to_part(), w + ".to_part");
  vector3(f.point(), Vector3d::Zero(), w + ".point", false);
  vector3(f.axis(), Vector3d::UnitZ(), w + ".axis", true);
  vector3(f.to_point(), Vector3d::Zero(), w + ".to_point", false);
  for (const auto& [field, name] : {std::pair{".frame", &f.frame()}, std::pair{".to_frame", &f.to_frame()}})
    if (!name->empty()) {
      DUET_THROW_UNLESS(ConfigError, !f.subsystem().empty(), w, field, ": a frame of a subsystem's state needs subsystem");
      cfg::check_name(*name, w, std::string(field + 1));
    }
}

void check_distance(const config::Constraint& c, const std::string& w, const Index& subsystems) {
  DUET_THROW_UNLESS(ConfigError, c.has_robot() && c.has_other(), w, ": a distance needs robot (a point on a subsystem) and other");
  check_frame(c.robot(), w + ".robot", subsystems, true);
  check_frame(c.other(), w + ".other", subsystems, false);
  const std::string& shape = c.shape();
  DUET_THROW_UNLESS(ConfigError, c.robot().axis().empty() || shape == "line", w,
                    ".robot.axis: the robot's side is a point, or a line with shape line (a line–line distance)");
  DUET_THROW_UNLESS(ConfigError, shape.empty() || shape == "point" || shape == "line" || shape == "plane" || shape == "segment", w,
                    ".shape: '", shape, "', expected point, line, plane or segment");
  const bool segment = shape == "segment";
  DUET_THROW_UNLESS(ConfigError, shape.empty() || shape == "point" || segment || c.other().person().empty(), w, ".shape: a ", shape,
                    " is fixed in the world or on a subsystem (its frame moves and turns it); a tracked person's side is a point");
  DUET_THROW_UNLESS(ConfigError, !segment || !c.other().subsystem().empty() || !c.other().to_part().empty(), w,
                    ".other: a segment runs between two frames of a subsystem (subsystem) or two parts of a person (person, part, to_part)");
  for (const auto& [field, f] : {std::pair{".robot", &c.robot()}, std::pair{".other", &c.other()}})
    DUET_THROW_UNLESS(ConfigError, segment || (f->to_frame().empty() && f->to_point().empty() && f->to_part().empty()), w, field,
                      ": to_frame, to_part and to_point are a segment's second end (shape: segment)");
  DUET_THROW_UNLESS(ConfigError, c.side().empty() || c.side() == "keep_out" || c.side() == "keep_in", w, ".side: '", c.side(),
                    "', expected keep_out or keep_in");
  const bool plane = shape == "plane";
  DUET_THROW_UNLESS(ConfigError, std::isfinite(c.d_safe()) && (plane ? std::abs(c.d_safe()) <= 100 : c.d_safe() >= 0 && c.d_safe() <= 100),
                    w, ".d_safe: ", c.d_safe(), plane ? ", expected a signed distance within ±100 m" : ", expected 0..100 m");
  DUET_THROW_UNLESS(ConfigError, c.subsystem().empty() && c.max_velocity() == 0, w,
                    ": subsystem and max_velocity belong to kind velocity_limit");
  DUET_THROW_UNLESS(ConfigError, c.reaction_s() >= 0 && c.reaction_s() <= 1, w, ".reaction_s: ", c.reaction_s(), ", expected 0..1 s");
  DUET_THROW_UNLESS(ConfigError, c.reaction_s() == 0 || !c.other().person().empty() || !c.robot().person().empty(), w,
                    ".reaction_s: predicts a tracked person's position; this distance has no person");
  DUET_THROW_UNLESS(ConfigError, c.weight() == 0 || c.soft(), w, ".weight: the slack's weight of a soft constraint (soft: true)");
  DUET_THROW_UNLESS(ConfigError, c.weight() >= 0 && c.weight() <= 1e9, w, ".weight: ", c.weight(), ", expected 0 < weight <= 1e9 (omit it for 1e4)");
}

}  // namespace

void check_constraints(const google::protobuf::RepeatedPtrField<config::Constraint>& cs, const std::string& where, const Index& subsystems) {
  for (int i = 0; i < cs.size(); ++i) {
    const config::Constraint& c = cs[i];
    const std::string w = where + "[" + std::to_string(i) + "]";
    DUET_THROW_UNLESS(ConfigError, !c.name().empty(), w, ".name: missing (the status names a constraint that cannot be met)");
    cfg::check_name(c.name(), w, "name");
    const std::string& kind = c.kind();
    DUET_THROW_UNLESS(ConfigError, kind.empty() || kind == "distance" || kind == "joint_limits" || kind == "velocity_limit", w,
                      ".kind: '", kind, "', expected distance, joint_limits or velocity_limit");
    // η is a rate: one planner period must not jump past d_safe (η T < 1); 1000 /s bounds it for any rate.
    DUET_THROW_UNLESS(ConfigError, c.eta() >= 0 && c.eta() <= 1000, w, ".eta: ", c.eta(), ", expected 0 < eta <= 1000 /s (omit it for 5)");
    if (kind.empty() || kind == "distance") {
      check_distance(c, w, subsystems);
      continue;
    }
    DUET_THROW_UNLESS(ConfigError, !c.has_robot() && !c.has_other() && c.shape().empty() && c.side().empty() && c.d_safe() == 0 &&
                                       c.reaction_s() == 0 && !c.soft() && c.weight() == 0, w,
                      ": robot, other, shape, side, d_safe, reaction_s, soft and weight belong to kind distance");
    if (kind == "velocity_limit") {
      DUET_THROW_UNLESS(ConfigError, subsystems.count(c.subsystem()), w, ".subsystem: '", c.subsystem(), "' is not one of the planner's subsystems");
      DUET_THROW_UNLESS(ConfigError, c.max_velocity() > 0 && c.max_velocity() <= 100, w, ".max_velocity: ", c.max_velocity(),
                        ", expected 0 < max_velocity <= 100 (rad/s or m/s)");
      DUET_THROW_UNLESS(ConfigError, c.eta() == 0, w, ".eta: not used by a velocity_limit");
    } else {
      DUET_THROW_UNLESS(ConfigError, c.subsystem().empty() && c.max_velocity() == 0, w,
                        ": subsystem and max_velocity belong to kind velocity_limit");
    }
  }
}

ConstraintPlan parse_constraint(const config::Constraint& c, const Index& slots, const Index& frames) {
  ConstraintPlan cp;
  cp.name = c.name();
  cp.kind = c.kind() == "joint_limits" ? ConstraintPlan::Kind::kJointLimits
            : c.kind() == "velocity_limit" ? ConstraintPlan::Kind::kVelocityLimit
                                           : ConstraintPlan::Kind::kDistance;
  cp.eta = c.eta() > 0 ? c.eta() : 5.0;
  cp.reaction_s = c.reaction_s();
  cp.soft_weight = c.soft() ? (c.weight() > 0 ? c.weight() : 1e4) : 0.0;
  cp.subsystem = c.subsystem().empty() ? -1 : slots.at(c.subsystem());
  cp.max_velocity = c.max_velocity();
  const auto side = [&](const config::ConstraintFrame& f) {
    ConstraintPlan::Side s;
    s.point = vector3(f.point(), Vector3d::Zero(), "point", false);
    s.axis = vector3(f.axis(), Vector3d::UnitZ(), "axis", true);
    s.has_axis = !f.axis().empty();
    s.frame = f.frame();
    s.to_frame = f.to_frame();
    s.to_point = vector3(f.to_point(), Vector3d::Zero(), "to_point", false);
    if (!f.subsystem().empty()) {
      s.where = ConstraintPlan::Where::kSubsystem;
      s.index = slots.at(f.subsystem());
    } else if (!f.person().empty()) {
      s.where = ConstraintPlan::Where::kPerson;
      s.part = part_of(f.part(), "part");
      s.to_part = part_of(f.to_part(), "to_part");
      s.index = frames.at(f.person());
    }
    return s;
  };
  cp.robot = side(c.robot());
  cp.other = side(c.other());
  cp.shape = c.shape() == "plane"     ? ConstraintPlan::Shape::kPlane
             : c.shape() == "line"    ? ConstraintPlan::Shape::kLine
             : c.shape() == "segment" ? ConstraintPlan::Shape::kSegment
                                      : ConstraintPlan::Shape::kPoint;
  cp.keep_out = c.side() != "keep_in";
  cp.d_safe = c.d_safe();
  return cp;
}

namespace {

using Jacobian3 = Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxBodyDof>;

Eigen::Matrix3d skew(const Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

// The direction u = r u₀ r* of a line or plane on a side, and its 3 × n Jacobian: u̇ = ω × u with the angular
// velocity ω = 2 vec(ṙ r*) = 2 vec(H⁻(r*) J_r q̇) (zero when the side is fixed: no Jr columns).
Vector3d turning_axis(const PointNow& side, const dq::Quaternion& r, const Vector3d& u0, int n, Jacobian3& Ju) {
  const Vector3d u = (r * dq::Quaternion::pure(u0) * dq::conj(r)).vec3();
  Ju.setZero(3, n);
  if (side.Jr.cols() != n) return u;
  Jacobian4 Jw;  // ω as a pure quaternion's 4 rows
  Jw.noalias() = 2.0 * dq::hminus4(dq::conj(r)) * side.Jr;
  Ju.noalias() = -skew(u) * Jw.bottomRows<3>();
  return u;
}

// Line–line: lines (p₁, u₁) on the robot and (p₂, u₂) on the other side, e = p₁ − p₂, w = u₁ × u₂:
// D = (e·w)² / ‖w‖² (the squared distance between them), with J_w = −[u₂]× J_u₁ + [u₁]× J_u₂,
// J_{e·w} = wᵀ J_e + eᵀ J_w, J_{‖w‖²} = 2 wᵀ J_w. False for nearly parallel lines (‖w‖² < 1e-6): the caller then
// takes the robot's point to the other's line.
bool line_line(const PointNow& robot, const PointNow& other, const Vector3d& u1, const Jacobian3& Ju1, const Vector3d& u2,
               const Jacobian3& Ju2, kin::DistanceValue& d) {
  const Vector3d w = u1.cross(u2), e = robot.t - other.t;
  const double k = w.squaredNorm();
  if (k < 1e-6) return false;
  const double cw = e.dot(w);
  Jacobian3 Jw;
  Jw.noalias() = -skew(u2) * Ju1;
  Jw.noalias() += skew(u1) * Ju2;
  const Jacobian3 Je = robot.Jt.bottomRows<3>() - other.Jt.bottomRows<3>();
  d.value = cw * cw / k;
  d.J = (2 * cw / k) * (w.transpose() * Je + e.transpose() * Jw) - (cw * cw / (k * k)) * (2.0 * w.transpose() * Jw);
  return true;
}

}  // namespace

// D and its Jacobian from the two sides (the paper's point–point, point–line and point–plane distances, with the
// other side's own motion as the residual Ḋ_o): keep out  −J q̇ ≤ η (D − D_safe) + Ḋ_o,  keep in  J q̇ ≤ η (D_safe − D) − Ḋ_o.
ctrl::LinearConstraint distance_row(const ConstraintPlan& c, const PointNow& robot, const PointNow& other, const dq::Quaternion& other_r,
                                    double& distance, const dq::Quaternion& robot_r) {
  kin::DistanceValue d;
  double residual = 0, d_safe = c.d_safe * c.d_safe;
  const int n = static_cast<int>(robot.Jt.cols());
  // The robot's point relative to the other's (both may move: the other's Jt is zero when it does not).
  const Vector3d e = robot.t - other.t;
  const auto Je = robot.Jt.bottomRows<3>() - other.Jt.bottomRows<3>();
  Jacobian3 Ju;
  switch (c.shape) {
    case ConstraintPlan::Shape::kPoint: {
      d.value = e.squaredNorm();
      d.J = 2.0 * e.transpose() * Je;
      residual = -2.0 * e.dot(other.velocity);
      break;
    }
    case ConstraintPlan::Shape::kLine: {  // ‖e × l‖²: (e × l)˙ = −[l]× ė + [e]× l̇
      const Vector3d l = turning_axis(other, other_r, c.other.axis, n, Ju);
      if (c.robot.has_axis) {
        Jacobian3 Ju1;
        const Vector3d u1 = turning_axis(robot, robot_r, c.robot.axis, n, Ju1);
        if (line_line(robot, other, u1, Ju1, l, Ju, d)) break;
      }
      const Vector3d el = e.cross(l);
      d.value = el.squaredNorm();
      d.J = 2.0 * el.transpose() * (-skew(l) * Je + skew(e) * Ju);
      break;
    }
    case ConstraintPlan::Shape::kPlane: {  // n·e: ṅ·e + n·ė
      const Vector3d nrm = turning_axis(other, other_r, c.other.axis, n, Ju);
      d.value = nrm.dot(e);
      d.J = nrm.transpose() * Je + e.transpose() * Ju;
      d_safe = c.d_safe;
      break;
    }
    case ConstraintPlan::Shape::kSegment: break;  // segment_row's
  }
  distance = d.value;
  ctrl::LinearConstraint row = ctrl::vector_field_inequality(d, d_safe, c.eta, c.keep_out ? ctrl::VfiSide::kKeepOut : ctrl::VfiSide::kKeepIn);
  row.b += c.keep_out ? residual : -residual;
  return row;
}

void closest_points(const Vector3d& a0, const Vector3d& a1, const Vector3d& b0, const Vector3d& b1, double& s, double& t) {
  // Minimise ‖r + s u − t v‖² over the unit square: the unconstrained stationary point, then each parameter clamped
  // and the other re-solved for it (the minimum of a convex quadratic on a box lies on that path).
  constexpr double kTiny = 1e-18;
  const Vector3d u = a1 - a0, v = b1 - b0, r = a0 - b0;
  const double uu = u.squaredNorm(), vv = v.squaredNorm(), uv = u.dot(v), ur = u.dot(r), vr = v.dot(r);
  const auto unit = [](double x) { return std::clamp(x, 0.0, 1.0); };
  if (uu <= kTiny && vv <= kTiny) {
    s = t = 0;
    return;
  }
  if (uu <= kTiny) {
    s = 0, t = unit(vr / vv);
    return;
  }
  if (vv <= kTiny) {
    t = 0, s = unit(-ur / uu);
    return;
  }
  const double det = uu * vv - uv * uv;  // 0 for parallel segments: any s will do, take 0
  s = det > kTiny * uu * vv ? unit((uv * vr - ur * vv) / det) : 0.0;
  t = (uv * s + vr) / vv;
  if (t < 0) t = 0, s = unit(-ur / uu);
  else if (t > 1) t = 1, s = unit((uv - ur) / uu);
}

ctrl::LinearConstraint segment_row(const ConstraintPlan& c, const PointNow& a0, const PointNow& a1, const PointNow& b0,
                                   const PointNow& b1, double& distance) {
  double s = 0, t = 0;
  closest_points(a0.t, a1.t, b0.t, b1.t, s, t);
  const Vector3d e = (a0.t + s * (a1.t - a0.t)) - (b0.t + t * (b1.t - b0.t));
  kin::DistanceValue d;
  d.value = e.squaredNorm();
  d.J = 2.0 * e.transpose() *
        ((1 - s) * a0.Jt.bottomRows<3>() + s * a1.Jt.bottomRows<3>() - (1 - t) * b0.Jt.bottomRows<3>() - t * b1.Jt.bottomRows<3>());
  distance = d.value;
  ctrl::LinearConstraint row = ctrl::vector_field_inequality(d, c.d_safe * c.d_safe, c.eta, c.keep_out ? ctrl::VfiSide::kKeepOut : ctrl::VfiSide::kKeepIn);
  // The other side's own motion (a person's segment): Ḋ_o = −2 e·((1 − t) v_b0 + t v_b1), as for a point.
  const double residual = -2.0 * e.dot((1 - t) * b0.velocity + t * b1.velocity);
  row.b += c.keep_out ? residual : -residual;
  return row;
}

const mw::KinematicFrame* state_frame(const mw::KinematicState& state, const std::string& name) {
  for (const mw::KinematicFrame& f : state.frames)
    if (f.name == name) return &f;
  return nullptr;
}

std::string missing_state_frame(const ConstraintPlan& c, const std::vector<StateInput>& states, const std::vector<std::string>& names) {
  const bool segment = c.shape == ConstraintPlan::Shape::kSegment;
  for (const ConstraintPlan::Side* side : {&c.robot, &c.other}) {
    if (side->where != ConstraintPlan::Where::kSubsystem) continue;
    const auto i = static_cast<std::size_t>(side->index);
    for (const std::string* frame : {&side->frame, segment ? &side->to_frame : &side->frame})
      if (!frame->empty() && !state_frame(states[i].msg, *frame))
        return "'" + names[i] + "' publishes no frame '" + *frame + "' (its component file's frames: names the frames a state carries)";
  }
  return "";
}

}  // namespace duet::plan::detail
