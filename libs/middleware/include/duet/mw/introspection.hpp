// SPDX-License-Identifier: Apache-2.0
#pragma once
// Field-by-field access to the value types (names as in the IDL), for printing, JSON and bit-exact dumps.
#include <bit>
#include <cmath>
#include <cstdio>
#include <string>
#include <type_traits>

#include "duet/mw/messages.hpp"

namespace duet::mw {

/// Calls f(name, field) for each field of T in IDL order.
#define DUET_VISIT_FIELD(f) fn(#f, v.f);
#define DUET_DEFINE_VISIT(T)                                \
  template <typename V, typename F>                         \
    requires std::is_same_v<std::remove_const_t<V>, T>      \
  void for_each_field(V& v, F&& fn) {                       \
    DUET_FIELDS_##T(DUET_VISIT_FIELD)                       \
  }
DUET_DEFINE_VISIT(DualQuaternion)
DUET_DEFINE_VISIT(Header)
DUET_DEFINE_VISIT(PrimitiveError)
DUET_DEFINE_VISIT(KinematicFrame)
DUET_DEFINE_VISIT(KinematicState)
DUET_DEFINE_VISIT(JointVelocityCommand)
DUET_DEFINE_VISIT(BaseOdometry)
DUET_DEFINE_VISIT(HumanState)
DUET_DEFINE_VISIT(FesCommand)
DUET_DEFINE_VISIT(TaskStatus)
DUET_DEFINE_VISIT(ComponentHealth)
DUET_DEFINE_VISIT(Wrench)
DUET_DEFINE_VISIT(TaskEvent)
#undef DUET_DEFINE_VISIT

template <typename T>
concept Struct = requires(const T& t) { for_each_field(t, [](const char*, const auto&) {}); };

namespace detail {
inline void json_string(std::string& out, const std::string& s) {
  out += '"';
  for (const unsigned char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (c < 0x20) {
          char b[8];
          std::snprintf(b, sizeof b, "\\u%04x", c);
          out += b;
        } else {
          out += static_cast<char>(c);
        }
    }
  }
  out += '"';
}
}  // namespace detail

/// JSON of one value; field names as in the IDL. Non-finite doubles are written as the strings "NaN",
/// "Infinity", "-Infinity" (as Protobuf's JSON does), so every line parses and pipes into jq.
template <typename T>
void append_json(std::string& out, const T& v) {
  if constexpr (std::is_same_v<T, double>) {
    if (std::isnan(v)) out += "\"NaN\"";
    else if (std::isinf(v)) out += v > 0 ? "\"Infinity\"" : "\"-Infinity\"";
    else {
      char b[32];
      std::snprintf(b, sizeof b, "%.17g", v);
      out += b;
    }
  } else if constexpr (std::is_same_v<T, bool>) {
    out += v ? "true" : "false";
  } else if constexpr (std::is_integral_v<T>) {
    out += std::to_string(v);
  } else if constexpr (std::is_same_v<T, std::string>) {
    detail::json_string(out, v);
  } else if constexpr (requires { v.begin(); v.size(); }) {
    out += '[';
    bool first = true;
    for (const auto& e : v) {
      if (!first) out += ',';
      first = false;
      append_json(out, e);
    }
    out += ']';
  } else {
    out += '{';
    bool first = true;
    for_each_field(v, [&](const char* name, const auto& f) {
      if (!first) out += ',';
      first = false;
      out += '"';
      out += name;
      out += "\":";
      append_json(out, f);
    });
    out += '}';
  }
}
template <typename T>
std::string to_json(const T& v) {
  std::string s;
  append_json(s, v);
  return s;
}

/// Exact text of a value: doubles as their 64-bit patterns, so two dumps are equal iff the values are
/// bit-identical (±0.0, NaN payloads and denormals included).
template <typename T>
void append_dump(std::string& out, const T& v) {
  if constexpr (std::is_same_v<T, double>) {
    char b[24];
    std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(std::bit_cast<std::uint64_t>(v)));
    out += b;
  } else if constexpr (std::is_same_v<T, bool> || std::is_integral_v<T>) {
    out += std::to_string(v);
  } else if constexpr (std::is_same_v<T, std::string>) {
    detail::json_string(out, v);
  } else if constexpr (requires { v.begin(); v.size(); }) {
    out += '[';
    for (const auto& e : v) {
      append_dump(out, e);
      out += ' ';
    }
    out += ']';
  } else {
    out += '{';
    for_each_field(v, [&](const char* name, const auto& f) {
      out += name;
      out += '=';
      append_dump(out, f);
      out += ' ';
    });
    out += '}';
  }
}
template <typename T>
std::string dump(const T& v) {
  std::string s;
  append_dump(s, v);
  return s;
}

}  // namespace duet::mw
