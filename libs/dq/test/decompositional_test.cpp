// SPDX-License-Identifier: Apache-2.0
#include "duet/dq/decompositional.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <numbers>

#include "duet/testing/compare.hpp"
#include "duet/testing/random.hpp"

namespace duet::dq {
namespace {

using duet::testing::compare_dq;
using duet::testing::compare_matrices;
constexpr double kPi = std::numbers::pi;

// Example 2.4 / figure 15: h1 = translation a1 along y, then rotation π/2 about z;
// h2 = translation a2 along y, then rotation π/2 about x.
struct Fig15 {
  double a1 = 0.7, a2 = 0.4;
  DualQuaternion h1 = from_rotation_translation(rotation(kPi / 2, {0, 0, 1}), Quaternion::pure({0, a1, 0}));
  DualQuaternion h2 = from_rotation_translation(rotation(kPi / 2, {1, 0, 0}), Quaternion::pure({0, a2, 0}));
};

TEST(Decompositional, TplusExtractsTheTranslation_Def2_16) {
  const Fig15 f;
  EXPECT_TRUE(compare_dq(tplus(f.h1), from_translation(Vector3d(0, f.a1, 0)), 1e-15));
}

TEST(Decompositional, StandardProductOfExample2_4) {
  // Fig. 15a: h2's translation is taken in F1, which is rotated by π/2 about z: y1 = −x0.
  const Fig15 f;
  const DualQuaternion h = f.h1 * f.h2;
  EXPECT_TRUE(compare_matrices(translation(h).vec3(), Vector3d(-f.a2, f.a1, 0), 1e-15));
  EXPECT_TRUE(compare_matrices(h.p.vec4(), (f.h1.p * f.h2.p).vec4(), 0.0));
}

TEST(Decompositional, DecompositionalProductOfExample2_5) {
  // Fig. 15b: the translations add in F0 and the rotation r2 is applied in a frame aligned with F0.
  const Fig15 f;
  const DualQuaternion h = dec_mul(f.h1, f.h2);
  EXPECT_TRUE(compare_matrices(translation(h).vec3(), Vector3d(0, f.a1 + f.a2, 0), 1e-15));
  EXPECT_TRUE(compare_matrices(h.p.vec4(), (f.h2.p * f.h1.p).vec4(), 1e-15));
  EXPECT_TRUE(is_unit(h));
}

TEST(Decompositional, EquivalentForm_Eq2_16_Example2_6) {
  // h1 ⊗ h2 = t⁺(h1) h2 P(h1): h2 acts on a frame at F1's position aligned with F0.
  duet::testing::Rng rng;
  SCOPED_TRACE(rng.describe());
  for (int i = 0; i < 300; ++i) {
    const DualQuaternion h1 = rng.unit_dual_quaternion(), h2 = rng.unit_dual_quaternion();
    EXPECT_TRUE(compare_dq(dec_mul(h1, h2), tplus(h1) * h2 * dq_of(h1.p), 1e-13));
  }
}

TEST(Decompositional, HomogeneousMatrixForm_Corollary2_1) {
  // T1 ⊗ T2 = [R2 R1, p1 + p2].
  duet::testing::Rng rng;
  SCOPED_TRACE(rng.describe());
  for (int i = 0; i < 300; ++i) {
    const DualQuaternion h1 = rng.unit_dual_quaternion(), h2 = rng.unit_dual_quaternion();
    const auto R = [](const Quaternion& q) { return Eigen::Quaterniond(q.w, q.x, q.y, q.z).toRotationMatrix(); };
    const DualQuaternion h3 = dec_mul(h1, h2);
    EXPECT_TRUE(compare_matrices(R(h3.p), R(h2.p) * R(h1.p), 1e-13));
    EXPECT_TRUE(compare_matrices(translation(h3).vec3(), translation(h1).vec3() + translation(h2).vec3(), 1e-13));
  }
}

TEST(Decompositional, FactsA10ToA13) {
  duet::testing::Rng rng;
  SCOPED_TRACE(rng.describe());
  int distinct = 0;
  for (int i = 0; i < 300; ++i) {
    const DualQuaternion h1 = rng.unit_dual_quaternion(), h2 = rng.unit_dual_quaternion(),
                         h3 = rng.unit_dual_quaternion();
    // A.10: ⊗ binds tighter: h1 h2 ⊗ h3 means h1 (h2 ⊗ h3), which differs from (h1 h2) ⊗ h3.
    if (!compare_dq(h1 * dec_mul(h2, h3), dec_mul(h1 * h2, h3), 1e-6)) ++distinct;
    // A.11: associativity.
    EXPECT_TRUE(compare_dq(dec_mul(dec_mul(h1, h2), h3), dec_mul(h1, dec_mul(h2, h3)), 1e-13));
    // A.12: identity.
    EXPECT_TRUE(compare_dq(dec_mul(h1, DualQuaternion::identity()), h1, 1e-14));
    EXPECT_TRUE(compare_dq(dec_mul(DualQuaternion::identity(), h1), h1, 1e-14));
    // A.13: pure translations commute under ⊗ and equal the standard product on the left.
    const DualQuaternion t = tplus(h1);
    EXPECT_TRUE(compare_dq(dec_mul(t, h2), dec_mul(h2, t), 1e-13));
    EXPECT_TRUE(compare_dq(dec_mul(t, h2), t * h2, 1e-13));
  }
  EXPECT_GT(distinct, 290);  // the two groupings really are different operations
}

TEST(Decompositional, SequenceIsOneDecomposedMovement_Prop2_3) {
  duet::testing::Rng rng;
  SCOPED_TRACE(rng.describe());
  const DualQuaternion h1 = rng.unit_dual_quaternion(), h2 = rng.unit_dual_quaternion(),
                       h3 = rng.unit_dual_quaternion();
  const DualQuaternion lhs = dec_mul(dec_mul(h1, h2), h3);
  const DualQuaternion rhs = tplus(h3) * tplus(h2) * tplus(h1) * dq_of(h3.p * h2.p * h1.p);
  EXPECT_TRUE(compare_dq(lhs, rhs, 1e-13));
}

TEST(Decompositional, InverseUnderDecompositionalProduct_Prop2_4) {
  duet::testing::Rng rng;
  SCOPED_TRACE(rng.describe());
  for (int i = 0; i < 300; ++i) {
    const DualQuaternion h = rng.unit_dual_quaternion(2.0);
    EXPECT_TRUE(compare_dq(dec_mul(dec_inverse(h), h), DualQuaternion::identity(), 1e-13));
    EXPECT_TRUE(compare_dq(dec_mul(h, dec_inverse(h)), DualQuaternion::identity(), 1e-13));
  }
}

TEST(Decompositional, FrameInTheBoxIsInvariantToTheInnerFrame_Fig16) {
  // Two ⊗ moves of a box: the box pose depends only on the moves, whatever inner frame rides in it; the
  // inner frame follows rigidly (x_inner = x_box c, c constant).
  duet::testing::Rng rng;
  SCOPED_TRACE(rng.describe());
  const DualQuaternion box0 = from_translation(Vector3d(0.3, 0.1, 0.0));  // aligned with the base
  const DualQuaternion m1 = rng.unit_dual_quaternion(), m2 = rng.unit_dual_quaternion();
  const DualQuaternion box2 = dec_mul(dec_mul(box0, m1), m2);
  EXPECT_TRUE(compare_matrices(translation(box2).vec3(),
                               translation(box0).vec3() + translation(m1).vec3() + translation(m2).vec3(), 1e-13));
  EXPECT_TRUE(compare_matrices(box2.p.vec4(), (m2.p * m1.p).vec4(), 1e-13));
  // Moving any frame by ⊗ gives the same position change and the same rotation about the base axes.
  for (int i = 0; i < 50; ++i) {
    const DualQuaternion inner = set_rotation(box0, rng.unit_quaternion());
    const DualQuaternion moved = dec_mul(inner, m1);
    EXPECT_TRUE(compare_matrices(translation(moved).vec3(), translation(box2 * conj(box2) * box0).vec3() +
                                                                translation(m1).vec3(), 1e-13));
    EXPECT_TRUE(compare_matrices(moved.p.vec4(), (m1.p * inner.p).vec4(), 1e-13));
  }
}

}  // namespace
}  // namespace duet::dq
