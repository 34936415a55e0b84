// SPDX-License-Identifier: Apache-2.0
#pragma once
// Little-endian field access for device protocols. Every read is bounds-checked: a reader that runs past its
// buffer stops and reports it (ok() false) instead of reading memory it was not given — a truncated datagram is
// an error, never undefined behaviour. No allocation.
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>

namespace duet::dev {

class ByteReader {
 public:
  ByteReader(const std::uint8_t* data, std::size_t size) : p_(data), n_(size) {}
  template <typename T>
  T get() {
    T v{};
    if (!ok_ || n_ - pos_ < sizeof(T)) {
      ok_ = false;
      return v;
    }
    std::memcpy(&v, p_ + pos_, sizeof(T));  // the protocols are little-endian, as is every host Duet builds for
    static_assert(std::endian::native == std::endian::little);
    pos_ += sizeof(T);
    return v;
  }
  /// One field of a layout function (see fri.cpp): the same description reads and writes a message.
  template <typename T>
  void operator()(T& v) { v = get<T>(); }
  template <typename T, std::size_t N>
  void operator()(T (&a)[N]) {
    for (auto& v : a) (*this)(v);
  }
  /// Skips n bytes (fails past the end).
  void skip(std::size_t n) {
    if (!ok_ || n_ - pos_ < n) {
      ok_ = false;
      return;
    }
    pos_ += n;
  }
  /// A NUL-terminated string of at most `max` bytes including the NUL; returns its length (0 on failure).
  std::size_t skip_cstring(std::size_t max) {
    for (std::size_t i = 0; ok_ && i < max && pos_ + i < n_; ++i)
      if (p_[pos_ + i] == 0) {
        pos_ += i + 1;
        return i;
      }
    ok_ = false;
    return 0;
  }
  bool ok() const { return ok_; }
  std::size_t position() const { return pos_; }
  std::size_t remaining() const { return ok_ ? n_ - pos_ : 0; }

 private:
  const std::uint8_t* p_;
  std::size_t n_, pos_{0};
  bool ok_{true};
};

class ByteWriter {
 public:
  ByteWriter(std::uint8_t* data, std::size_t capacity) : p_(data), n_(capacity) {}
  template <typename T>
  void put(T v) {
    if (!ok_ || n_ - pos_ < sizeof(T)) {
      ok_ = false;
      return;
    }
    std::memcpy(p_ + pos_, &v, sizeof(T));
    pos_ += sizeof(T);
  }
  template <typename T>
  void operator()(const T& v) { put(v); }
  template <typename T, std::size_t N>
  void operator()(const T (&a)[N]) {
    for (const auto& v : a) put(v);
  }
  void bytes(const void* src, std::size_t n) {
    if (!ok_ || n_ - pos_ < n) {
      ok_ = false;
      return;
    }
    std::memcpy(p_ + pos_, src, n);
    pos_ += n;
  }
  bool ok() const { return ok_; }
  std::size_t position() const { return pos_; }
  std::uint8_t* at(std::size_t offset) { return p_ + offset; }

 private:
  std::uint8_t* p_;
  std::size_t n_, pos_{0};
  bool ok_{true};
};

}  // namespace duet::dev
