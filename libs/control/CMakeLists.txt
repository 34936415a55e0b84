# SPDX-License-Identifier: Apache-2.0
duet_add_library(NAME control SRCS src/pseudo_inverse.cpp src/primitives.cpp src/task_solver.cpp src/qp_solver.cpp src/qp_law.cpp
  DEPS duet::kinematics)
add_library(duet::ctrl ALIAS duet_control)
duet_add_test(NAME control_test
  SRCS test/pseudo_inverse_test.cpp test/primitives_test.cpp test/task_solver_test.cpp test/qp_law_test.cpp
  DEPS duet::control)
duet_add_test(NAME control_allocation_test SRCS test/allocation_test.cpp DEPS duet::control duet::alloc_counter)
# The dense QP solver against Ipopt (Debian's coinor-libipopt-dev), the reference only the tests link.
if(DUET_BUILD_TESTS)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
  # The reference as a library of its own: the scenario QPs (tests/scenarios/scenario_qps_test.cpp) use it too.
  add_library(duet_ipopt_reference STATIC test/ipopt_qp.cpp)
  target_include_directories(duet_ipopt_reference PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/test)
  target_link_libraries(duet_ipopt_reference PUBLIC Eigen3::Eigen PRIVATE PkgConfig::IPOPT)
  duet_target_defaults(duet_ipopt_reference)
  duet_add_test(NAME qp_solver_test SRCS test/qp_solver_test.cpp DEPS duet::control duet::alloc_counter duet_ipopt_reference)
endif()
