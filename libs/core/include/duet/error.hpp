// SPDX-License-Identifier: Apache-2.0
#pragma once
// The two tiers of checks (docs/architecture.md):
//  - DUET_DEMAND / DUET_ASSERT: broken invariants (bugs). DEMAND always aborts with file:line, ASSERT
//    only in debug builds.
//  - duet::Error subclasses: bad input at a boundary (config, model, CLI, wire). Messages name the path,
//    the value received and what was expected.
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <string>

namespace duet {

/// Base of every error Duet throws at a boundary.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
/// Malformed or out-of-range configuration (YAML files validated against proto/ schemas).
class ConfigError : public Error {
 public:
  using Error::Error;
};
/// A robot model that cannot be built (bad D-H table, URDF without the named links, non-unit frame).
class ModelError : public Error {
 public:
  using Error::Error;
};
/// Bad arguments to a public math function checked at the boundary (wrong sizes, NaN, non-unit input).
class ArgumentError : public Error {
 public:
  using Error::Error;
};

namespace detail {
[[noreturn]] inline void demand_failed(const char* cond, const char* file, int line) {
  std::fprintf(stderr, "duet: internal invariant violated: %s at %s:%d\n", cond, file, line);
  std::abort();
}
template <typename... Ts>
std::string concat(const Ts&... parts) {
  std::ostringstream s;
  s.precision(17);
  (s << ... << parts);
  return s.str();
}
}  // namespace detail
}  // namespace duet

#define DUET_DEMAND(cond) \
  ((cond) ? static_cast<void>(0) : ::duet::detail::demand_failed(#cond, __FILE__, __LINE__))
#ifdef NDEBUG
#define DUET_ASSERT(cond) static_cast<void>(0)
#else
#define DUET_ASSERT(cond) DUET_DEMAND(cond)
#endif
/// Throws `ExceptionType` built from the streamed message parts unless `cond` holds.
#define DUET_THROW_UNLESS(ExceptionType, cond, ...) \
  do {                                              \
    if (!(cond)) throw ExceptionType(::duet::detail::concat(__VA_ARGS__)); \
  } while (false)
