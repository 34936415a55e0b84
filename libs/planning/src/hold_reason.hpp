// SPDX-License-Identifier: Apache-2.0
#pragma once
// The words of a "stale" status: why the planner holds every subsystem still.
#include <string>

#include "duet/plan/io.hpp"
#include "duet/plan/planner_state.hpp"
#include "duet/plan/task_plan.hpp"

namespace duet::plan::detail {

/// The reason for holding: `which` is the slot, frame source, primitive of the phase (kMissingPart) or 0/1
/// (kNotFinite: the task error / the solution) the cause is about.
std::string hold_reason(HoldCause cause, int which, const TaskPlan& plan, std::size_t phase, const Inputs& in);

}  // namespace duet::plan::detail
