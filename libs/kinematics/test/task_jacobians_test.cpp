// SPDX-License-Identifier: Apache-2.0
#include "duet/kin/task_jacobians.hpp"

#include "duet/kin/distance_jacobians.hpp"

#include <gtest/gtest.h>

#include <array>

#include "duet/testing/compare.hpp"
#include "duet/testing/finite_difference.hpp"
#include "duet/testing/random.hpp"
#include "test_robots.hpp"

namespace duet::kin {
namespace {

using duet::testing::compare_matrices;
using duet::testing::kFdTolerance;
using duet::testing::numerical_jacobian;

class TaskJacobians : public ::testing::TestWithParam<int> {
 protected:
  SerialChain chain = GetParam() == 0 ? test::lwr4() : test::mixed_chain(DhConvention::kModified);
};

// The line of each axis of the end effector's frame: its line (unit direction, moment p × l) and its Jacobian
// against central differences of the line itself.
TEST_P(TaskJacobians, LineJacobianMatchesFiniteDifferences) {
  duet::testing::Rng rng;
  SCOPED_TRACE(rng.describe());
  for (int s = 0; s < 30; ++s) {
    const Eigen::VectorXd q = rng.vector(chain.dof(), -3, 3);
    for (const Vector3d& axis : std::array<Vector3d, 3>{Vector3d::UnitX(), Vector3d::UnitZ(), Vector3d(1, 2, -2) / 3.0}) {
      const dq::DualQuaternion x = chain.fkm(q), line = frame_line(x, axis);
      EXPECT_NEAR(line.p.vec4().norm(), 1.0, 1e-12);
      EXPECT_NEAR(line.p.w, 0.0, 1e-12);
      EXPECT_NEAR(line.p.vec3().dot(line.d.vec3()), 0.0, 1e-12) << "a Plücker line's moment is normal to it";
      const auto f = [&](const Eigen::VectorXd& v) { return frame_line(chain.fkm(v), axis).vec8(); };
      EXPECT_TRUE(compare_matrices(line_jacobian(chain.pose_jacobian(q), x, axis), numerical_jacobian<8>(f, q), kFdTolerance));
    }
  }
}

// The distances of vector-field inequalities (point–point squared, point–plane signed, point–line squared): each value
// against its definition, each Jacobian against central differences of the value.
TEST_P(TaskJacobians, DistanceJacobiansOfPointPlaneAndLineMatchFiniteDifferences) {
  duet::testing::Rng rng;
  SCOPED_TRACE(rng.describe());
  const Vector3d p(0.3, -0.2, 0.5), n = Vector3d(1, 2, 2) / 3.0, a(0.1, 0.4, -0.3), l = Vector3d(2, -1, 2) / 3.0;
  for (int s = 0; s < 30; ++s) {
    const Eigen::VectorXd q = rng.vector(chain.dof(), -3, 3);
    const dq::DualQuaternion x = chain.fkm(q);
    const Jacobian8 J = chain.pose_jacobian(q);
    const Vector3d t = dq::translation(x).vec3();
    const DistanceValue pp = point_point_distance(J, x, p), pl = point_plane_distance(J, x, n, 0.2),
                        ln = point_line_distance(J, x, a, l);
    EXPECT_NEAR(pp.value, (t - p).squaredNorm(), 1e-12);
    EXPECT_NEAR(pl.value, n.dot(t) - 0.2, 1e-12);
    EXPECT_NEAR(ln.value, ((t - a) - (t - a).dot(l) * l).squaredNorm(), 1e-12) << "squared distance to the line";
    const auto fd = [&](auto value) {
      return numerical_jacobian<1>([&](const Eigen::VectorXd& v) { return Eigen::Matrix<double, 1, 1>(value(v)); }, q);
    };
    EXPECT_TRUE(compare_matrices(pp.J, fd([&](const Eigen::VectorXd& v) { return point_point_distance(chain.pose_jacobian(v), chain.fkm(v), p).value; }), kFdTolerance));
    EXPECT_TRUE(compare_matrices(pl.J, fd([&](const Eigen::VectorXd& v) { return point_plane_distance(chain.pose_jacobian(v), chain.fkm(v), n, 0.2).value; }), kFdTolerance));
    EXPECT_TRUE(compare_matrices(ln.J, fd([&](const Eigen::VectorXd& v) { return point_line_distance(chain.pose_jacobian(v), chain.fkm(v), a, l).value; }), kFdTolerance));
  }
}

TEST_P(TaskJacobians, TranslationJacobianMatchesFiniteDifferences_Eq3_14) {
  duet::testing::Rng rng;
  SCOPED_TRACE(rng.describe());
  for (int s = 0; s < 50; ++s) {
    const Eigen::VectorXd q = rng.vector(chain.dof(), -3, 3);
    const auto f = [&](const Eigen::VectorXd& v) { return dq::translation(chain.fkm(v)).vec4(); };
    EXPECT_TRUE(compare_matrices(translation_jacobian(chain.pose_jacobian(q), chain.fkm(q)),
                                 numerical_jacobian<4>(f, q), kFdTolerance));
  }
}

TEST_P(TaskJacobians, RotationJacobianMatchesFiniteDifferences_Remark3_3) {
  duet::testing::Rng rng;
  SCOPED_TRACE(rng.describe());
  for (int s = 0; s < 50; ++s) {
    const Eigen::VectorXd q = rng.vector(chain.dof(), -3, 3);
    const auto f = [&](const Eigen::VectorXd& v) { return chain.fkm(v).p.vec4(); };
    EXPECT_TRUE(compare_matrices(rotation_jacobian(chain.pose_jacobian(q)), numerical_jacobian<4>(f, q), kFdTolerance));
  }
}

TEST_P(TaskJacobians, SquaredDistanceJacobianMatchesFiniteDifferences_Eq3_59) {
  duet::testing::Rng rng;
  SCOPED_TRACE(rng.describe());
  for (int s = 0; s < 50; ++s) {
    const Eigen::VectorXd q = rng.vector(chain.dof(), -3, 3);
    const auto f = [&](const Eigen::VectorXd& v) {
      Eigen::Matrix<double, 1, 1> d;
      d << dq::squared_norm(dq::translation(chain.fkm(v)));
      return d;
    };
    EXPECT_TRUE(compare_matrices(distance_jacobian(chain.pose_jacobian(q), chain.fkm(q)), numerical_jacobian<1>(f, q),
                                 kFdTolerance));
  }
}

TEST_P(TaskJacobians, ConjugateJacobianMatchesFiniteDifferences_Eq3_13) {
  duet::testing::Rng rng;
  const Eigen::VectorXd q = rng.vector(chain.dof(), -3, 3);
  const auto f = [&](const Eigen::VectorXd& v) { return dq::conj(chain.fkm(v)).vec8(); };
  EXPECT_TRUE(compare_matrices(conjugate_jacobian(chain.pose_jacobian(q)), numerical_jacobian<8>(f, q), kFdTolerance));
}

INSTANTIATE_TEST_SUITE_P(Models, TaskJacobians, ::testing::Values(0, 1));

}  // namespace
}  // namespace duet::kin
