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

// Examples 3.4-3.5 under physics: the two LWR 4 of the broom scenario hold a 0.5 kg broom through two welds, servoed
// at the broom configuration with gravity compensation. At rest the welds carry exactly the broom's weight.
TEST(Mjcf, TheWeldsOfAStaticHeldBroomCarryItsWeight) {
  const auto arm = duet::kin::load_robot(source_path("config/robots/kuka_lwr4.yaml"));
  const duet::dq::DualQuaternion mount_l = duet::dq::from_translation(Eigen::Vector3d(0, 0.15, 0));
  const duet::dq::DualQuaternion mount_r = duet::dq::from_translation(Eigen::Vector3d(0, -0.15, 0));
  Eigen::VectorXd ql(7), qr(7);
  ql << 0.46, 1.08, 0.0, -1.01, 0.26, 0.78, 0.27;
  qr << -0.35, 0.21, -0.43, -1.74, 0.04, 1.16, -0.20;  // config/components/broom/arm_*.yaml
  const duet::dq::DualQuaternion xl = mount_l * arm.fkm(ql), xr = mount_r * arm.fkm(qr);
  const Eigen::Vector3d to_right = duet::dq::translation(duet::dq::conj(xl) * xr).vec3();
  duet::physics::MjcfOptions o;
  o.link_masses = {2.7, 2.7, 2.7, 2.7, 1.7, 1.6, 0.3};
  o.servo_kp = 3000;
  o.joint_damping = 60;
  std::vector<duet::physics::SceneArm> arms = {{arm, mount_l, ql, o}, {arm, mount_r, qr, o}};
  arms[0].options.prefix = "arm_left/";
  arms[1].options.prefix = "arm_right/";
  duet::physics::HeldObject broom;  // 1 m along the line through both hands, its frame at the left hand
  broom.name = "broom";
  broom.pose = xl;
  const Eigen::Vector3d along = to_right.normalized();
  broom.from = -0.3 * along;
  broom.to = (to_right.norm() + 0.3) * along;
  const std::string xml = duet::physics::mjcf_held_object_scene(arms, broom, "broom");
  Model model(xml);
  ASSERT_NE(model.m, nullptr);
  for (int i = 0; i < 7; ++i) {
    model.d->qpos[i] = model.d->ctrl[i] = ql[i];
    model.d->qpos[7 + i] = model.d->ctrl[7 + i] = qr[i];
  }
  mj_forward(model.m, model.d);
  const int broom_dof = model.m->jnt_dofadr[mj_name2id(model.m, mjOBJ_JOINT, "broom")];
  for (int k = 0; k < 3000; ++k) {
    for (int i = 0; i < 14; ++i) model.d->qfrc_applied[i] = model.d->qfrc_bias[i];  // the arms' gravity compensation
    mj_step(model.m, model.d);
  }
  mj_forward(model.m, model.d);
  // The force each weld exerts on the broom: the translational part of J^T f over the weld's rows (world frame).
  Eigen::Vector3d f[2] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  for (int r = 0; r < model.d->nefc; ++r) {
    if (model.d->efc_type[r] != mjCNSTR_EQUALITY) continue;
    const int which = model.d->efc_id[r];
    for (int a = 0; a < 3; ++a) f[which][a] += model.d->efc_J[r * model.m->nv + broom_dof + a] * model.d->efc_force[r];
  }
  const Eigen::Vector3d total = f[0] + f[1];
  const double weight = 0.5 * 9.81;
  std::printf("[ measured ] static broom: weld forces left (%.3f %.3f %.3f) N, right (%.3f %.3f %.3f) N, sum z %.4f N vs weight %.4f N; "
              "broom speed %.2e m/s\n", f[0].x(), f[0].y(), f[0].z(), f[1].x(), f[1].y(), f[1].z(), total.z(), weight,
              Eigen::Map<const Eigen::Vector3d>(model.d->qvel + broom_dof).norm());
  EXPECT_NEAR(total.z(), weight, 0.01 * weight);
  EXPECT_NEAR(total.x(), 0.0, 0.01 * weight);
  EXPECT_NEAR(total.y(), 0.0, 0.01 * weight);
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
