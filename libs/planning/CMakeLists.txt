# SPDX-License-Identifier: Apache-2.0
# duet::plan — the whole-body planner as a library: setup (load + validate), Inputs/Outputs, Planner::step.
# No transport and no clock: the DDS process (components/planner), duet sim and tests drive it.
duet_add_library(NAME planning SRCS src/setup.cpp src/task_names.cpp src/io.cpp src/task_plan.cpp src/hold_reason.cpp src/constraints.cpp src/planner.cpp
  DEPS duet::hrc duet::control duet::kinematics duet::config duet::msg duet::rt_base duet::proto)
add_library(duet::plan ALIAS duet_planning)
duet_add_test(NAME planning_test SRCS test/planner_test.cpp test/hrc_planner_test.cpp DEPS duet::plan duet::testing)
duet_add_test(NAME planning_constraints_test SRCS test/constraints_test.cpp DEPS duet::plan duet::testing)
duet_add_test(NAME planning_allocation_test SRCS test/allocation_test.cpp DEPS duet::plan duet::testing duet::alloc_counter)
