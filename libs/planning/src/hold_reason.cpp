// SPDX-License-Identifier: Apache-2.0
#include "hold_reason.hpp"

#include "constraints.hpp"

namespace duet::plan {

const char* run_state_name(RunState s) {
  switch (s) {
    case RunState::kRunning: return "running";
    case RunState::kStale: return "stale";
    case RunState::kFailed: return "failed";
    case RunState::kDone: return "done";
  }
  return "?";
}

namespace detail {

std::string hold_reason(HoldCause cause, int which, const TaskPlan& plan, std::size_t phase, const Inputs& in) {
  const config::PlannerConfig& pc = plan.setup.planner;
  const auto w = static_cast<std::size_t>(which);
  switch (cause) {
    case HoldCause::kRejectedState:
      return "state of '" + plan.subsystem_names[w] + "' rejected: " + in.states[w].problem.text() + ": all commands zero";
    case HoldCause::kRejectedFrame:
      return "frame of '" + plan.frame_names[w] + "' rejected: " + in.frames[w].problem.text() + ": all commands zero";
    case HoldCause::kOutOfStep:
      return "'" + plan.subsystem_names[w] + "' is out of step with the subsystems coupled to it (applied cycle " +
             std::to_string(in.states[w].msg.applied_cycle) + ", measured at a different instant or under an older command) for more than " +
             std::to_string(static_cast<double>(plan.max_wait_ns) * 1e-9) + " s: all commands zero";
    case HoldCause::kDuplicate:
      return std::to_string(in.states[w].live_writers) + " live writers publish the state of '" + plan.subsystem_names[w] +
             "' (two processes of one instance, or a replay onto a live domain): all commands zero";
    case HoldCause::kFault:
      return "'" + plan.subsystem_names[w] + "' reports a fault (" + in.states[w].fault_reason + "): all commands zero";
    case HoldCause::kStaleState:
      return "state of '" + plan.subsystem_names[w] + "' is missing or older than " +
             (plan.slots[w].stale_after_s > 0 ? std::to_string(plan.slots[w].stale_after_s) + " s"
                                              : std::to_string(pc.stale_after_periods()) + " periods") +
             ": all commands zero";
    case HoldCause::kStaleFrame:
      return "frame of '" + plan.frame_names[w] + "' is missing or older than " + std::to_string(pc.frame_stale_s()) +
             " s: all commands zero";
    case HoldCause::kMissingPart:
      return "frame '" + plan.phases[phase].primitives[w].part_name + "' is not provided by its tracker: all commands zero";
    case HoldCause::kNotFinite:
      return std::string("the ") + (which ? "solution" : "task error") + " is not finite this cycle: all commands zero";
    case HoldCause::kConstraint: {
      const auto& cs = plan.phases[phase].constraints;
      if (which < 0) {
        const ConstraintPlan& c = cs[static_cast<std::size_t>(-1 - which)];
        const auto& side = c.robot.where == ConstraintPlan::Where::kPerson ? c.robot : c.other;
        static const char* const parts[] = {"hand", "wrist", "elbow"};
        return "constraint '" + c.name + "' needs the " + parts[static_cast<int>(side.part)] + " of '" +
               plan.frame_names[static_cast<std::size_t>(side.index)] + "', which its tracker does not provide: all commands zero";
      }
      return "constraint '" + cs[w].name + "' cannot be met by any step within the joint and velocity limits: all commands zero";
    }
    case HoldCause::kMissingStateFrame: {
      const ConstraintPlan& c = plan.phases[phase].constraints[w];
      return "constraint '" + c.name + "': " + missing_state_frame(c, in.states, plan.subsystem_names) + ": all commands zero";
    }
    case HoldCause::kNone: break;
  }
  return "";
}

}  // namespace detail
}  // namespace duet::plan
