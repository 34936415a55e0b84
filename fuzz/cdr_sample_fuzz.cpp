// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: any bytes as a serialized sample of each Duet type (what arrives on the wire or from a
// recording). Decoding must fail cleanly or give a value that check_sample judges without crashing; a value that
// decodes is encoded again and must decode to the same value. Built by scripts/fuzz.
#include <cstdint>
#include <vector>

#include "duet/mw/cdr.hpp"
#include "duet/mw/cdr_size.hpp"
#include "duet/mw/sample_check.hpp"

namespace {
template <typename T>
void one(const std::uint8_t* data, std::size_t size) {
  T v{};
  if (!duet::mw::cdr_decode(data, size, v).empty()) return;
  if constexpr (requires { duet::mw::check_sample(v); }) (void)duet::mw::check_sample(v).ok();
  std::vector<std::uint8_t> again;
  duet::mw::cdr_encode(v, again);
  T w{};
  if (!duet::mw::cdr_decode(again.data(), again.size(), w).empty()) __builtin_trap();
  // Bit-exact comparison is not possible for NaN payloads (NaN != NaN); compare the bytes instead.
  std::vector<std::uint8_t> third;
  duet::mw::cdr_encode(w, third);
  if (third != again) __builtin_trap();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  one<duet::mw::KinematicState>(data, size);
  one<duet::mw::JointVelocityCommand>(data, size);
  one<duet::mw::BaseOdometry>(data, size);
  one<duet::mw::HumanState>(data, size);
  one<duet::mw::FesCommand>(data, size);
  one<duet::mw::TaskStatus>(data, size);
  one<duet::mw::ComponentHealth>(data, size);
  one<duet::mw::Wrench>(data, size);
  one<duet::mw::TaskEvent>(data, size);
  return 0;
}
