# SPDX-License-Identifier: Apache-2.0
# Tests that run real processes (the duet binary, components); unit tests sit beside each library.
add_subdirectory(integration)
add_subdirectory(scenarios)
# libFuzzer (ASan + UBSan) on the MCAP reader, the CDR decoder with check_sample and the kinematics line parser,
# 5 s each from the seeds (issue #11; scripts/fuzz SECONDS for longer runs).
if(DUET_BUILD_TESTS)
  add_test(NAME fuzz_smoke COMMAND ${PROJECT_SOURCE_DIR}/scripts/fuzz 5)
  # Alone: a fuzzer keeps a core busy, which would disturb the timing checks of the DDS tests beside it.
  set_tests_properties(fuzz_smoke PROPERTIES LABELS fuzz TIMEOUT 600 RUN_SERIAL TRUE)
  duet_test_network(fuzz_smoke)
endif()
add_subdirectory(container)
add_subdirectory(faults)
# The npm packages the tests install run on Debian 12's own Node.js (18.20.4), not only on a newer preinstalled one.
if(DUET_BUILD_TESTS)
  add_test(NAME js_engines_test COMMAND python3 ${PROJECT_SOURCE_DIR}/tests/js/check_engines.py ${PROJECT_SOURCE_DIR}/tests/js/package-lock.json)
  set_tests_properties(js_engines_test PROPERTIES LABELS unit)
endif()
# The guide: no dead relative link, no cited *.md outside the repository, no issue number in its prose, every
# `duet` command line of its shell blocks a verb and options duet accepts; and the checker itself finds planted ones.
if(DUET_BUILD_TESTS)
  add_test(NAME docs_test COMMAND python3 ${PROJECT_SOURCE_DIR}/tests/docs/check_docs.py ${PROJECT_SOURCE_DIR} $<TARGET_FILE:duet>)
  add_test(NAME docs_checker_self_test COMMAND python3 ${PROJECT_SOURCE_DIR}/tests/docs/check_docs.py --self-test $<TARGET_FILE:duet>)
  set_tests_properties(docs_test docs_checker_self_test PROPERTIES LABELS unit)
endif()
# The cores link no DDS vendor: a binary of the planner and the physics world alone has no Fast DDS or Cyclone
# DDS library among its NEEDED entries (and duet_mw_peer, the control, does).
if(DUET_BUILD_TESTS)
  add_executable(cores_only link/cores_only.cpp)
  target_link_libraries(cores_only PRIVATE duet::plan duet::physics_world)
  duet_target_defaults(cores_only)
  add_test(NAME cores_link_no_dds_test COMMAND sh ${PROJECT_SOURCE_DIR}/tests/link/check_no_dds.sh $<TARGET_FILE:duet_mw_peer> --
           $<TARGET_FILE:cores_only>)
  set_tests_properties(cores_link_no_dds_test PROPERTIES LABELS unit)
endif()
