// SPDX-License-Identifier: Apache-2.0
// Duet against KDL on the same LWR 4: poses agree, and J_ξ = G J_x (corollary 3.1) equals KDL's geometric
// Jacobian. KDL is the peer of the benchmarks too.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <numbers>

#include "duet/dq/twist_wrench.hpp"
#include "duet/kin/urdf_chain.hpp"
#include "duet/testing/compare.hpp"
#include "duet/testing/random.hpp"
#include "test_robots.hpp"

namespace duet::kin {
namespace {

using duet::testing::compare_matrices;

KDL::Chain kdl_lwr4() {
  const double d[] = {0.31, 0, 0.4, 0, 0.39, 0, 0};
  const double pi = std::numbers::pi;
  const double alpha[] = {pi / 2, -pi / 2, -pi / 2, pi / 2, pi / 2, -pi / 2, 0};
  KDL::Chain c;
  for (int i = 0; i < 7; ++i)
    c.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::RotZ), KDL::Frame::DH(0.0, alpha[i], d[i], 0.0)));
  return c;
}

TEST(KdlAgreement, DhUrdfAndKdlGiveTheSamePoseAndGeometricJacobian_Corollary3_1) {
  const SerialChain dh = test::lwr4();
  const SerialChain urdf = load_urdf_chain(test::robot_file("kuka_lwr4.urdf"), "lwr4_base", "lwr4_tool");
  const KDL::Chain chain = kdl_lwr4();
  KDL::ChainFkSolverPos_recursive fk(chain);
  KDL::ChainJntToJacSolver jac(chain);
  duet::testing::Rng rng;
  SCOPED_TRACE(rng.describe());
  for (int s = 0; s < 200; ++s) {
    const Eigen::VectorXd q = rng.vector(7, -3, 3);
    KDL::JntArray kq(7);
    kq.data = q;
    KDL::Frame f;
    ASSERT_GE(fk.JntToCart(kq, f), 0);
    KDL::Jacobian kj(7);
    ASSERT_GE(jac.JntToJac(kq, kj), 0);

    for (const SerialChain* c : {&dh, &urdf}) {
      dq::DualQuaternion x;
      Jacobian8 J;
      c->fkm_and_jacobian(q, x, J);
      const Eigen::Vector3d p(f.p.x(), f.p.y(), f.p.z());
      EXPECT_TRUE(compare_matrices(dq::translation(x).vec3(), p, 1e-12));
      const Eigen::Matrix3d R = Eigen::Quaterniond(x.p.w, x.p.x, x.p.y, x.p.z).toRotationMatrix();
      Eigen::Matrix3d Rk;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) Rk(i, j) = f.M(i, j);
      EXPECT_TRUE(compare_matrices(R, Rk, 1e-12));
      // J_ξ = G J_x: rows 1–3 linear velocity of the effector origin, rows 5–7 angular velocity, both in the
      // base frame — exactly KDL's [v; ω] with the reference point at the effector.
      const Jacobian8 Jxi = dq::generalized_jacobian(x) * J;
      EXPECT_TRUE(Jxi.row(0).isZero(1e-12));
      EXPECT_TRUE(Jxi.row(4).isZero(1e-12));
      EXPECT_TRUE(compare_matrices(Jxi.middleRows<3>(1), kj.data.topRows<3>(), 1e-12));
      EXPECT_TRUE(compare_matrices(Jxi.middleRows<3>(5), kj.data.bottomRows<3>(), 1e-12));
    }
  }
}

}  // namespace
}  // namespace duet::kin
