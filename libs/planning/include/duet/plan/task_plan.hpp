// SPDX-License-Identifier: Apache-2.0
#pragma once
// The immutable half of a planner: its configuration and task, parsed and resolved once — subsystem slots and
// their mounts, frame sources, task poses, FES targets, phases with their primitives, conditions and actions,
// the coherence settings — so that a step never parses or looks a name up. Like Pinocchio's Model it is never
// written after it is built; a Planner holds it shared, so copies of a planner share one plan.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "duet/ctrl/primitives.hpp"
#include "duet/ctrl/task_solver.hpp"
#include "duet/dq/dual_quaternion.hpp"
#include "duet/hrc/cooperation_frames.hpp"
#include "duet/plan/setup.hpp"
#include "duet/dq/types.hpp"

namespace duet::plan {

/// The part of a tracked person a `from` reference follows.
enum class Part { kHand, kWrist, kElbow };

/// A primitive's variable: a slot index, or one of the cooperative variables.
inline constexpr int kRelative = -1, kAbsolute = -2;

struct PrimitivePlan {
  ctrl::PrimitiveKind kind{ctrl::PrimitiveKind::kDualPosition};
  int variable{-1};  ///< slot index, or kRelative / kAbsolute
  enum class Ref { kTarget, kMotion, kHold, kFrame, kOf, kPose } ref{Ref::kHold};
  dq::DualQuaternion target, motion, offset;
  int of{-1};             ///< kOf: the variable whose measured pose is the base (slot, kRelative or kAbsolute)
  int pose{-1};           ///< kOf with a task pose as offset, or kPose: index in TaskPlan::poses
  bool conjugate{false};  ///< kOf: the offset's conjugate
  bool c1{false};         ///< kOf through algorithm C.1 (the `of` variable measured in the tracker's frame)
  hrc::Posture posture{hrc::Posture::kMimicking};
  dq::Quaternion r_tv_m{1, 0, 0, 0};
  Part part{Part::kHand};
  int frame{-1};  ///< index in TaskPlan::frame_names for a `from` reference
  double gain{1.0};
  bool feedforward{false};
  std::string error_name;  ///< "variable:kind" in the status
  std::string part_name;   ///< "instance.part", for the status when the tracker lacks the part
};

struct ConditionPlan {
  bool present{false};
  PrimitivePlan measure;
  double below{0};
  std::string event;  ///< holds once this event was raised
};

struct ActionPlan {
  int fes{-1};  ///< index in TaskPlan::fes_names
  bool hand_open{false};
  std::string event;
};

/// A hard constraint of the qp law (config::Constraint, docs/constraints.md).
struct ConstraintPlan {
  enum class Kind { kDistance, kJointLimits, kVelocityLimit } kind{Kind::kDistance};
  enum class Shape { kPoint, kLine, kPlane, kSegment } shape{Shape::kPoint};
  enum class Where { kWorld, kSubsystem, kPerson };
  /// One side of a distance: a point (and, for a line or plane, an axis) in a subsystem's tip frame or one of the
  /// frames its state carries, a tracked person's part or the world; for a segment, also its second end.
  struct Side {
    Where where{Where::kWorld};
    int index{-1};  ///< the slot, or the frame source (TaskPlan::frame_names)
    Part part{Part::kHand};
    Vector3d point{Vector3d::Zero()}, axis{Vector3d::UnitZ()};
    std::string frame;      ///< a KinematicState::frames name; empty = the tip
    std::string to_frame;   ///< a segment's second end: frame (empty = the tip) ...
    Vector3d to_point{Vector3d::Zero()};  ///< ... and point in it
    Part to_part{Part::kHand};  ///< a segment on a person: its second end's part
    bool has_axis{false};       ///< `axis` given (the robot's side of a line–line distance)
  };
  std::string name;
  Side robot, other;
  bool keep_out{true};
  double d_safe{0}, eta{5};
  double reaction_s{0};     ///< a person's predicted position this far past the present
  double soft_weight{0};    ///< soft: the slack's weight (0: hard)
  int subsystem{-1};        ///< kVelocityLimit: the slot
  double max_velocity{0};   ///< kVelocityLimit
};

struct PhasePlan {
  std::string name;
  std::vector<PrimitivePlan> primitives;        ///< in level order
  std::vector<int> level_sizes;                 ///< primitives per level
  std::vector<ConditionPlan> level_when;        ///< per level
  std::vector<std::vector<int>> level_move;     ///< per level: slots it may move (empty = the phase's)
  ConditionPlan until;
  std::vector<ActionPlan> on_done;
  std::vector<int> move;                        ///< slot indices allowed to move (empty = all)
  std::vector<std::pair<int, int>> hold;        ///< (slot, joint) held still
  std::vector<std::string> hold_names;          ///< as written, per `hold` entry
  std::vector<bool> needs_frame;                ///< per frame source: referenced by this phase
  ctrl::SolverOptions solver;
  bool qp_law{false};                           ///< `law: qp` (ctrl::solve_qp) instead of the prioritized law
  std::vector<ConstraintPlan> constraints;      ///< the task's, then the phase's (qp law only)
  std::vector<int> distance_rows;               ///< indices in `constraints` of the distances, in row order
  double limit_horizon_s{0};                    ///< a joint_limits constraint's 1/η, else the planner's
  double tolerance{1e-3}, dwell_s{0.2}, timeout_s{60}, duration_s{0};
};

/// Where a subsystem sits in the whole body: its parent and the fixed mount between them (corollary 4.1).
struct SlotPlan {
  int parent{-1};
  dq::DualQuaternion mount{dq::DualQuaternion::identity()};
  std::vector<int> path;      ///< slot indices from the world to this one
  double stale_after_s{0};    ///< its own staleness (a source with its own rate), 0 = the planner's periods
};

/// A named task pose (x_task) as configured: constant, mirrored from a subsystem (5.7) or frozen on an event.
struct PosePlan {
  std::string name, freeze_on;
  dq::DualQuaternion value;  ///< the configured value (the start value of a mirrored pose)
  int mirror_of{-1};         ///< slot
  int from_axis{0}, to_axis{2};
  double gain{2};
  Vector3d base_p{Vector3d::Zero()};
};

struct TaskPlan {
  PlannerSetup setup;
  std::vector<std::string> subsystem_names, frame_names, fes_names;
  std::vector<SlotPlan> slots;
  std::vector<PosePlan> poses;
  std::vector<int> fes_slot;  ///< per FES target: its slot (the person's arm in the chain), or -1
  std::vector<PhasePlan> phases;
  int left{-1}, right{-1};
  std::vector<int> coupled;  ///< the slots held to one cycle (coherence.couple), in slot order
  std::int64_t apply_delay_ns{0}, max_skew_ns{0}, max_wait_ns{0};
  double period_s{0};
  double state_stale_s{0};  ///< stale_after_periods at the planner's rate, with 2 ms of slack
  double frame_stale_s{0}, limit_horizon_s{0};
  std::size_t most_primitives{1};
};

/// Parses a validated setup (load_planner). Throws ConfigError for what validation cannot see.
TaskPlan make_task_plan(PlannerSetup setup);

}  // namespace duet::plan
