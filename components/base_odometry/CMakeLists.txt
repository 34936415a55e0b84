# SPDX-License-Identifier: Apache-2.0
add_library(duet_base_component STATIC base_core.cpp base_component.cpp drivers/sim/sim_base_driver.cpp
  drivers/kobuki/kobuki_base_driver.cpp drivers/mujoco/mujoco_base_driver.cpp)
target_include_directories(duet_base_component PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(duet_base_component PUBLIC duet::rt duet::kinematics duet::config duet::proto duet::devices duet::physics)
duet_target_defaults(duet_base_component)
add_executable(duet_base_odometry main.cpp)
target_link_libraries(duet_base_odometry PRIVATE duet_base_component)
duet_target_defaults(duet_base_odometry)

duet_add_test(NAME base_component_test SRCS test/base_component_test.cpp DEPS duet::mw duet::kinematics)
if(TARGET base_component_test)
  add_dependencies(base_component_test duet_base_odometry)
  set_tests_properties(base_component_test PROPERTIES LABELS "dds;components")
endif()
duet_add_test(NAME base_sim_driver_test SRCS test/sim_base_driver_test.cpp DEPS duet_base_component duet::alloc_counter)
duet_add_test(NAME base_kobuki_driver_test SRCS test/kobuki_driver_test.cpp DEPS duet_base_component)
duet_add_test(NAME base_mujoco_driver_test SRCS test/mujoco_base_driver_test.cpp DEPS duet_base_component duet::physics_world duet::testing)
# Linked into the Python module too (a shared object): position-independent.
set_target_properties(duet_base_component PROPERTIES POSITION_INDEPENDENT_CODE ON)
