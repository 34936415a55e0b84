# SPDX-License-Identifier: Apache-2.0
# duet::testing — compare helpers, seeded RNG, finite differences, child processes, scratch directories (test-only).
duet_add_library(NAME testing SRCS src/random.cpp src/process.cpp src/scratch.cpp DEPS duet::dq GTest::gtest)
target_compile_definitions(duet_testing PUBLIC DUET_SOURCE_DIR_FALLBACK="${PROJECT_SOURCE_DIR}"
  DUET_BINARY_DIR_FALLBACK="${PROJECT_BINARY_DIR}")
# The allocation counter replaces malloc/operator new process-wide: link it only into the test that
# proves the hot paths allocate nothing.
add_library(duet_alloc_counter STATIC src/alloc_counter.cpp)
target_include_directories(duet_alloc_counter PUBLIC include)
duet_target_defaults(duet_alloc_counter)
add_library(duet::alloc_counter ALIAS duet_alloc_counter)
