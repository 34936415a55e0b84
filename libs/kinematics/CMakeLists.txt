# SPDX-License-Identifier: Apache-2.0
duet_add_library(NAME kinematics
  SRCS src/serial_chain.cpp src/mobile_base.cpp src/cdts.cpp src/coupled_chain.cpp
       src/object_manipulation.cpp src/urdf_chain.cpp src/robot_description.cpp src/whole_body.cpp
  DEPS duet::dq duet::config
  PRIVATE_DEPS ${urdfdom_LIBRARIES})
target_include_directories(duet_kinematics SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS})
add_library(duet::kin ALIAS duet_kinematics)

duet_add_test(NAME kinematics_test
  SRCS test/serial_chain_test.cpp test/task_jacobians_test.cpp test/mobile_base_test.cpp test/cdts_test.cpp
       test/coupled_chain_test.cpp test/object_manipulation_test.cpp test/urdf_chain_test.cpp
       test/robot_description_test.cpp test/whole_body_test.cpp
  DEPS duet::kinematics)
duet_add_test(NAME kinematics_kdl_test SRCS test/kdl_agreement_test.cpp DEPS duet::kinematics ${orocos_kdl_LIBRARIES})
if(TARGET kinematics_kdl_test)
  target_include_directories(kinematics_kdl_test SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
endif()
duet_add_test(NAME kinematics_allocation_test SRCS test/allocation_test.cpp DEPS duet::kinematics duet::alloc_counter)
