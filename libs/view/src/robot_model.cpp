// SPDX-License-Identifier: Apache-2.0
#include "duet/cfg/file_paths.hpp"
#include "duet/view/robot_model.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>

#include "duet/cfg/yaml_proto.hpp"
#include "duet/config/components.pb.h"
#include "duet/error.hpp"
#include "duet/kin/robot_description.hpp"
#include "duet/launch/deployment.hpp"
#include "duet/plan/setup.hpp"

namespace duet::view {
namespace {

using dq::DualQuaternion;

std::string xyz_rpy(const DualQuaternion& x) {
  const dq::Quaternion t = dq::translation(x);
  const Eigen::Matrix3d R = Eigen::Quaterniond(x.p.w, x.p.x, x.p.y, x.p.z).normalized().toRotationMatrix();
  // URDF rpy: R = Rz(yaw) Ry(pitch) Rx(roll).
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  double roll, yaw;
  if (std::abs(std::cos(pitch)) > 1e-9) {
    roll = std::atan2(R(2, 1), R(2, 2));
    yaw = std::atan2(R(1, 0), R(0, 0));
  } else {  // gimbal lock: all of the rotation in yaw
    roll = 0;
    yaw = std::atan2(-R(0, 1), R(1, 1));
  }
  std::ostringstream s;
  s.precision(17);
  s << "xyz=\"" << t.x << ' ' << t.y << ' ' << t.z << "\" rpy=\"" << roll << ' ' << pitch << ' ' << yaw << "\"";
  return s.str();
}

/// A cylinder from the link frame's origin to `to` (in that frame), as a URDF visual.
std::string segment(const Vector3d& to, double radius) {
  const double len = to.norm();
  if (len < 1e-6) return "";
  const Eigen::Quaterniond q = Eigen::Quaterniond::FromTwoVectors(Vector3d::UnitZ(), to / len);
  const DualQuaternion pose = dq::from_rotation_translation(dq::Quaternion{q.w(), q.x(), q.y(), q.z()},
                                                            dq::Quaternion::pure(0.5 * to));
  std::ostringstream s;
  s << "    <visual><origin " << xyz_rpy(pose) << "/><geometry><cylinder radius=\"" << radius << "\" length=\"" << len
    << "\"/></geometry><material name=\"duet_link\"/></visual>\n";
  return s.str();
}

void link(std::ostringstream& u, const std::string& name, const std::string& visuals) {
  u << "  <link name=\"" << name << "\">\n" << visuals << "  </link>\n";
}
void joint(std::ostringstream& u, const std::string& name, const char* type, const std::string& parent, const std::string& child,
           const DualQuaternion& origin, const Vector3d& axis = Vector3d::UnitZ(), const kin::JointLimits* lim = nullptr) {
  u << "  <joint name=\"" << name << "\" type=\"" << type << "\">\n    <parent link=\"" << parent << "\"/><child link=\"" << child
    << "\"/>\n    <origin " << xyz_rpy(origin) << "/>\n";
  if (std::string(type) != "fixed") u << "    <axis xyz=\"" << axis.x() << ' ' << axis.y() << ' ' << axis.z() << "\"/>\n";
  if (lim) {
    const auto finite = [](double v, double fallback) { return std::isfinite(v) ? v : fallback; };
    u << "    <limit lower=\"" << finite(lim->lower, -1e3) << "\" upper=\"" << finite(lim->upper, 1e3) << "\" effort=\"100\" velocity=\""
      << finite(lim->velocity, 10) << "\"/>\n";
  }
  u << "  </joint>\n";
}

std::string tool_of(const std::string& parent) { return parent.empty() ? "world" : parent + "/tool"; }

}  // namespace

RobotModel load_robot_model(const std::string& deployment_path) {
  const launch::ResolvedDeployment d = launch::load_deployment(deployment_path);
  RobotModel m;
  const launch::ResolvedComponent* planner = nullptr;
  std::map<std::string, const launch::ResolvedComponent*> by_instance;
  for (const auto& c : d.components) {
    by_instance[c.instance] = &c;
    if (c.kind == "planner") planner = &c;
  }
  DUET_THROW_UNLESS(ConfigError, planner != nullptr, deployment_path, ": no planner component: duet view takes the robot's "
                    "subsystem tree from the planner's file");
  const plan::PlannerSetup setup = plan::load_planner(planner->config_path);
  m.robot_name = setup.planner.robot_name();
  m.left_arm = setup.planner.left_arm();
  m.right_arm = setup.planner.right_arm();
  for (const auto& s : setup.planner.subsystems()) {
    const auto it = by_instance.find(s.instance());
    DUET_THROW_UNLESS(ConfigError, it != by_instance.end(), planner->config_path, ": subsystems: '", s.instance(),
                      "' is not a component of ", deployment_path);
    // A person (chapter 5) is drawn from her own state topic, not as a link chain: her file is no arm's.
    if (it->second->kind == "human_perception") continue;
    SubsystemModel sm;
    sm.instance = s.instance();
    sm.parent = s.parent();
    if (s.mount_size()) sm.mount = kin::frame_from_config(s.mount(), planner->config_path, "subsystems[" + s.instance() + "].mount");
    const launch::ResolvedComponent& c = *it->second;
    if (c.kind == "base_odometry") {
      sm.is_base = true;
    } else {
      config::ArmComponentConfig a;
      cfg::load_yaml_file(c.config_path, a);
      sm.chain = kin::load_robot(cfg::path_beside(c.config_path, a.robot()));
    }
    m.subsystems.push_back(std::move(sm));
  }
  return m;
}

std::string urdf_of(const RobotModel& m) {
  std::ostringstream u;
  u << "<?xml version=\"1.0\"?>\n<!-- Generated by duet view from the deployment's robot files -->\n<robot name=\""
    << (m.robot_name.empty() ? "duet" : m.robot_name) << "\">\n"
    << "  <material name=\"duet_link\"><color rgba=\"0.85 0.55 0.15 1\"/></material>\n"
    << "  <material name=\"duet_joint\"><color rgba=\"0.25 0.3 0.35 1\"/></material>\n";
  link(u, "world", "");
  const std::string ball = "    <visual><geometry><sphere radius=\"0.05\"/></geometry><material name=\"duet_joint\"/></visual>\n";
  for (const SubsystemModel& s : m.subsystems) {
    const std::string p = s.instance + "/";
    if (s.is_base) {
      link(u, p + "x", "");
      link(u, p + "y", "");
      link(u, p + "tool", "    <visual><origin xyz=\"0 0 0.1\" rpy=\"0 0 0\"/><geometry><box size=\"0.6 0.45 0.2\"/></geometry>"
                          "<material name=\"duet_joint\"/></visual>\n");
      joint(u, p + "mount", "fixed", tool_of(s.parent), p + "mount", s.mount);
      link(u, p + "mount", "");
      joint(u, p + "x", "prismatic", p + "mount", p + "x", DualQuaternion::identity(), Vector3d::UnitX());
      joint(u, p + "y", "prismatic", p + "x", p + "y", DualQuaternion::identity(), Vector3d::UnitY());
      joint(u, p + "phi", "continuous", p + "y", p + "tool", DualQuaternion::identity(), Vector3d::UnitZ());
      continue;
    }
    const auto& js = s.chain.joints();
    link(u, p + "mount", js.empty() ? "" : segment(dq::translation(s.chain.joint_origin(0)).vec3(), 0.035));
    joint(u, p + "mount", "fixed", tool_of(s.parent), p + "mount", s.mount);
    for (std::size_t i = 0; i < js.size(); ++i) {
      const DualQuaternion next = i + 1 < js.size() ? s.chain.joint_origin(i + 1) : js[i].post * s.chain.effector();
      link(u, p + "link_" + std::to_string(i + 1), ball + segment(dq::translation(next).vec3(), 0.035));
      joint(u, p + js[i].name, js[i].type == kin::JointType::kRevolute ? "revolute" : "prismatic",
            i == 0 ? p + "mount" : p + "link_" + std::to_string(i), p + "link_" + std::to_string(i + 1), s.chain.joint_origin(i),
            js[i].axis, &js[i].limits);
    }
    link(u, p + "tool", "    <visual><geometry><sphere radius=\"0.03\"/></geometry><material name=\"duet_joint\"/></visual>\n");
    joint(u, p + "tool", "fixed", js.empty() ? p + "mount" : p + "link_" + std::to_string(js.size()), p + "tool",
          js.empty() ? s.chain.base() * s.chain.effector() : js.back().post * s.chain.effector());
  }
  u << "</robot>\n";
  return u.str();
}

void frames_of(const SubsystemModel& s, const Eigen::Ref<const Eigen::VectorXd>& q, std::vector<Transform>& out) {
  const std::string p = s.instance + "/";
  out.push_back({tool_of(s.parent), p + "mount", s.mount});
  if (s.is_base) {
    if (q.size() < 3) return;
    out.push_back({p + "mount", p + "x", dq::from_translation(Vector3d(q[0], 0, 0))});
    out.push_back({p + "x", p + "y", dq::from_translation(Vector3d(0, q[1], 0))});
    out.push_back({p + "y", p + "tool", dq::from_rotation_translation(dq::rotation(q[2], Vector3d::UnitZ()), dq::Quaternion{})});
    return;
  }
  const auto& js = s.chain.joints();
  if (q.size() != static_cast<Eigen::Index>(js.size())) return;
  for (std::size_t i = 0; i < js.size(); ++i)
    out.push_back({i == 0 ? p + "mount" : p + "link_" + std::to_string(i), p + "link_" + std::to_string(i + 1),
                   s.chain.joint_origin(i) * kin::SerialChain::joint_motion(js[i], q[static_cast<Eigen::Index>(i)])});
  out.push_back({js.empty() ? p + "mount" : p + "link_" + std::to_string(js.size()), p + "tool",
                 js.empty() ? s.chain.base() * s.chain.effector() : js.back().post * s.chain.effector()});
}

}  // namespace duet::view
