// SPDX-License-Identifier: Apache-2.0
#pragma once
// A benchmark run by hand keeps its DDS traffic on this machine, as the suite's runs do (ctest sets DUET_INTERFACE=lo
// for every test): without it, every participant of the run — the bench's own and its children's, which inherit the
// environment — took the machine's external interface: discovery multicast on it, and unicast to its address (found
// by tracing a components run). A caller who wants another interface sets DUET_INTERFACE.
#include <cstdlib>

namespace duet::bench {

inline void keep_dds_on_loopback() { ::setenv("DUET_INTERFACE", "lo", 0); }

}  // namespace duet::bench
