# SPDX-License-Identifier: Apache-2.0
add_executable(duet_planner main.cpp planner_component.cpp)
target_link_libraries(duet_planner PRIVATE duet::plan duet::rt duet::proto)
duet_target_defaults(duet_planner)
duet_add_test(NAME planner_config_test SRCS test/planner_config_test.cpp DEPS duet::testing)
if(TARGET planner_config_test)
  add_dependencies(planner_config_test duet_planner)
endif()
# Domains 220-221.
duet_add_test(NAME planner_wire_test SRCS test/planner_wire_test.cpp DEPS duet::mw duet::kinematics duet::testing)
if(TARGET planner_wire_test)
  add_dependencies(planner_wire_test duet_planner)
  set_tests_properties(planner_wire_test PROPERTIES LABELS dds)
endif()
