// SPDX-License-Identifier: Apache-2.0
#pragma once
// Vendor-neutral QoS (docs/architecture.md) and the profiles Duet uses.
#include <algorithm>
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
  /// A reader only: match no writer of its own participant, where the vendor can (Cyclone DDS: ignore-local
  /// "participant"; Fast DDS 2.9 has no such QoS and ignores it — Subscriber::ignores_own_participant says which).
  /// For a watch of a topic the participant itself writes (rt::SoleWriterGuard): it then costs nothing per own sample.
  bool ignore_own_participant{false};
};

/// State topics: keep-last 1, best effort (a newer sample supersedes a lost one), deadline = 3 periods,
/// liveliness lease = 10 periods, at least kStateLeaseFloorNs.
///
/// The lease is what counts a state's live publishers (a second one holds the planner; a killed one stops counting
/// after it); it is not what makes a silent subsystem stale — the planner judges that from the samples themselves
/// (stale_after_periods). Automatic liveliness costs traffic: each participant asserts it to every peer over UDP, shared
/// memory or not, at a rate set by the shortest lease it offers. At 10 ms (1 kHz) that was ~117 datagrams per second
/// per peer with Cyclone DDS (Fast DDS announces at lease/3: ~300), i.e. ~600 into every process of a six-participant
/// host — each a wake-up of its receive thread, at the component's real-time priority — for a count nobody needs to
/// the millisecond. The floor sits far below the launcher's first restart delay (0.5 s), so a restarted component still
/// finds its killed predecessor gone.
/// Command readers (arm, base, FES): command_qos() with a history deep enough to see every writer's latest sample
/// each cycle. With keep-last 1 a keyless topic keeps only the newest sample of *any* writer, so a second
/// commander that always writes just after the owner would hide the owner's commands from the reader entirely
/// (measured: of two writers at 20 Hz, a 20 Hz reader saw only the second) — and the owner check could not work.
inline constexpr int kCommandReaderDepth = 16;

inline constexpr std::int64_t kStateLeaseFloorNs = 100000000;
inline Qos state_qos(std::int64_t period_ns) {
  return {Reliability::kBestEffort, Durability::kVolatile, 1, 3 * period_ns, std::max(10 * period_ns, kStateLeaseFloorNs)};
}
/// Commands: reliable keep-last 1 (the validity deadline lives in the message).
inline Qos command_qos() { return {Reliability::kReliable, Durability::kVolatile, 1, 0, 0}; }
inline Qos command_reader_qos() { return {Reliability::kReliable, Durability::kVolatile, kCommandReaderDepth, 0, 0}; }
/// Static descriptions (joint names, limits): reliable, transient-local so late joiners get them.
inline Qos static_qos() { return {Reliability::kReliable, Durability::kTransientLocal, 1, 0, 0}; }

}  // namespace duet::mw
