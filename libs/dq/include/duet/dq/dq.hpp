// SPDX-License-Identifier: Apache-2.0
#pragma once
// Umbrella header of duet::dq.
#include "duet/dq/decompositional.hpp"
#include "duet/dq/dual_quaternion.hpp"
#include "duet/dq/hamilton.hpp"
#include "duet/dq/log_exp.hpp"
#include "duet/dq/plucker.hpp"
#include "duet/dq/quaternion.hpp"
#include "duet/dq/twist_wrench.hpp"
#include "duet/dq/types.hpp"
