// SPDX-License-Identifier: Apache-2.0
#pragma once
// What a Planner step reads and writes. The caller (a DDS process, the lockstep simulator, a replay) owns both
// and fills Inputs from whatever transport it has; samples are checked on the way in (offer_*), so a step only
// ever sees validated data. Both keep their buffers between steps: once warm, filling and stepping allocate
// nothing.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "duet/mw/messages.hpp"
#include "duet/mw/sample_check.hpp"

namespace duet::plan {

/// The newest accepted state of one subsystem.
struct StateInput {
  mw::KinematicState msg;
  bool have{false};
  std::int64_t received_ns{0};  ///< on the planner's clock (Inputs::now_ns)
  mw::SampleProblem problem;    ///< of the newest sample when it was rejected (then `have` is false)
  std::uint64_t rejected{0};
  int live_writers{1};  ///< publishers of the state topic, when the transport knows (> 1: two instances)
  /// The subsystem's own health says `fault` (its driver cannot be trusted or commanded): treated like a stale
  /// state, with this reason. Set from its ComponentHealth (offer_health).
  bool fault{false};
  std::string fault_reason;
};

/// The newest and the previous accepted sample of a frame source (the person's hand...): the reference and its
/// feed-forward rate.
struct FrameInput {
  mw::HumanState msg, prev;
  bool have{false}, have_prev{false};
  std::int64_t received_ns{0};
  mw::SampleProblem problem;
  std::uint64_t rejected{0};
};

struct Inputs {
  std::int64_t now_ns{0};    ///< the planner's monotonic clock: freshness, phase time, dwell, timeouts
  std::int64_t stamp_ns{0};  ///< the clock for the stamps of what is published (wall time in a process)
  std::vector<StateInput> states;  ///< one per subsystem, in configuration order (Planner::subsystems())
  std::vector<FrameInput> frames;  ///< one per frame source (Planner::frame_sources())
  /// Task events received since the last step (`duet task event NAME`); the caller clears them after the step.
  std::vector<std::string> events;

  /// Checks `sample` (mw::check_sample with the subsystem's name) and, when good, swaps it in as the newest
  /// state of subsystem `i`; a bad one is counted and makes the subsystem stale until a good one arrives.
  /// `sample` is left holding the buffers of the previous state (swap: no allocation).
  void offer_state(std::size_t i, mw::KinematicState& sample, const std::string& subsystem, std::int64_t received_ns);
  /// The subsystem's ComponentHealth: a valid one (mw::check_sample) sets `fault` from its state; the reason is
  /// copied only when it changes.
  void offer_health(std::size_t i, const mw::ComponentHealth& h);
  /// The same for frame source `i`; the previous good sample is kept for the feed-forward estimate.
  void offer_frame(std::size_t i, mw::HumanState& sample, std::int64_t received_ns);
};

/// One command per subsystem; `send` says whether this step produced one for it.
struct CommandOutput {
  mw::JointVelocityCommand msg;
  bool send{false};
};

enum class LogLevel { kInfo, kWarn, kError };

/// Where the task stands: the caller steps while it is running.
enum class Verdict { kRunning, kDone, kFailed };
/// A process's exit status for a verdict: 0 done (or still running when stopped), 1 failed.
inline int exit_code(Verdict v) { return v == Verdict::kFailed ? 1 : 0; }
struct LogLine {
  LogLevel level{LogLevel::kInfo};
  std::string text;
};

/// One FES command per FES target of the task's actions (Planner::fes_targets()).
struct FesOutput {
  mw::FesCommand msg;
  bool send{false};
};

struct Outputs {
  std::vector<CommandOutput> commands;  ///< one per subsystem
  std::vector<FesOutput> fes;           ///< one per FES target
  mw::TaskStatus status;
  bool status_due{false};  ///< publish `status` this step
  /// What the planner would log this step (transitions only: phase start/end, stale, fresh again).
  std::array<LogLine, 8> log;
  std::size_t log_count{0};
  Verdict verdict{Verdict::kRunning};  ///< the caller stops stepping once it is not kRunning
};

}  // namespace duet::plan
