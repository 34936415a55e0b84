// SPDX-License-Identifier: Apache-2.0
#pragma once
// What a recording keeps about each topic besides its messages: the writer's QoS and the type, as channel
// metadata (strings), so that a replay offers the same QoS.
#include <cstdint>
#include <map>
#include <string>

#include "duet/mw/qos.hpp"

namespace duet::bag {

std::map<std::string, std::string> qos_metadata(const mw::Qos& q);
/// The QoS of a channel's metadata; missing keys keep the defaults of `fallback`. Throws BagError on bad values.
mw::Qos qos_from_metadata(const std::map<std::string, std::string>& m, const mw::Qos& fallback);

/// Header.seq of a Duet sample from its CDR bytes (every Duet type starts with a Header); false when the bytes
/// are too short to hold one.
bool header_seq(const std::uint8_t* data, std::size_t size, std::uint64_t& seq);

}  // namespace duet::bag
