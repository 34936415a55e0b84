# SPDX-License-Identifier: Apache-2.0
# duet::rt — what every component shares: periodic loop and timing statistics, stop signals, logging, the
# command gate (edge safety) and the health topic.
# duet::rt_base is the part without a transport (loops, clocks, rates, real-time settings, logging, driver status,
# the command gate): the cores link it. duet::rt adds what talks DDS (the health topic, DDS settings).
duet_add_library(NAME rt_base SRCS src/periodic_loop.cpp src/log.cpp src/command_gate.cpp src/rate.cpp src/wakeup.cpp
  src/driver_status.cpp src/realtime.cpp DEPS duet::msg duet::dq duet::core duet::proto)
duet_add_library(NAME runtime SRCS src/health_reporter.cpp src/dds_settings.cpp DEPS duet::rt_base duet::mw duet::dq duet::core duet::proto duet::config)
add_library(duet::rt ALIAS duet_runtime)
duet_add_test(NAME runtime_test SRCS test/clock_test.cpp test/command_gate_test.cpp test/periodic_loop_test.cpp test/state_set_trigger_test.cpp test/set_arrivals_test.cpp test/dds_settings_test.cpp DEPS duet::rt duet::alloc_counter)
