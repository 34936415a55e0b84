# SPDX-License-Identifier: Apache-2.0
duet_add_test(NAME kinematics_cli_test SRCS kinematics_cli_test.cpp DEPS duet::kinematics duet::proto)
add_dependencies(kinematics_cli_test duet)
