// SPDX-License-Identifier: Apache-2.0
#include "duet/kin/coupled_chain.hpp"

#include <array>

#include "duet/error.hpp"

namespace duet::kin {

using dq::DualQuaternion;

namespace {
constexpr std::size_t kMaxBlocks = 16;
}

void compose_chain(std::span<const SubsystemBlock> blocks, int total_dof, DualQuaternion& x, Jacobian8& J,
                   const DualQuaternion& tip) {
  DUET_THROW_UNLESS(ArgumentError, total_dof >= 0 && total_dof <= kMaxBodyDof, "compose_chain: total_dof ",
                    total_dof, " outside [0, ", kMaxBodyDof, "]");
  DUET_THROW_UNLESS(ArgumentError, blocks.size() <= kMaxBlocks, "compose_chain: ", blocks.size(),
                    " blocks, at most ", kMaxBlocks);
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    const SubsystemBlock& b = blocks[i];
    const int n = b.J ? static_cast<int>(b.J->cols()) : 0;
    DUET_THROW_UNLESS(ArgumentError, b.column >= 0 && b.column + n <= total_dof, "compose_chain: block ", i,
                      " occupies columns [", b.column, ", ", b.column + n, ") outside [0, ", total_dof, ")");
  }
  // prefix[i] = x_{i−1}^0 m_i (pose of block i's frame); suffix[i] = x_i … x_k tip after block i's motion.
  std::array<DualQuaternion, kMaxBlocks> prefix;
  DualQuaternion acc = DualQuaternion::identity();
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    prefix[i] = acc * blocks[i].mount;
    acc = prefix[i] * blocks[i].x;
  }
  x = acc * tip;
  J.setZero(8, total_dof);
  DualQuaternion suffix = tip;
  for (std::size_t k = blocks.size(); k-- > 0;) {
    const SubsystemBlock& b = blocks[k];
    if (b.J != nullptr) {
      // L_k = H⁺(prefix_k) H⁻(suffix_k) J_k: column by column, prefix · col · suffix.
      for (int c = 0; c < b.J->cols(); ++c) {
        const DualQuaternion col = DualQuaternion::from_vec8(b.J->col(c));
        J.col(b.column + c) = (prefix[k] * col * suffix).vec8();
      }
    }
    suffix = b.mount * b.x * suffix;
  }
}

}  // namespace duet::kin
