// SPDX-License-Identifier: Apache-2.0
#pragma once
#include <string>

#include "duet/config/components.pb.h"
#include "duet/mw/participant.hpp"

namespace duet::rt {

/// Participant options of a component from its `dds:` settings: backend from the file, else DUET_DDS, else
/// Cyclone; domain from the file, else DUET_DOMAIN (set by `duet launch` and the rendered units), else 0;
/// interface and peers from the file, else DUET_INTERFACE and DUET_PEERS (comma-separated).
/// Throws ConfigError naming `origin` and the field.
mw::ParticipantOptions participant_options(const config::DdsSettings& d, const std::string& origin);

}  // namespace duet::rt
