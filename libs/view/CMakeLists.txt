# SPDX-License-Identifier: Apache-2.0
# duet::view — `duet view`: the Foxglove WebSocket bridge and the built-in page's server.
# The WebSocket transport is its own C++17 target: Debian 12's websocketpp 0.8.2 (standalone asio) does not compile
# as C++20; its header exposes no websocketpp type.
find_package(Threads REQUIRED)
add_library(duet_view_ws STATIC src/ws_server.cpp)
target_include_directories(duet_view_ws PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_definitions(duet_view_ws PRIVATE ASIO_STANDALONE _WEBSOCKETPP_CPP11_STL_)
target_compile_options(duet_view_ws PRIVATE -Wall -Wextra)
target_link_libraries(duet_view_ws PRIVATE Threads::Threads)
set_target_properties(duet_view_ws PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON POSITION_INDEPENDENT_CODE ON)
duet_add_library(NAME view SRCS src/protocol.cpp src/fair_queue.cpp src/bridge.cpp src/robot_model.cpp
  DEPS duet::mw duet::bag duet::core duet::kinematics duet::launch duet::plan duet::config duet::proto
  PRIVATE_DEPS duet_view_ws nlohmann_json::nlohmann_json)
duet_add_test(NAME view_protocol_test SRCS test/protocol_test.cpp test/robot_model_test.cpp DEPS duet::view nlohmann_json::nlohmann_json)
