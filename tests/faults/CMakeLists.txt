# SPDX-License-Identifier: Apache-2.0
# The fault-injection suite (issue #17): `ctest -L faults`.
add_executable(duet_netem netem.cpp)
duet_target_defaults(duet_netem)
add_library(duet_clock_shim SHARED clock_shim.c)
target_link_libraries(duet_clock_shim PRIVATE dl)
duet_add_test(NAME fault_test SRCS fault_test.cpp DEPS duet::bag duet::mw duet::testing TIMEOUT 900)
add_dependencies(fault_test duet duet_netem duet_clock_shim duet_arm duet_planner)
set_tests_properties(fault_test PROPERTIES LABELS "dds;netns;faults")
