// SPDX-License-Identifier: Apache-2.0
#pragma once
// The mutable half of a planner: how far its task has come. Everything a step reads from one cycle to the next
// lives here and nowhere else, as plain values — copy it to snapshot a run, assign it back to restore one (a
// restored planner steps exactly as the original would). Like Drake's Context beside its System.
#include <cstdint>
#include <string>
#include <vector>

#include "duet/dq/dual_quaternion.hpp"
#include "duet/dq/types.hpp"
#include "duet/hrc/cooperation_frames.hpp"
#include "duet/mw/messages.hpp"
#include "duet/plan/io.hpp"

namespace duet::plan {

/// The `state` field of a TaskStatus.
enum class RunState { kRunning, kStale, kFailed, kDone };
const char* run_state_name(RunState s);

/// Why the commands are zero this step: the status reason is rebuilt only when this changes (no allocation in a
/// long stale spell).
enum class HoldCause { kNone, kRejectedState, kRejectedFrame, kDuplicate, kFault, kStaleState, kStaleFrame, kMissingPart,
                       kNotFinite, kOutOfStep, kConstraint, kMissingStateFrame };

/// A task pose's current value (its configuration is in PosePlan).
struct PoseValue {
  dq::DualQuaternion value;
  bool have_p0{false}, frozen{false};
  Vector3d p0{Vector3d::Zero()};
};

/// Algorithm C.1 set up once per (tracked variable, robot variable): at the first cycle of the first phase that
/// uses it; later phases go on from the same start (the operator's motion is measured since the task began).
struct C1Link {
  int of{-1}, variable{-1};
  hrc::CooperationFrames frames;
};

struct PlannerState {
  // The task.
  std::size_t phase{0};
  bool phase_started{false};
  std::int64_t phase_start_ns{0};
  std::vector<dq::DualQuaternion> x0;  ///< per primitive of the phase, captured at its start
  std::vector<int> c1;                 ///< per primitive of the phase: index in c1_links, or -1
  std::vector<C1Link> c1_links;
  bool within{false};  ///< every error within tolerance (or the condition held) since within_since_ns
  std::int64_t within_since_ns{0};
  std::vector<PoseValue> poses;     ///< per TaskPlan::poses
  std::vector<std::string> raised;  ///< task events raised so far
  Verdict verdict{Verdict::kRunning};
  // Holding still.
  bool stale{false};
  std::int64_t stale_since_ns{0};
  HoldCause cause{HoldCause::kNone};
  int cause_which{-1};
  std::string reason;  ///< of the current hold
  std::int64_t out_of_step_since_ns{0};
  std::uint64_t waited_steps{0};
  // What was published.
  std::uint64_t cycle{0};
  std::vector<int> dof;                   ///< per slot: joints of its last state (0 = nothing to command)
  std::vector<std::uint64_t> command_seq;  ///< per slot
  std::vector<bool> fes_active, fes_hand_open;  ///< per FES target: an action turned it on; the hand as it left it
  std::vector<std::uint64_t> fes_seq;
  mw::TaskStatus status;  ///< the last status (its Header.seq counts every published one)
  std::string last_reason;
  std::string relaxed;         ///< "soft constraint 'NAME' relaxed" while one is (the running status's reason)
  char relaxed_detail[48]{};   ///< ... and by how much
  bool have_running_status{false};
  std::int64_t last_running_status_ns{0};
};

}  // namespace duet::plan
