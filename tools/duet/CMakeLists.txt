# SPDX-License-Identifier: Apache-2.0
add_executable(duet main.cpp help.cpp)
target_link_libraries(duet PRIVATE duet::cli duet::lockstep)
duet_target_defaults(duet)
