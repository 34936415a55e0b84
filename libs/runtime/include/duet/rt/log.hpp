// SPDX-License-Identifier: Apache-2.0
#pragma once
// Structured logging: one line per event on stderr, `<UTC time> <LEVEL> <instance>: <message> key=value ...`,
// so that `duet launch` can prefix and forward it and tools can grep it. Not for the 1 kHz path: log there
// only on state changes (and rate-limit repeated ones).
#include <string>

namespace duet::rt {

enum class LogLevel { kDebug, kInfo, kWarn, kError };

void log(LogLevel level, const std::string& instance, const std::string& message);
inline void log_info(const std::string& i, const std::string& m) { log(LogLevel::kInfo, i, m); }
inline void log_warn(const std::string& i, const std::string& m) { log(LogLevel::kWarn, i, m); }
inline void log_error(const std::string& i, const std::string& m) { log(LogLevel::kError, i, m); }

}  // namespace duet::rt
