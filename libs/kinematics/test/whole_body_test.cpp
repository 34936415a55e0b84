// SPDX-License-Identifier: Apache-2.0
#include "duet/kin/whole_body.hpp"

#include <gtest/gtest.h>

#include "duet/testing/compare.hpp"
#include "duet/testing/finite_difference.hpp"
#include "duet/testing/random.hpp"
#include "test_robots.hpp"

namespace duet::kin {
namespace {

using duet::testing::compare_matrices;

class WholeBodyModel : public ::testing::TestWithParam<std::string> {};

// Moves the configuration c along whole-body velocity direction e_i by h.
BodyConfiguration step(const WholeBody& body, const BodyConfiguration& c, int i, double h) {
  BodyConfiguration out = c;
  int col = i;
  if (col < body.base_dof()) {
    if (const auto* d = std::get_if<DifferentialDriveBase>(&*body.base())) {
      out.base += h * d->wheel_map(c.base[2]).col(col);
    } else {
      out.base[col] += h;
    }
    return out;
  }
  col -= body.base_dof();
  if (col < body.torso_dof()) {
    out.torso[col] += h;
    return out;
  }
  col -= body.torso_dof();
  if (col < body.left().dof()) {
    out.left[col] += h;
    return out;
  }
  out.right[col - body.left().dof()] += h;
  return out;
}

TEST_P(WholeBodyModel, WholeBodyJacobiansMatchFiniteDifferences_Def4_1_Table3) {
  const WholeBody body = load_body(test::robot_file(GetParam()));
  duet::testing::Rng rng;
  SCOPED_TRACE(rng.describe());
  for (int s = 0; s < 20; ++s) {
    BodyConfiguration c;
    c.base = rng.vector(3, -2, 2);
    c.torso = rng.vector(body.torso_dof(), -1, 1);
    c.left = rng.vector(body.left().dof(), -1.5, 1.5);
    c.right = rng.vector(body.right().dof(), -1.5, 1.5);
    BodyKinematics k;
    body.evaluate(c, k);
    ASSERT_EQ(k.J1.cols(), body.dof());
    const double h = duet::testing::kFdStep;
    Jacobian8 fd1(8, body.dof()), fd2(8, body.dof()), fdr(8, body.dof()), fda(8, body.dof());
    for (int i = 0; i < body.dof(); ++i) {
      BodyKinematics kp, km;
      body.evaluate(step(body, c, i, h), kp);
      body.evaluate(step(body, c, i, -h), km);
      fd1.col(i) = (kp.x1.vec8() - km.x1.vec8()) / (2 * h);
      fd2.col(i) = (kp.x2.vec8() - km.x2.vec8()) / (2 * h);
      fdr.col(i) = (kp.x_r.vec8() - km.x_r.vec8()) / (2 * h);
      fda.col(i) = (kp.x_a.vec8() - km.x_a.vec8()) / (2 * h);
    }
    EXPECT_TRUE(compare_matrices(k.J1, fd1, duet::testing::kFdTolerance));
    EXPECT_TRUE(compare_matrices(k.J2, fd2, duet::testing::kFdTolerance));
    EXPECT_TRUE(compare_matrices(k.J_r, fdr, duet::testing::kFdTolerance));
    EXPECT_TRUE(compare_matrices(k.J_a, fda, 1e-6));
    // Table 3: the trunk (base and torso) cannot change the relative pose.
    const int trunk = body.base_dof() + body.torso_dof();
    EXPECT_TRUE(k.J_r.leftCols(trunk).isZero(1e-12));
  }
}

INSTANTIATE_TEST_SUITE_P(ConfigBodies, WholeBodyModel,
                         ::testing::Values("assist_robot.yaml", "chapter4_robot.yaml", "broom_two_lwr4.yaml"),
                         [](const auto& p) { return p.param.substr(0, p.param.find('.')); });

TEST(WholeBody, AssistHasSeventeenDof) {
  const WholeBody body = load_body(test::robot_file("assist_robot.yaml"));
  EXPECT_EQ(body.dof(), 17);  // 2 wheels + 1 torso + 7 + 7
  EXPECT_EQ(load_body(test::robot_file("chapter4_robot.yaml")).dof(), 12);  // 2 + 2 + 4 + 4 (table 4)
}

TEST(WholeBody, WrongConfigurationSizeIsAnError) {
  const WholeBody body = load_body(test::robot_file("assist_robot.yaml"));
  BodyConfiguration c;
  c.torso = VectorXq::Zero(1);
  c.left = VectorXq::Zero(6);
  c.right = VectorXq::Zero(7);
  BodyKinematics k;
  DUET_EXPECT_THROWS_MESSAGE(body.evaluate(c, k), ArgumentError, "q has 6 entries", "expected 7");
}

}  // namespace
}  // namespace duet::kin
