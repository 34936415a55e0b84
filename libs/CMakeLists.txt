# SPDX-License-Identifier: Apache-2.0
# Dependency order: core -> dq -> config -> kinematics -> control; testing is test-only support.
add_subdirectory(core)
add_subdirectory(dq)
if(DUET_BUILD_TESTS)  # test-only support: needs GoogleTest, which is only looked for with tests on
  add_subdirectory(testing)
endif()
add_subdirectory(config)
add_subdirectory(kinematics)
add_subdirectory(control)
add_subdirectory(scenarios)
add_subdirectory(devices)
add_subdirectory(middleware)
add_subdirectory(runtime)
add_subdirectory(planning)
add_subdirectory(bag)
add_subdirectory(launch)
add_subdirectory(view)
add_subdirectory(cli)
