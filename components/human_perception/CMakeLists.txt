# SPDX-License-Identifier: Apache-2.0
add_executable(duet_human_perception human_component.cpp drivers/human_drivers.cpp)
target_link_libraries(duet_human_perception PRIVATE duet::rt duet::kinematics duet::config duet::proto)
duet_target_defaults(duet_human_perception)
duet_add_test(NAME human_component_test SRCS test/human_component_test.cpp DEPS duet::mw duet::kinematics)
if(TARGET human_component_test)
  add_dependencies(human_component_test duet_human_perception)
  set_tests_properties(human_component_test PROPERTIES LABELS "dds;components")
endif()
