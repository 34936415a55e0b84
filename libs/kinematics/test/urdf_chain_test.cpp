// SPDX-License-Identifier: Apache-2.0
#include "duet/kin/urdf_chain.hpp"

#include <gtest/gtest.h>

#include "duet/testing/compare.hpp"
#include "duet/testing/finite_difference.hpp"
#include "duet/testing/random.hpp"
#include "test_robots.hpp"

namespace duet::kin {
namespace {

using duet::testing::compare_matrices;

TEST(UrdfChain, LwrUrdfEqualsTheDhTable) {
  const SerialChain dh = test::lwr4();
  const SerialChain urdf = load_urdf_chain(test::robot_file("kuka_lwr4.urdf"), "lwr4_base", "lwr4_tool");
  ASSERT_EQ(urdf.dof(), 7);
  EXPECT_EQ(urdf.joint_names()[2], "e1");
  EXPECT_NEAR(urdf.upper_limits()[1], 2.094, 0.0);
  EXPECT_NEAR(urdf.velocity_limits()[4], 3.56, 0.0);
  duet::testing::Rng rng;
  SCOPED_TRACE(rng.describe());
  for (int s = 0; s < 100; ++s) {
    const Eigen::VectorXd q = rng.vector(7, -3, 3);
    // Same pose up to the sign of the dual quaternion (both represent the same rigid motion; here the
    // products happen to agree exactly in sign too).
    EXPECT_TRUE(duet::testing::compare_dq(urdf.fkm(q), dh.fkm(q), 1e-12));
    EXPECT_TRUE(compare_matrices(urdf.pose_jacobian(q), dh.pose_jacobian(q), 1e-12));
  }
}

// A URDF exercising fixed joints in the middle and at the end, a prismatic joint, a continuous joint and
// non-principal axes.
constexpr const char* kOddRobot = R"(<?xml version="1.0"?>
<robot name="odd">
  <link name="world"/><link name="a"/><link name="b"/><link name="c"/><link name="d"/><link name="e"/><link name="tool"/>
  <link name="side"/>
  <joint name="fixed_mount" type="fixed"><parent link="world"/><child link="a"/><origin xyz="0.1 0 0.2" rpy="0.1 0.2 0.3"/></joint>
  <joint name="j1" type="revolute"><parent link="a"/><child link="b"/><origin xyz="0 0.1 0" rpy="0 0 0"/>
    <axis xyz="1 1 0"/><limit lower="-1" upper="1" effort="1" velocity="2"/></joint>
  <joint name="j2" type="prismatic"><parent link="b"/><child link="c"/><origin xyz="0 0 0.3" rpy="0.5 0 0"/>
    <axis xyz="0 0.6 0.8"/><limit lower="0" upper="0.5" effort="1" velocity="0.1"/></joint>
  <joint name="mid" type="fixed"><parent link="c"/><child link="d"/><origin xyz="0.05 0 0" rpy="0 1.0 0"/></joint>
  <joint name="j3" type="continuous"><parent link="d"/><child link="e"/><origin xyz="0 0 0.1" rpy="0 0 0.7"/>
    <axis xyz="0 0 -1"/></joint>
  <joint name="end" type="fixed"><parent link="e"/><child link="tool"/><origin xyz="0 0 0.15" rpy="0.3 0 0"/></joint>
  <joint name="branch" type="fixed"><parent link="a"/><child link="side"/></joint>
</robot>)";

TEST(UrdfChain, AnyAxisPrismaticContinuousAndFixedJointsMatchFiniteDifferences) {
  const SerialChain c = urdf_chain_from_string(kOddRobot, "odd.urdf", "world", "tool");
  ASSERT_EQ(c.dof(), 3);
  EXPECT_EQ(c.joints()[1].type, JointType::kPrismatic);
  EXPECT_TRUE(std::isinf(c.upper_limits()[2]));  // continuous
  duet::testing::Rng rng;
  SCOPED_TRACE(rng.describe());
  for (int s = 0; s < 50; ++s) {
    const Eigen::VectorXd q = rng.vector(3, -2, 2);
    const auto f = [&](const Eigen::VectorXd& v) { return c.fkm(v).vec8(); };
    EXPECT_TRUE(compare_matrices(c.pose_jacobian(q), duet::testing::numerical_jacobian<8>(f, q),
                                 duet::testing::kFdTolerance));
  }
  // At q = 0 the tip is the product of all origins.
  const auto o = [](double x, double y, double z, double r, double p, double yaw) {
    const dq::Quaternion q = dq::rotation(yaw, {0, 0, 1}) * dq::rotation(p, {0, 1, 0}) * dq::rotation(r, {1, 0, 0});
    return dq::from_rotation_translation(q, {0, x, y, z});
  };
  const dq::DualQuaternion expected = o(0.1, 0, 0.2, 0.1, 0.2, 0.3) * o(0, 0.1, 0, 0, 0, 0) * o(0, 0, 0.3, 0.5, 0, 0) *
                                      o(0.05, 0, 0, 0, 1.0, 0) * o(0, 0, 0.1, 0, 0, 0.7) * o(0, 0, 0.15, 0.3, 0, 0);
  EXPECT_TRUE(duet::testing::compare_dq(c.fkm(Eigen::Vector3d::Zero()), expected, 1e-14));
}

TEST(UrdfChain, ErrorsNameTheFileAndTheLink) {
  DUET_EXPECT_THROWS_MESSAGE(load_urdf_chain("/no/such.urdf", "a", "b"), ModelError, "/no/such.urdf", "cannot open");
  DUET_EXPECT_THROWS_MESSAGE(urdf_chain_from_string(kOddRobot, "odd.urdf", "world", "hand"), ModelError, "odd.urdf",
                             "tip_link 'hand'");
  DUET_EXPECT_THROWS_MESSAGE(urdf_chain_from_string(kOddRobot, "odd.urdf", "sky", "tool"), ModelError, "base_link 'sky'");
  DUET_EXPECT_THROWS_MESSAGE(urdf_chain_from_string(kOddRobot, "odd.urdf", "side", "tool"), ModelError,
                             "not an ancestor");
  DUET_EXPECT_THROWS_MESSAGE(urdf_chain_from_string("<robot>", "broken.urdf", "a", "b"), ModelError, "broken.urdf",
                             "not a valid URDF");
  DUET_EXPECT_THROWS_MESSAGE(urdf_chain_from_string(kOddRobot, "odd.urdf", "world", "a"), ModelError, "no moving joint");
  const std::string floating = R"(<robot name="f"><link name="w"/><link name="b"/>
    <joint name="free" type="floating"><parent link="w"/><child link="b"/></joint></robot>)";
  DUET_EXPECT_THROWS_MESSAGE(urdf_chain_from_string(floating, "f.urdf", "w", "b"), ModelError, "joint 'free'",
                             "floating or planar");
}

// Found by fuzz/urdf_chain_fuzz.cpp in a clean-clone run: an origin of 7.7e38 m is finite, and its pose's dual part then
// failed the unit-norm check the fuzzer asserts. Offsets beyond 1 km are refused with the number.
TEST(UrdfChain, AnAbsurdJointOffsetIsRefusedWithTheNumber) {
  const std::string far = R"(<robot name="r"><link name="a"/><link name="b"/>
    <joint name="j" type="revolute"><parent link="a"/><child link="b"/><origin xyz="5 7.7e38 0.3" rpy="0 0 0"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>)";
  DUET_EXPECT_THROWS_MESSAGE(urdf_chain_from_string(far, "far.urdf", "a", "b"), ModelError, "far.urdf", "joint 'j'",
                             "origin xyz component 7.69", "expected at most 1000 m in magnitude");
}

// Found by fuzz/urdf_chain_fuzz.cpp (issue #17): urdfdom accepts a joint whose parent is its own child when the
// robot's root tree is elsewhere; walking up from the tip then looped for ever.
TEST(UrdfChain, AJointThatIsItsOwnParentIsACycleNotAHang) {
  const std::string loop = R"(<robot name="l"><link name="base"/><link name="a"/><link name="b"/><link name="tip"/>
    <joint name="j1" type="revolute"><parent link="base"/><child link="a"/><axis xyz="0 0 1"/>
      <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
    <joint name="j2" type="revolute"><parent link="b"/><child link="b"/><axis xyz="0 0 1"/>
      <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
    <joint name="j3" type="revolute"><parent link="b"/><child link="tip"/><axis xyz="0 0 1"/>
      <limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>)";
  DUET_EXPECT_THROWS_MESSAGE(urdf_chain_from_string(loop, "loop.urdf", "base", "tip"), ModelError, "loop.urdf", "cycle");
}

// Found by fuzz/urdf_chain_fuzz.cpp (issue #17): a UTF-8 sequence cut short at the end made TinyXML 2.6.2 (under
// urdfdom) read past the text — a heap-buffer-overflow. Invalid UTF-8 and NUL bytes are refused before parsing.
TEST(UrdfChain, TextThatIsNotUtf8IsRefusedBeforeTheXmlParserSeesIt) {
  const std::string good = R"(<robot name="r"><link name="base"/><link name="tip"/>
    <joint name="j" type="revolute"><parent link="base"/><child link="tip"/><axis xyz="0 0 1"/>
      <limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>)";
  EXPECT_EQ(urdf_chain_from_string(good + "<!-- caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\xa4\x96 -->", "ok.urdf", "base", "tip").dof(), 1);
  for (const std::string& tail : {std::string("\xff\x29\xdf"), std::string("\xdf"), std::string("\xe2\x82"), std::string("\xc0\xaf"),
                                  std::string("\xed\xa0\x80"), std::string("\xf4\x90\x80\x80"), std::string("a\0b", 3)}) {
    DUET_EXPECT_THROWS_MESSAGE(urdf_chain_from_string(good + tail, "bad.urdf", "base", "tip"), ModelError, "bad.urdf",
                               "not valid UTF-8 at byte " + std::to_string(good.size() + (tail[0] == 'a' ? 1 : 0)));
  }
}

TEST(UrdfChain, LimitsOutOfOrderAreRefused) {
  const std::string bad = R"(<robot name="r"><link name="base"/><link name="tip"/>
    <joint name="j" type="revolute"><parent link="base"/><child link="tip"/><axis xyz="0 0 1"/>
      <limit lower="1" upper="-1" effort="1" velocity="1"/></joint></robot>)";
  DUET_EXPECT_THROWS_MESSAGE(urdf_chain_from_string(bad, "bad.urdf", "base", "tip"), ModelError, "joint 'j'", "above upper");
}

}  // namespace
}  // namespace duet::kin
