# SPDX-License-Identifier: Apache-2.0
# Thesis scenarios end to end: real component processes over DDS with sim drivers.
duet_add_test(NAME kuka_setpoint_test SRCS kuka_setpoint_test.cpp DEPS duet::mw duet::kinematics TIMEOUT 600)
add_dependencies(kuka_setpoint_test duet duet_arm duet_planner)
set_tests_properties(kuka_setpoint_test PROPERTIES LABELS "dds;scenarios")
duet_add_test(NAME assist_reach_test SRCS assist_reach_test.cpp DEPS duet::testing TIMEOUT 600)
add_dependencies(assist_reach_test duet duet_arm duet_base_odometry duet_planner)
set_tests_properties(assist_reach_test PROPERTIES LABELS "dds;scenarios")
duet_add_test(NAME mobile_pouring_test SRCS mobile_pouring_test.cpp DEPS duet::testing TIMEOUT 900)
add_dependencies(mobile_pouring_test duet duet_arm duet_base_odometry duet_human_perception duet_planner)
set_tests_properties(mobile_pouring_test PROPERTIES LABELS "dds;scenarios")
duet_add_test(NAME two_arm_and_handover_test SRCS two_arm_and_handover_test.cpp DEPS duet::testing TIMEOUT 900)
add_dependencies(two_arm_and_handover_test duet duet_arm duet_base_odometry duet_human_perception duet_planner)
set_tests_properties(two_arm_and_handover_test PROPERTIES LABELS "dds;scenarios")
