// SPDX-License-Identifier: Apache-2.0
#pragma once
// The joint-level link between the physics world (duet_mujoco_world) and the `mujoco` drivers of the subsystems it
// simulates: one POSIX shared-memory segment per world, /dev/shm/duet.<domain>.<world>, scoped by the DDS domain so
// that two deployments (or two concurrent tests) on one host never meet. Why shared memory and not DDS joint topics:
// the driver is the robot controller's stand-in and runs in the component's 1 kHz loop; a round trip through DDS
// costs tens of microseconds and a thread hop per direction (measured side by side by `duet bench mujoco`), shared
// memory a few hundred nanoseconds and no thread. The world and its drivers then must share a host, as a real robot
// controller and its interface PC share a cable.
//
// Layout (version 2): a header, then kMaxSlots slots, one per subsystem. Every number is a std::atomic (lock-free,
// address-free), so the segment is valid across processes; each direction of a slot is a seqlock (odd = being
// written), so a reader never sees half an update. The world writes state and the heartbeat; a driver writes its
// slot's command and owns the slot (owner_pid, taken with compare-and-swap; a dead owner's slot is taken over).
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>

#include <vector>

namespace duet::physics {

inline constexpr std::uint64_t kBusMagic = 0x444C525754455544ULL;  // "DUETWRLD" little-endian
inline constexpr std::uint32_t kBusVersion = 2;
inline constexpr int kBusMaxSlots = 16;
inline constexpr int kBusMaxJoints = 16;
inline constexpr int kBusNameSize = 64;

enum class SlotKind : std::uint32_t { kSerial = 0, kPlanarBase = 1 };

struct BusSlot {
  char name[kBusNameSize];  // the subsystem's instance, NUL-terminated
  std::uint32_t kind;       // SlotKind: serial joints, or a planar base's [x y φ]
  std::uint32_t dof;
  std::atomic<std::int64_t> owner_pid;
  // world → driver
  std::atomic<std::uint32_t> state_seq;
  std::atomic<std::int64_t> state_time_ns;
  std::atomic<double> q[kBusMaxJoints], qdot[kBusMaxJoints];
  // driver → world
  std::atomic<std::uint32_t> command_seq;
  std::atomic<std::int64_t> valid_until_ns;  // on the world's clock: after it the world holds (rate 0)
  std::atomic<std::uint32_t> hold_epoch;     // +1 by activate(): the world takes the measured position as set-point
  std::atomic<double> qdot_command[kBusMaxJoints];
};

struct BusHeader {
  std::atomic<std::uint64_t> magic;  // written last by the creator: a half-built segment is never mistaken for one
  std::uint32_t version, slot_count;
  std::uint64_t size;
  std::atomic<std::int64_t> world_pid;
  std::atomic<std::int64_t> heartbeat_ns;  // the world's clock at its last step
  std::atomic<std::uint64_t> steps;
  std::atomic<std::uint64_t> unstable_steps;  // steps MuJoCo flagged unstable (and reset): a fault for the drivers
  double timestep_s;
  char world_name[kBusNameSize];
  BusSlot slots[kBusMaxSlots];
};

/// Segment name of a world on a domain: "/duet.<domain>.<world>".
std::string bus_name(int domain, const std::string& world);

/// One subsystem's joint state as the world last wrote it.
struct SlotState {
  std::int64_t time_ns{0};
  int dof{0};
  double q[kBusMaxJoints]{}, qdot[kBusMaxJoints]{};
};

/// A mapping of the segment (either side). Not copyable; unmapped (and, for the creator, unlinked) on destruction.
class WorldBus {
 public:
  struct SlotSpec {
    std::string name;
    SlotKind kind{SlotKind::kSerial};
    int dof{0};
  };
  /// The world's side: creates the segment. Throws ConfigError when a live world already owns the name (its pid in
  /// the message) or the slots do not fit; a segment left by a dead world is replaced.
  static std::unique_ptr<WorldBus> create(const std::string& name, const std::string& world, double timestep_s,
                                          const std::vector<SlotSpec>& slots);
  /// A driver's side: maps an existing segment. Returns null with `why` set when there is none or it is not a Duet
  /// world bus of this version (size, magic, version checked before anything is read).
  static std::unique_ptr<WorldBus> attach(const std::string& name, std::string& why) noexcept;
  ~WorldBus();
  WorldBus(const WorldBus&) = delete;
  WorldBus& operator=(const WorldBus&) = delete;

  BusHeader& header() noexcept { return *h_; }
  /// Index of the slot named `name`, or -1.
  int find(const std::string& name) const noexcept;
  /// True when this mapping's segment is still the one under the name (a restarted world made a new one).
  bool current() const noexcept;

  // ---- world side ----
  void write_state(int slot, std::int64_t time_ns, const double* q, const double* qdot) noexcept;
  /// The slot's command if still valid at now_ns (else false: hold). `hold_epoch` returns the driver's counter.
  bool read_command(int slot, std::int64_t now_ns, double* qdot, std::uint32_t& hold_epoch) const noexcept;
  void beat(std::int64_t now_ns) noexcept;

  // ---- driver side ----
  /// Takes the slot for this process: false with `why` when a live process owns it (a duplicated component).
  bool claim(int slot, std::string& why) noexcept;
  void release(int slot) noexcept;
  bool read_state(int slot, SlotState& out) const noexcept;
  void write_command(int slot, const double* qdot, int n, std::int64_t valid_until_ns) noexcept;
  void request_hold(int slot) noexcept;

 private:
  WorldBus() = default;
  BusHeader* h_{nullptr};
  std::string name_;
  bool owner_{false};
  std::uint64_t dev_{0}, ino_{0};
};

}  // namespace duet::physics
