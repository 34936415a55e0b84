// SPDX-License-Identifier: Apache-2.0
#pragma once
// The whole-body planner as a value: composes whatever subsystems its configuration names — only from the x_i
// and J_i they publish and the fixed mounts between them (corollary 4.1) — into each arm's whole-body pose and
// Jacobian and, with two arms, the cooperative variables (definition 4.1); runs a task's phases with the
// primitives of table 2, augmented within a level and prioritized across levels; and produces one
// JointVelocityCommand per subsystem and a TaskStatus per step. Any needed state older than a few periods (or
// rejected, or published by two writers) → all commands zero and the status names the cause; the task resumes
// by itself when the states are fresh again.
//
// Three parts, as Pinocchio's model/data and Drake's system/context: the TaskPlan (parsed once, shared,
// immutable), the PlannerState (the task's progress: copy it to snapshot, `restore` to go back) and a scratch
// workspace (overwritten by every step). `step` is a function of the Inputs, the plan and the state — no
// transport, no clock, no logging inside — so the same code runs as a DDS process, in one process on simulated
// time (duet sim) and on recorded data. Once warm (its first step of a phase), a step allocates nothing.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "duet/ctrl/qp_law.hpp"
#include "duet/ctrl/task_solver.hpp"
#include "duet/kin/cdts.hpp"
#include "duet/kin/coupled_chain.hpp"
#include "duet/plan/io.hpp"
#include "duet/plan/planner_state.hpp"
#include "duet/plan/setup.hpp"
#include "duet/plan/task_plan.hpp"

namespace duet::plan {
namespace detail {
struct PointNow;  // constraints.hpp
}

class Planner {
 public:
  explicit Planner(PlannerSetup setup);

  const PlannerSetup& setup() const { return plan_->setup; }
  const TaskPlan& plan() const { return *plan_; }
  /// The task's progress: a copy is a snapshot.
  const PlannerState& state() const { return state_; }
  /// Goes back to a snapshot of this planner (or of one built from the same files): the next step is the one
  /// that followed the snapshot. Throws ConfigError when its sizes do not fit this plan.
  void restore(const PlannerState& s);

  /// Subsystem instances in configuration order (the order of Inputs::states and Outputs::commands).
  const std::vector<std::string>& subsystems() const { return plan_->subsystem_names; }
  /// Instances whose frames the task references (`from`), in the order of Inputs::frames.
  const std::vector<std::string>& frame_sources() const { return plan_->frame_names; }
  /// human_perception instances whose FES an action commands (`on_done: fes`), in the order of Outputs::fes.
  const std::vector<std::string>& fes_targets() const { return plan_->fes_names; }
  /// The value of the task pose `name` this cycle (x_task...), identity when there is none; for tests and tools.
  dq::DualQuaternion task_pose(const std::string& name) const;
  /// Whether the task pose `name` has been frozen by its event.
  bool task_pose_frozen(const std::string& name) const;
  /// Inputs and Outputs sized for this planner.
  Inputs make_inputs() const;
  Outputs make_outputs() const;

  /// One cycle. Does nothing once the task has ended. `in` must come from make_inputs (sizes are demanded).
  void step(const Inputs& in, Outputs& out);
  /// Zero velocity to every subsystem whose size is known (the safe stop), e.g. when the process stops; `out` then
  /// holds only those commands (no status, no log line). Coupled subsystems stop at one application time.
  void zero(std::int64_t stamp_ns, Outputs& out);
  /// Ends the task as failed for a reason found outside (another commander on the command topics): zero commands
  /// and a "failed" status with `reason`.
  void fail(const std::string& reason, std::int64_t stamp_ns, Outputs& out);

  Verdict verdict() const { return state_.verdict; }
  bool finished() const { return state_.verdict != Verdict::kRunning; }
  /// Whether every commanded subsystem's last state reports the cycle of the last commands (the stop, at the end):
  /// the process may leave once they have applied it.
  bool applied_everywhere(const Inputs& in) const;
  std::size_t phase() const { return state_.phase; }
  /// The reason of the last published status ("" while running normally): for the health topic.
  const std::string& last_reason() const { return state_.last_reason; }
  /// Steps that computed nothing because the coupled subsystems' states were out of step (coherent execution).
  std::uint64_t waited_steps() const { return state_.waited_steps; }
  /// The slots held to one cycle (coherence.couple), in slot order.
  const std::vector<int>& coupled() const { return plan_->coupled; }
  /// "running" statuses are published at this period of the planner clock (25 Hz), whatever the cycle rate.
  static constexpr std::int64_t kRunningStatusPeriodNs = 40000000;
  /// A command is valid for this long after its step (the subsystem stops when it expires).
  static constexpr std::int64_t kCommandValidityNs = 50000000;

  using Part = plan::Part;

 private:
  // Scratch of one step: overwritten before it is read, never carried to the next step.
  struct Workspace {
    struct SlotView {
      int column{0};
      dq::DualQuaternion x;
      Jacobian8 J;
      VectorXq vmax;
    };
    std::vector<SlotView> slots;
    int total{0};  ///< joints of the whole body this step
    std::vector<kin::SubsystemBlock> blocks;
    kin::CdtsState cdts;
    std::vector<ctrl::Task> levels, prims;
    VectorXq moving;  ///< columns some enabled level may move
    double worst{0};  ///< the largest task error (NaN when one is NaN)
    ctrl::SolveResult solution;
    ctrl::QpLawWorkspace qp;  ///< `law: qp`: sized on its first step, reused
    std::vector<ctrl::LinearConstraint> rows;  ///< this step's distance rows (PhasePlan::distance_rows' order)
  };

  // The stages of a step, in order; each returns false when the step ends there (a hold or the task's end).
  bool inputs_fresh(const Inputs& in, Outputs& out);
  bool coupled_in_step(const Inputs& in, Outputs& out);
  void resume_after_hold(std::int64_t now, Outputs& out);
  bool read_subsystems(const Inputs& in, Outputs& out);
  void follow_task_poses(const Inputs& in, Outputs& out);
  void start_phase(std::int64_t now, Outputs& out);
  bool build_levels(const Inputs& in, Outputs& out);
  bool solve_levels(const Inputs& in, Outputs& out);
  void write_commands(const Inputs& in, Outputs& out);
  void complete_or_go_on(const Inputs& in, Outputs& out);

  // Pieces of the stages.
  void begin_step(Outputs& out) const;
  void demand_sized(const Inputs& in) const;
  /// This step's task of primitive `k` of the phase; sets `missing_part` when its frame lacks the part.
  ctrl::Task primitive_task(std::size_t k, const Inputs& in, int& missing_part);
  ctrl::StepLimits step_limits(const Inputs& in) const;
  /// The phase's distance constraints as rows a·q̇ ≤ b over the whole body (ws_.rows); false (a hold) when a
  /// person they need lacks the part.
  bool constraint_rows(const Inputs& in, Outputs& out);
  /// One side of a distance this cycle; false when a person lacks the part.
  bool constraint_point(const ConstraintPlan::Side& s, const Inputs& in, detail::PointNow& p, dq::Quaternion& r);
  const std::string& relaxed_note();
  bool person_point(int source, Part part, const Vector3d& point, const Inputs& in, detail::PointNow& p, dq::Quaternion& r);
  void person_segment_rows(const ConstraintPlan& c, const detail::PointNow& robot, const detail::PointNow& robot_to,
                           const detail::PointNow& other, const detail::PointNow& other_to, const Inputs& in);
  bool subsystem_point(int slot, const std::string& frame, const Vector3d& point, const Inputs& in, detail::PointNow& p,
                       dq::Quaternion& r);
  bool condition_holds(const ConditionPlan& c, double& error);
  void finish_phase(const Inputs& in, double t_phase, double error, Outputs& out);
  void end_failed(const std::string& reason, std::int64_t stamp_ns, Outputs& out);
  // Within a step: replaces this step's commands. `together`: the coupled subsystems stop at one application time
  // (the task's end, the process stopping); otherwise at once (a safety stop: stale, fault, refusal).
  void zero_commands(std::int64_t stamp_ns, Outputs& out, bool together = false);
  void publish_status(RunState state, const std::string& reason, std::int64_t stamp_ns, Outputs& out, const char* detail = "");
  /// All commands zero and a "stale" status naming the cause; returns false (the step ends).
  bool hold(HoldCause cause, int which, const Inputs& in, Outputs& out);
  /// The coupled subsystems' states describe one instant under one cycle: -1, or the slot out of step with the first.
  int out_of_step(const Inputs& in) const;
  void log(Outputs& out, LogLevel level, const std::string& text) const;
  void pose_of(int slot, dq::DualQuaternion& x, Jacobian8& J);
  /// As pose_of, with slot's own tip pose and Jacobian replaced by (xi, Ji): one of the frames its state carries.
  void pose_of(int slot, const dq::DualQuaternion& xi, const Jacobian8& Ji, dq::DualQuaternion& x, Jacobian8& J);
  void variable(int v, dq::DualQuaternion& x, Jacobian8& J);
  /// This cycle's reference of a primitive (not `from`, which needs the frame inputs).
  dq::DualQuaternion reference(const PrimitivePlan& pp, const dq::DualQuaternion& x0, const hrc::CooperationFrames* c1 = nullptr);
  void raise_event(const std::string& name, Outputs& out);
  void emit_fes(const Inputs& in, Outputs& out);

  std::shared_ptr<const TaskPlan> plan_;
  PlannerState state_;
  Workspace ws_;
};

}  // namespace duet::plan
