// SPDX-License-Identifier: Apache-2.0
#pragma once

namespace duet::mw {

// Notes that this process joins a DDS domain, for the suite's domain-collision check: when DUET_DOMAIN_LOG names a
// file, one line "<domain> <network namespace> <DUET_TEST_NAME> <pid>" is appended to it (one write(2) with O_APPEND,
// so concurrent processes never interleave a line). ctest sets both variables for every test and, after the
// suite, tests/domains/check_domains.py fails when two tests joined one domain — the collision that makes two
// concurrently running tests see each other's participants (a network namespace of its own does not prevent it:
// Fast DDS's shared memory meets across namespaces). Without the variable it does
// nothing. Participant::create calls it; code that creates vendor participants directly (the raw benchmarks) too.
void note_domain_use(int domain) noexcept;

}  // namespace duet::mw
