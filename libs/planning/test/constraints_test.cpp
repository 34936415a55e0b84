// SPDX-License-Identifier: Apache-2.0
// `constraints:` of the qp law on simulated time: the rows' Jacobians against central differences, a table plane the
// tool stays above, a tool point off a fixed point, a tracked hand that comes at the tool, an unsatisfiable pair
// named in the status with zero commands, velocity limits and joint limits in VFI form, and the checks of the files.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "../src/constraints.hpp"
#include "duet/ctrl/qp_law.hpp"
#include "duet/dq/decompositional.hpp"
#include "duet/dq/hamilton.hpp"
#include "duet/error.hpp"
#include "plant.hpp"

namespace duet::plan {
namespace {

using testing::Arm;
using testing::Rig;
using testing::kQ0;
using testing::kQTarget;
using testing::pose_yaml;
using testing::write_setup;

const char* kOneArm = "robot_name: t\nsubsystems:\n  - {instance: arm}\nrate_hz: 500\n";

Vector3d tool_at(const Arm& a, const Vector3d& local = Vector3d::Zero()) {
  dq::DualQuaternion x;
  Jacobian8 J;
  a.chain.fkm_and_jacobian(a.q, x, J);
  return dq::translation(x * dq::from_translation(local)).vec3();
}

std::string task_with(const std::string& constraints, const std::string& target, double timeout = 6) {
  return "name: t\n" + (constraints.empty() ? std::string() : "constraints:\n" + constraints) + "phases:\n  - name: go\n    law: qp\n    levels:\n      - primitives:\n"
         "          - {variable: arm, kind: position, target: " + target + ", gain: 3}\n    timeout_s: " + std::to_string(timeout) + "\n";
}

std::string refusal(const std::string& planner, const std::string& task) {
  try {
    write_setup(planner, task);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "accepted";
}

// One side of a distance on an arm's tip, put in the world by `base`: its translation and rotation Jacobians in
// columns first_column.. of a two-arm body (14 joints).
void arm_side(const Arm& arm, const VectorXq& q, int first_column, const dq::DualQuaternion& base, detail::PointNow& p, dq::Quaternion& r) {
  dq::DualQuaternion x;
  Jacobian8 J;
  arm.chain.fkm_and_jacobian(q, x, J);
  x = base * x, J = dq::hplus8(base) * J;
  p.t = dq::translation(x).vec3(), r = x.p;
  p.Jt.setZero(4, 14), p.Jr.setZero(4, 14);
  p.Jt.middleCols(first_column, 7) = kin::translation_jacobian(J, x);
  p.Jr.middleCols(first_column, 7) = J.topRows<4>();
}

// A row over two arms' 14 joints (the first arm's 7, then the second's) against central differences of the distance
// `row_at(q_a, q_b, d)` returns in d: −a_j = ∂D/∂q_j (keep out, η = 1).
template <typename RowAt>
void expect_row_matches_central_differences(const ctrl::LinearConstraint& row, RowAt&& row_at, const VectorXq& qa, const VectorXq& qb,
                                            const std::string& what) {
  const double h = 1e-6;
  for (int j = 0; j < 14; ++j) {
    VectorXq qa_p = qa, qa_m = qa, qb_p = qb, qb_m = qb;
    if (j < 7) qa_p[j] += h, qa_m[j] -= h;
    else qb_p[j - 7] += h, qb_m[j - 7] -= h;
    double dp = 0, dm = 0;
    row_at(qa_p, qb_p, dp);
    row_at(qa_m, qb_m, dm);
    EXPECT_NEAR(-row.a[j], (dp - dm) / (2 * h), 1e-7) << what << " joint " << j;
  }
}

// D(q) of each shape from the arm's point (0, 0, 0.1) in its tip frame, and the row's Jacobian: central differences.
TEST(Constraints, DistanceRowJacobiansMatchCentralDifferences) {
  Arm a("arm", kQ0);
  const Vector3d local{0, 0, 0.1};
  const auto robot_point = [&](const VectorXq& q) {
    Arm b = a;
    b.q = q;
    dq::DualQuaternion x;
    Jacobian8 J;
    b.chain.fkm_and_jacobian(b.q, x, J);
    const dq::DualQuaternion at = dq::from_translation(local), xp = x * at;
    detail::PointNow p;
    p.t = dq::translation(xp).vec3();
    p.Jt = kin::translation_jacobian(dq::hminus8(at) * J, xp);
    return p;
  };
  for (const auto shape : {ConstraintPlan::Shape::kPoint, ConstraintPlan::Shape::kLine, ConstraintPlan::Shape::kPlane}) {
    ConstraintPlan c;
    c.shape = shape;
    c.other.axis = Vector3d(0.3, -0.2, 0.9).normalized();
    c.eta = 1;  // b = D − D_safe with d_safe = 0: the row carries −J and D
    detail::PointNow other;
    other.t = {0.2, 0.4, -0.1};
    other.Jt.setZero(4, 7);
    const dq::Quaternion r = dq::Quaternion::identity();
    double d0 = 0;
    const ctrl::LinearConstraint row = detail::distance_row(c, robot_point(a.q), other, r, d0);
    const double h = 1e-6;
    for (int j = 0; j < 7; ++j) {
      VectorXq qp = a.q, qm = a.q;
      qp[j] += h, qm[j] -= h;
      double dp = 0, dm = 0;
      detail::distance_row(c, robot_point(qp), other, r, dp);
      detail::distance_row(c, robot_point(qm), other, r, dm);
      EXPECT_NEAR(-row.a[j], (dp - dm) / (2 * h), 1e-7) << "shape " << static_cast<int>(shape) << " joint " << j;
    }
    EXPECT_NEAR(row.b, d0, 1e-15);
  }
}

// A line and a plane on a second arm (through its tip, along / normal to an axis of its tip frame) move and turn with
// that arm: D(q) over both arms' 14 joints, the row's Jacobian against central differences.
TEST(Constraints, ALineAndAPlaneOnAMovingSubsystemTurnWithItAndTheirJacobiansMatchCentralDifferences) {
  Arm a("a", kQ0), b("b", kQTarget);
  const dq::DualQuaternion base_b = dq::from_translation(Vector3d(0.1, 0.5, 0.05));
  for (const auto shape : {ConstraintPlan::Shape::kLine, ConstraintPlan::Shape::kPlane}) {
    ConstraintPlan c;
    c.shape = shape;
    c.other.axis = Vector3d(0.2, 0.5, -0.8).normalized();
    c.eta = 1;
    const auto row_at = [&](const VectorXq& qa, const VectorXq& qb, double& d) {
      detail::PointNow robot, other;
      dq::Quaternion ra, rb;
      arm_side(a, qa, 0, dq::DualQuaternion::identity(), robot, ra);
      arm_side(b, qb, 7, base_b, other, rb);
      return detail::distance_row(c, robot, other, rb, d);
    };
    double d0 = 0;
    const ctrl::LinearConstraint row = row_at(a.q, b.q, d0);
    expect_row_matches_central_differences(row, row_at, a.q, b.q, "shape " + std::to_string(static_cast<int>(shape)));
    const double turning = row.a.rightCols(7).cwiseAbs().maxCoeff();  // the part from the other arm's joints
    EXPECT_GT(turning, 1e-3) << "the other arm's joints move the line or plane";
    EXPECT_NEAR(row.b, d0, 1e-15);
  }
}

// A line on each arm (through its tip, along an axis of its tip frame): the line–line distance over both arms' 14
// joints against central differences; nearly parallel lines fall back to the point–line distance.
TEST(Constraints, ALineLineDistanceBetweenTwoArmsMatchesCentralDifferences) {
  Arm a("a", kQ0), b("b", kQTarget);
  const dq::DualQuaternion base_b = dq::from_translation(Vector3d(0.1, 0.5, 0.05));
  ConstraintPlan c;
  c.shape = ConstraintPlan::Shape::kLine;
  c.robot.axis = Vector3d(0.6, -0.3, 0.74).normalized(), c.robot.has_axis = true;
  c.other.axis = Vector3d(0.2, 0.5, -0.8).normalized();
  c.eta = 1;
  const auto row_at = [&](const VectorXq& qa, const VectorXq& qb, double& d) {
    detail::PointNow robot, other;
    dq::Quaternion ra, rb;
    arm_side(a, qa, 0, dq::DualQuaternion::identity(), robot, ra);
    arm_side(b, qb, 7, base_b, other, rb);
    return detail::distance_row(c, robot, other, rb, d, ra);
  };
  double d0 = 0;
  const ctrl::LinearConstraint row = row_at(a.q, b.q, d0);
  // The distance itself: the minimum over points of both lines (a search), within the search's resolution.
  {
    detail::PointNow robot, other;
    dq::Quaternion ra, rb;
    arm_side(a, a.q, 0, dq::DualQuaternion::identity(), robot, ra);
    arm_side(b, b.q, 7, base_b, other, rb);
    const Vector3d u1 = (ra * dq::Quaternion::pure(c.robot.axis) * dq::conj(ra)).vec3(), u2 = (rb * dq::Quaternion::pure(c.other.axis) * dq::conj(rb)).vec3();
    double best = 1e9;
    for (int i = -2000; i <= 2000; ++i) {  // for each point of the first line, the second's closest in closed form
      const Vector3d p = robot.t + (i * 1e-3) * u1, e = p - other.t;
      best = std::min(best, (e - e.dot(u2) * u2).norm());
    }
    EXPECT_NEAR(std::sqrt(d0), best, 1e-6) << "the line–line distance";
  }
  expect_row_matches_central_differences(row, row_at, a.q, b.q, "");
  EXPECT_NEAR(row.b, d0, 1e-15);
}

// The closest points of two segments against a brute-force search over both parameters (random segments, some
// short, some parallel, some crossing).
TEST(Constraints, SegmentClosestPointsAreTheMinimumOverBothSegments) {
  std::srand(7);
  const auto rnd = [] { return 2.0 * std::rand() / RAND_MAX - 1.0; };
  const auto pt = [&] { return Vector3d(rnd(), rnd(), rnd()); };
  for (int trial = 0; trial < 300; ++trial) {
    Vector3d a0 = pt(), a1 = pt(), b0 = pt(), b1 = pt();
    if (trial % 10 == 1) b1 = b0 + 0.7 * (a1 - a0);            // parallel
    if (trial % 10 == 2) a1 = a0 + 1e-12 * Vector3d::UnitX();  // a point
    if (trial % 10 == 3) b0 = 0.5 * (a0 + a1) - 0.3 * (b1 - b0), b1 = b0 + 0.6 * (b1 - b0);  // crossing near a's middle
    double s = -1, t = -1;
    detail::closest_points(a0, a1, b0, b1, s, t);
    ASSERT_TRUE(s >= 0 && s <= 1 && t >= 0 && t <= 1) << trial;
    const double got = ((a0 + s * (a1 - a0)) - (b0 + t * (b1 - b0))).norm();
    double best = 1e9;
    for (int i = 0; i <= 400; ++i)
      for (int j = 0; j <= 400; ++j)
        best = std::min(best, ((a0 + i / 400.0 * (a1 - a0)) - (b0 + j / 400.0 * (b1 - b0))).norm());
    EXPECT_LE(got, best + 1e-12) << "trial " << trial;
    EXPECT_GE(got, best - 5e-3) << "trial " << trial;  // the grid's step bounds how far below it the minimum can be
  }
}

// A segment of one arm (its elbow frame, link 4, to its tip) against a segment of a second arm: D(q) over all 14
// joints, the row's Jacobian against central differences.
TEST(Constraints, SegmentRowJacobianMatchesCentralDifferences) {
  Arm a("a", kQ0), b("b", kQTarget);
  const Vector3d shift(0.1, 0.35, 0.05);
  const auto ends = [&](const VectorXq& q, int first_column, const Vector3d& offset, detail::PointNow& p0, detail::PointNow& p1) {
    for (auto [p, link] : {std::pair{&p0, 4}, std::pair{&p1, 7}}) {
      const dq::DualQuaternion x = dq::from_translation(offset) * a.chain.fkm(q, link);
      const Jacobian8 J = dq::hplus8(dq::from_translation(offset)) * a.chain.pose_jacobian(q, link);
      p->t = dq::translation(x).vec3();
      p->Jt.setZero(4, 14);
      p->Jt.middleCols(first_column, 7) = kin::translation_jacobian(J, x);
    }
  };
  const auto row_at = [&](const VectorXq& qa, const VectorXq& qb, double& d) {
    detail::PointNow a0, a1, b0, b1;
    ends(qa, 0, Vector3d::Zero(), a0, a1);
    ends(qb, 7, shift, b0, b1);
    ConstraintPlan c;
    c.shape = ConstraintPlan::Shape::kSegment;
    c.eta = 1;
    return detail::segment_row(c, a0, a1, b0, b1, d);
  };
  double d0 = 0;
  const ctrl::LinearConstraint row = row_at(a.q, b.q, d0);
  ASSERT_GT(d0, 1e-4) << "the segments should not touch here";
  expect_row_matches_central_differences(row, row_at, a.q, b.q, "");
  EXPECT_NEAR(row.b, d0, 1e-15);
}

// The arm's elbow (a frame its state carries: link 4 of the LWR) kept off a point on the elbow's own way to the
// target — and the same task when the state does not carry that frame: held, and the status says which frame.
TEST(Constraints, AFrameOfTheStateKeepsOutOfASphereAndAMissingOneIsNamed) {
  Arm probe("arm", kQ0), there("arm", kQTarget);
  const Vector3d start = dq::translation(probe.chain.fkm(probe.q, 4)).vec3(), goal = dq::translation(there.chain.fkm(there.q, 4)).vec3();
  const Vector3d centre = 0.5 * (start + goal) + Vector3d(0, 0, 0.01);
  ASSERT_GT((start - goal).norm(), 0.1) << "the elbow must move for this to mean something";
  const std::string keep_out = "  - {name: elbow_off, robot: {subsystem: arm, frame: elbow}, other: {point: [" + std::to_string(centre.x()) +
                               ", " + std::to_string(centre.y()) + ", " + std::to_string(centre.z()) + "]}, d_safe: 0.06, eta: 10}\n";
  const std::string task = task_with(keep_out, pose_yaml(dq::from_translation(tool_at(there))), 8);
  Arm with_elbow("arm", kQ0);
  with_elbow.frames = {{"elbow", 4}};
  Rig r(write_setup(kOneArm, task), {with_elbow});
  double closest = 1e9;
  while (!r.planner.finished()) {
    r.step();
    closest = std::min(closest, (dq::translation(r.arms[0].chain.fkm(r.arms[0].q, 4)).vec3() - centre).norm());
  }
  EXPECT_GE(closest, 0.06 - 1e-4);
  std::printf("[ measured ] elbow frame vs a sphere of 0.06 m on its way: closest %.5f m\n", closest);
  Rig none(write_setup(kOneArm, task), {Arm("arm", kQ0)});
  for (int i = 0; i < 20; ++i) none.step();
  ASSERT_FALSE(none.statuses.empty());
  EXPECT_EQ(none.statuses.back().state, "stale");
  EXPECT_NE(none.statuses.back().reason.find("constraint 'elbow_off': 'arm' publishes no frame 'elbow'"), std::string::npos)
      << none.statuses.back().reason;
  for (double v : none.out.commands[0].msg.qdot) EXPECT_EQ(v, 0.0);
  EXPECT_EQ(none.arms[0].q, Arm("arm", kQ0).q) << "nothing moved";
}

TEST(Constraints, TheToolStopsAtATablePlaneAboveItsTarget) {
  Arm probe("arm", kQ0);
  const Vector3d start = tool_at(probe), goal = start - Vector3d(0, 0, 0.25);
  const double table = start.z() - 0.1;  // the target lies 0.15 m below the table top
  const dq::DualQuaternion target = dq::from_translation(goal);
  const std::string plane = "  - {name: table, robot: {subsystem: arm}, other: {point: [0, 0, " + std::to_string(table) +
                            "]}, shape: plane, d_safe: 0.0, eta: 10}\n";
  Rig r(write_setup(kOneArm, task_with(plane, pose_yaml(target), 3)), {Arm("arm", kQ0)});
  double lowest = 1e9;
  while (!r.planner.finished()) {
    r.step();
    lowest = std::min(lowest, tool_at(r.arms[0]).z());
  }
  EXPECT_GE(lowest, table - 1e-4) << "the tool went below the table";
  EXPECT_LT(lowest, table + 2e-3) << "and went down to it";
  Rig free(write_setup(kOneArm, task_with("", pose_yaml(target), 10)), {Arm("arm", kQ0)});
  EXPECT_EQ(free.run(10), Verdict::kDone);
  EXPECT_LT(tool_at(free.arms[0]).z(), table - 0.1) << "without the plane the target is reached";
}

// A plane on a second subsystem (a "tray" arm mounted 0.1 m below the first; the plane through its tip, its normal
// fixed in the tip frame, level at the start): the arm's tool, sent 0.25 m down, stays above the plane while the
// tray tilts and moves sideways by its own task — the plane moves and turns with the tray's frame, through its mount.
TEST(Constraints, AToolStaysAboveAPlaneThatMovesAndTurnsWithAnotherSubsystem) {
  const dq::DualQuaternion mount = dq::from_translation(Vector3d(0, 0, -0.1));
  const auto tray_tip = [&](const Arm& tray) {
    dq::DualQuaternion x;
    Jacobian8 J;
    tray.chain.fkm_and_jacobian(tray.q, x, J);
    return mount * x;
  };
  Arm probe("tray", kQ0);
  const dq::DualQuaternion x0 = tray_tip(probe);
  // The plane's normal in the tray's tip frame: world +z at the start.
  const Vector3d axis = (dq::conj(x0.p) * dq::Quaternion::pure(Vector3d::UnitZ()) * x0.p).vec3();
  const Vector3d start = tool_at(probe);
  const dq::DualQuaternion target = dq::from_translation(start - Vector3d(0, 0, 0.25));
  // The tray tilts 0.4 rad about the world x axis through its tip and moves 5 cm sideways (a full pose: it turns the
  // plane by its own task, not only to make room).
  const dq::DualQuaternion tilt{dq::Quaternion(std::cos(0.2), std::sin(0.2), 0, 0), dq::Quaternion{}};
  const Vector3d p0 = dq::translation(x0).vec3();
  const dq::DualQuaternion tray_target = dq::from_translation(p0 + Vector3d(0, 0.05, 0)) * tilt * dq::from_translation(-p0) * x0;
  const std::string planner = "robot_name: t\nsubsystems:\n  - {instance: arm}\n  - {instance: tray, mount: " + pose_yaml(mount) +
                              "}\nrate_hz: 500\n";
  char axis_yaml[96];
  std::snprintf(axis_yaml, sizeof axis_yaml, "[%.17g, %.17g, %.17g]", axis.x(), axis.y(), axis.z());
  const std::string task = "name: t\nconstraints:\n  - {name: tray_plane, robot: {subsystem: arm}, other: {subsystem: tray, axis: " +
                           std::string(axis_yaml) + "}, shape: plane, d_safe: 0.02, eta: 10}\nphases:\n  - name: go\n    law: qp\n"
                           "    levels:\n      - primitives:\n          - {variable: arm, kind: position, target: " + pose_yaml(target) +
                           ", gain: 3}\n          - {variable: tray, kind: dual_position, target: " + pose_yaml(tray_target) +
                           ", gain: 2}\n    timeout_s: 3\n";
  Rig r(write_setup(planner, task), {Arm("arm", kQ0), Arm("tray", kQ0)});
  double closest = 1e9, turned = 0;
  while (!r.planner.finished()) {
    r.step();
    const dq::DualQuaternion x = tray_tip(r.arms[1]);
    const Vector3d n = (x.p * dq::Quaternion::pure(axis) * dq::conj(x.p)).vec3();
    closest = std::min(closest, n.dot(tool_at(r.arms[0]) - dq::translation(x).vec3()));
    turned = std::max(turned, std::acos(std::clamp(n.z(), -1.0, 1.0)));
  }
  EXPECT_GE(closest, 0.02 - 1e-4) << "the tool crossed the tray's plane";
  EXPECT_LT(closest, 0.02 + 2e-3) << "and came down to it";
  EXPECT_GT(turned, 0.3) << "the plane turned with the tray (rad)";
  std::printf("[ measured ] tool above the tray's plane: closest %.5f m (d_safe 0.02), the plane turned up to %.3f rad\n", closest, turned);
}

TEST(Constraints, APointOfTheToolKeepsOutOfASphere) {
  Arm probe("arm", kQ0);
  const Vector3d local{0, 0, 0.05};
  const Vector3d start = tool_at(probe, local), goal = tool_at(Arm("arm", kQTarget), local);
  const Vector3d centre = 0.5 * (start + goal);  // on the straight way
  const std::string keep_out = "  - {name: ball, robot: {subsystem: arm, point: [0, 0, 0.05]}, other: {point: [" + std::to_string(centre.x()) +
                               ", " + std::to_string(centre.y()) + ", " + std::to_string(centre.z()) + "]}, d_safe: 0.08, eta: 10}\n";
  Rig r(write_setup(kOneArm, task_with(keep_out, pose_yaml(dq::from_translation(tool_at(Arm("arm", kQTarget)))), 8)), {Arm("arm", kQ0)});
  double closest = 1e9;
  while (!r.planner.finished()) {
    r.step();
    closest = std::min(closest, (tool_at(r.arms[0], local) - centre).norm());
  }
  EXPECT_GE(closest, 0.08 - 1e-4);
  std::printf("[ measured ] tool point vs a sphere of 0.08 m on its way: closest %.5f m\n", closest);
}

// A hand coming straight down at the tool at 0.2 m/s (50 Hz samples) for 3 s, the tool yielding below it: the
// closest distance while she moves and the tool has to give way (t in [1.75 s, 2.75 s]), with the person's position
// predicted `reaction_s` past the present.
double head_on_closest(double reaction_s) {
  Arm probe("arm", kQ0);
  const Vector3d tool = tool_at(probe);
  const std::string keep_out = "  - {name: tool_off_hand, robot: {subsystem: arm}, other: {person: human}, d_safe: 0.1, eta: 20, reaction_s: " +
                               std::to_string(reaction_s) + "}\n";
  const std::string task = "name: t\nconstraints:\n" + keep_out +
                           "phases:\n  - name: hold\n    law: qp\n    levels:\n      - primitives:\n          - {variable: arm, kind: position, hold: true, gain: 5}\n"
                           "    duration_s: 2.8\n";
  Rig r(write_setup(kOneArm, task), {Arm("arm", kQ0)});
  mw::HumanState h;
  double closest = 1e9;
  for (int k = 0; !r.planner.finished(); ++k) {
    const double t = 1e-9 * static_cast<double>(r.now - 1000000000);
    if (k % 10 == 0) {
      h.hand = mw::DualQuaternion::from(dq::from_translation(tool + Vector3d(0, 0, 0.4 - 0.2 * std::min(t, 3.0))));
      h.header.stamp_ns = r.now;
      mw::HumanState copy = h;
      r.in.offer_frame(0, copy, r.now);
    }
    r.step();
    if (t >= 1.75 && t <= 2.75) closest = std::min(closest, (tool_at(r.arms[0]) - dq::translation(h.hand.to_dq()).vec3()).norm());
  }
  EXPECT_EQ(r.planner.verdict(), Verdict::kDone) << r.statuses.back().reason;
  return closest;
}

// A reaction time (the robot's delay to answer) moves the predicted person ahead: while she comes at the tool, it
// gives way that much earlier — about v · reaction_s farther from her.
TEST(Constraints, AReactionTimeKeepsAnApproachingHandFarther) {
  const double now = head_on_closest(0.0), ahead = head_on_closest(0.05);
  EXPECT_GE(now, 0.1 - 5e-4);
  EXPECT_GT(ahead, now + 5e-3) << "50 ms at 0.2 m/s is 1 cm";
  std::printf("[ measured ] hand coming at the tool at 0.2 m/s: closest while moving %.5f m predicted to the present, %.5f m "
              "with reaction_s 0.05\n", now, ahead);
}

// A tracked forearm (elbow to wrist, 0.3 m long, level) coming down at 0.2 m/s (50 Hz samples) with its middle over
// the tool: the closest distance from the tool to the segment of her last sample before each step, with the
// forearm as a segment constraint — and with only her wrist kept away, which lets the forearm's middle through.
double forearm_closest(const std::string& other) {
  Arm probe("arm", kQ0);
  const Vector3d tool = tool_at(probe);
  const std::string keep_out = "  - {name: tool_off_forearm, robot: {subsystem: arm}, other: " + other + ", d_safe: 0.1, eta: 20}\n";
  const std::string task = "name: t\nconstraints:\n" + keep_out +
                           "phases:\n  - name: hold\n    law: qp\n    levels:\n      - primitives:\n          - {variable: arm, kind: position, hold: true, gain: 5}\n"
                           "    duration_s: 3.5\n";
  Rig r(write_setup(kOneArm, task), {Arm("arm", kQ0)});
  mw::HumanState h;
  h.has_elbow = h.has_wrist = true;
  double closest = 1e9;
  for (int k = 0; !r.planner.finished(); ++k) {
    const double t = 1e-9 * static_cast<double>(r.now - 1000000000);
    if (k % 10 == 0) {
      const Vector3d mid = tool + Vector3d(0.02, 0.01, 0.4 - 0.2 * std::min(t, 3.0));
      h.elbow = mw::DualQuaternion::from(dq::from_translation(mid - Vector3d(0.15, 0, 0)));
      h.wrist = mw::DualQuaternion::from(dq::from_translation(mid + Vector3d(0.15, 0, 0)));
      h.hand = mw::DualQuaternion::from(dq::from_translation(mid + Vector3d(0.22, 0, 0)));
      h.header.stamp_ns = r.now;
      mw::HumanState copy = h;
      r.in.offer_frame(0, copy, r.now);
    }
    r.step();
    double s = 0, u = 0;
    const Vector3d p = tool_at(r.arms[0]), e = dq::translation(h.elbow.to_dq()).vec3(), w = dq::translation(h.wrist.to_dq()).vec3();
    detail::closest_points(p, p, e, w, s, u);
    closest = std::min(closest, (p - (e + u * (w - e))).norm());
  }
  EXPECT_EQ(r.planner.verdict(), Verdict::kDone) << r.statuses.back().reason;
  return closest;
}

TEST(Constraints, ATrackedForearmIsASegmentTheToolKeepsItsDistanceFrom) {
  const double segment = forearm_closest("{person: human, part: elbow, to_part: wrist}, shape: segment");
  const double wrist_only = forearm_closest("{person: human, part: wrist}");
  std::printf("[ measured ] a forearm coming down over the tool at 0.2 m/s: closest %.5f m as a segment, %.5f m keeping only "
              "the wrist away (d_safe 0.1)\n", segment, wrist_only);
  EXPECT_GE(segment, 0.1 - 5e-4);
  EXPECT_LT(wrist_only, 0.05) << "the forearm's middle passes the tool when only the wrist is kept away";
}

TEST(Constraints, AHandComingAtTheToolIsYieldedToAheadOfItsSamples) {
  Arm probe("arm", kQ0);
  const Vector3d tool = tool_at(probe);
  const std::string keep_out = "  - {name: tool_off_hand, robot: {subsystem: arm}, other: {person: human}, d_safe: 0.1, eta: 20}\n";
  const std::string task = "name: t\nconstraints:\n" + keep_out +
                           "phases:\n  - name: hold\n    law: qp\n    levels:\n      - primitives:\n          - {variable: arm, kind: position, hold: true, gain: 5}\n"
                           "    duration_s: 4\n";
  Rig r(write_setup(kOneArm, task), {Arm("arm", kQ0)});
  ASSERT_EQ(r.planner.frame_sources(), std::vector<std::string>{"human"});
  // A tracker at 50 Hz: the hand along y at 0.2 m/s, 1 cm above the tool, from 0.4 m before it to 0.4 m past it.
  mw::HumanState h;
  double closest = 1e9;
  int k = 0;
  while (!r.planner.finished()) {
    if (k++ % 10 == 0) {
      const double t = 1e-9 * static_cast<double>(r.now - 1000000000);
      h.hand = mw::DualQuaternion::from(dq::from_translation(tool + Vector3d(0, -0.4 + 0.2 * t, 0.01)));
      h.header.stamp_ns = r.now;
      mw::HumanState copy = h;
      r.in.offer_frame(0, copy, r.now);
    }
    r.step();
    closest = std::min(closest, (tool_at(r.arms[0]) - dq::translation(h.hand.to_dq()).vec3()).norm());
  }
  EXPECT_EQ(r.planner.verdict(), Verdict::kDone) << r.statuses.back().reason;
  EXPECT_GE(closest, 0.1 - 5e-4) << "distance to the last published hand sample";
  std::printf("[ measured ] hand passing the tool at 0.2 m/s, 50 Hz samples: closest %.5f m (d_safe 0.1)\n", closest);
}

// Two planes no step can satisfy together: the tool above z + 0.05 ("above") and below z − 0.05 ("below", soft or hard).
std::string contradicting_planes(double z, bool soft_below) {
  return "  - {name: above, robot: {subsystem: arm}, other: {point: [0, 0, " + std::to_string(z + 0.05) +
         "]}, shape: plane, d_safe: 0, eta: 10}\n  - {name: below, robot: {subsystem: arm}, other: {point: [0, 0, " +
         std::to_string(z - 0.05) + "], axis: [0, 0, -1]}, shape: plane, d_safe: 0, eta: 10" + (soft_below ? ", soft: true" : "") +
         "}\n";
}

TEST(Constraints, AnUnsatisfiablePairIsNamedAndNothingMoves) {
  Arm probe("arm", kQ0);
  const double z = tool_at(probe).z();
  const std::string both = contradicting_planes(z, false);
  Rig r(write_setup(kOneArm, task_with(both, pose_yaml(dq::from_translation(tool_at(probe))), 2)), {Arm("arm", kQ0)});
  for (int i = 0; i < 20; ++i) r.step();
  ASSERT_FALSE(r.statuses.empty());
  EXPECT_EQ(r.statuses.back().state, "stale");
  EXPECT_NE(r.statuses.back().reason.find("constraint '"), std::string::npos) << r.statuses.back().reason;
  EXPECT_NE(r.statuses.back().reason.find("cannot be met by any step"), std::string::npos) << r.statuses.back().reason;
  for (double v : r.out.commands[0].msg.qdot) EXPECT_EQ(v, 0.0);
  EXPECT_LT((tool_at(r.arms[0]) - tool_at(probe)).norm(), 1e-12);
}

// A tracked person's constraint poses two rows (her last sample, her predicted position) — not four — and an
// unsatisfiable pair listed after it is still named: the rows and the constraints they name stay in step.
TEST(Constraints, APersonsConstraintPosesTwoRowsAndAnUnsatisfiablePairAfterItIsNamed) {
  Arm probe("arm", kQ0);
  const double z = tool_at(probe).z();
  const std::string person = "  - {name: off_hand, robot: {subsystem: arm}, other: {person: human}, d_safe: 0.1, eta: 20}\n";
  const std::string both = contradicting_planes(z, false);
  Rig r(write_setup(kOneArm, task_with(person + both, pose_yaml(dq::from_translation(tool_at(probe))), 2)), {Arm("arm", kQ0)});
  struct Rows {
    long most{0};
  } seen;
  ctrl::set_qp_observer([](const ctrl::QpLevelRecord& q, void* u) {
    static_cast<Rows*>(u)->most = std::max(static_cast<Rows*>(u)->most, static_cast<long>(q.A_in.rows()) - 2 * q.H.rows());
  }, &seen);
  mw::HumanState h;
  h.hand = mw::DualQuaternion::from(dq::from_translation(tool_at(probe) + Vector3d(1, 0, 0)));  // far: not what binds
  for (int i = 0; i < 20; ++i) {
    h.header.stamp_ns = r.now;
    mw::HumanState copy = h;
    r.in.offer_frame(0, copy, r.now);
    r.step();
  }
  ctrl::set_qp_observer(nullptr, nullptr);
  EXPECT_EQ(seen.most, 4) << "two rows for the person, one per plane";
  ASSERT_FALSE(r.statuses.empty());
  const std::string& why = r.statuses.back().reason;
  EXPECT_TRUE(why.find("constraint 'above'") != std::string::npos || why.find("constraint 'below'") != std::string::npos) << why;
  for (double v : r.out.commands[0].msg.qdot) EXPECT_EQ(v, 0.0);
}

// The same pair with `below` soft: the hard `above` is met (the tool climbs to its plane), `below` is relaxed by the
// least slack instead of the robot stopping, and the running status names it.
TEST(Constraints, ASoftConstraintIsRelaxedWhereAHardOneLeavesNoRoomAndTheStatusNamesIt) {
  Arm probe("arm", kQ0);
  const double z = tool_at(probe).z();
  const std::string both = contradicting_planes(z, true);
  Rig r(write_setup(kOneArm, task_with(both, pose_yaml(dq::from_translation(tool_at(probe))), 2)), {Arm("arm", kQ0)});
  for (int i = 0; i < 500; ++i) r.step();
  ASSERT_FALSE(r.statuses.empty());
  EXPECT_EQ(r.statuses.back().state, "running") << r.statuses.back().reason;
  EXPECT_NE(r.statuses.back().reason.find("soft constraint 'below' relaxed by"), std::string::npos) << r.statuses.back().reason;
  EXPECT_GE(tool_at(r.arms[0]).z(), z + 0.05 - 1e-3) << "the hard plane is met";
  bool logged = false;
  for (const std::string& l : r.log) logged = logged || l.find("soft constraint 'below' relaxed") != std::string::npos;
  EXPECT_TRUE(logged) << "a log line when the relaxation begins";
}

TEST(Constraints, AVelocityLimitBoundsTheSubsystemsJoints) {
  const std::string cap = "  - {name: slow, kind: velocity_limit, subsystem: arm, max_velocity: 0.2}\n";
  Rig r(write_setup(kOneArm, task_with(cap, pose_yaml(dq::from_translation(tool_at(Arm("arm", kQTarget)))), 4)), {Arm("arm", kQ0)});
  double peak = 0;
  for (int i = 0; i < 500; ++i) {
    r.step();
    for (double v : r.out.commands[0].msg.qdot) peak = std::max(peak, std::abs(v));
  }
  EXPECT_LE(peak, 0.2 + 1e-9);
  EXPECT_GT(peak, 0.19) << "the limit binds on this motion";
}

TEST(Constraints, JointLimitsInVfiFormApproachNoFasterThanEta) {
  Arm probe("arm", kQ0);
  std::vector<double> beyond = kQ0;
  const double upper = probe.chain.upper_limits()[3];
  beyond[3] = upper + 0.3;
  const dq::DualQuaternion target = dq::from_translation(tool_at(Arm("arm", beyond)));
  for (const double eta : {2.0, 20.0}) {
    const std::string limits = "  - {name: limits, kind: joint_limits, eta: " + std::to_string(eta) + "}\n";
    Rig r(write_setup(kOneArm, task_with(limits, pose_yaml(target), 3)), {Arm("arm", kQ0)});
    double worst_rate = 0;
    while (!r.planner.finished()) {
      r.step();
      const double gap = upper - r.arms[0].q[3];
      ASSERT_GE(gap, -1e-9);
      const double rate = r.out.commands[0].msg.qdot[3];
      if (gap > 1e-6) worst_rate = std::max(worst_rate, rate / gap);
    }
    EXPECT_LE(worst_rate, eta * (1 + 1e-6)) << "q̇ <= η (q_max − q)";
  }
}

TEST(ConstraintsSetup, BadConstraintsAreRefusedWithFileFieldAndValue) {
  const std::string target = pose_yaml(dq::from_translation(Vector3d(0.3, 0, 0.5)));
  const auto task = [&](const std::string& c) { return task_with(c, target); };
  EXPECT_NE(refusal(kOneArm, task("  - {name: a, robot: {subsystem: leg}, other: {}}\n")).find("constraints[0].robot.subsystem: 'leg' is not one of the planner's subsystems"), std::string::npos);
  EXPECT_NE(refusal(kOneArm, task("  - {name: a, robot: {subsystem: arm}, other: {}, shape: cone}\n")).find("constraints[0].shape: 'cone', expected point, line, plane or segment"), std::string::npos);
  EXPECT_NE(refusal(kOneArm, task("  - {name: a, robot: {subsystem: arm}, other: {person: human}, shape: plane}\n")).find("is fixed in the world"), std::string::npos);
  EXPECT_NE(refusal(kOneArm, task("  - {name: a, robot: {subsystem: arm}, other: {point: [0, 0, 1], to_part: wrist}, shape: segment}\n")).find(".other.to_part: needs person"), std::string::npos);
  EXPECT_NE(refusal(kOneArm, task("  - {name: a, robot: {subsystem: arm}, other: {point: [0, 0, 1]}, weight: 5}\n")).find(".weight: the slack's weight of a soft constraint"), std::string::npos);
  EXPECT_NE(refusal(kOneArm, task("  - {name: a, robot: {subsystem: arm}, other: {point: [0, 0, 1]}, soft: true, weight: -1}\n")).find(".weight: -1, expected 0 < weight"), std::string::npos);
  EXPECT_NE(refusal(kOneArm, task("  - {name: a, kind: joint_limits, soft: true}\n")).find("soft and weight belong to kind distance"), std::string::npos);
  EXPECT_NE(refusal(kOneArm, task("  - {name: a, robot: {subsystem: arm, axis: [1, 0, 0]}, other: {point: [0, 0, 1]}, shape: plane}\n")).find(".robot.axis: the robot's side is a point, or a line with shape line"), std::string::npos);
  EXPECT_EQ(refusal(kOneArm, task("  - {name: a, robot: {subsystem: arm, axis: [1, 0, 0]}, other: {point: [0, 0, 1], axis: [0, 1, 0]}, shape: line, d_safe: 0.05}\n")), "accepted");
  EXPECT_NE(refusal(kOneArm, task("  - {name: a, robot: {subsystem: arm}, other: {person: human, to_part: wrist}}\n")).find("to_part and to_point are a segment's second end"), std::string::npos);
  EXPECT_NE(refusal(kOneArm, task("  - {name: a, robot: {subsystem: arm}, other: {person: human, part: elbow}, shape: segment}\n")).find("two parts of a person"), std::string::npos);
  EXPECT_NE(refusal(kOneArm, task("  - {name: a, robot: {subsystem: arm}, other: {person: human, to_part: knee}, shape: segment}\n")).find("to_part"), std::string::npos);
  EXPECT_NE(refusal(kOneArm, task("  - {robot: {subsystem: arm}, other: {}}\n")).find("constraints[0].name: missing"), std::string::npos);
  EXPECT_NE(refusal(kOneArm, task("  - {name: a, robot: {subsystem: arm}, other: {}, d_safe: .nan}\n")).find("constraints[0].d_safe: expected a finite number, got '.nan'"), std::string::npos);
  EXPECT_NE(refusal(kOneArm, task("  - {name: a, robot: {subsystem: arm}, other: {}, d_safe: -0.5}\n")).find("constraints[0].d_safe: -0.5, expected 0..100 m"), std::string::npos)
      << refusal(kOneArm, task("  - {name: a, robot: {subsystem: arm}, other: {}, d_safe: -0.5}\n"));
  EXPECT_NE(refusal(kOneArm, task("  - {name: a, robot: {subsystem: arm}, other: {point: [1, 2]}}\n")).find("constraints[0].other.point: 2 numbers, expected 3"), std::string::npos);
  EXPECT_NE(refusal(kOneArm, task("  - {name: a, robot: {subsystem: arm}, other: {axis: [0, 0, 0]}, shape: line}\n")).find("other.axis: a zero vector"), std::string::npos);
  EXPECT_NE(refusal(kOneArm, task("  - {name: a, kind: velocity_limit, subsystem: arm, max_velocity: -1}\n")).find("max_velocity: -1, expected 0 < max_velocity"), std::string::npos);
  EXPECT_NE(refusal(kOneArm, task("  - {name: a, robot: {subsystem: arm}, other: {}, eta: 1e9}\n")).find("constraints[0].eta: 1000000000, expected 0 < eta <= 1000"), std::string::npos);
  EXPECT_NE(refusal(kOneArm, task("  - {name: a, robot: {subsystem: arm, to_frame: elbow}, other: {}}\n")).find("constraints[0].robot: to_frame, to_part and to_point are a segment's second end"), std::string::npos);
  EXPECT_NE(refusal(kOneArm, task("  - {name: a, robot: {subsystem: arm}, other: {point: [0, 0, 1]}, shape: segment}\n")).find("constraints[0].other: a segment runs between two frames of a subsystem"), std::string::npos);
  EXPECT_NE(refusal(kOneArm, task("  - {name: a, robot: {subsystem: arm}, other: {person: human, frame: elbow}}\n")).find("constraints[0].other.frame: a frame of a subsystem's state needs subsystem"), std::string::npos);
  EXPECT_NE(refusal(kOneArm, task("  - {name: a, robot: {subsystem: arm, to_point: [1, .nan, 0]}, other: {}}\n")).find("to_point"), std::string::npos);
  EXPECT_NE(refusal(kOneArm, task("  - {name: a, robot: {subsystem: arm}, other: {}, reaction_s: 0.1}\n")).find("constraints[0].reaction_s: predicts a tracked person's position"), std::string::npos);
  EXPECT_NE(refusal(kOneArm, task("  - {name: a, robot: {subsystem: arm}, other: {person: human}, reaction_s: 5}\n")).find("constraints[0].reaction_s: 5, expected 0..1 s"), std::string::npos);
  std::string prioritized = task("  - {name: a, robot: {subsystem: arm}, other: {}}\n");
  prioritized.replace(prioritized.find("    law: qp\n"), 12, "");
  EXPECT_NE(refusal(kOneArm, prioritized).find("phases[0].law: 'prioritized' with 1 constraint(s) (the task's and the phase's): constraints need law: qp"),
            std::string::npos)
      << refusal(kOneArm, prioritized);
}

}  // namespace
}  // namespace duet::plan
