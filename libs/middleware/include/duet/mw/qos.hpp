// SPDX-License-Identifier: Apache-2.0
#pragma once
// Vendor-neutral QoS (docs/architecture.md) and the profiles Duet uses.
#include <cstdint>

namespace duet::mw {

enum class Reliability { kBestEffort, kReliable };
enum class Durability { kVolatile, kTransientLocal };

struct Qos {
  Reliability reliability{Reliability::kReliable};
  Durability durability{Durability::kVolatile};
  int depth{1};                         ///< KEEP_LAST depth
  std::int64_t deadline_ns{0};          ///< 0 = no deadline
  std::int64_t liveliness_lease_ns{0};  ///< 0 = infinite lease (AUTOMATIC liveliness otherwise)
};

/// State topics: keep-last 1, best effort (a newer sample supersedes a lost one), deadline = 3 periods,
/// liveliness lease = 10 periods so a dead publisher is noticed quickly.
/// Command readers (arm, base, FES): command_qos() with a history deep enough to see every writer's latest sample
/// each cycle. With keep-last 1 a keyless topic keeps only the newest sample of *any* writer, so a second
/// commander that always writes just after the owner would hide the owner's commands from the reader entirely
/// (measured: of two writers at 20 Hz, a 20 Hz reader saw only the second) — and the owner check could not work.
inline constexpr int kCommandReaderDepth = 16;

inline Qos state_qos(std::int64_t period_ns) {
  return {Reliability::kBestEffort, Durability::kVolatile, 1, 3 * period_ns, 10 * period_ns};
}
/// Commands: reliable keep-last 1 (the validity deadline lives in the message).
inline Qos command_qos() { return {Reliability::kReliable, Durability::kVolatile, 1, 0, 0}; }
inline Qos command_reader_qos() { return {Reliability::kReliable, Durability::kVolatile, kCommandReaderDepth, 0, 0}; }
/// Static descriptions (joint names, limits): reliable, transient-local so late joiners get them.
inline Qos static_qos() { return {Reliability::kReliable, Durability::kTransientLocal, 1, 0, 0}; }

}  // namespace duet::mw
