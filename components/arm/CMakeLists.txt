# SPDX-License-Identifier: Apache-2.0
add_library(duet_arm_component STATIC arm_core.cpp arm_component.cpp drivers/arm_driver_registry.cpp drivers/sim/sim_arm_driver.cpp
  drivers/fri/fri_arm_driver.cpp drivers/mujoco/mujoco_arm_driver.cpp)
target_include_directories(duet_arm_component PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(duet_arm_component PUBLIC duet::rt duet::kinematics duet::config duet::proto duet::devices duet::physics
  Threads::Threads)
duet_target_defaults(duet_arm_component)
add_executable(duet_arm main.cpp)
target_link_libraries(duet_arm PRIVATE duet_arm_component)
duet_target_defaults(duet_arm)

duet_add_test(NAME arm_sim_driver_test SRCS test/sim_arm_driver_test.cpp DEPS duet_arm_component duet::alloc_counter)
duet_add_test(NAME arm_fri_driver_test SRCS test/fri_driver_test.cpp DEPS duet_arm_component)
duet_add_test(NAME arm_component_test SRCS test/arm_component_test.cpp DEPS duet::mw duet::kinematics)
if(TARGET arm_component_test)
  add_dependencies(arm_component_test duet_arm)
  set_tests_properties(arm_component_test PROPERTIES LABELS "dds;components")
endif()
# Linked into the Python module too (a shared object): position-independent.
set_target_properties(duet_arm_component PROPERTIES POSITION_INDEPENDENT_CODE ON)
