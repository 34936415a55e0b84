// SPDX-License-Identifier: Apache-2.0
#pragma once
// Cyclone DDS 0.10 (every release, 0.10.2-0.10.5) creates a shared-memory reader in two steps a callback can run
// between: dds_create_reader attaches the new iceoryx subscriber to the domain's listener thread
// (iox_listener_attach_subscriber_event_with_context_data), and only afterwards sets the context — monitor and
// parent reader — that the subscriber's callback dereferences. A chunk queued for the subscriber in between (its
// publisher runs, RouDi connects the two, the creating thread is preempted) runs the callback with a NULL context on
// the listener thread, and the process dies (SIGSEGV in shm_subscriber_callback; docs/dds.md, "Shared memory").
//
// The guard closes that window without changing Cyclone: Duet defines the iceoryx attach call itself
// (shm_callback_guard.cpp), so that libddsc's call reaches it (symbol interposition: a program's own definition
// comes first); it registers, in place of Cyclone's callback, one that waits until the context is set — the
// creating thread sets it right after the attach returns — and then calls Cyclone's. Other callers' callbacks are
// passed through untouched. The header has no vendor types, so that a test can include it.
#include <cstdint>

namespace duet::mw::backends {

struct ShmCallbackGuardCounts {
  std::uint64_t attached{0};  ///< Cyclone's shared-memory subscribers whose callback goes through the guard
  std::uint64_t waited{0};    ///< callbacks that found their reader's context not yet set, and waited for it
  std::uint64_t gave_up{0};   ///< ... and still not set after the wait's bound: returned without reading (the
                              ///< chunks stay queued for the next callback)
};

/// Whether libddsc's attach calls resolve to the guard in this process (true for a program that links duet::mw;
/// a shared object built with hidden symbols would not interpose).
bool shm_callback_guard_installed();
ShmCallbackGuardCounts shm_callback_guard_counts();

/// The guarded callback's logic (exposed for tests): waits (up to `max_wait_ns`) until the Cyclone context behind
/// `context` (an iox_sub_context_t) has its monitor and parent reader, then calls `cyclone(subscriber, context)`;
/// false when it gave up.
bool call_when_context_set(void (*cyclone)(void*, void*), void* subscriber, void* context, std::int64_t max_wait_ns);

}  // namespace duet::mw::backends
