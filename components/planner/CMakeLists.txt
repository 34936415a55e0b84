# SPDX-License-Identifier: Apache-2.0
add_executable(duet_planner main.cpp planner_component.cpp)
target_link_libraries(duet_planner PRIVATE duet::rt duet::control duet::kinematics duet::config duet::proto)
duet_target_defaults(duet_planner)
duet_add_test(NAME planner_config_test SRCS test/planner_config_test.cpp DEPS duet::testing)
add_dependencies(planner_config_test duet_planner)
