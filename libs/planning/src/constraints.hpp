// SPDX-License-Identifier: Apache-2.0
#pragma once
// The `constraints:` of a task and its phases (docs/constraints.md): checked against the planner's subsystems when
// the files load, parsed once into ConstraintPlans, and turned each cycle into the hard rows a·q̇ ≤ b of the qp law
// (vector-field inequalities, ctrl/vfi.hpp).
#include <map>
#include <span>
#include <string>
#include <vector>

#include <google/protobuf/repeated_field.h>

#include "duet/config/planner.pb.h"
#include "duet/ctrl/vfi.hpp"
#include "duet/plan/io.hpp"
#include "duet/plan/task_plan.hpp"

namespace duet::plan::detail {

/// Checks `cs` (a task's or a phase's, at `where` = "file: phases[1].constraints") against the subsystem names.
/// Throws ConfigError naming the file, the field and the value.
void check_constraints(const google::protobuf::RepeatedPtrField<config::Constraint>& cs, const std::string& where,
                       const std::map<std::string, int>& subsystems);

/// The parsed form of one checked constraint; `frames` (name → frame source) already holds every person it names.
ConstraintPlan parse_constraint(const config::Constraint& c, const std::map<std::string, int>& slots, const std::map<std::string, int>& frames);

/// One side of a distance this cycle: the point's translation and its 4 × n translation Jacobian over the whole
/// body (zero for a person or the world), and the point's velocity not due to the robot's joints (a person's,
/// estimated from its last two samples; zero otherwise).
struct PointNow {
  Vector3d t{Vector3d::Zero()};
  Jacobian4 Jt;
  Vector3d velocity{Vector3d::Zero()};
  /// The 4 × n Jacobian of the side's frame rotation r (the primary part of its pose Jacobian): a line's direction
  /// or a plane's normal on a subsystem turns with it. Empty (0 columns) for a person or the world: fixed.
  Jacobian4 Jr;
};

/// The row of distance constraint `c` from its two sides (the other's line or plane taken from `other`'s frame
/// `other_r`, a rotation in the world; on a subsystem it moves and turns with it: other.Jt, other.Jr). Returns the
/// distance as the row measures it (squared for point and line).
/// With `shape: line` and an axis on the robot's side too (`robot_r` its frame's rotation), the distance between the
/// two lines (line–line); nearly parallel ones, the robot's point to the other's line.
ctrl::LinearConstraint distance_row(const ConstraintPlan& c, const PointNow& robot, const PointNow& other,
                                    const dq::Quaternion& other_r, double& distance,
                                    const dq::Quaternion& robot_r = dq::Quaternion::identity());

/// The row of segment constraint `c` (shape segment) between [a0, a1] on the robot's side and [b0, b1] on the other's:
/// D = ‖a(s) − b(t)‖² at the closest points, J = 2 (a − b)ᵀ (J_a(s) − J_b(t)) with s, t held (they minimise D, so
/// their own variation adds nothing to first order); the other's ends' own velocities (a person's) as the residual.
/// Returns D in `distance`.
ctrl::LinearConstraint segment_row(const ConstraintPlan& c, const PointNow& a0, const PointNow& a1, const PointNow& b0,
                                   const PointNow& b1, double& distance);

/// The closest points of the segments a0 + s (a1 − a0) and b0 + t (b1 − b0), s, t in [0, 1] (either may be a point).
void closest_points(const Vector3d& a0, const Vector3d& a1, const Vector3d& b0, const Vector3d& b1, double& s, double& t);

/// The frame `name` among those `state` carries, or null.
const mw::KinematicFrame* state_frame(const mw::KinematicState& state, const std::string& name);

/// "'arm_left' publishes no frame 'elbow'" for the first frame `c` names that its subsystem's state does not carry
/// (empty when every one is there).
std::string missing_state_frame(const ConstraintPlan& c, const std::vector<StateInput>& states, const std::vector<std::string>& names);

}  // namespace duet::plan::detail
