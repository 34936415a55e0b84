# SPDX-License-Identifier: Apache-2.0
duet_add_library(NAME dq INTERFACE DEPS Eigen3::Eigen duet::core)
duet_add_test(NAME dq_test
  SRCS test/dual_quaternion_test.cpp test/log_exp_test.cpp test/hamilton_test.cpp
       test/decompositional_test.cpp test/twist_wrench_test.cpp test/plucker_test.cpp
  DEPS duet::dq)
