# SPDX-License-Identifier: Apache-2.0
# Thesis examples as reusable runs (the demo, the golden tests and later the scenario checks share them).
duet_add_library(NAME scenarios SRCS src/broom.cpp src/plot.cpp src/pouring_report.cpp DEPS duet::control duet::kinematics)
duet_add_test(NAME scenarios_test SRCS test/broom_test.cpp DEPS duet::scenarios)
