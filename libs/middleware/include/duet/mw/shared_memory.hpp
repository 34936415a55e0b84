// SPDX-License-Identifier: Apache-2.0
#pragma once
// Shared memory between the processes of one host (ParticipantOptions::shared_memory). What each vendor needs and
// what does not combine, checked before a participant is made so that the answer is a sentence, not a hang:
// Cyclone DDS 0.10 carries samples through iceoryx, whose daemon RouDi must be running on the host (without it
// iceoryx's runtime waits for it, then aborts the process), and iceoryx bypasses DDS-Security's access control
// and encryption; Fast DDS 2.9's shared-memory transport needs no daemon and runs below its security plugins.
#include <string>

#include "duet/mw/participant.hpp"

namespace duet::mw {

/// Where iceoryx 2.0's RouDi listens (a Unix datagram socket; RouDi's own location, not configurable).
inline constexpr const char* kRoudiSocket = "/tmp/roudi";

/// True when a RouDi is running on this host (its socket accepts a connection).
bool roudi_running();

/// "" when `o` can be created as asked; else why not, as one sentence naming the setting: shared memory with
/// Cyclone DDS and DDS-Security, or with Cyclone DDS and no RouDi running.
std::string shared_memory_problem(const ParticipantOptions& o);

/// DUET_SHARED_MEMORY: unset, "", "0", "false" → false; "1", "true" → true; anything else a ConfigError naming it.
bool shared_memory_from_env();

}  // namespace duet::mw
