# SPDX-License-Identifier: Apache-2.0
duet_add_library(NAME config SRCS src/yaml_proto.cpp src/expression.cpp src/number.cpp
  DEPS duet::core duet::proto yaml-cpp)
# GCC 12 reports false -Wdangling-pointer positives inside yaml-cpp's node headers.
target_compile_options(duet_config PRIVATE -Wno-dangling-pointer)
duet_add_test(NAME config_test SRCS test/yaml_proto_test.cpp DEPS duet::config)
