# SPDX-License-Identifier: Apache-2.0
# Schemas of every YAML file Duet reads (robots, tasks, deployments) and of the CLI's JSON queries.
# Generated code goes to the build tree only.
add_library(duet_proto STATIC duet/config/robot.proto duet/config/kinematics_query.proto
  duet/config/components.proto duet/config/deployment.proto duet/config/planner.proto duet/config/emulators.proto
  duet/config/world.proto duet/config/calibration.proto)
protobuf_generate(TARGET duet_proto LANGUAGE cpp IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
                  PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR})
target_include_directories(duet_proto SYSTEM PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(duet_proto PUBLIC protobuf::libprotobuf)
set_target_properties(duet_proto PROPERTIES POSITION_INDEPENDENT_CODE ON)
add_library(duet::proto ALIAS duet_proto)
