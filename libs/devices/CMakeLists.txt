# SPDX-License-Identifier: Apache-2.0
# duet::devices — real device protocols, byte for byte from their documented layouts, and their transports:
# KUKA FRI 1.0 (UDP), the Kobuki serial protocol, OptiTrack NatNet 3.x/4.x (UDP). No DDS, no component logic:
# the drivers under components/ and the emulators under tools/emulators use them.
find_package(Threads REQUIRED)
duet_add_library(NAME devices SRCS src/fri.cpp src/udp_socket.cpp src/kobuki.cpp src/serial_port.cpp src/natnet.cpp DEPS duet::core Threads::Threads)
duet_add_test(NAME devices_test SRCS test/fri_test.cpp test/kobuki_test.cpp test/natnet_test.cpp DEPS duet::devices)
