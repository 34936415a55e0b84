// SPDX-License-Identifier: Apache-2.0
// One 17-DOF ASSIST whole-body step — compose (corollary 4.1), CDTS, two-level prioritized DLS — allocates
// nothing; neither do the SVD pseudo-inverse, the Siciliano–Slotine recursion or the limit handling.
#include <gtest/gtest.h>

#include "duet/ctrl/qp_law.hpp"
#include "duet/ctrl/task_solver.hpp"
#include "duet/kin/whole_body.hpp"
#include "duet/testing/alloc_counter.hpp"
#include "duet/testing/paths.hpp"
#include "duet/testing/random.hpp"

namespace duet::ctrl {
namespace {

TEST(Allocation, WholeBodyStepAllocatesNothing) {
  const kin::WholeBody body = kin::load_body(duet::testing::source_path("config/robots/assist_robot.yaml"));
  duet::testing::Rng rng;
  kin::BodyConfiguration c;
  c.base = rng.vector(3, -1, 1);
  c.torso = rng.vector(1, -1, 1);
  c.left = rng.vector(7, -1, 1);
  c.right = rng.vector(7, -1, 1);
  kin::BodyKinematics k;
  const dq::DualQuaternion xr_d = dq::from_translation(Vector3d(0, 0.4, 0));
  const dq::DualQuaternion xa_d = dq::from_translation(Vector3d(0.5, 0, 1.0));
  StepLimits lim;
  lim.q = VectorXq::Zero(17);
  lim.lower = VectorXq::Constant(17, -0.01);
  lim.upper = VectorXq::Constant(17, 0.01);
  lim.max_step = VectorXq::Constant(17, 0.001);
  std::size_t total = 0;
  for (const InverseKind inv : {InverseKind::kDampedLeastSquares, InverseKind::kPseudoInverse}) {
    for (const PriorityScheme scheme : {PriorityScheme::kThesis, PriorityScheme::kSicilianoSlotine}) {
      SolverOptions o;
      o.inverse.kind = inv;
      o.inverse.damping = 0.01;
      o.inverse.adaptive_threshold = 0.05;
      o.scheme = scheme;
      duet::testing::AllocationScope scope;
      for (int i = 0; i < 20; ++i) {
        body.evaluate(c, k);
        const Task levels[] = {make_task(PrimitiveKind::kDualPosition, k.x_r, k.J_r, xr_d, 0.5),
                               make_task(PrimitiveKind::kDualPosition, k.x_a, k.J_a, xa_d, 0.5)};
        const SolveResult r = solve(levels, o, lim);
        ASSERT_NE(r.status, SolveStatus::kInvalid);
      }
      EXPECT_EQ(scope.allocations(), 0u) << "inverse " << static_cast<int>(inv) << " scheme " << static_cast<int>(scheme);
      total += scope.allocations();
    }
  }
  EXPECT_EQ(total, 0u);
  // The same 17-DOF step with `law: qp` (68 bound rows over two levels): allocation-free once its workspace is sized.
  QpLawWorkspace ws;
  SolverOptions o;
  o.inverse.kind = InverseKind::kDampedLeastSquares;
  o.inverse.damping = 0.01;
  body.evaluate(c, k);
  const Task warm[] = {make_task(PrimitiveKind::kDualPosition, k.x_r, k.J_r, xr_d, 0.5),
                       make_task(PrimitiveKind::kDualPosition, k.x_a, k.J_a, xa_d, 0.5)};
  ASSERT_NE(solve_qp(warm, o, lim, ws).status, SolveStatus::kInvalid);
  duet::testing::AllocationScope scope;
  for (int i = 0; i < 20; ++i) {
    body.evaluate(c, k);
    const Task levels[] = {make_task(PrimitiveKind::kDualPosition, k.x_r, k.J_r, xr_d, 0.5),
                           make_task(PrimitiveKind::kDualPosition, k.x_a, k.J_a, xa_d, 0.5)};
    ASSERT_NE(solve_qp(levels, o, lim, ws).status, SolveStatus::kInvalid);
  }
  EXPECT_EQ(scope.allocations(), 0u) << "law: qp";
}

}  // namespace
}  // namespace duet::ctrl
