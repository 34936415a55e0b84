# SPDX-License-Identifier: Apache-2.0
# The container image with podman (issue #18). Label `container`: not part of `scripts/bootstrap test` (it needs
# build-minimal/ and podman); `scripts/bootstrap container` and .ci/run run it. Domain 228.
duet_add_test(NAME container_test SRCS container_test.cpp DEPS duet::testing TIMEOUT 1800)
add_dependencies(container_test duet)
set_tests_properties(container_test PROPERTIES LABELS container RUN_SERIAL TRUE)
