# SPDX-License-Identifier: Apache-2.0
# duet::physics — MuJoCo models from Duet's robot descriptions (issue #14). The library itself is plain text
# generation; the tests load the models into MuJoCo 2.2.2 (libmujoco-dev).
duet_add_library(NAME physics SRCS src/mjcf.cpp DEPS duet::kinematics duet::core)
# Not Debian's mujoco CMake package: its imported target names /usr/include/libqhull_r, which nothing installs.
find_library(MUJOCO_LIBRARY mujoco REQUIRED)
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h REQUIRED)
duet_add_test(NAME physics_test SRCS test/mjcf_test.cpp DEPS duet::physics duet::kinematics ${MUJOCO_LIBRARY})
if(TARGET physics_test)
  target_include_directories(physics_test SYSTEM PRIVATE ${MUJOCO_INCLUDE_DIR})
endif()
