// SPDX-License-Identifier: Apache-2.0
// The generated MJCF in MuJoCo 2.2.2: for every serial robot file (standard D-H, modified D-H, URDF, torsos) the
// tool site's pose after mj_kinematics equals libs/kinematics' fkm for random q within the limits; an unpowered LWR 4
// falls under gravity; bad masses are refused.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <Eigen/Geometry>
#include <cstdio>
#include <fstream>
#include <random>

#include "duet/error.hpp"
#include "duet/kin/robot_description.hpp"
#include "duet/physics/mjcf.hpp"
#include "duet/testing/paths.hpp"

namespace {

using duet::testing::source_path;

struct Model {
  mjModel* m{nullptr};
  mjData* d{nullptr};
  explicit Model(const std::string& xml) {
    const std::string path = ::testing::TempDir() + "/duet_mjcf_" + std::to_string(::getpid()) + ".xml";
    std::ofstream(path) << xml;
    char err[1000] = "";
    m = mj_loadXML(path.c_str(), nullptr, err, sizeof err);
    std::remove(path.c_str());
    EXPECT_NE(m, nullptr) << err << "\n" << xml;
    if (m) d = mj_makeData(m);
  }
  ~Model() {
    if (d) mj_deleteData(d);
    if (m) mj_deleteModel(m);
  }
};

class EveryRobotFile : public ::testing::TestWithParam<const char*> {};

TEST_P(EveryRobotFile, ToolSitePoseEqualsTheKinematicsForRandomQ) {
  const auto chain = duet::kin::load_robot(source_path(std::string("config/robots/") + GetParam()));
  Model model(duet::physics::mjcf_model(chain, {}, chain.name()));
  ASSERT_NE(model.m, nullptr);
  ASSERT_EQ(model.m->nq, chain.dof());
  const int site = mj_name2id(model.m, mjOBJ_SITE, "tool");
  ASSERT_GE(site, 0);
  std::mt19937 rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    Eigen::VectorXd q(chain.dof());
    for (int i = 0; i < chain.dof(); ++i) {
      const double lo = std::max(chain.lower_limits()[i], -3.0), hi = std::min(chain.upper_limits()[i], 3.0);
      q[i] = std::uniform_real_distribution<double>(lo, hi)(rng);
      model.d->qpos[i] = q[i];
    }
    mj_kinematics(model.m, model.d);
    const duet::dq::DualQuaternion x = chain.fkm(q);
    const Eigen::Vector3d p = duet::dq::translation(x).vec3();
    const Eigen::Matrix3d R = Eigen::Quaterniond(x.p.w, x.p.x, x.p.y, x.p.z).toRotationMatrix();
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(model.d->site_xpos[3 * site + k], p[k], 1e-9) << GetParam() << " trial " << trial;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(model.d->site_xmat[9 * site + 3 * r + c], R(r, c), 1e-9) << GetParam();
  }
}

INSTANTIATE_TEST_SUITE_P(Robots, EveryRobotFile,
                         ::testing::Values("kuka_lwr4.yaml", "kuka_lwr4_urdf.yaml", "hoap3_left_arm.yaml", "hoap3_right_arm.yaml",
                                           "torso_1dof.yaml", "torso_2dof.yaml"),
                         [](const ::testing::TestParamInfo<const char*>& p) {
                           std::string n = p.param;
                           return n.substr(0, n.find('.'));
                         });

TEST(Mjcf, AnUnpoweredLwr4FallsUnderGravity) {
  const auto chain = duet::kin::load_robot(source_path("config/robots/kuka_lwr4.yaml"));
  duet::physics::MjcfOptions o;
  o.link_masses = {2.7, 2.7, 2.7, 2.7, 1.7, 1.6, 0.3};  // LWR 4: ≈ 14 kg over its seven links (documented assumption)
  Model model(duet::physics::mjcf_model(chain, o, "lwr4"));
  ASSERT_NE(model.m, nullptr);
  model.d->qpos[1] = 0.5;  // shoulder bent: the arm's weight has a lever arm about joint 2
  mj_forward(model.m, model.d);
  const double q1 = model.d->qpos[1];
  for (int i = 0; i < 1000; ++i) mj_step(model.m, model.d);  // 1 s, no actuation
  EXPECT_GT(std::abs(model.d->qpos[1] - q1), 0.1) << "joint 2 did not move under gravity: " << model.d->qpos[1];
}

TEST(Mjcf, AServoedLwr4TracksAVelocityCommandWithAMeasuredLag) {
  const auto chain = duet::kin::load_robot(source_path("config/robots/kuka_lwr4.yaml"));
  duet::physics::MjcfOptions o;
  o.link_masses = {2.7, 2.7, 2.7, 2.7, 1.7, 1.6, 0.3};
  o.servo_kp = 800;
  o.joint_damping = 40;
  Model model(duet::physics::mjcf_model(chain, o, "lwr4_servo"));
  ASSERT_NE(model.m, nullptr);
  ASSERT_EQ(model.m->nu, 7);
  model.d->qpos[1] = 0.5;
  for (int i = 0; i < 7; ++i) model.d->ctrl[i] = model.d->qpos[i];
  mj_forward(model.m, model.d);
  // q̇ = 0.3 rad/s on joint 2 integrated into its set-point (what the `mujoco` driver will do), gravity compensated.
  const double v = 0.3;
  double max_lag = 0;
  for (int k = 0; k < 2000; ++k) {
    model.d->ctrl[1] += v * model.m->opt.timestep;
    for (int i = 0; i < model.m->nv; ++i) model.d->qfrc_applied[i] = model.d->qfrc_bias[i];
    mj_step(model.m, model.d);
    if (k > 1000) max_lag = std::max(max_lag, model.d->ctrl[1] - model.d->qpos[1]);
  }
  const double lag_s = max_lag / v;
  std::printf("[ measured ] servo kp 800, damping 40: joint 2 lags its set-point by %.4f rad = %.1f ms at 0.3 rad/s\n", max_lag, 1e3 * lag_s);
  EXPECT_GT(max_lag, 0.0) << "a servo lags";
  EXPECT_LT(lag_s, 0.2) << "and tracks";
  EXPECT_NEAR(model.d->qvel[1], v, 0.02) << "in steady state it moves at the commanded rate";
}

TEST(Mjcf, RefusesMassesThatAreNotPositiveOrDoNotMatchTheJoints) {
  const auto chain = duet::kin::load_robot(source_path("config/robots/kuka_lwr4.yaml"));
  duet::physics::MjcfOptions o;
  o.link_masses = {1, 1};
  EXPECT_THROW(duet::physics::mjcf_body_tree(chain, o), duet::ModelError);
  o.link_masses.assign(7, 1.0);
  o.link_masses[3] = std::nan("");
  EXPECT_THROW(duet::physics::mjcf_body_tree(chain, o), duet::ModelError);
  o.link_masses.clear();
  o.total_mass = -1;
  EXPECT_THROW(duet::physics::mjcf_body_tree(chain, o), duet::ModelError);
}

}  // namespace
