// SPDX-License-Identifier: Apache-2.0
// The iceoryx attach call, defined here so that Cyclone's shared-memory readers get a callback that waits for
// their context (shm_callback_guard.hpp says why). The real call is the next definition in lookup order
// (dlsym RTLD_NEXT: libiceoryx_binding_c).
#include "shm_callback_guard.hpp"

#include <dlfcn.h>

// The iceoryx C binding's headers declare C functions without extern "C" when read as C++ (its own sources wrap
// them so); the guard defines one of them, with C linkage, so they are read the same way here.
extern "C" {
#include <iceoryx_binding_c/chunk.h>
#include <iceoryx_binding_c/config.h>
#include <iceoryx_binding_c/listener.h>
#include <iceoryx_binding_c/publisher.h>
#include <iceoryx_binding_c/subscriber.h>
}
#include <dds/ddsi/ddsi_shm_transport.h>  // iox_sub_context_t: Debian's libddsc's own layout

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <thread>

namespace duet::mw::backends {
namespace {

using Callback = void (*)(iox_sub_t, void*);
using Attach = iox_ListenerResult (*)(iox_listener_t, iox_sub_t, iox_SubscriberEvent, Callback, void*);

constexpr std::int64_t kMaxWaitNs = 1'000'000'000;  // the creating thread sets the context microseconds after

std::atomic<Callback> g_cyclone{nullptr};  // Cyclone's one shared-memory callback (shm_subscriber_callback)
std::atomic<std::uint64_t> g_attached{0}, g_waited{0}, g_gave_up{0};

// Whether `cb` is code of libddsc: only Cyclone's callback gets Cyclone's context, so only it is wrapped.
bool in_libddsc(Callback cb) {
  Dl_info info{};
  return dladdr(reinterpret_cast<void*>(cb), &info) != 0 && info.dli_fname && std::strstr(info.dli_fname, "libddsc") != nullptr;
}

bool context_set(const iox_sub_context_t* c) {
  return __atomic_load_n(&c->monitor, __ATOMIC_ACQUIRE) != nullptr && __atomic_load_n(&c->parent_reader, __ATOMIC_ACQUIRE) != nullptr;
}

// Until the context is set (true), or `max_wait_ns` passed (false). Either is said on stderr: it is the moment that
// crashed the process before the guard, and rare (none in 10 500 creations beside a 10 kHz stream here).
bool wait_for_context(const iox_sub_context_t* c, std::int64_t max_wait_ns) {
  if (context_set(c)) return true;
  g_waited.fetch_add(1, std::memory_order_relaxed);
  const auto t0 = std::chrono::steady_clock::now();
  const auto end = t0 + std::chrono::nanoseconds(max_wait_ns);
  for (int spins = 0; !context_set(c); ++spins) {
    if (std::chrono::steady_clock::now() >= end) {
      g_gave_up.fetch_add(1, std::memory_order_relaxed);
      std::fprintf(stderr, "cyclonedds: a shared-memory callback came for a reader still being created, whose context "
                           "was not set within %.0f ms: left unread, its samples wait for the next one (docs/dds.md)\n",
                   static_cast<double>(max_wait_ns) * 1e-6);
      return false;
    }
    // A preempted creating thread needs this CPU more than a spinning one does.
    if (spins < 100) std::this_thread::yield();
    else std::this_thread::sleep_for(std::chrono::microseconds(50));
  }
  std::fprintf(stderr, "cyclonedds: a shared-memory callback came for a reader still being created; held %.0f us until "
                       "its context was set (Cyclone 0.10's reader-creation race, which crashed the process before; "
                       "docs/dds.md)\n",
               std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
  return true;
}

void guarded(iox_sub_t subscriber, void* context) {
  if (wait_for_context(static_cast<const iox_sub_context_t*>(context), kMaxWaitNs))
    g_cyclone.load(std::memory_order_acquire)(subscriber, context);
}

Attach real_attach() {
  static const Attach real = reinterpret_cast<Attach>(dlsym(RTLD_NEXT, "iox_listener_attach_subscriber_event_with_context_data"));
  return real;
}

}  // namespace

bool call_when_context_set(void (*cyclone)(void*, void*), void* subscriber, void* context, std::int64_t max_wait_ns) {
  if (!wait_for_context(static_cast<const iox_sub_context_t*>(context), max_wait_ns)) return false;
  cyclone(subscriber, context);
  return true;
}

bool shm_callback_guard_installed() {
  return dlsym(RTLD_DEFAULT, "iox_listener_attach_subscriber_event_with_context_data") ==
         reinterpret_cast<void*>(&iox_listener_attach_subscriber_event_with_context_data);
}

ShmCallbackGuardCounts shm_callback_guard_counts() {
  return {g_attached.load(), g_waited.load(), g_gave_up.load()};
}

}  // namespace duet::mw::backends

extern "C" iox_ListenerResult iox_listener_attach_subscriber_event_with_context_data(iox_listener_t const self,
                                                                                     iox_sub_t const subscriber,
                                                                                     const iox_SubscriberEvent event,
                                                                                     void (*callback)(iox_sub_t, void*),
                                                                                     void* const contextData) {
  using namespace duet::mw::backends;
  const Attach real = real_attach();
  if (!real) return ListenerResult_UNDEFINED_ERROR;  // no iceoryx binding loaded: nothing could be attached anyway
  if (!callback || !in_libddsc(callback)) return real(self, subscriber, event, callback, contextData);
  g_cyclone.store(callback, std::memory_order_release);  // one static function in libddsc: the same every time
  g_attached.fetch_add(1, std::memory_order_relaxed);
  return real(self, subscriber, event, &guarded, contextData);
}
