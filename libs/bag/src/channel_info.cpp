// SPDX-License-Identifier: Apache-2.0
#include "duet/bag/channel_info.hpp"

#include <cstring>

#include "duet/bag/mcap_records.hpp"

namespace duet::bag {

std::map<std::string, std::string> qos_metadata(const mw::Qos& q) {
  return {{"duet.reliability", q.reliability == mw::Reliability::kReliable ? "reliable" : "best_effort"},
          {"duet.durability", q.durability == mw::Durability::kTransientLocal ? "transient_local" : "volatile"},
          {"duet.history_depth", std::to_string(q.depth)},
          {"duet.deadline_ns", std::to_string(q.deadline_ns)},
          {"duet.liveliness_lease_ns", std::to_string(q.liveliness_lease_ns)}};
}

mw::Qos qos_from_metadata(const std::map<std::string, std::string>& m, const mw::Qos& fallback) {
  mw::Qos q = fallback;
  const auto get = [&](const char* k) -> const std::string* {
    auto it = m.find(k);
    return it == m.end() ? nullptr : &it->second;
  };
  if (const auto* v = get("duet.reliability")) {
    if (*v == "reliable") q.reliability = mw::Reliability::kReliable;
    else if (*v == "best_effort") q.reliability = mw::Reliability::kBestEffort;
    else throw BagError("channel metadata duet.reliability: '" + *v + "', expected reliable or best_effort");
  }
  if (const auto* v = get("duet.durability")) {
    if (*v == "transient_local") q.durability = mw::Durability::kTransientLocal;
    else if (*v == "volatile") q.durability = mw::Durability::kVolatile;
    else throw BagError("channel metadata duet.durability: '" + *v + "', expected transient_local or volatile");
  }
  const auto number = [&](const char* k, auto& out) {
    if (const auto* v = get(k)) {
      try {
        std::size_t used = 0;
        const long long n = std::stoll(*v, &used);
        if (used != v->size() || n < 0) throw std::invalid_argument("");
        out = static_cast<std::remove_reference_t<decltype(out)>>(n);
      } catch (const std::exception&) {
        throw BagError(std::string("channel metadata ") + k + ": '" + *v + "', expected a non-negative integer");
      }
    }
  };
  number("duet.history_depth", q.depth);
  number("duet.deadline_ns", q.deadline_ns);
  number("duet.liveliness_lease_ns", q.liveliness_lease_ns);
  if (q.depth <= 0) q.depth = fallback.depth;
  return q;
}

bool header_seq(const std::uint8_t* data, std::size_t size, std::uint64_t& seq) {
  // body offsets (after the 4-byte header): stamp_ns 0..8, frame_id length 8..12, chars, seq aligned to 8.
  if (size < 4 + 12) return false;
  std::uint32_t len = 0;
  std::memcpy(&len, data + 4 + 8, 4);
  std::size_t off = 12 + static_cast<std::size_t>(len);
  off = (off + 7) / 8 * 8;
  if (len > size || 4 + off + 8 > size) return false;
  std::memcpy(&seq, data + 4 + off, 8);
  return true;
}

}  // namespace duet::bag
