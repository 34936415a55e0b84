# SPDX-License-Identifier: Apache-2.0
duet_add_test(NAME kinematics_cli_test SRCS kinematics_cli_test.cpp DEPS duet::kinematics duet::proto)
add_dependencies(kinematics_cli_test duet)
duet_add_test(NAME topic_cli_test SRCS topic_cli_test.cpp DEPS duet::mw)
add_dependencies(topic_cli_test duet duet_mw_peer)
set_tests_properties(topic_cli_test PROPERTIES LABELS dds)
duet_add_test(NAME launch_test SRCS launch_test.cpp DEPS duet::testing TIMEOUT 600)
add_dependencies(launch_test duet duet_arm duet_base_odometry duet_human_perception)
set_tests_properties(launch_test PROPERTIES LABELS "dds;launch")
