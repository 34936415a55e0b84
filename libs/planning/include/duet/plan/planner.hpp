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
// No transport, no clock, no logging inside: `step` is a function of the Inputs and the planner's own state, so
// the same code runs as a DDS process, in one process on simulated time (duet sim) and on recorded data.
// Once warm (its first step of a phase), a step allocates nothing.
#include <map>
#include <string>
#include <vector>

#include "duet/ctrl/task_solver.hpp"
#include "duet/hrc/cooperation_frames.hpp"
#include "duet/kin/cdts.hpp"
#include "duet/kin/coupled_chain.hpp"
#include "duet/plan/io.hpp"
#include "duet/plan/setup.hpp"

namespace duet::plan {

class Planner {
 public:
  explicit Planner(PlannerSetup setup);

  const PlannerSetup& setup() const { return setup_; }
  /// Subsystem instances in configuration order (the order of Inputs::states and Outputs::commands).
  const std::vector<std::string>& subsystems() const { return subsystem_names_; }
  /// Instances whose frames the task references (`from`), in the order of Inputs::frames.
  const std::vector<std::string>& frame_sources() const { return frame_names_; }
  /// human_perception instances whose FES an action commands (`on_done: fes`), in the order of Outputs::fes.
  const std::vector<std::string>& fes_targets() const { return fes_names_; }
  /// The value of the task pose `name` this cycle (x_task...), identity when there is none; for tests and tools.
  dq::DualQuaternion task_pose(const std::string& name) const;
  /// Whether the task pose `name` has been frozen by its event.
  bool task_pose_frozen(const std::string& name) const;
  /// Inputs and Outputs sized for this planner.
  Inputs make_inputs() const;
  Outputs make_outputs() const;

  /// One cycle. Does nothing once the task has ended (outputs.verdict >= 0).
  void step(const Inputs& in, Outputs& out);
  /// Zero velocity to every subsystem whose size is known (the safe stop), e.g. when the process stops; `out` then
  /// holds only those commands (no status, no log line). Coupled subsystems stop at one application time.
  void zero(std::int64_t stamp_ns, Outputs& out);
  /// Ends the task as failed for a reason found outside (another commander on the command topics): zero commands
  /// and a "failed" status with `reason`.
  void fail(const std::string& reason, std::int64_t stamp_ns, Outputs& out);

  int verdict() const { return verdict_; }
  /// Whether every commanded subsystem's last state reports the cycle of the last commands (the stop, at the end):
  /// the process may leave once they have applied it.
  bool applied_everywhere(const Inputs& in) const;
  std::size_t phase() const { return phase_; }
  /// The reason of the last published status ("" while running normally): for the health topic.
  const std::string& last_reason() const { return last_reason_; }
  /// Steps that computed nothing because the coupled subsystems' states were out of step (coherent execution).
  std::uint64_t waited_steps() const { return waited_steps_; }
  /// The slots held to one cycle (coherence.couple), in slot order.
  const std::vector<int>& coupled() const { return coupled_; }
  /// "running" statuses are published at this period of the planner clock (25 Hz), whatever the cycle rate.
  static constexpr std::int64_t kRunningStatusPeriodNs = 40000000;
  /// A command is valid for this long after its step (the subsystem stops when it expires).
  static constexpr std::int64_t kCommandValidityNs = 50000000;

  /// The part of a tracked person a `from` reference follows.
  enum class Part { kHand, kWrist, kElbow };

 private:
  // Parsed once (the loop must not parse configuration at 1 kHz).
  struct PrimitivePlan {
    ctrl::PrimitiveKind kind{ctrl::PrimitiveKind::kDualPosition};
    int variable{-1};  ///< slot index, or kRelative / kAbsolute
    enum class Ref { kTarget, kMotion, kHold, kFrame, kOf, kPose } ref{Ref::kHold};
    dq::DualQuaternion target, motion, offset;
    int of{-1};            ///< kOf: the variable whose measured pose is the base (slot, kRelative or kAbsolute)
    int pose{-1};          ///< kOf with a task pose as offset, or kPose: index in poses_
    bool conjugate{false}; ///< kOf: the offset's conjugate
    bool c1{false};        ///< kOf through algorithm C.1 (the `of` variable measured in the tracker's frame)
    hrc::Posture posture{hrc::Posture::kMimicking};
    dq::Quaternion r_tv_m{1, 0, 0, 0};
    Part part{Part::kHand};
    int frame{-1};  ///< index in frame_sources() for a `from` reference
    double gain{1.0};
    bool feedforward{false};
    std::string error_name;   ///< "variable:kind" in the status
    std::string part_name;    ///< "instance.part", for the status when the tracker lacks the part
  };
  struct ConditionPlan {
    bool present{false};
    PrimitivePlan measure;
    double below{0};
    std::string event;  ///< holds once this event was raised
  };
  struct ActionPlan {
    int fes{-1};  ///< index in fes_targets()
    bool hand_open{false};
    std::string event;
  };
  struct PhasePlan {
    std::vector<PrimitivePlan> primitives;  ///< in level order
    std::vector<int> level_sizes;           ///< primitives per level
    std::vector<ConditionPlan> level_when;  ///< per level
    std::vector<std::vector<int>> level_move;  ///< per level: slots it may move (empty = the phase's)
    ConditionPlan until;
    std::vector<ActionPlan> on_done;
    std::vector<int> move;                  ///< slot indices allowed to move (empty = all)
    std::vector<std::pair<int, int>> hold;  ///< (slot, joint) held still
    std::vector<bool> needs_frame;          ///< per frame source: referenced by this phase
    ctrl::SolverOptions solver;
    double tolerance{1e-3}, dwell_s{0.2}, timeout_s{60}, duration_s{0};
  };
  static constexpr int kRelative = -1, kAbsolute = -2;
  // A named task pose (x_task): constant, mirrored from a subsystem (5.7), frozen on an event.
  struct PoseState {
    std::string name, freeze_on;
    dq::DualQuaternion value;
    int mirror_of{-1};  ///< slot
    int from_axis{0}, to_axis{2};
    double gain{2};
    bool have_p0{false}, frozen{false};
    Vector3d p0{Vector3d::Zero()}, base_p{Vector3d::Zero()};
  };

  struct Slot {
    int parent{-1};
    dq::DualQuaternion mount{dq::DualQuaternion::identity()};
    std::vector<int> path;  ///< slot indices from the world to this one
    std::uint64_t command_seq{0};
    int dof{0}, column{0};
    dq::DualQuaternion x;
    Jacobian8 J;
    VectorXq vmax;
  };
  // Why the commands are zero this step: the status reason is rebuilt only when this changes (no allocation in a
  // long stale spell).
  enum class Cause { kNone, kRejectedState, kRejectedFrame, kDuplicate, kFault, kStaleState, kStaleFrame, kMissingPart, kNotFinite,
                     kOutOfStep };
  // Within a step: replaces this step's commands. `together`: the coupled subsystems stop at one application time
  // (the task's end, the process stopping); otherwise at once (a safety stop: stale, fault, refusal).
  void zero_commands(std::int64_t stamp_ns, Outputs& out, bool together = false);
  void publish_status(const char* state, const std::string& reason, std::int64_t stamp_ns, Outputs& out, const char* detail = "");
  void hold_stale(Cause cause, int which, const Inputs& in, Outputs& out);
  /// The coupled subsystems' states describe one instant under one cycle: -1, or the slot out of step with the first.
  int out_of_step(const Inputs& in) const;
  void log(Outputs& out, LogLevel level, const std::string& text) const;
  void pose_of(int slot, dq::DualQuaternion& x, Jacobian8& J);
  /// This cycle's reference of a primitive (not `from`, which needs the frame inputs).
  dq::DualQuaternion reference(const PrimitivePlan& pp, const dq::DualQuaternion& x0, const kin::CdtsState& cdts,
                               const hrc::CooperationFrames* c1 = nullptr);
  PrimitivePlan parse_primitive(const config::Primitive& p, const std::map<std::string, int>& index,
                                const std::map<std::string, int>& frame_index, const std::map<std::string, int>& pose_index,
                                PhasePlan& plan) const;
  void raise_event(const std::string& name, const kin::CdtsState& cdts, Outputs& out);
  void emit_fes(const Inputs& in, Outputs& out);

  PlannerSetup setup_;
  std::vector<std::string> subsystem_names_, frame_names_, fes_names_;
  std::vector<PoseState> poses_;
  std::vector<std::string> raised_;    ///< task events raised so far
  std::vector<bool> fes_active_;       ///< per FES target: an action turned it on
  std::vector<bool> fes_hand_open_;
  std::vector<std::uint64_t> fes_seq_;
  std::vector<int> fes_slot_;          ///< per FES target: its slot (the person's arm in the chain), or -1
  std::vector<Slot> slots_;
  std::vector<PhasePlan> plans_;
  int left_{-1}, right_{-1};
  // Coherent execution (config::Coherence): the slots held to one cycle, the cycle counter, the times.
  std::vector<int> coupled_;
  std::uint64_t cycle_{0};
  std::int64_t apply_delay_ns_{0}, max_skew_ns_{0}, max_wait_ns_{0}, out_of_step_since_{0};
  std::uint64_t waited_steps_{0};
  double period_s_{0};
  std::vector<kin::SubsystemBlock> blocks_;
  std::vector<ctrl::Task> levels_, prims_;
  std::vector<dq::DualQuaternion> x0_;  ///< per primitive, captured at phase start
  // Algorithm C.1 is set up once per (tracked variable, robot variable): at the first cycle of the first phase that
  // uses it; later phases go on from the same start (the operator's motion is measured since the task began).
  struct C1Link {
    int of{-1}, variable{-1};
    hrc::CooperationFrames frames;
  };
  std::vector<C1Link> c1_links_;
  std::vector<int> c1_;  ///< per primitive of the phase: index in c1_links_, or -1
  int total_{0};
  std::size_t phase_{0};
  bool phase_started_{false}, within_{false}, stale_{false}, have_running_status_{false};
  std::int64_t phase_start_{0}, within_since_{0}, stale_since_{0}, last_running_status_{0};
  Cause cause_{Cause::kNone};
  int cause_which_{-1};
  std::string reason_, last_reason_;
  mw::TaskStatus st_;
  int verdict_{-1};
};

}  // namespace duet::plan
