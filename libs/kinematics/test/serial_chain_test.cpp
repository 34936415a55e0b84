// SPDX-License-Identifier: Apache-2.0
#include "duet/kin/serial_chain.hpp"

#include <gtest/gtest.h>

#include "duet/testing/compare.hpp"
#include "duet/testing/finite_difference.hpp"
#include "duet/testing/random.hpp"
#include "test_robots.hpp"

namespace duet::kin {
namespace {

using duet::testing::compare_matrices;
using duet::testing::kFdTolerance;
using duet::testing::numerical_jacobian;
using dq::DualQuaternion;

DualQuaternion rz(double t) { return dq::dq_of(dq::rotation(t, {0, 0, 1})); }
DualQuaternion rx(double t) { return dq::dq_of(dq::rotation(t, {1, 0, 0})); }
DualQuaternion pz(double d) { return dq::from_translation(Vector3d(0, 0, d)); }
DualQuaternion px(double a) { return dq::from_translation(Vector3d(a, 0, 0)); }

struct ChainCase {
  std::string name;
  SerialChain (*make)();
};

class SerialChainJacobian : public ::testing::TestWithParam<ChainCase> {};

TEST_P(SerialChainJacobian, PoseJacobianMatchesFiniteDifferences_Eq2_24) {
  const SerialChain chain = GetParam().make();
  duet::testing::Rng rng;
  SCOPED_TRACE(rng.describe());
  for (int s = 0; s < 50; ++s) {
    const Eigen::VectorXd q = rng.vector(chain.dof(), -3.0, 3.0);
    const auto f = [&](const Eigen::VectorXd& v) { return chain.fkm(v).vec8(); };
    EXPECT_TRUE(compare_matrices(chain.pose_jacobian(q), numerical_jacobian<8>(f, q), kFdTolerance));
    for (int link = 0; link <= chain.dof(); ++link) {
      const auto fl = [&](const Eigen::VectorXd& v) { return chain.fkm(v, link).vec8(); };
      EXPECT_TRUE(compare_matrices(chain.pose_jacobian(q, link), numerical_jacobian<8>(fl, q), kFdTolerance))
          << "link " << link;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    Models, SerialChainJacobian,
    ::testing::Values(ChainCase{"lwr4_standard_dh", &test::lwr4}, ChainCase{"hoap3_modified_dh", &test::hoap3_left},
                      ChainCase{"mixed_standard", [] { return test::mixed_chain(DhConvention::kStandard); }},
                      ChainCase{"mixed_modified", [] { return test::mixed_chain(DhConvention::kModified); }}),
    [](const auto& p) { return p.param.name; });

TEST(SerialChain, FkmIsTheProductOfStandardDhLinks_Eq2_20_2_22) {
  const SerialChain chain = test::mixed_chain(DhConvention::kStandard);
  duet::testing::Rng rng;
  const Eigen::VectorXd q = rng.vector(chain.dof(), -2, 2);
  const std::vector<DhRow>& rows = test::kMixedRows;
  DualQuaternion x = chain.base();
  for (int i = 0; i < 5; ++i) {
    const DhRow& r = rows[static_cast<std::size_t>(i)];
    const bool rev = r.type == JointType::kRevolute;
    const double theta = rev ? r.theta + q[i] : r.theta, d = rev ? r.d : r.d + q[i];
    x = x * rz(theta) * pz(d) * px(r.a) * rx(r.alpha);
    EXPECT_TRUE(duet::testing::compare_dq(chain.fkm(q, i + 1), x, 1e-14));
  }
  EXPECT_TRUE(duet::testing::compare_dq(chain.fkm(q), x * chain.effector(), 1e-14));
}

TEST(SerialChain, FkmIsTheProductOfModifiedDhLinks_Eq2_23) {
  const SerialChain chain = test::mixed_chain(DhConvention::kModified);
  duet::testing::Rng rng;
  const Eigen::VectorXd q = rng.vector(chain.dof(), -2, 2);
  const std::vector<DhRow>& rows = test::kMixedRows;
  DualQuaternion x = chain.base();
  for (int i = 0; i < 5; ++i) {
    const DhRow& r = rows[static_cast<std::size_t>(i)];
    const bool rev = r.type == JointType::kRevolute;
    const double theta = rev ? r.theta + q[i] : r.theta, d = rev ? r.d : r.d + q[i];
    x = x * rx(r.alpha) * px(r.a) * rz(theta) * pz(d);
  }
  EXPECT_TRUE(duet::testing::compare_dq(chain.fkm(q), x * chain.effector(), 1e-14));
}

TEST(SerialChain, ColumnsAreTheScaledJointAxisLines_Eq2_28_to_2_30) {
  // For a revolute joint, column i is vec8(z_i x_E) with z_i = ½ x_i^0 k (x_i^0)* (standard D-H, w = k).
  const SerialChain chain = test::lwr4();
  duet::testing::Rng rng;
  const Eigen::VectorXd q = rng.vector(7, -2, 2);
  const DualQuaternion xe = chain.fkm(q);
  const Jacobian8 J = chain.pose_jacobian(q);
  for (int i = 0; i < 7; ++i) {
    const DualQuaternion xi = chain.fkm(q, i);
    const DualQuaternion z = 0.5 * (xi * dq::dq_of({0, 0, 0, 1}) * dq::conj(xi));
    EXPECT_TRUE(compare_matrices(J.col(i), (z * xe).vec8(), 1e-14));
  }
}

TEST(SerialChain, LwrAtZeroIsStraightUp) {
  // Table 8 at q = 0: all offsets along z, total height 0.31 + 0.4 + 0.39.
  const SerialChain chain = test::lwr4();
  const DualQuaternion x = chain.fkm(Eigen::VectorXd::Zero(7));
  EXPECT_TRUE(compare_matrices(dq::translation(x).vec3(), Vector3d(0, 0, 1.1), 1e-15));
}

TEST(SerialChain, BadSizesAndLinksAreErrorsThatSayWhat) {
  const SerialChain chain = test::lwr4();
  DUET_EXPECT_THROWS_MESSAGE(chain.fkm(Eigen::VectorXd::Zero(6)), ArgumentError, "kuka_lwr4", "q has 6 entries",
                             "expected 7");
  DUET_EXPECT_THROWS_MESSAGE(chain.pose_jacobian(Eigen::VectorXd::Zero(8)), ArgumentError, "q has 8");
  DUET_EXPECT_THROWS_MESSAGE(chain.fkm(Eigen::VectorXd::Zero(7), 8), ArgumentError, "link index 8");
}

TEST(SerialChain, BadModelsAreModelErrors) {
  Joint j;
  j.axis = Vector3d(0, 0, 0);
  DUET_EXPECT_THROWS_MESSAGE(SerialChain("bad", {j}), ModelError, "bad", "joints[0]", "axis has norm 0");
  std::vector<Joint> many(kMaxChainDof + 1);
  DUET_EXPECT_THROWS_MESSAGE(SerialChain("big", many), ModelError, "at most");
  DualQuaternion nonunit = DualQuaternion::identity();
  nonunit.p.w = 1.1;
  DUET_EXPECT_THROWS_MESSAGE(SerialChain("b", {Joint{}}, nonunit), ArgumentError, "reference_frame",
                             "expected a unit dual quaternion");
  Joint lim;
  lim.limits.lower = 1.0;
  lim.limits.upper = -1.0;
  DUET_EXPECT_THROWS_MESSAGE(SerialChain("l", {lim}), ModelError, "limits", "lower <= upper");
}

}  // namespace
}  // namespace duet::kin
