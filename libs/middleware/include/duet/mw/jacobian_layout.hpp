// SPDX-License-Identifier: Apache-2.0
#pragma once
// The layout of KinematicState::jacobian on the wire: the 8 × n pose Jacobian row-major, element (r, c) at
// r·n + c (idl/duet/msg/duet_msgs.idl). Every writer and reader goes through these two functions.
#include <cstddef>
#include <vector>

#include "duet/dq/types.hpp"

namespace duet::mw {

/// Writes J (8 × n) into `out`, which must already hold 8·n numbers (no allocation in a publisher's loop).
inline void pack_jacobian(const Jacobian8& J, std::vector<double>& out) {
  const int n = static_cast<int>(J.cols());
  for (int r = 0; r < 8; ++r)
    for (int c = 0; c < n; ++c) out[static_cast<std::size_t>(r * n + c)] = J(r, c);
}

/// Reads the 8 × n Jacobian of `in` (8·n numbers, checked on the way in by check_sample) into J.
inline void unpack_jacobian(const std::vector<double>& in, int n, Jacobian8& J) {
  J.resize(8, n);
  for (int r = 0; r < 8; ++r)
    for (int c = 0; c < n; ++c) J(r, c) = in[static_cast<std::size_t>(r * n + c)];
}

}  // namespace duet::mw
