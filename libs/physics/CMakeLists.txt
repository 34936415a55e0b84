# SPDX-License-Identifier: Apache-2.0
# duet::physics — MuJoCo models from Duet's robot descriptions and the world bus (plain text and shared memory: the
# `mujoco` drivers link this, not MuJoCo); duet::physics_world — the world core on MuJoCo 2.2.2 (libmujoco-dev).
duet_add_library(NAME physics SRCS src/mjcf.cpp src/world_bus.cpp src/world_link.cpp DEPS duet::kinematics duet::core duet::rt_base)
target_link_libraries(duet_physics PUBLIC rt)
# Not Debian's mujoco CMake package: its imported target names /usr/include/libqhull_r, which nothing installs.
find_library(MUJOCO_LIBRARY mujoco REQUIRED)
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h REQUIRED)
duet_add_library(NAME physics_world SRCS src/world.cpp DEPS duet::physics duet::config duet::proto duet::msg)
target_include_directories(duet_physics_world SYSTEM PRIVATE ${MUJOCO_INCLUDE_DIR})
target_link_libraries(duet_physics_world PUBLIC ${MUJOCO_LIBRARY})
duet_add_test(NAME physics_test SRCS test/mjcf_test.cpp test/world_test.cpp DEPS duet::physics_world duet::kinematics ${MUJOCO_LIBRARY})
if(TARGET physics_test)
  target_include_directories(physics_test SYSTEM PRIVATE ${MUJOCO_INCLUDE_DIR})
endif()
