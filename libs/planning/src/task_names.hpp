// SPDX-License-Identifier: Apache-2.0
#pragma once
// The names a task file uses, parsed: shared by the validation (setup.cpp) and the planner's one-time parse.
#include <map>
#include <string>
#include <utility>

#include "duet/ctrl/primitives.hpp"
#include "duet/plan/task_plan.hpp"

namespace duet::plan::detail {

/// dual_position (default) | orientation | position | distance. Throws ConfigError at `where`.
ctrl::PrimitiveKind kind_of(const std::string& k, const std::string& where);
/// "instance:index" → (subsystem index, joint index). Throws ConfigError at `where`.
std::pair<int, int> held_joint(const std::string& h, const std::map<std::string, int>& index, const std::string& where);
/// hand (default) | wrist | elbow. Throws ConfigError at `where`.
Part part_of(const std::string& p, const std::string& where);
/// x | y | z → 0 | 1 | 2; empty → `fallback`.
int axis_of(const std::string& a, int fallback, const std::string& where);

}  // namespace duet::plan::detail
