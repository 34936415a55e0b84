# SPDX-License-Identifier: Apache-2.0
# Tests that run real processes (the duet binary, components); unit tests sit beside each library.
add_subdirectory(integration)
add_subdirectory(scenarios)
