# SPDX-License-Identifier: Apache-2.0
# Google Benchmark with KDL in the same binary (same LWR 4, same random configurations), printing ratios.
find_package(benchmark REQUIRED)
add_executable(duet_bench_kinematics kinematics_bench.cpp)
target_link_libraries(duet_bench_kinematics PRIVATE duet::control duet::kinematics duet::plan duet_arm_component duet_base_component benchmark::benchmark
                      ${orocos_kdl_LIBRARIES})
target_include_directories(duet_bench_kinematics SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
target_compile_definitions(duet_bench_kinematics PRIVATE DUET_SOURCE_DIR_FALLBACK="${PROJECT_SOURCE_DIR}")
duet_target_defaults(duet_bench_kinematics)
if(DUET_BUILD_TESTS)
  # Smoke run only (it must start and finish); timing is never asserted in tests.
  add_test(NAME bench_kinematics_smoke COMMAND duet_bench_kinematics --benchmark_min_time=0.001 --no-summary)
  set_tests_properties(bench_kinematics_smoke PROPERTIES LABELS bench ENVIRONMENT "DUET_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  duet_test_network(bench_kinematics_smoke)
endif()

# duet_bench_qp: law: qp on the ASSIST robot, Duet's QP solver beside Ipopt on the same QPs (Ipopt: the tests' package).
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT IMPORTED_TARGET ipopt)
if(IPOPT_FOUND)
  add_executable(duet_bench_qp qp_bench.cpp ${PROJECT_SOURCE_DIR}/libs/control/test/ipopt_qp.cpp)
  target_link_libraries(duet_bench_qp PRIVATE duet::control duet::kinematics duet::plan duet_arm_component duet_base_component
                        benchmark::benchmark PkgConfig::IPOPT)
  target_compile_definitions(duet_bench_qp PRIVATE DUET_SOURCE_DIR_FALLBACK="${PROJECT_SOURCE_DIR}")
  duet_target_defaults(duet_bench_qp)
  if(DUET_BUILD_TESTS)
    add_test(NAME bench_qp_smoke COMMAND duet_bench_qp --benchmark_min_time=0.001 --calls 100)
    set_tests_properties(bench_qp_smoke PROPERTIES LABELS bench ENVIRONMENT "DUET_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
    duet_test_network(bench_qp_smoke)
  endif()
endif()

# duet bench latency: Duet vs raw vendor ping-pongs vs ddsperf.
add_library(duet_bench_raw_fastdds OBJECT latency/raw_fastdds.cpp)
target_link_libraries(duet_bench_raw_fastdds PRIVATE duet::idl_fastdds duet::mw duet::testing)
add_library(duet_bench_raw_cyclonedds OBJECT latency/raw_cyclonedds.cpp)
target_link_libraries(duet_bench_raw_cyclonedds PRIVATE duet::idl_cyclonedds duet::mw duet::testing)
add_executable(duet_bench_latency latency/main.cpp latency/duet_pingpong.cpp
               $<TARGET_OBJECTS:duet_bench_raw_fastdds> $<TARGET_OBJECTS:duet_bench_raw_cyclonedds>)
target_link_libraries(duet_bench_latency PRIVATE duet::mw duet::launch duet::idl_fastdds duet::idl_cyclonedds duet::alloc_counter duet::testing)
duet_target_defaults(duet_bench_latency)
if(DUET_BUILD_TESTS)
  # Domains 20-25 (one per case).
  add_test(NAME bench_latency_smoke COMMAND duet_bench_latency --seconds 1 --rate 200 --rounds 1 --domain-base 20 --skip-ddsperf)
  set_tests_properties(bench_latency_smoke PROPERTIES LABELS "bench;dds" TIMEOUT 300)
  duet_test_network(bench_latency_smoke)
endif()

# duet bench components: loop rate and jitter of real component processes.
add_executable(duet_bench_components components/main.cpp)
target_link_libraries(duet_bench_components PRIVATE duet::mw duet::launch)
target_compile_definitions(duet_bench_components PRIVATE DUET_SOURCE_DIR_FALLBACK="${PROJECT_SOURCE_DIR}"
                           DUET_BINARY_DIR_FALLBACK="${PROJECT_BINARY_DIR}")
duet_target_defaults(duet_bench_components)

# duet bench record: synthetic publisher -> `duet record`, messages/s and loss; replay timing.
add_executable(duet_bench_record record/main.cpp)
target_link_libraries(duet_bench_record PRIVATE duet::bag duet::mw duet::testing)
target_compile_definitions(duet_bench_record PRIVATE DUET_BINARY_DIR_FALLBACK="${PROJECT_BINARY_DIR}")
duet_target_defaults(duet_bench_record)
if(DUET_BUILD_TESTS)
  add_test(NAME bench_record_smoke COMMAND duet_bench_record --seconds 0.5 --rates 2000 --backend cyclonedds --domain-base 78
           --out ${CMAKE_CURRENT_BINARY_DIR}/bench_record_smoke)
  set_tests_properties(bench_record_smoke PROPERTIES LABELS "bench;dds" TIMEOUT 300)
  duet_test_network(bench_record_smoke)
endif()

# duet bench fri: the FRI driver's answer latency at 1 kHz on loopback, beside a bare UDP echo.
add_executable(duet_bench_fri fri/main.cpp)
target_link_libraries(duet_bench_fri PRIVATE duet_arm_component)
target_compile_definitions(duet_bench_fri PRIVATE DUET_SOURCE_DIR_FALLBACK="${PROJECT_SOURCE_DIR}")
duet_target_defaults(duet_bench_fri)
if(DUET_BUILD_TESTS)
  add_test(NAME bench_fri_smoke COMMAND duet_bench_fri --seconds 1)
  set_tests_properties(bench_fri_smoke PROPERTIES LABELS bench ENVIRONMENT "DUET_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  duet_test_network(bench_fri_smoke)
endif()

# duet bench mujoco: the physics step's real-time factor (ASSIST-like robot + broom), the world bus against DDS
# topics for the world <-> driver handoff, and a whole physics deployment's component rates.
add_executable(duet_bench_mujoco mujoco/main.cpp)
target_link_libraries(duet_bench_mujoco PRIVATE duet::physics_world duet::mw duet::launch)
target_include_directories(duet_bench_mujoco SYSTEM PRIVATE ${MUJOCO_INCLUDE_DIR})
target_compile_definitions(duet_bench_mujoco PRIVATE DUET_SOURCE_DIR_FALLBACK="${PROJECT_SOURCE_DIR}"
                           DUET_BINARY_DIR_FALLBACK="${PROJECT_BINARY_DIR}")
duet_target_defaults(duet_bench_mujoco)
if(DUET_BUILD_TESTS)
  add_test(NAME bench_mujoco_smoke COMMAND duet_bench_mujoco --seconds 0.2 --rounds 200 --domain 98 --skip-deployment)
  set_tests_properties(bench_mujoco_smoke PROPERTIES LABELS "bench;dds" ENVIRONMENT "DUET_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  duet_test_network(bench_mujoco_smoke)
endif()

# duet bench load (issue #17): N ASSIST-like robots on one domain, both vendors: discovery, rates, latency, CPU/RSS.
add_executable(duet_bench_load load/main.cpp)
target_link_libraries(duet_bench_load PRIVATE duet::mw)
target_compile_definitions(duet_bench_load PRIVATE DUET_SOURCE_DIR_FALLBACK="${PROJECT_SOURCE_DIR}"
                           DUET_BINARY_DIR_FALLBACK="${PROJECT_BINARY_DIR}")
duet_target_defaults(duet_bench_load)
