# SPDX-License-Identifier: Apache-2.0
# The physics world of a deployment (issue #14): a process like the components, serving the `mujoco` drivers.
add_executable(duet_mujoco_world main.cpp)
target_link_libraries(duet_mujoco_world PRIVATE duet::physics_world duet::rt duet::mw)
target_include_directories(duet_mujoco_world SYSTEM PRIVATE ${MUJOCO_INCLUDE_DIR})
duet_target_defaults(duet_mujoco_world)
