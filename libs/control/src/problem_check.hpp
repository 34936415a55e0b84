// SPDX-License-Identifier: Apache-2.0
#pragma once
// The input check both laws share: levels of one width with matching errors, finite numbers, limits of the width.
#include <span>

#include "duet/ctrl/task_solver.hpp"

namespace duet::ctrl::detail {

inline constexpr std::size_t kMaxLevels = 8;

/// True when `levels` and `lim` can be solved; `n` is the number of joints.
bool valid_problem(std::span<const Task> levels, const StepLimits& lim, int& n);

}  // namespace duet::ctrl::detail
