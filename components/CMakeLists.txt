# SPDX-License-Identifier: Apache-2.0
# One process per subsystem. Drivers sit under their component.
add_subdirectory(arm)
add_subdirectory(base_odometry)
add_subdirectory(human_perception)
add_subdirectory(planner)
add_subdirectory(lockstep)
add_subdirectory(emulators)
add_subdirectory(mujoco_world)
