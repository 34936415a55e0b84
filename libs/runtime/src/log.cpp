// SPDX-License-Identifier: Apache-2.0
#include "duet/rt/log.hpp"

#include <cstdio>
#include <ctime>
#include <mutex>

#include "duet/rt/clock.hpp"

namespace duet::rt {

void log(LogLevel level, const std::string& instance, const std::string& message) {
  static std::mutex m;
  const std::int64_t ns = wall_ns();
  const std::time_t s = static_cast<std::time_t>(ns / 1000000000);
  std::tm tm{};
  gmtime_r(&s, &tm);
  char t[32];
  std::strftime(t, sizeof t, "%Y-%m-%dT%H:%M:%S", &tm);
  static const char* names[] = {"DEBUG", "INFO", "WARN", "ERROR"};
  std::lock_guard<std::mutex> lock(m);
  std::fprintf(stderr, "%s.%03dZ %s %s: %s\n", t, static_cast<int>((ns / 1000000) % 1000), names[static_cast<int>(level)],
               instance.c_str(), message.c_str());
  std::fflush(stderr);
}

}  // namespace duet::rt
