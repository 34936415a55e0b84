// SPDX-License-Identifier: Apache-2.0
#pragma once
// Plain CDR (XCDR1) of Duet's @final types, little endian, with the 4-byte encapsulation header — the bytes both
// vendors put on the wire (docs/dds-vendors.md §1). Used where a recording is read without a DDS vendor (`duet bag
// export`, replay on Cyclone DDS 0.10, which has no public API to write raw bytes on a typed writer) and by tests
// that check a vendor's bytes. The field walk is the same as the backends' converters (DUET_FIELDS_*).
#include <array>
#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

#include "duet/mw/introspection.hpp"

namespace duet::mw {

namespace detail {

struct CdrWriter {
  std::vector<std::uint8_t>& out;
  void align(std::size_t a) {
    const std::size_t off = out.size() - 4;  // alignment is relative to the body, after the header
    out.resize(out.size() + (a - off % a) % a, 0);
  }
  template <typename T>
  void put(const T& v) {
    if constexpr (std::is_same_v<T, bool>) {
      out.push_back(v ? 1 : 0);
    } else if constexpr (std::is_arithmetic_v<T>) {
      align(sizeof(T));
      const std::size_t at = out.size();
      out.resize(at + sizeof(T));
      std::memcpy(out.data() + at, &v, sizeof(T));
    } else if constexpr (std::is_same_v<T, std::string>) {
      put(static_cast<std::uint32_t>(v.size() + 1));
      out.insert(out.end(), v.begin(), v.end());
      out.push_back(0);
    } else if constexpr (requires { v.begin(); v.size(); }) {
      put(static_cast<std::uint32_t>(v.size()));
      for (const auto& e : v) put(e);
    } else {
      for_each_field(v, [&](const char*, const auto& f) { put(f); });
    }
  }
};

struct CdrReader {
  const std::uint8_t* data;
  std::size_t size, off{4};
  std::string error;  // first failure: the field path and what went wrong
  // The path to the current field, kept as names and indices and spelled out only on failure (decoding is a hot
  // path: replay on Cyclone DDS, export).
  struct Step {
    const char* name;  // nullptr for a sequence element
    std::uint32_t index;
  };
  std::array<Step, 16> path{};
  std::size_t depth{0};
  bool fail(const std::string& what) {
    if (!error.empty()) return false;
    for (std::size_t i = 0; i < depth; ++i) {
      if (path[i].name) error += (error.empty() ? "" : ".") + std::string(path[i].name);
      else error += "[" + std::to_string(path[i].index) + "]";
    }
    error = (error.empty() ? std::string("sample") : error) + ": " + what + " at byte " + std::to_string(off);
    return false;
  }
  bool push(Step st) {
    if (depth == path.size()) return fail("nested too deep");
    path[depth++] = st;
    return true;
  }
  bool align(std::size_t a) {
    off += (a - (off - 4) % a) % a;
    return off <= size || fail("truncated");
  }
  template <typename T>
  bool get(T& v) {
    if (!error.empty()) return false;
    if constexpr (std::is_same_v<T, bool>) {
      if (off + 1 > size) return fail("truncated");
      if (data[off] > 1) return fail("boolean byte " + std::to_string(data[off]) + ", expected 0 or 1");
      v = data[off++] != 0;
      return true;
    } else if constexpr (std::is_arithmetic_v<T>) {
      if (!align(sizeof(T)) || off + sizeof(T) > size) return fail("truncated");
      std::memcpy(&v, data + off, sizeof(T));
      off += sizeof(T);
      return true;
    } else if constexpr (std::is_same_v<T, std::string>) {
      std::uint32_t n = 0;
      if (!get(n)) return false;
      if (n == 0 || off + n > size) return fail("string length " + std::to_string(n) + " exceeds the sample");
      if (data[off + n - 1] != 0) return fail("string not NUL-terminated");
      v.assign(reinterpret_cast<const char*>(data + off), n - 1);
      off += n;
      return true;
    } else if constexpr (requires { v.begin(); v.size(); v.resize(0); }) {
      std::uint32_t n = 0;
      if (!get(n)) return false;
      if (n > size - off) return fail("sequence length " + std::to_string(n) + " exceeds the sample");
      v.resize(n);
      if (!push({nullptr, 0})) return false;
      for (std::uint32_t i = 0; i < n; ++i) {
        path[depth - 1].index = i;
        if (!get(v[i])) return false;
      }
      --depth;
      return true;
    } else {
      if (!push({nullptr, 0})) return false;
      for_each_field(v, [&](const char* name, auto& f) {
        if (!error.empty()) return;
        path[depth - 1] = {name, 0};
        get(f);
      });
      --depth;
      return error.empty();
    }
  }
};

}  // namespace detail

/// Serializes `v` (header 00 01 00 00, then the body) into `out` (replaced).
template <typename T>
void cdr_encode(const T& v, std::vector<std::uint8_t>& out) {
  out.assign({0x00, 0x01, 0x00, 0x00});
  detail::CdrWriter w{out};
  w.put(v);
}

/// Deserializes `bytes` into `v`; returns an empty string, or what is wrong (field path, byte offset). Trailing
/// padding (up to 3 bytes, as some vendors send) is accepted; more is an error.
template <typename T>
std::string cdr_decode(const std::uint8_t* bytes, std::size_t size, T& v) {
  if (size < 4) return "sample of " + std::to_string(size) + " bytes: shorter than the encapsulation header";
  if (bytes[0] != 0x00 || bytes[1] != 0x01)
    return "encapsulation " + std::to_string(bytes[0]) + " " + std::to_string(bytes[1]) + ": expected 0 1 (plain CDR, little endian)";
  detail::CdrReader r{bytes, size, 4, {}, {}, 0};
  if (!r.get(v)) return r.error;
  if (size - r.off > 3) return std::to_string(size - r.off) + " bytes left after the sample";
  return {};
}

}  // namespace duet::mw
