# SPDX-License-Identifier: Apache-2.0
# The logic behind the `duet` verbs (tools/duet only dispatches).
duet_add_library(NAME cli SRCS src/json_writer.cpp src/query_json.cpp src/kinematics_command.cpp src/demo_command.cpp src/mobile_pouring_demo.cpp src/broom_physics_demo.cpp src/topic_command.cpp src/launch_command.cpp src/bag_command.cpp src/view_command.cpp src/keys_command.cpp src/calibrate_command.cpp src/ball_in_hoop_demo.cpp src/task_command.cpp
  DEPS duet::kinematics duet::scenarios duet::proto duet::mw duet::launch duet::bag duet::view duet::hrc duet::lockstep)
target_compile_definitions(duet_cli PRIVATE DUET_SOURCE_DIR_FALLBACK="${PROJECT_SOURCE_DIR}")
