# SPDX-License-Identifier: Apache-2.0
cmake_minimum_required(VERSION 3.25)
project(duet VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(DUET_BUILD_TESTS "Build the tests" ON)
option(DUET_BUILD_BENCH "Build the benchmarks (needs Google Benchmark and KDL)" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(DuetHelpers)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Protobuf REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(urdfdom REQUIRED)
find_package(nlohmann_json REQUIRED)  # duet view (Foxglove bridge), with websocketpp + standalone asio
if(DUET_BUILD_TESTS OR DUET_BUILD_BENCH)
  find_package(orocos_kdl REQUIRED)  # the peer of the kinematics tests and benchmarks
endif()
if(DUET_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
endif()

add_subdirectory(idl)
add_subdirectory(proto)
add_subdirectory(libs)
add_subdirectory(components)
add_subdirectory(tools)
add_subdirectory(python)
if(DUET_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(DUET_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(DUET_BUILD_TESTS)
  duet_check_test_domains()  # after every add_test, benchmarks' smoke tests included
endif()
