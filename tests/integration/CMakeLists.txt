# SPDX-License-Identifier: Apache-2.0
duet_add_test(NAME kinematics_cli_test SRCS kinematics_cli_test.cpp DEPS duet::kinematics duet::proto)
add_dependencies(kinematics_cli_test duet)
duet_add_test(NAME topic_cli_test SRCS topic_cli_test.cpp DEPS duet::mw)
add_dependencies(topic_cli_test duet duet_mw_peer)
set_tests_properties(topic_cli_test PROPERTIES LABELS dds)
duet_add_test(NAME launch_test SRCS launch_test.cpp DEPS duet::testing TIMEOUT 600)
add_dependencies(launch_test duet duet_arm duet_base_odometry duet_human_perception)
set_tests_properties(launch_test PROPERTIES LABELS "dds;launch")
add_executable(duet_netns_probe netns_probe.cpp)
target_link_libraries(duet_netns_probe PRIVATE duet::mw)
duet_target_defaults(duet_netns_probe)
duet_add_test(NAME multihost_test SRCS multihost_test.cpp DEPS duet::testing TIMEOUT 600)
add_dependencies(multihost_test duet duet_netns_probe duet_arm duet_base_odometry duet_human_perception duet_planner)
set_tests_properties(multihost_test PROPERTIES LABELS "dds;netns;launch")
duet_add_test(NAME record_replay_test SRCS record_replay_test.cpp DEPS duet::bag duet::mw duet::testing util TIMEOUT 900)
add_dependencies(record_replay_test duet duet_mw_peer duet_arm duet_base_odometry duet_human_perception duet_planner)
# Alone (RUN_SERIAL): it checks replay timing (median lateness of a written message < 0.25 ms), which six 1 kHz processes of a
# scenario test beside it on 2 cores pushed to 1.2 ms in a clean-clone CI run.
set_tests_properties(record_replay_test PROPERTIES LABELS "dds;bag" RUN_SERIAL TRUE)
# duet view (issue #16): Foxglove's client and decoder against the bridge beside a live arm.
duet_add_test(NAME view_test SRCS view_test.cpp DEPS duet::mw duet::kinematics duet::testing nlohmann_json::nlohmann_json ${urdfdom_LIBRARIES} TIMEOUT 900)
target_include_directories(view_test SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS})
add_dependencies(view_test duet duet_arm)
# Alone: headless Chromium (software WebGL) beside a 1 kHz arm takes both cores; run beside kuka_setpoint_test it
# starved that test's planners (TwoCommanders saw no rogue writer for 40 s) and lost its own samples (97 of 100).
set_tests_properties(view_test PROPERTIES LABELS "dds;view" RUN_SERIAL TRUE)
# DDS-Security (issue #17): secure ASSIST deployment per vendor, intruders, a tcpdump capture in its own namespace.
duet_add_test(NAME secure_test SRCS secure_test.cpp DEPS duet::mw duet::security duet::testing TIMEOUT 900)
add_executable(duet_secure_probe secure_probe.cpp)
target_link_libraries(duet_secure_probe PRIVATE duet::mw)
duet_target_defaults(duet_secure_probe)
add_dependencies(secure_test duet duet_secure_probe duet_arm duet_base_odometry duet_planner)
set_tests_properties(secure_test PROPERTIES LABELS "dds;security;netns" RESOURCE_LOCK secure_domains)
# The Fast DDS half again with shared memory on (Fast DDS's SHM transport runs below the security plugins; Cyclone DDS
# refuses the combination, shared_memory_test). Fast DDS's shared memory crosses network namespaces, so it shares
# secure_test's domains only one at a time (resource lock).
add_test(NAME secure_shm_test COMMAND secure_test --gtest_color=no --gtest_filter=Vendors/Secure.*/fastdds)
set_tests_properties(secure_shm_test PROPERTIES TIMEOUT 900 LABELS "dds;security;netns;shm" RESOURCE_LOCK secure_domains
  ENVIRONMENT "DUET_SOURCE_DIR=${PROJECT_SOURCE_DIR};DUET_BINARY_DIR=${PROJECT_BINARY_DIR};DUET_SHARED_MEMORY=1;${DUET_TEST_NETWORK_ENV}")
duet_test_domain_log(secure_shm_test)
# Appendix C calibration (issue #15): `duet calibrate ball_in_hoop` on synthetic tracker measures.
duet_add_test(NAME calibrate_cli_test SRCS calibrate_cli_test.cpp DEPS duet::kinematics)
add_dependencies(calibrate_cli_test duet)
# Nothing leaves the machine (issue: the suite stays on loopback): a packet capture on every interface during a
# scenario on each vendor. Alone: it would count the DDS traffic of the tests beside it as well — which must be on
# loopback too, but then a failure would not say whose it was.
duet_add_test(NAME loopback_only_test SRCS loopback_only_test.cpp DEPS duet::mw duet::testing TIMEOUT 600)
add_dependencies(loopback_only_test duet duet_arm duet_planner)
if(DUET_BUILD_BENCH)  # the benchmarks run by hand
  add_dependencies(loopback_only_test duet_bench_components duet_bench_load duet_bench_mujoco)
endif()
set_tests_properties(loopback_only_test PROPERTIES LABELS dds RUN_SERIAL TRUE)
