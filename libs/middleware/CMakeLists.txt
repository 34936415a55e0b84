# SPDX-License-Identifier: Apache-2.0
# duet::msg — the wire types without a transport: the plain message structs (messages.hpp), their checks
# (sample_check), CDR (cdr.hpp), introspection and the topic scheme. Cores (planning, physics) link only this.
duet_add_library(NAME msg SRCS src/sample_check.cpp DEPS duet::dq duet::core)

# duet::mw — vendor-neutral DDS. Vendor headers only in backends/* (each its own OBJECT library, so the two
# generated duet_msgs.h never meet in one translation unit).
add_library(duet_mw_fastdds OBJECT backends/fastdds/fastdds_backend.cpp)
target_include_directories(duet_mw_fastdds PRIVATE include)
target_link_libraries(duet_mw_fastdds PRIVATE duet::idl_fastdds duet::dq)
duet_target_defaults(duet_mw_fastdds)
set_target_properties(duet_mw_fastdds PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The shared-memory callback guard defines an iceoryx C call (shm_callback_guard.hpp): iceoryx's headers, which
# Debian's cyclonedds-dev depends on.
find_package(iceoryx_binding_c REQUIRED)
add_library(duet_mw_cyclonedds OBJECT backends/cyclonedds/cyclone_backend.cpp backends/cyclonedds/shm_callback_guard.cpp)
target_include_directories(duet_mw_cyclonedds PRIVATE include)
target_link_libraries(duet_mw_cyclonedds PRIVATE duet::idl_cyclonedds duet::dq iceoryx_binding_c::iceoryx_binding_c)
duet_target_defaults(duet_mw_cyclonedds)
set_target_properties(duet_mw_cyclonedds PROPERTIES POSITION_INDEPENDENT_CODE ON)

duet_add_library(NAME middleware SRCS src/participant.cpp src/shared_memory.cpp src/domain_log.cpp $<TARGET_OBJECTS:duet_mw_fastdds> $<TARGET_OBJECTS:duet_mw_cyclonedds>
  DEPS duet::msg duet::dq duet::core PRIVATE_DEPS duet::idl_fastdds duet::idl_cyclonedds)
add_library(duet::mw ALIAS duet_middleware)

if(DUET_BUILD_TESTS)
  add_executable(duet_mw_peer test/mw_peer.cpp)
  target_link_libraries(duet_mw_peer PRIVATE duet::mw)
  duet_target_defaults(duet_mw_peer)
endif()

if(DUET_BUILD_TESTS)
  add_executable(mw_conformance_test test/conformance_test.cpp)
  target_link_libraries(mw_conformance_test PRIVATE duet::testing GTest::gtest GTest::gtest_main)
  duet_target_defaults(mw_conformance_test)
  add_dependencies(mw_conformance_test duet_mw_peer)
  # Domains 100-139: one block of 10 per vendor pair.
  duet_for_each_backend_pair(NAME mw_conformance TARGET mw_conformance_test DOMAIN_BASE 100)
  # The same cases with shared memory on (Cyclone: iceoryx beside its RouDi; Fast DDS: its SHM transport), each vendor
  # with itself (across vendors it is UDP). Alone (RUN_SERIAL, ~10 s each): domains 145-150 for both, no other test
  # beside them, one RouDi per host (and the resource lock iceoryx for the scenario test's).
  add_executable(duet_with_roudi test/with_roudi.cpp)
  target_link_libraries(duet_with_roudi PRIVATE duet::mw)
  duet_target_defaults(duet_with_roudi)
  foreach(vendor_base "fastdds;145" "cyclonedds;145")
    list(GET vendor_base 0 vendor)
    list(GET vendor_base 1 base)
    add_test(NAME mw_conformance_shm_${vendor} COMMAND duet_with_roudi $<TARGET_FILE:mw_conformance_test> --gtest_color=no)
    set_tests_properties(mw_conformance_shm_${vendor} PROPERTIES TIMEOUT 600 LABELS "dds;shm" RESOURCE_LOCK iceoryx RUN_SERIAL TRUE
      ENVIRONMENT "DUET_SOURCE_DIR=${PROJECT_SOURCE_DIR};DUET_BINARY_DIR=${PROJECT_BINARY_DIR};DUET_PUB_BACKEND=${vendor};DUET_SUB_BACKEND=${vendor};DUET_DOMAIN_BASE=${base};DUET_SHARED_MEMORY=1;${DUET_TEST_NETWORK_ENV}")
    duet_test_domain_log(mw_conformance_shm_${vendor})
  endforeach()
endif()
if(DUET_BUILD_TESTS)
  # Domains 140-143.
  duet_add_test(NAME mw_in_process_test SRCS test/in_process_test.cpp DEPS duet::mw duet::rt_base duet::alloc_counter)
  duet_add_test(NAME mw_serialized_test SRCS test/serialized_test.cpp DEPS duet::mw duet::testing)
  set_tests_properties(mw_serialized_test PROPERTIES LABELS dds)
  set_tests_properties(mw_in_process_test PROPERTIES LABELS dds)
  # The one-writer guards' cases again with shared memory on (the path where a watch that heard its own samples woke
  # its listener thread for each): alone, beside a RouDi, on the same domains 140-143.
  add_test(NAME mw_in_process_shm COMMAND duet_with_roudi $<TARGET_FILE:mw_in_process_test> --gtest_color=no
           --gtest_filter=*IgnoresItsOwnParticipant*:*OneWriterGuard*)
  set_tests_properties(mw_in_process_shm PROPERTIES TIMEOUT 300 LABELS "dds;shm" RESOURCE_LOCK iceoryx RUN_SERIAL TRUE
    ENVIRONMENT "DUET_SOURCE_DIR=${PROJECT_SOURCE_DIR};DUET_BINARY_DIR=${PROJECT_BINARY_DIR};DUET_SHARED_MEMORY=1;${DUET_TEST_NETWORK_ENV}")
  duet_test_domain_log(mw_in_process_shm)
endif()
if(DUET_BUILD_TESTS)
  # The Cyclone backend's shared-memory callback guard (its header is the backend's own): beside a RouDi, alone,
  # domain 144.
  add_executable(mw_shm_callback_guard_test test/shm_callback_guard_test.cpp)
  target_link_libraries(mw_shm_callback_guard_test PRIVATE duet::mw duet::idl_cyclonedds iceoryx_binding_c::iceoryx_binding_c duet::testing GTest::gtest GTest::gtest_main)
  duet_target_defaults(mw_shm_callback_guard_test)
  add_test(NAME mw_shm_callback_guard COMMAND duet_with_roudi $<TARGET_FILE:mw_shm_callback_guard_test> --gtest_color=no)
  set_tests_properties(mw_shm_callback_guard PROPERTIES TIMEOUT 120 LABELS "dds;shm" RESOURCE_LOCK iceoryx RUN_SERIAL TRUE
    ENVIRONMENT "DUET_SOURCE_DIR=${PROJECT_SOURCE_DIR};DUET_BINARY_DIR=${PROJECT_BINARY_DIR};${DUET_TEST_NETWORK_ENV}")
  duet_test_domain_log(mw_shm_callback_guard)
endif()
if(DUET_BUILD_TESTS)
  # Domains 170-173, namespaces named after the test's pid.
  duet_add_test(NAME mw_netns_test SRCS test/netns_test.cpp DEPS duet::testing)
  add_dependencies(mw_netns_test duet_mw_peer)
  set_tests_properties(mw_netns_test PROPERTIES LABELS "dds;netns")
endif()
