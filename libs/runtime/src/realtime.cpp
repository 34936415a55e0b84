// SPDX-License-Identifier: Apache-2.0
#include "duet/rt/realtime.hpp"

#include <alloca.h>
#include <sched.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "duet/error.hpp"
#include "duet/rt/log.hpp"

namespace duet::rt {
namespace {

constexpr int kMaxStackKb = 8192;

int policy_of(const std::string& p) { return p == "fifo" ? SCHED_FIFO : p == "rr" ? SCHED_RR : SCHED_OTHER; }

// The stack the loop will use, touched now so that its pages are resident (and locked with lock_memory).
void prefault_stack(int kb) {
  volatile unsigned char* page = static_cast<unsigned char*>(alloca(static_cast<std::size_t>(kb) * 1024));
  for (int i = 0; i < kb * 1024; i += 4096) page[i] = 0;
}

}  // namespace

void check_realtime(const config::RealtimeSettings& s, const std::string& origin) {
  const std::string& p = s.policy();
  DUET_THROW_UNLESS(ConfigError, p.empty() || p == "other" || p == "fifo" || p == "rr", origin, ": realtime.policy: '", p,
                    "', expected other, fifo or rr");
  if (p == "fifo" || p == "rr")
    DUET_THROW_UNLESS(ConfigError, s.priority() == 0 || (s.priority() >= 1 && s.priority() <= 99), origin, ": realtime.priority: ",
                      s.priority(), ", expected 1..99");
  else
    DUET_THROW_UNLESS(ConfigError, s.priority() == 0, origin, ": realtime.priority: ", s.priority(),
                      ", given without policy fifo or rr");
  for (int i = 0; i < s.cpus_size(); ++i)
    DUET_THROW_UNLESS(ConfigError, s.cpus(i) >= 0 && s.cpus(i) < CPU_SETSIZE, origin, ": realtime.cpus[", i, "]: ", s.cpus(i),
                      ", expected 0..", CPU_SETSIZE - 1);
  DUET_THROW_UNLESS(ConfigError, s.prefault_stack_kb() >= 0 && s.prefault_stack_kb() <= kMaxStackKb, origin,
                    ": realtime.prefault_stack_kb: ", s.prefault_stack_kb(), ", expected 0..", kMaxStackKb);
}

RealtimeReport apply_realtime(const config::RealtimeSettings& s, const std::string& origin) {
  check_realtime(s, origin);
  RealtimeReport r;
  const auto refused = [&](const std::string& what) {
    DUET_THROW_UNLESS(ConfigError, !s.required(), origin, ": ", what, " (realtime.required is true)");
    r.refused.push_back(what);
  };
  const auto add = [&](const std::string& what) { r.applied += (r.applied.empty() ? "" : ", ") + what; };
  if (s.cpus_size() > 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    std::string list;
    for (const int c : s.cpus()) CPU_SET(c, &set), list += (list.empty() ? "" : ",") + std::to_string(c);
    if (sched_setaffinity(0, sizeof set, &set) == 0) add("CPUs " + list);
    else refused("realtime.cpus: [" + list + "] refused (" + std::strerror(errno) + "; this machine has " +
                 std::to_string(sysconf(_SC_NPROCESSORS_ONLN)) + " online)");
  }
  const int policy = policy_of(s.policy());
  if (policy != SCHED_OTHER) {
    sched_param sp{};
    sp.sched_priority = s.priority() == 0 ? 50 : s.priority();
    const char* name = policy == SCHED_FIFO ? "SCHED_FIFO" : "SCHED_RR";
    if (sched_setscheduler(0, policy, &sp) == 0) add(std::string(name) + " priority " + std::to_string(sp.sched_priority));
    else refused(std::string("realtime.policy: ") + name + " priority " + std::to_string(sp.sched_priority) + " refused (" +
                 std::strerror(errno) + "; needs root, CAP_SYS_NICE or an RLIMIT_RTPRIO): running SCHED_OTHER");
  }
  if (s.prefault_stack_kb() > 0) {
    prefault_stack(s.prefault_stack_kb());
    add(std::to_string(s.prefault_stack_kb()) + " kB stack pre-faulted");
  }
  if (s.lock_memory()) {
    if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) add("memory locked");
    else refused(std::string("realtime.lock_memory refused (") + std::strerror(errno) + "; needs root, CAP_IPC_LOCK or a larger RLIMIT_MEMLOCK)");
  }
  return r;
}

void apply_realtime_logged(const config::RealtimeSettings& s, const std::string& origin, const std::string& me) {
  const RealtimeReport r = apply_realtime(s, origin);
  if (!r.applied.empty()) log_info(me, "realtime: " + r.applied);
  for (const std::string& w : r.refused) log_warn(me, origin + ": " + w);
}

}  // namespace duet::rt
