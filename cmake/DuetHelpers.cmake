# SPDX-License-Identifier: Apache-2.0
# duet_add_library / duet_add_test: one declaration per target, strict warnings on our code only.

set(DUET_WARNINGS -Wall -Wextra -Wpedantic -Werror=conversion -Werror=shadow -Werror=return-type
                  -Wno-sign-conversion
                  -Wno-restrict)  # GCC 12 reports false -Wrestrict positives inside std::string concatenation

# Eigen's fixed-capacity matrices and our DQ algebra are all inline: optimise them even in RelWithDebInfo.
function(duet_target_defaults target)
  get_target_property(_type ${target} TYPE)
  if(_type STREQUAL "INTERFACE_LIBRARY")
    return()
  endif()
  target_compile_options(${target} PRIVATE ${DUET_WARNINGS})
  target_compile_features(${target} PUBLIC cxx_std_20)
endfunction()

# duet_add_library(NAME name [INTERFACE] SRCS ... DEPS ... PRIVATE_DEPS ...)
#   -> target duet_<name>, alias duet::<name>, headers in include/
function(duet_add_library)
  cmake_parse_arguments(A "INTERFACE" "NAME" "SRCS;DEPS;PRIVATE_DEPS" ${ARGN})
  set(t duet_${A_NAME})
  if(A_INTERFACE)
    add_library(${t} INTERFACE)
    target_include_directories(${t} INTERFACE
      $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
    target_link_libraries(${t} INTERFACE ${A_DEPS})
    target_compile_features(${t} INTERFACE cxx_std_20)
  else()
    add_library(${t} STATIC ${A_SRCS})
    target_include_directories(${t} PUBLIC
      $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
    target_link_libraries(${t} PUBLIC ${A_DEPS} PRIVATE ${A_PRIVATE_DEPS})
    set_target_properties(${t} PROPERTIES POSITION_INDEPENDENT_CODE ON)
    duet_target_defaults(${t})
  endif()
  add_library(duet::${A_NAME} ALIAS ${t})
endfunction()

# duet_add_test(NAME name SRCS ... DEPS ... [LABELS ...] [ENV ...])
# Every test talks on loopback (or inside the network namespaces it makes, which then clear this): DDS discovery
# never leaves the machine during a suite run. Users' own deployments keep the vendors' autodetection.
set(DUET_TEST_NETWORK_ENV "DUET_INTERFACE=lo")

# duet_test_network(TEST...): the loopback rule for tests added with add_test directly.
function(duet_test_network)
  foreach(t ${ARGN})
    set_property(TEST ${t} APPEND PROPERTY ENVIRONMENT "${DUET_TEST_NETWORK_ENV}")
    duet_test_domain_log(${t})
  endforeach()
endfunction()

function(duet_add_test)
  cmake_parse_arguments(A "" "NAME;TIMEOUT" "SRCS;DEPS;LABELS;ENV" ${ARGN})
  if(NOT DUET_BUILD_TESTS)
    return()
  endif()
  add_executable(${A_NAME} ${A_SRCS})
  target_link_libraries(${A_NAME} PRIVATE ${A_DEPS} duet::testing GTest::gtest GTest::gtest_main)
  duet_target_defaults(${A_NAME})
  # The test's own code at -O1 (after the build type's -O3, so it wins): it compiles a quarter faster (17.5 s → 13.6 s
  # for hrc_planner_test.cpp here) and test files are 40 % of the build's compile time; what a test measures runs in
  # the libraries and programs it links or starts, which keep the build type's flags. Speed is for benchmarks.
  target_compile_options(${A_NAME} PRIVATE -O1)
  add_test(NAME ${A_NAME} COMMAND ${A_NAME} --gtest_color=no)
  if(NOT A_TIMEOUT)
    set(A_TIMEOUT 300)
  endif()
  set_tests_properties(${A_NAME} PROPERTIES TIMEOUT ${A_TIMEOUT}
    ENVIRONMENT "DUET_SOURCE_DIR=${PROJECT_SOURCE_DIR};DUET_BINARY_DIR=${PROJECT_BINARY_DIR};${DUET_TEST_NETWORK_ENV};${A_ENV}")
  if(A_LABELS)
    set_tests_properties(${A_NAME} PROPERTIES LABELS "${A_LABELS}")
  endif()
  duet_test_domain_log(${A_NAME})
endfunction()

# duet_for_each_backend_pair(NAME base TARGET exe [DOMAIN_BASE n]): one ctest per (publisher, subscriber)
# vendor pair — fastdds→fastdds, cyclonedds→cyclonedds, fastdds→cyclonedds, cyclonedds→fastdds — each with its
# own block of 10 DDS domain ids so the pairs can run concurrently (the form of rmw's
# call_for_each_rmw_implementation).
function(duet_for_each_backend_pair)
  cmake_parse_arguments(A "" "NAME;TARGET;DOMAIN_BASE" "ARGS" ${ARGN})
  if(NOT A_DOMAIN_BASE)
    set(A_DOMAIN_BASE 100)
  endif()
  set(i 0)
  foreach(pair "fastdds;fastdds" "cyclonedds;cyclonedds" "fastdds;cyclonedds" "cyclonedds;fastdds")
    list(GET pair 0 pub)
    list(GET pair 1 sub)
    math(EXPR base "${A_DOMAIN_BASE} + 10 * ${i}")
    set(test_name ${A_NAME}_${pub}_to_${sub})
    add_test(NAME ${test_name} COMMAND ${A_TARGET} --gtest_color=no ${A_ARGS})
    set_tests_properties(${test_name} PROPERTIES TIMEOUT 600 LABELS dds
      ENVIRONMENT "DUET_SOURCE_DIR=${PROJECT_SOURCE_DIR};DUET_BINARY_DIR=${PROJECT_BINARY_DIR};DUET_PUB_BACKEND=${pub};DUET_SUB_BACKEND=${sub};DUET_DOMAIN_BASE=${base};${DUET_TEST_NETWORK_ENV}")
    duet_test_domain_log(${test_name})
    math(EXPR i "${i} + 1")
  endforeach()
endfunction()


# The suite's domain-collision check. Two tests that join one DDS domain see each other's participants when ctest
# runs them side by side (network namespaces of their own do not keep Fast DDS's shared memory apart) — a flake that waits for the day the scheduler pairs them. Every
# test added through the helpers above gets DUET_DOMAIN_LOG/DUET_TEST_NAME (each participant notes its domain there,
# duet/mw/domain_log.hpp) and the fixture duet_domains; duet_check_test_domains() (top level, once) adds the test
# that empties the log first and the one that reads it last (tests/domains/check_domains.py) and fails on any
# domain two tests used, whether or not they happened to overlap in this run.
set(DUET_DOMAIN_LOG ${CMAKE_BINARY_DIR}/Testing/duet-domains.log)

function(duet_test_domain_log t)
  set_property(TEST ${t} APPEND PROPERTY ENVIRONMENT "DUET_DOMAIN_LOG=${DUET_DOMAIN_LOG};DUET_TEST_NAME=${t}")
  set_property(TEST ${t} APPEND PROPERTY FIXTURES_REQUIRED duet_domains)
endfunction()

function(duet_check_test_domains)
  add_test(NAME domains_log_reset COMMAND ${CMAKE_COMMAND} -E rm -f ${DUET_DOMAIN_LOG})
  set_tests_properties(domains_log_reset PROPERTIES FIXTURES_SETUP duet_domains)
  add_test(NAME domains_unique COMMAND python3 ${PROJECT_SOURCE_DIR}/tests/domains/check_domains.py ${DUET_DOMAIN_LOG}
           ${PROJECT_BINARY_DIR})
  set_tests_properties(domains_unique PROPERTIES FIXTURES_CLEANUP duet_domains LABELS unit)
  add_test(NAME domains_checker_self_test COMMAND python3 ${PROJECT_SOURCE_DIR}/tests/domains/check_domains.py --self-test)
  set_tests_properties(domains_checker_self_test PROPERTIES LABELS unit)
endfunction()
