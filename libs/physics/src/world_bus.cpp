// SPDX-License-Identifier: Apache-2.0
#include "duet/physics/world_bus.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <new>

#include "duet/error.hpp"

namespace duet::physics {
namespace {

static_assert(std::atomic<double>::is_always_lock_free && std::atomic<std::int64_t>::is_always_lock_free,
              "the bus needs address-free atomics");

bool alive(std::int64_t pid) noexcept {
  return pid > 0 && (::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM);
}

void copy_name(char (&dst)[kBusNameSize], const std::string& s) {
  std::memset(dst, 0, kBusNameSize);
  std::memcpy(dst, s.data(), std::min<std::size_t>(s.size(), kBusNameSize - 1));
}

}  // namespace

std::string bus_name(int domain, const std::string& world) { return "/duet." + std::to_string(domain) + "." + world; }

std::unique_ptr<WorldBus> WorldBus::create(const std::string& name, const std::string& world, double timestep_s,
                                           const std::vector<SlotSpec>& slots) {
  DUET_THROW_UNLESS(ConfigError, slots.size() <= static_cast<std::size_t>(kBusMaxSlots), "world ", world, ": ", slots.size(),
                    " subsystems, at most ", kBusMaxSlots);
  for (const SlotSpec& s : slots) {
    DUET_THROW_UNLESS(ConfigError, s.dof >= 1 && s.dof <= kBusMaxJoints, "world ", world, ": ", s.name, " has ", s.dof,
                      " joints, expected 1..", kBusMaxJoints);
    DUET_THROW_UNLESS(ConfigError, !s.name.empty() && s.name.size() < static_cast<std::size_t>(kBusNameSize), "world ", world,
                      ": subsystem name '", s.name, "' must have 1..", kBusNameSize - 1, " characters");
  }
  // A world already running under this name (the same deployment started twice) is refused; a dead one's segment
  // is replaced.
  {
    std::string why;
    if (auto old = attach(name, why)) {
      const std::int64_t pid = old->header().world_pid.load();
      DUET_THROW_UNLESS(ConfigError, !alive(pid) || pid == ::getpid(), "world ", world, ": another world is running on ", name,
                        " (pid ", pid, "): two worlds of one deployment on one domain");
    }
  }
  ::shm_unlink(name.c_str());
  const int fd = ::shm_open(name.c_str(), O_CREAT | O_EXCL | O_RDWR, 0600);
  DUET_THROW_UNLESS(ConfigError, fd >= 0, "world ", world, ": shm_open ", name, ": ", std::strerror(errno));
  if (::ftruncate(fd, sizeof(BusHeader)) != 0) {
    const int e = errno;
    ::close(fd);
    ::shm_unlink(name.c_str());
    throw ConfigError("world " + world + ": ftruncate " + name + ": " + std::strerror(e));
  }
  void* p = ::mmap(nullptr, sizeof(BusHeader), PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
  struct stat st {};
  ::fstat(fd, &st);
  ::close(fd);
  DUET_THROW_UNLESS(ConfigError, p != MAP_FAILED, "world ", world, ": mmap ", name, ": ", std::strerror(errno));
  std::unique_ptr<WorldBus> b(new WorldBus);
  b->h_ = new (p) BusHeader;  // the atomics' initialisation on the fresh (zeroed) pages
  b->name_ = name;
  b->owner_ = true;
  b->dev_ = st.st_dev;
  b->ino_ = st.st_ino;
  BusHeader& h = *b->h_;
  h.version = kBusVersion;
  h.slot_count = static_cast<std::uint32_t>(slots.size());
  h.size = sizeof(BusHeader);
  h.world_pid = ::getpid();
  h.timestep_s = timestep_s;
  copy_name(h.world_name, world);
  for (std::size_t i = 0; i < slots.size(); ++i) {
    BusSlot& s = h.slots[i];
    copy_name(s.name, slots[i].name);
    s.kind = static_cast<std::uint32_t>(slots[i].kind);
    s.dof = static_cast<std::uint32_t>(slots[i].dof);
  }
  h.magic.store(kBusMagic, std::memory_order_release);
  return b;
}

std::unique_ptr<WorldBus> WorldBus::attach(const std::string& name, std::string& why) noexcept {
  const int fd = ::shm_open(name.c_str(), O_RDWR, 0);
  if (fd < 0) {
    why = "no physics world on " + name + " (" + std::strerror(errno) + "): is duet_mujoco_world running on this host and domain?";
    return nullptr;
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0 || static_cast<std::size_t>(st.st_size) != sizeof(BusHeader)) {
    ::close(fd);
    why = name + ": " + std::to_string(st.st_size) + " bytes, expected " + std::to_string(sizeof(BusHeader)) +
          " (not a world bus of version " + std::to_string(kBusVersion) + ")";
    return nullptr;
  }
  void* p = ::mmap(nullptr, sizeof(BusHeader), PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
  ::close(fd);
  if (p == MAP_FAILED) {
    why = name + ": mmap: " + std::strerror(errno);
    return nullptr;
  }
  auto* h = static_cast<BusHeader*>(p);
  if (h->magic.load(std::memory_order_acquire) != kBusMagic || h->version != kBusVersion || h->size != sizeof(BusHeader) ||
      h->slot_count > static_cast<std::uint32_t>(kBusMaxSlots)) {
    ::munmap(p, sizeof(BusHeader));
    why = name + ": not a ready world bus of version " + std::to_string(kBusVersion) + " (magic, version, size or slot count)";
    return nullptr;
  }
  std::unique_ptr<WorldBus> b(new WorldBus);
  b->h_ = h;
  b->name_ = name;
  b->dev_ = st.st_dev;
  b->ino_ = st.st_ino;
  return b;
}

WorldBus::~WorldBus() {
  if (!h_) return;
  if (owner_) {
    h_->world_pid.store(0);
    if (current()) ::shm_unlink(name_.c_str());
  }
  ::munmap(h_, sizeof(BusHeader));
}

int WorldBus::find(const std::string& name) const noexcept {
  for (std::uint32_t i = 0; i < h_->slot_count; ++i)
    if (std::strncmp(h_->slots[i].name, name.c_str(), kBusNameSize) == 0) return static_cast<int>(i);
  return -1;
}

bool WorldBus::current() const noexcept {
  const int fd = ::shm_open(name_.c_str(), O_RDONLY, 0);
  if (fd < 0) return false;
  struct stat st {};
  const bool same = ::fstat(fd, &st) == 0 && st.st_dev == dev_ && st.st_ino == ino_;
  ::close(fd);
  return same;
}

void WorldBus::write_state(int slot, std::int64_t time_ns, const double* q, const double* qdot) noexcept {
  BusSlot& s = h_->slots[slot];
  const std::uint32_t seq = s.state_seq.load(std::memory_order_relaxed);
  s.state_seq.store(seq + 1, std::memory_order_relaxed);
  std::atomic_thread_fence(std::memory_order_release);
  s.state_time_ns.store(time_ns, std::memory_order_relaxed);
  for (std::uint32_t i = 0; i < s.dof; ++i) {
    s.q[i].store(q[i], std::memory_order_relaxed);
    s.qdot[i].store(qdot[i], std::memory_order_relaxed);
  }
  s.state_seq.store(seq + 2, std::memory_order_release);
}

bool WorldBus::read_state(int slot, SlotState& out) const noexcept {
  const BusSlot& s = h_->slots[slot];
  const int dof = static_cast<int>(std::min<std::uint32_t>(s.dof, kBusMaxJoints));
  for (int attempt = 0; attempt < 1000; ++attempt) {
    const std::uint32_t a = s.state_seq.load(std::memory_order_acquire);
    if (a & 1U) continue;
    out.time_ns = s.state_time_ns.load(std::memory_order_relaxed);
    out.dof = dof;
    for (int i = 0; i < dof; ++i) {
      out.q[i] = s.q[i].load(std::memory_order_relaxed);
      out.qdot[i] = s.qdot[i].load(std::memory_order_relaxed);
    }
    std::atomic_thread_fence(std::memory_order_acquire);
    if (s.state_seq.load(std::memory_order_relaxed) == a) return a != 0;  // 0: never written
  }
  return false;  // a writer stuck mid-update (killed while writing): no consistent state
}

void WorldBus::write_command(int slot, const double* qdot, int n, std::int64_t valid_until_ns) noexcept {
  BusSlot& s = h_->slots[slot];
  const std::uint32_t seq = s.command_seq.load(std::memory_order_relaxed);
  s.command_seq.store(seq + 1, std::memory_order_relaxed);
  std::atomic_thread_fence(std::memory_order_release);
  s.valid_until_ns.store(valid_until_ns, std::memory_order_relaxed);
  const int dof = static_cast<int>(std::min<std::uint32_t>(s.dof, kBusMaxJoints));
  for (int i = 0; i < dof; ++i) s.qdot_command[i].store(i < n ? qdot[i] : 0.0, std::memory_order_relaxed);
  s.command_seq.store(seq + 2, std::memory_order_release);
}

bool WorldBus::read_command(int slot, std::int64_t now_ns, double* qdot, std::uint32_t& hold_epoch) const noexcept {
  const BusSlot& s = h_->slots[slot];
  hold_epoch = s.hold_epoch.load(std::memory_order_acquire);
  const int dof = static_cast<int>(std::min<std::uint32_t>(s.dof, kBusMaxJoints));
  for (int attempt = 0; attempt < 1000; ++attempt) {
    const std::uint32_t a = s.command_seq.load(std::memory_order_acquire);
    if (a & 1U) continue;
    const std::int64_t until = s.valid_until_ns.load(std::memory_order_relaxed);
    for (int i = 0; i < dof; ++i) qdot[i] = s.qdot_command[i].load(std::memory_order_relaxed);
    std::atomic_thread_fence(std::memory_order_acquire);
    if (s.command_seq.load(std::memory_order_relaxed) != a) continue;
    return a != 0 && now_ns <= until;
  }
  return false;
}

void WorldBus::beat(std::int64_t now_ns) noexcept {
  h_->heartbeat_ns.store(now_ns, std::memory_order_release);
  h_->steps.fetch_add(1, std::memory_order_relaxed);
}

bool WorldBus::claim(int slot, std::string& why) noexcept {
  BusSlot& s = h_->slots[slot];
  const std::int64_t me = ::getpid();
  for (;;) {
    std::int64_t cur = s.owner_pid.load();
    if (cur == me) return true;
    if (cur != 0 && alive(cur)) {
      why = std::string("subsystem ") + s.name + " of world " + h_->world_name + " is driven by pid " + std::to_string(cur) +
            " already (two components for one subsystem)";
      return false;
    }
    if (s.owner_pid.compare_exchange_strong(cur, me)) return true;
  }
}

void WorldBus::release(int slot) noexcept {
  std::int64_t me = ::getpid();
  h_->slots[slot].owner_pid.compare_exchange_strong(me, 0);
}

void WorldBus::request_hold(int slot) noexcept { h_->slots[slot].hold_epoch.fetch_add(1, std::memory_order_acq_rel); }

}  // namespace duet::physics
