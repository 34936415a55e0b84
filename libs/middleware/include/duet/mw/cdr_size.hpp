// SPDX-License-Identifier: Apache-2.0
#pragma once
// Size of a sample as it travels on the wire: XCDR1 (plain CDR) of an @final type plus the 4-byte
// encapsulation header — what both vendors send for Duet's types (docs/dds-vendors.md §2). Used by `duet topic bw`.
#include <cstddef>
#include <string>
#include <type_traits>
#include <vector>

#include "duet/mw/introspection.hpp"

namespace duet::mw {

namespace detail {
inline std::size_t align(std::size_t off, std::size_t a) { return (off + a - 1) / a * a; }

template <typename T>
std::size_t cdr_add(std::size_t off, const T& v) {
  if constexpr (std::is_same_v<T, bool>) {
    return off + 1;
  } else if constexpr (std::is_arithmetic_v<T>) {
    return align(off, sizeof(T)) + sizeof(T);
  } else if constexpr (std::is_same_v<T, std::string>) {
    return align(off, 4) + 4 + v.size() + 1;
  } else if constexpr (requires { v.begin(); v.size(); }) {
    off = align(off, 4) + 4;
    for (const auto& e : v) off = cdr_add(off, e);
    return off;
  } else {
    for_each_field(v, [&](const char*, const auto& f) { off = cdr_add(off, f); });
    return off;
  }
}
}  // namespace detail

/// Serialized size in bytes, encapsulation header included.
template <typename T>
std::size_t cdr_size(const T& v) {
  return 4 + detail::cdr_add(0, v);
}

/// Calls f.template operator()<T>() with the value type of `id`.
template <typename F>
decltype(auto) with_type(TypeId id, F&& f) {
  switch (id) {
    case TypeId::kKinematicState: return f.template operator()<KinematicState>();
    case TypeId::kJointVelocityCommand: return f.template operator()<JointVelocityCommand>();
    case TypeId::kBaseOdometry: return f.template operator()<BaseOdometry>();
    case TypeId::kHumanState: return f.template operator()<HumanState>();
    case TypeId::kFesCommand: return f.template operator()<FesCommand>();
    case TypeId::kTaskStatus: return f.template operator()<TaskStatus>();
    case TypeId::kComponentHealth: return f.template operator()<ComponentHealth>();
    case TypeId::kWrench: return f.template operator()<Wrench>();
    case TypeId::kTaskEvent: return f.template operator()<TaskEvent>();
  }
  return f.template operator()<KinematicState>();
}

}  // namespace duet::mw
