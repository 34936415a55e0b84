// SPDX-License-Identifier: Apache-2.0
// LD_PRELOAD shim for the fault suite: steps this process's wall clock (CLOCK_REALTIME, gettimeofday, time) by the
// number of nanoseconds written in the file named by DUET_CLOCK_STEP_FILE (absent or unreadable file = 0), as a
// host whose clock was stepped by NTP or by hand would see it. The file is looked at every 10 ms at most;
// CLOCK_MONOTONIC is left alone, as the kernel leaves it.
#define _GNU_SOURCE
#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/time.h>
#include <time.h>

typedef int (*clock_gettime_fn)(clockid_t, struct timespec*);
static clock_gettime_fn real_clock_gettime;
static long long offset_ns;
static long long next_look_ns;

static long long offset(void) {
  struct timespec m;
  if (!real_clock_gettime) real_clock_gettime = (clock_gettime_fn)dlsym(RTLD_NEXT, "clock_gettime");
  real_clock_gettime(CLOCK_MONOTONIC, &m);
  const long long now = (long long)m.tv_sec * 1000000000LL + m.tv_nsec;
  if (now >= next_look_ns) {
    next_look_ns = now + 10000000LL;
    const char* path = getenv("DUET_CLOCK_STEP_FILE");
    long long v = 0;
    FILE* f = path ? fopen(path, "r") : NULL;
    if (f) {
      if (fscanf(f, "%lld", &v) != 1) v = 0;
      fclose(f);
    }
    __atomic_store_n(&offset_ns, v, __ATOMIC_RELAXED);
  }
  return __atomic_load_n(&offset_ns, __ATOMIC_RELAXED);
}

static void shift(struct timespec* t, long long by) {
  long long ns = (long long)t->tv_sec * 1000000000LL + t->tv_nsec + by;
  t->tv_sec = (time_t)(ns / 1000000000LL);
  t->tv_nsec = (long)(ns % 1000000000LL);
  if (t->tv_nsec < 0) t->tv_nsec += 1000000000L, t->tv_sec -= 1;
}

int clock_gettime(clockid_t id, struct timespec* t) {
  if (!real_clock_gettime) real_clock_gettime = (clock_gettime_fn)dlsym(RTLD_NEXT, "clock_gettime");
  const int r = real_clock_gettime(id, t);
  if (r == 0 && (id == CLOCK_REALTIME || id == CLOCK_REALTIME_COARSE)) shift(t, offset());
  return r;
}

int gettimeofday(struct timeval* tv, void* tz) {
  (void)tz;
  struct timespec t;
  const int r = clock_gettime(CLOCK_REALTIME, &t);
  if (r == 0 && tv) tv->tv_sec = t.tv_sec, tv->tv_usec = t.tv_nsec / 1000;
  return r;
}

time_t time(time_t* out) {
  struct timespec t;
  clock_gettime(CLOCK_REALTIME, &t);
  if (out) *out = t.tv_sec;
  return t.tv_sec;
}
