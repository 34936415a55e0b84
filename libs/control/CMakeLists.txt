# SPDX-License-Identifier: Apache-2.0
duet_add_library(NAME control SRCS src/pseudo_inverse.cpp src/primitives.cpp src/task_solver.cpp
  DEPS duet::kinematics)
add_library(duet::ctrl ALIAS duet_control)
duet_add_test(NAME control_test
  SRCS test/pseudo_inverse_test.cpp test/primitives_test.cpp test/task_solver_test.cpp
  DEPS duet::control)
duet_add_test(NAME control_allocation_test SRCS test/allocation_test.cpp DEPS duet::control duet::alloc_counter)
