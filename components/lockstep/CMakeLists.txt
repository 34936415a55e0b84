# SPDX-License-Identifier: Apache-2.0
# duet::lockstep — duet sim: a deployment's components (their cores) in one process on simulated time.
duet_add_library(NAME lockstep SRCS src/simulation.cpp src/status_csv.cpp src/sim_command.cpp
  DEPS duet::plan duet::launch duet::bag duet_arm_component duet_base_component duet_human_component duet::physics_world)
