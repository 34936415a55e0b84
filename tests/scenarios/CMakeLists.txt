# SPDX-License-Identifier: Apache-2.0
# Thesis scenarios end to end: real component processes over DDS with sim drivers.
duet_add_test(NAME kuka_setpoint_test SRCS kuka_setpoint_test.cpp DEPS duet::mw duet::kinematics duet::plan duet::testing TIMEOUT 600)
add_dependencies(kuka_setpoint_test duet duet_arm duet_planner)
set_tests_properties(kuka_setpoint_test PROPERTIES LABELS "dds;scenarios")
duet_add_test(NAME assist_reach_test SRCS assist_reach_test.cpp DEPS duet::plan duet::testing TIMEOUT 600)
add_dependencies(assist_reach_test duet duet_arm duet_base_odometry duet_planner)
set_tests_properties(assist_reach_test PROPERTIES LABELS "dds;scenarios")
duet_add_test(NAME mobile_pouring_test SRCS mobile_pouring_test.cpp DEPS duet::plan duet::testing TIMEOUT 900)
add_dependencies(mobile_pouring_test duet duet_arm duet_base_odometry duet_human_perception duet_planner)
set_tests_properties(mobile_pouring_test PROPERTIES LABELS "dds;scenarios")
duet_add_test(NAME two_arm_and_handover_test SRCS two_arm_and_handover_test.cpp DEPS duet::plan duet::testing TIMEOUT 900)
add_dependencies(two_arm_and_handover_test duet duet_arm duet_base_odometry duet_human_perception duet_planner)
set_tests_properties(two_arm_and_handover_test PROPERTIES LABELS "dds;scenarios")
duet_add_test(NAME broom_test SRCS broom_test.cpp DEPS duet::mw duet::dq duet::plan duet::testing TIMEOUT 600)
add_dependencies(broom_test duet duet_arm duet_planner)
set_tests_properties(broom_test PROPERTIES LABELS "dds;scenarios")
# The grasp under load (coherent execution): busy loops and two robots; alone, so that its load slows no other test.
duet_add_test(NAME broom_load_test SRCS broom_load_test.cpp DEPS duet::mw duet::dq duet::testing TIMEOUT 900)
add_dependencies(broom_load_test duet duet_arm duet_planner)
set_tests_properties(broom_load_test PROPERTIES LABELS "dds;scenarios;load" RUN_SERIAL TRUE)
# duet sim (issue #12): every deployment in lockstep, deterministic; --realtime on domain 227.
duet_add_test(NAME lockstep_test SRCS lockstep_test.cpp DEPS duet::plan duet::mw duet::dq duet::testing TIMEOUT 600)
add_dependencies(lockstep_test duet)
set_tests_properties(lockstep_test PROPERTIES LABELS "scenarios;lockstep")
# Real drivers against their device emulators (issue #13). The deployments' fixed FRI/NatNet ports and Kobuki
# device link are one resource: its tests never run at the same time.
duet_add_test(NAME real_drivers_test SRCS real_drivers_test.cpp DEPS duet::mw duet::devices duet::testing TIMEOUT 900)
add_dependencies(real_drivers_test duet duet_arm duet_base_odometry duet_human_perception duet_planner duet_fri_emulator
  duet_kobuki_emulator duet_natnet_emulator)
set_tests_properties(real_drivers_test PROPERTIES LABELS "dds;scenarios;drivers" RESOURCE_LOCK "device_ports")
# Physics (issue #14): the four MuJoCo scenarios on both vendors, the world killed and restarted, bad scenes.
duet_add_test(NAME physics_scenarios_test SRCS physics_scenarios_test.cpp DEPS duet::mw duet::testing TIMEOUT 900)
add_dependencies(physics_scenarios_test duet duet_arm duet_base_odometry duet_human_perception duet_planner duet_mujoco_world)
set_tests_properties(physics_scenarios_test PROPERTIES LABELS "dds;scenarios;physics")
# Chapter 5 (issue #15): water pouring and the ball in the hoop over DDS, each vendor and mixed; a tracker dropout.
duet_add_test(NAME hrc_scenarios_test SRCS hrc_scenarios_test.cpp DEPS duet::mw duet::hrc duet::plan duet::testing TIMEOUT 900)
add_dependencies(hrc_scenarios_test duet duet_arm duet_human_perception duet_planner)
set_tests_properties(hrc_scenarios_test PROPERTIES LABELS "dds;scenarios;hrc")
# The planner's recovery from a subsystem never heard (issue #17's Fast DDS secure pairing stall): real processes.
duet_add_test(NAME planner_rewire_test SRCS planner_rewire_test.cpp DEPS duet::testing TIMEOUT 600)
add_dependencies(planner_rewire_test duet_arm duet_planner)
set_tests_properties(planner_rewire_test PROPERTIES LABELS "dds;scenarios")
# Shared memory on one host (dds.shared_memory, issue #24): each vendor in a network namespace of its own, RouDi's
# death, refusals. Domains 174 and 176; one RouDi per host (resource lock iceoryx, shared with mw_conformance_shm_*).
duet_add_test(NAME shared_memory_test SRCS shared_memory_test.cpp DEPS duet::mw duet::bag duet::testing TIMEOUT 900)
add_dependencies(shared_memory_test duet duet_arm duet_base_odometry duet_planner duet_mw_peer)
set_tests_properties(shared_memory_test PROPERTIES LABELS "dds;scenarios;shm;netns" RESOURCE_LOCK iceoryx)
# Constrained control (the qp law's constraints): its scenarios under duet sim and over DDS, one with the MuJoCo world. Domains 80-83, 151-152, 154-156.
duet_add_test(NAME constraints_scenarios_test SRCS constraints_scenarios_test.cpp DEPS duet::bag duet::dq duet::testing nlohmann_json::nlohmann_json TIMEOUT 600)
add_dependencies(constraints_scenarios_test duet duet_arm duet_human_perception duet_planner duet_mujoco_world)
set_tests_properties(constraints_scenarios_test PROPERTIES LABELS "dds;scenarios;constraints")
# The QP solver against Ipopt on the QPs the constrained scenarios pose (duet sim in process; no DDS).
duet_add_test(NAME scenario_qps_test SRCS scenario_qps_test.cpp DEPS duet::lockstep duet::launch duet::ctrl duet_ipopt_reference duet::testing TIMEOUT 600)
set_tests_properties(scenario_qps_test PROPERTIES LABELS "scenarios;constraints")
