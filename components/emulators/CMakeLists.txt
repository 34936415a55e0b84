# SPDX-License-Identifier: Apache-2.0
# The device side of each real driver's protocol, as processes: what the drivers' tests and the *_fri /
# *_real_drivers deployments run instead of the hardware.
add_library(duet_emulators STATIC fri/fri_krc.cpp)
target_include_directories(duet_emulators PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(duet_emulators PUBLIC duet::devices duet::kinematics duet::rt duet::config duet::proto)
duet_target_defaults(duet_emulators)
add_executable(duet_fri_emulator fri/main.cpp)
target_link_libraries(duet_fri_emulator PRIVATE duet_emulators)
duet_target_defaults(duet_fri_emulator)
add_executable(duet_kobuki_emulator kobuki/main.cpp)
target_link_libraries(duet_kobuki_emulator PRIVATE duet_emulators)
duet_target_defaults(duet_kobuki_emulator)
add_executable(duet_natnet_emulator natnet/main.cpp)
target_link_libraries(duet_natnet_emulator PRIVATE duet_emulators duet_human_component)
duet_target_defaults(duet_natnet_emulator)
