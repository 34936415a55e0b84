// SPDX-License-Identifier: Apache-2.0
// glibc lets an executable interpose malloc & co.; we forward to the __libc_* entry points and count.
#include <execinfo.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "duet/testing/alloc_counter.hpp"

extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);
}

namespace {
std::atomic<std::size_t> g_count{0};
// Per-thread count: a scope must not charge the calling thread with allocations of the middleware's own
// threads. Plain thread_local integers need no allocation (static TLS model in an executable).
thread_local std::size_t t_count = 0;
thread_local bool t_trace = false;
inline void count() {
  g_count.fetch_add(1, std::memory_order_relaxed);
  ++t_count;
  if (t_trace) {  // print who allocates (diagnostics only); no recursion while printing
    t_trace = false;
    void* frames[24];
    const int n = backtrace(frames, 24);
    backtrace_symbols_fd(frames, n, 2);
    write(2, "----\n", 5);
    t_trace = true;
  }
}
}  // namespace

namespace duet::testing {
std::size_t allocation_count() { return g_count.load(std::memory_order_relaxed); }
std::size_t thread_allocation_count() { return t_count; }
void trace_allocations(bool on) { t_trace = on; }
}  // namespace duet::testing

extern "C" {
void* malloc(std::size_t n) {
  count();
  return __libc_malloc(n);
}
void* calloc(std::size_t a, std::size_t b) {
  count();
  return __libc_calloc(a, b);
}
void* realloc(void* p, std::size_t n) {
  count();
  return __libc_realloc(p, n);
}
void* aligned_alloc(std::size_t a, std::size_t n) {
  count();
  return __libc_memalign(a, n);
}
int posix_memalign(void** out, std::size_t a, std::size_t n) {
  count();
  *out = __libc_memalign(a, n);
  return *out ? 0 : 12;
}
void free(void* p) { __libc_free(p); }
}

void* operator new(std::size_t n) {
  void* p = malloc(n == 0 ? 1 : n);
  if (!p) throw std::bad_alloc();
  return p;
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { free(p); }
void operator delete[](void* p) noexcept { free(p); }
void operator delete(void* p, std::size_t) noexcept { free(p); }
void operator delete[](void* p, std::size_t) noexcept { free(p); }
