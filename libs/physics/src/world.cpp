// SPDX-License-Identifier: Apache-2.0
#include "duet/cfg/file_paths.hpp"
#include "duet/physics/world.hpp"

#include <mujoco/mujoco.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <regex>
#include <sstream>

#include "duet/cfg/yaml_proto.hpp"
#include "duet/config/components.pb.h"
#include "duet/config/planner.pb.h"
#include "duet/error.hpp"
#include "duet/kin/robot_description.hpp"
#include "duet/physics/mjcf.hpp"

namespace duet::physics {
namespace {

namespace fs = std::filesystem;
using dq::DualQuaternion;

// The set-point never runs further than this from the measured position (rad or m): an arm blocked by a contact
// does not wind up a jump for when it is freed.
constexpr double kWindup = 0.2;


DualQuaternion pose_of(const google::protobuf::RepeatedField<double>& v, const std::string& origin, const std::string& field) {
  if (v.empty()) return DualQuaternion::identity();
  DUET_THROW_UNLESS(ConfigError, v.size() == 8, origin, ": ", field, ": ", v.size(), " numbers, expected 8 (a unit dual quaternion)");
  DualQuaternion x{{v[0], v[1], v[2], v[3]}, {v[4], v[5], v[6], v[7]}};
  for (double c : v) DUET_THROW_UNLESS(ConfigError, std::isfinite(c), origin, ": ", field, ": ", c, ", expected finite numbers");
  DUET_THROW_UNLESS(ConfigError, dq::is_unit(x, 1e-6), origin, ": ", field, ": not a unit dual quaternion");
  return x;
}

void in_range(double v, double lo, double hi, const std::string& origin, const std::string& field, const char* unit) {
  DUET_THROW_UNLESS(ConfigError, std::isfinite(v) && v >= lo && v <= hi, origin, ": ", field, ": ", v, ", expected ", lo, "..", hi,
                    " ", unit);
}

// A compiled scene with a non-finite or absurd number (a box of size 1e300, a body at "nan 0 1") steps to NaN at once;
// MuJoCo's compiler accepts both. Refused at load, naming the element and the attribute. Lengths beyond 10 km and
// masses beyond 1000 t are no robot cell's; unit quaternions have unit norm.
constexpr double kMaxLength = 1e4, kMaxMass = 1e6;

void check_numbers(const mjModel* m, mjtObj type, const char* element, int id, const char* attribute, const mjtNum* v, int n,
                   double limit, const std::string& scene) {
  for (int k = 0; k < n; ++k) {
    if (std::isfinite(v[k]) && std::abs(v[k]) <= limit) continue;
    const char* name = mj_id2name(m, type, id);
    std::ostringstream o;
    o << scene << ": " << element << " '" << (name ? std::string(name) : "#" + std::to_string(id)) << "': " << attribute << " = ";
    for (int j = 0; j < n; ++j) o << (j ? " " : "") << v[j];
    o << ", expected finite values of magnitude <= " << limit;
    throw ModelError(o.str());
  }
}

// MuJoCo 2.2's XML reader drops an attribute holding "nan" or "inf" with a warning and compiles the default instead
// (a body written at "nan 0 1" stands at the origin): silently not what the file says. Refused from the text, with the
// line, the element and the attribute.
void check_scene_text(const std::string& scene) {
  std::ifstream in(scene);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  static const std::regex tag(R"(<([A-Za-z_][\w.-]*)([^<>]*)>)"), attribute(R"re(([\w:.-]+)\s*=\s*"([^"]*)")re"),
      non_finite(R"((^|\s)[+-]?(nan|inf|infinity)(\s|$))", std::regex::icase);
  for (auto t = std::sregex_iterator(text.begin(), text.end(), tag); t != std::sregex_iterator(); ++t) {
    const std::string attrs = (*t)[2].str();
    for (auto a = std::sregex_iterator(attrs.begin(), attrs.end(), attribute); a != std::sregex_iterator(); ++a) {
      if (!std::regex_search((*a)[2].str(), non_finite)) continue;
      const long line = 1 + std::count(text.begin(), text.begin() + t->position(0), '\n');
      std::smatch name;
      const bool named = std::regex_search(attrs, name, std::regex(R"re(\bname\s*=\s*"([^"]*)")re"));
      throw ModelError(scene + ":" + std::to_string(line) + ": <" + (*t)[1].str() + (named ? " name=\"" + name[1].str() + "\"" : "") +
                       "> " + (*a)[1].str() + " = \"" + (*a)[2].str() + "\", expected finite numbers");
    }
  }
}

void check_scene_numbers(const mjModel* m, const std::string& scene) {
  // Geoms first: a body's mass and inertia come from its geoms, so the cause is named, not its effect.
  for (int g = 0; g < m->ngeom; ++g) {
    check_numbers(m, mjOBJ_GEOM, "geom", g, "size", m->geom_size + 3 * g, 3, kMaxLength, scene);
    check_numbers(m, mjOBJ_GEOM, "geom", g, "pos", m->geom_pos + 3 * g, 3, kMaxLength, scene);
    check_numbers(m, mjOBJ_GEOM, "geom", g, "quat", m->geom_quat + 4 * g, 4, 1.0 + 1e-6, scene);
  }
  for (int b = 1; b < m->nbody; ++b) {  // 0 is the world
    check_numbers(m, mjOBJ_BODY, "body", b, "pos", m->body_pos + 3 * b, 3, kMaxLength, scene);
    check_numbers(m, mjOBJ_BODY, "body", b, "quat", m->body_quat + 4 * b, 4, 1.0 + 1e-6, scene);
    check_numbers(m, mjOBJ_BODY, "body", b, "mass", m->body_mass + b, 1, kMaxMass, scene);
    check_numbers(m, mjOBJ_BODY, "body", b, "inertia", m->body_inertia + 3 * b, 3, kMaxMass * kMaxLength * kMaxLength, scene);
  }
  for (int j = 0; j < m->njnt; ++j) {
    const int nq = m->jnt_type[j] == mjJNT_FREE ? 7 : m->jnt_type[j] == mjJNT_BALL ? 4 : 1;
    check_numbers(m, mjOBJ_JOINT, "joint", j, "qpos0", m->qpos0 + m->jnt_qposadr[j], nq, kMaxLength, scene);
  }
}

Eigen::Matrix3d rotation(const mjtNum* xmat) {
  Eigen::Matrix3d R;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) R(r, c) = xmat[3 * r + c];
  return R;
}

}  // namespace

config::WorldConfig load_world_config(const std::string& path) {
  config::WorldConfig c;
  cfg::load_yaml_file(path, c);
  if (c.instance().empty()) c.set_instance("world");
  cfg::check_name(c.instance(), path, "instance");
  cfg::check_name(c.robot_name(), path, "robot_name");
  DUET_THROW_UNLESS(ConfigError, !c.scene().empty(), path, ": scene: missing (an MJCF file under config/scenes/)");
  DUET_THROW_UNLESS(ConfigError, fs::exists(cfg::path_beside(path, c.scene())), path, ": scene: ", cfg::path_beside(path, c.scene()),
                    " does not exist");
  DUET_THROW_UNLESS(ConfigError, !c.planner().empty(), path, ": planner: missing (the planner file whose subsystems give the mounts)");
  DUET_THROW_UNLESS(ConfigError, c.subsystems_size() > 0, path, ": subsystems: expected at least one");
  DUET_THROW_UNLESS(ConfigError, c.subsystems_size() <= kBusMaxSlots, path, ": subsystems: ", c.subsystems_size(), ", at most ",
                    kBusMaxSlots);
  if (c.timestep_s() == 0) c.set_timestep_s(0.001);
  in_range(c.timestep_s(), 1e-4, 1e-2, path, "timestep_s", "s");
  if (!c.has_publish_rate_hz()) c.set_publish_rate_hz(100);
  in_range(c.publish_rate_hz(), 1, 1000, path, "publish_rate_hz", "Hz");
  if (c.realtime_factor() == 0) c.set_realtime_factor(1);
  in_range(c.realtime_factor(), 0.01, 100, path, "realtime_factor", "");
  for (int i = 0; i < c.subsystems_size(); ++i) {
    config::WorldSubsystem& s = *c.mutable_subsystems(i);
    const std::string f = "subsystems[" + std::to_string(i) + "]";
    DUET_THROW_UNLESS(ConfigError, !s.component().empty(), path, ": ", f, ".component: missing");
    if (s.kind().empty()) s.set_kind("serial");
    DUET_THROW_UNLESS(ConfigError, s.kind() == "serial" || s.kind() == "planar_base", path, ": ", f, ".kind: '", s.kind(),
                      "', expected serial or planar_base");
    const bool base = s.kind() == "planar_base";
    if (s.total_mass() == 0) s.set_total_mass(base ? 50 : 10);
    in_range(s.total_mass(), 1e-3, 1e4, path, f + ".total_mass", "kg");
    for (int k = 0; k < s.link_masses_size(); ++k) in_range(s.link_masses(k), 1e-3, 1e4, path, f + ".link_masses[" + std::to_string(k) + "]", "kg");
    if (s.kp() == 0) s.set_kp(base ? 2000 : 3000);
    if (s.kv() == 0) s.set_kv(base ? 500 : 60);
    in_range(s.kp(), 0, 1e6, path, f + ".kp", "N·m/rad");
    in_range(s.kv(), 0, 1e5, path, f + ".kv", "N·m·s/rad");
    if (s.damping() == 0) s.set_damping(0.5);
    in_range(s.damping(), 0, 1e4, path, f + ".damping", "N·m·s/rad");
    if (s.armature() == 0) s.set_armature(0.01);
    in_range(s.armature(), 0, 100, path, f + ".armature", "kg·m²");
    if (!s.has_gravity_compensation()) s.set_gravity_compensation(true);
    if (s.max_effort() == 0) s.set_max_effort(base ? 2000 : 300);
    in_range(s.max_effort(), 1e-3, 1e5, path, f + ".max_effort", "N·m");
    if (s.capsule_radius() == 0) s.set_capsule_radius(0.04);
    in_range(s.capsule_radius(), 1e-3, 1, path, f + ".capsule_radius", "m");
  }
  for (int i = 0; i < c.held_objects_size(); ++i) {
    config::HeldObjectSpec& h = *c.mutable_held_objects(i);
    const std::string f = "held_objects[" + std::to_string(i) + "]";
    DUET_THROW_UNLESS(ConfigError, !h.body().empty(), path, ": ", f, ".body: missing");
    DUET_THROW_UNLESS(ConfigError, h.grasps_size() >= 1 && h.grasps_size() <= 2, path, ": ", f, ".grasps: ", h.grasps_size(),
                      " grasps, expected 1 or 2");
    if (h.place().empty()) h.set_place(h.grasps_size() == 2 ? "between_grasps" : "at_grasp");
    DUET_THROW_UNLESS(ConfigError, h.place() == "at_grasp" || (h.place() == "between_grasps" && h.grasps_size() == 2), path, ": ", f,
                      ".place: '", h.place(), "', expected at_grasp, or between_grasps with two grasps");
    pose_of(h.offset(), path, f + ".offset");
  }
  return c;
}

struct World::Subsystem {
  std::string instance;
  SlotKind kind{SlotKind::kSerial};
  int dof{0};
  int slot{-1};
  std::vector<int> qadr, vadr, act;
  std::vector<double> q_sp, lower, upper, vmax, test_qdot;
  double kv_over_kp{0};
  bool gravity{true};
  std::uint32_t hold_epoch{0};
  bool test_command{false};
};

struct World::Held {
  std::string body;
  int body_id{-1}, dof_adr{-1}, qpos_adr{-1};
  std::vector<std::string> grasps;
  std::vector<int> eq;
};

World::World(const std::string& path, const std::string& bus_name) : cfg_(load_world_config(path)), path_(path) {
  // The tree: parents and mounts from the planner file.
  const std::string planner_path = cfg::path_beside(path, cfg_.planner());
  config::PlannerConfig planner;
  cfg::load_yaml_file(planner_path, planner);
  std::map<std::string, std::pair<std::string, DualQuaternion>> tree;  // instance → (parent, mount)
  for (int i = 0; i < planner.subsystems_size(); ++i) {
    const auto& s = planner.subsystems(i);
    tree[s.instance()] = {s.parent(), pose_of(s.mount(), planner_path, "subsystems[" + std::to_string(i) + "].mount")};
  }
  struct Built {
    std::string instance, parent;
    DualQuaternion mount;
    std::vector<double> q0;
    kin::SerialChain chain{"", {}};
    bool base{false};
    DualQuaternion tip_in_last{DualQuaternion::identity()};
    std::vector<double> vmax;
  };
  std::vector<Built> built(cfg_.subsystems_size());
  for (int i = 0; i < cfg_.subsystems_size(); ++i) {
    const config::WorldSubsystem& ws = cfg_.subsystems(i);
    const std::string f = "subsystems[" + std::to_string(i) + "].component";
    const std::string cpath = cfg::path_beside(path, ws.component());
    DUET_THROW_UNLESS(ConfigError, fs::exists(cpath), path, ": ", f, ": ", cpath, " does not exist");
    Built& b = built[i];
    b.base = ws.kind() == "planar_base";
    if (b.base) {
      config::BaseComponentConfig bc;
      cfg::load_yaml_file(cpath, bc);
      b.instance = bc.instance().empty() ? "base" : bc.instance();
      b.q0 = {0, 0, 0};
      DUET_THROW_UNLESS(ConfigError, bc.initial_pose_size() == 0 || bc.initial_pose_size() == 3, cpath, ": initial_pose: ",
                        bc.initial_pose_size(), " numbers, expected 3");
      for (int k = 0; k < bc.initial_pose_size(); ++k) b.q0[k] = bc.initial_pose(k);
      b.vmax = {2, 2, 3};
    } else {
      config::ArmComponentConfig ac;
      cfg::load_yaml_file(cpath, ac);
      b.instance = ac.instance();
      b.chain = kin::load_robot(cfg::path_beside(cpath, ac.robot()));
      b.q0.assign(b.chain.dof(), 0.0);
      DUET_THROW_UNLESS(ConfigError, ac.initial_q_size() == 0 || ac.initial_q_size() == b.chain.dof(), cpath, ": initial_q: ",
                        ac.initial_q_size(), " numbers for the ", b.chain.dof(), " joints of ", b.chain.name());
      for (int k = 0; k < ac.initial_q_size(); ++k) b.q0[k] = ac.initial_q(k);
      const VectorXq v = b.chain.velocity_limits();
      b.vmax.assign(v.data(), v.data() + v.size());
      const auto& js = b.chain.joints();
      b.tip_in_last = js.back().post * b.chain.effector();
      DUET_THROW_UNLESS(ConfigError, ws.link_masses_size() == 0 || ws.link_masses_size() == b.chain.dof(), path, ": subsystems[", i,
                        "].link_masses: ", ws.link_masses_size(), " masses for the ", b.chain.dof(), " links of ", b.chain.name());
    }
    cfg::check_name(b.instance, cpath, "instance");
    const auto t = tree.find(b.instance);
    DUET_THROW_UNLESS(ConfigError, t != tree.end(), path, ": ", f, ": subsystem '", b.instance, "' is not among the subsystems of ",
                      planner_path);
    b.parent = t->second.first;
    b.mount = t->second.second;
  }
  // The MJCF joint names of a subsystem, in its state's order.
  const auto joint_names = [](const Built& b) {
    std::vector<std::string> joints;
    if (b.base)
      joints = {b.instance + "/x", b.instance + "/y", b.instance + "/phi"};
    else
      for (const kin::Joint& j : b.chain.joints()) joints.push_back(b.instance + "/" + j.name);
    return joints;
  };
  // Children's bodies inside their parent's tip body, from the leaves up.
  std::map<std::string, int> index;
  for (int i = 0; i < static_cast<int>(built.size()); ++i) {
    DUET_THROW_UNLESS(ConfigError, index.emplace(built[i].instance, i).second, path, ": subsystems: '", built[i].instance, "' twice");
  }
  for (const Built& b : built)
    DUET_THROW_UNLESS(ConfigError, b.parent.empty() || index.count(b.parent), path, ": subsystem '", b.instance, "' is mounted on '",
                      b.parent, "' (", planner_path, "), which the world does not simulate");
  std::function<std::string(int)> emit = [&](int i) -> std::string {
    Built& b = built[i];
    const config::WorldSubsystem& ws = cfg_.subsystems(i);
    std::string inner;
    for (int k = 0; k < static_cast<int>(built.size()); ++k)
      if (built[k].parent == b.instance) inner += emit(k);
    const std::string p = b.instance + "/";
    // A child's mount is w.r.t. its parent's tip; the mount body sits in the parent's last link (or the base body).
    const DualQuaternion place = b.parent.empty() ? b.mount : built[index[b.parent]].tip_in_last * b.mount;
    std::ostringstream u;
    u.precision(17);
    u << "<body name=\"" << p << "mount\" " << mjcf_pos_quat(place) << ">\n";
    if (b.base) {
      // The planar base: x, y slides and a yaw hinge on the mount (the world origin), its mass in a low box that
      // touches nothing (the wheels' contact is not modelled: the servo on x, y, φ stands for the wheel drives).
      for (const char* j : {"x", "y", "phi"})
        u << "<joint name=\"" << p << j << "\" type=\"" << (j[0] == 'p' ? "hinge" : "slide") << "\" axis=\"" << (j[0] == 'x' ? "1 0 0" : j[0] == 'y' ? "0 1 0" : "0 0 1")
          << "\" damping=\"" << ws.damping() << "\" armature=\"" << ws.armature() << "\"/>\n";
      u << "<geom type=\"box\" size=\"0.25 0.2 0.05\" pos=\"0 0 0.05\" mass=\"" << ws.total_mass() << "\" contype=\"0\" conaffinity=\"0\"/>\n";
      u << "<site name=\"" << p << "tool\" size=\"0.01\"/>\n" << inner;
    } else {
      MjcfOptions o;
      o.prefix = p;
      o.total_mass = ws.total_mass();
      o.link_masses.assign(ws.link_masses().begin(), ws.link_masses().end());
      o.capsule_radius = ws.capsule_radius();
      o.joint_damping = ws.damping();
      o.armature = ws.armature();
      u << mjcf_body_tree(b.chain, o, inner);
    }
    u << "</body>\n";
    return u.str();
  };
  std::ostringstream robot;
  robot.precision(17);
  robot << "<mujoco>\n  <!-- Generated by Duet from " << path << " -->\n  <worldbody>\n";
  for (int i = 0; i < static_cast<int>(built.size()); ++i)
    if (built[i].parent.empty()) robot << emit(i);
  robot << "  </worldbody>\n  <actuator>\n";
  // One servo per joint: a general actuator with force kp·ctrl − kp·q − kv·q̇ (ctrl = q_sp + kv/kp · q̇_cmd, so
  // that the force is the PD of the header), saturated at max_effort. MuJoCo's implicit integrator takes its
  // velocity term implicitly: stiff gains stay stable at 1 ms.
  for (int i = 0; i < static_cast<int>(built.size()); ++i) {
    const Built& b = built[i];
    const config::WorldSubsystem& ws = cfg_.subsystems(i);
    const std::vector<std::string> joints = joint_names(b);
    for (const std::string& j : joints)
      robot << "    <general name=\"" << j << "/servo\" joint=\"" << j << "\" gainprm=\"" << ws.kp() << "\" biasprm=\"0 " << -ws.kp() << ' '
            << -ws.kv() << "\" biastype=\"affine\" forcelimited=\"true\" forcerange=\"" << -ws.max_effort() << ' ' << ws.max_effort()
            << "\"/>\n";
  }
  robot << "  </actuator>\n";
  // Held objects: a weld per grasp (its relative pose set after placement), no contact between an object and the
  // links of the arms holding it (a grasp is a weld; a capsule forearm overlaps what its hand holds).
  robot << "  <contact>\n";
  for (const auto& h : cfg_.held_objects())
    for (const std::string& g : h.grasps()) {
      const auto it = index.find(g);
      DUET_THROW_UNLESS(ConfigError, it != index.end() && !built[it->second].base, path, ": held_objects: grasp '", g,
                        "' is not a serial subsystem of this world");
      for (int k = 1; k <= built[it->second].chain.dof(); ++k)
        robot << "    <exclude body1=\"" << g << "/link_" << k << "\" body2=\"" << h.body() << "\"/>\n";
    }
  robot << "  </contact>\n  <equality>\n";
  for (const auto& h : cfg_.held_objects())
    for (const std::string& g : h.grasps())
      robot << "    <weld name=\"" << h.body() << "/" << g << "\" body1=\"" << g << "/link_" << built[index[g]].chain.dof() << "\" body2=\""
            << h.body() << "\"/>\n";
  robot << "  </equality>\n</mujoco>\n";
  robot_xml_ = robot.str();

  // Compile: the scene from its file, the generated robot from memory.
  const std::string scene = cfg::path_beside(path, cfg_.scene());
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  DUET_THROW_UNLESS(ModelError, mj_makeEmptyFileVFS(vfs.get(), "duet_robot.xml", static_cast<int>(robot_xml_.size())) == 0, scene,
                    ": cannot serve duet_robot.xml from memory");
  std::memcpy(vfs->filedata[mj_findFileVFS(vfs.get(), "duet_robot.xml")], robot_xml_.data(), robot_xml_.size());
  char err[2000] = "";
  try {
    check_scene_text(scene);
  } catch (...) {
    mj_deleteVFS(vfs.get());
    throw;
  }
  m_ = mj_loadXML(scene.c_str(), vfs.get(), err, sizeof err);
  mj_deleteVFS(vfs.get());
  if (!m_) {
    std::string e = err;
    std::replace(e.begin(), e.end(), '\n', ' ');
    throw ModelError(scene + ": MuJoCo: " + e + (e.find("duet_robot") == std::string::npos ? "" : " (the generated robot: duet_robot.xml)"));
  }
  check_scene_numbers(m_, scene);  // (a throw frees the model: mj_ owns it)
  m_->opt.timestep = cfg_.timestep_s();
  m_->opt.jacobian = mjJAC_DENSE;  // wrenches() reads efc_J as dense rows
  d_ = mj_makeData(m_);

  // Subsystems: their joints, actuators, initial configuration.
  std::vector<WorldBus::SlotSpec> slots;
  for (int i = 0; i < static_cast<int>(built.size()); ++i) {
    const Built& b = built[i];
    Subsystem s;
    s.instance = b.instance;
    s.kind = b.base ? SlotKind::kPlanarBase : SlotKind::kSerial;
    const std::vector<std::string> joints = joint_names(b);
    s.dof = static_cast<int>(joints.size());
    for (int k = 0; k < s.dof; ++k) {
      const int j = mj_name2id(m_, mjOBJ_JOINT, joints[k].c_str());
      const int a = mj_name2id(m_, mjOBJ_ACTUATOR, (joints[k] + "/servo").c_str());
      DUET_THROW_UNLESS(ModelError, j >= 0 && a >= 0, scene, ": joint ", joints[k], " of the generated robot is missing from the model");
      s.qadr.push_back(m_->jnt_qposadr[j]);
      s.vadr.push_back(m_->jnt_dofadr[j]);
      s.act.push_back(a);
      d_->qpos[m_->jnt_qposadr[j]] = b.q0[k];
      const bool limited = m_->jnt_limited[j];
      s.lower.push_back(limited ? m_->jnt_range[2 * j] : -1e300);
      s.upper.push_back(limited ? m_->jnt_range[2 * j + 1] : 1e300);
      s.vmax.push_back(b.vmax[k]);
    }
    s.q_sp = b.q0;
    s.test_qdot.assign(s.dof, 0.0);
    const config::WorldSubsystem& ws = cfg_.subsystems(i);
    s.kv_over_kp = ws.kp() > 0 ? ws.kv() / ws.kp() : 0;
    s.gravity = ws.gravity_compensation();
    slots.push_back({s.instance, s.kind, s.dof});
    subs_.push_back(std::move(s));
  }
  place_and_weld();
  if (!bus_name.empty()) {
    bus_ = WorldBus::create(bus_name, cfg_.instance(), cfg_.timestep_s(), slots);
    for (Subsystem& s : subs_) {
      s.slot = bus_->find(s.instance);
      s.hold_epoch = bus_->header().slots[s.slot].hold_epoch.load();
    }
  }
  // The first state on the bus before the first step: a driver may attach at once.
  mj_forward(m_, d_);
  if (bus_)
    for (Subsystem& s : subs_) {
      double q[kBusMaxJoints], v[kBusMaxJoints];
      for (int k = 0; k < s.dof; ++k) q[k] = d_->qpos[s.qadr[k]], v[k] = 0;
      bus_->write_state(s.slot, 0, q, v);
    }
}

void World::place_and_weld() {
  mj_kinematics(m_, d_);
  const auto site_pose = [&](const std::string& name) {
    const int id = mj_name2id(m_, mjOBJ_SITE, name.c_str());
    Eigen::Quaterniond r(rotation(d_->site_xmat + 9 * id));
    const Eigen::Vector3d p(d_->site_xpos[3 * id], d_->site_xpos[3 * id + 1], d_->site_xpos[3 * id + 2]);
    return std::pair{p, r.normalized()};
  };
  for (int i = 0; i < cfg_.held_objects_size(); ++i) {
    const config::HeldObjectSpec& hs = cfg_.held_objects(i);
    Held h;
    h.body = hs.body();
    h.body_id = mj_name2id(m_, mjOBJ_BODY, h.body.c_str());
    const std::string scene = cfg::path_beside(path_, cfg_.scene());
    DUET_THROW_UNLESS(ModelError, h.body_id >= 0, scene, ": held_objects[", i, "].body: no body '", h.body, "' in the scene");
    const int jnt = m_->body_jntadr[h.body_id];
    DUET_THROW_UNLESS(ModelError, jnt >= 0 && m_->jnt_type[jnt] == mjJNT_FREE && m_->body_jntnum[h.body_id] == 1, scene, ": body '", h.body,
                      "': a held object needs exactly one <freejoint/>");
    h.dof_adr = m_->jnt_dofadr[jnt];
    h.qpos_adr = m_->jnt_qposadr[jnt];
    h.grasps.assign(hs.grasps().begin(), hs.grasps().end());
    // The object's starting pose.
    Eigen::Vector3d p;
    Eigen::Quaterniond r;
    const auto [p1, r1] = site_pose(h.grasps[0] + "/tool");
    if (hs.place() == "between_grasps") {
      const auto [p2, r2] = site_pose(h.grasps[1] + "/tool");
      p = 0.5 * (p1 + p2);
      const Eigen::Vector3d x = (p2 - p1).normalized();
      Eigen::Vector3d z = Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitZ().dot(x) * x;
      if (z.norm() < 1e-6) z = Eigen::Vector3d::UnitY() - Eigen::Vector3d::UnitY().dot(x) * x;
      z.normalize();
      Eigen::Matrix3d R;
      R << x, z.cross(x), z;
      r = Eigen::Quaterniond(R);
    } else {
      const DualQuaternion off = pose_of(hs.offset(), path_, "held_objects[" + std::to_string(i) + "].offset");
      const DualQuaternion tool = dq::from_rotation_translation({r1.w(), r1.x(), r1.y(), r1.z()}, dq::Quaternion::pure(p1));
      const DualQuaternion x = tool * off;
      p = dq::translation(x).vec3();
      r = Eigen::Quaterniond(x.p.w, x.p.x, x.p.y, x.p.z);
    }
    for (int k = 0; k < 3; ++k) d_->qpos[h.qpos_adr + k] = p[k];
    d_->qpos[h.qpos_adr + 3] = r.w(), d_->qpos[h.qpos_adr + 4] = r.x(), d_->qpos[h.qpos_adr + 5] = r.y(), d_->qpos[h.qpos_adr + 6] = r.z();
    mj_kinematics(m_, d_);
    // Each weld at the relative pose this configuration gives: body2 (the object) in body1 (the hand's last link).
    for (const std::string& g : h.grasps) {
      const int eq = mj_name2id(m_, mjOBJ_EQUALITY, (h.body + "/" + g).c_str());
      const int b1 = m_->eq_obj1id[eq];
      const Eigen::Matrix3d R1 = rotation(d_->xmat + 9 * b1), R2 = rotation(d_->xmat + 9 * h.body_id);
      const Eigen::Vector3d t1(d_->xpos + 3 * b1), t2(d_->xpos + 3 * h.body_id);
      const Eigen::Vector3d rel_p = R1.transpose() * (t2 - t1);
      const Eigen::Quaterniond rel_q(R1.transpose() * R2);
      mjtNum* data = m_->eq_data + mjNEQDATA * eq;
      data[0] = data[1] = data[2] = 0;  // anchor: the object's origin
      for (int k = 0; k < 3; ++k) data[3 + k] = rel_p[k];
      data[6] = rel_q.w(), data[7] = rel_q.x(), data[8] = rel_q.y(), data[9] = rel_q.z();
      data[10] = 1;  // torquescale
      h.eq.push_back(eq);
    }
    held_.push_back(std::move(h));
  }
}

World::Mujoco::~Mujoco() {
  if (data) mj_deleteData(data);
  if (model) mj_deleteModel(model);
}

World::~World() = default;

double World::timestep() const { return m_->opt.timestep; }
double World::time() const { return d_->time; }
std::uint64_t World::instabilities() const { return static_cast<std::uint64_t>(d_->warning[mjWARN_BADQACC].number); }

int World::subsystem(const std::string& instance) const {
  for (std::size_t i = 0; i < subs_.size(); ++i)
    if (subs_[i].instance == instance) return static_cast<int>(i);
  return -1;
}

std::vector<double> World::q(int i) const {
  std::vector<double> out;
  for (int a : subs_[i].qadr) out.push_back(d_->qpos[a]);
  return out;
}

void World::command(int i, const std::vector<double>& qdot) {
  subs_[i].test_command = true;
  for (int k = 0; k < subs_[i].dof && k < static_cast<int>(qdot.size()); ++k) subs_[i].test_qdot[k] = qdot[k];
}

void World::step(std::int64_t now_ns) noexcept {
  const double dt = m_->opt.timestep;
  for (Subsystem& s : subs_) {
    double cmd[kBusMaxJoints] = {};
    bool valid = false;
    if (bus_ && s.slot >= 0) {
      std::uint32_t epoch = 0;
      valid = bus_->read_command(s.slot, now_ns, cmd, epoch);
      if (epoch != s.hold_epoch) {  // the driver (re)activated: hold where the subsystem is
        s.hold_epoch = epoch;
        for (int k = 0; k < s.dof; ++k) s.q_sp[k] = d_->qpos[s.qadr[k]];
      }
    } else if (s.test_command) {
      valid = true;
      for (int k = 0; k < s.dof; ++k) cmd[k] = s.test_qdot[k];
    }
    for (int k = 0; k < s.dof; ++k) {
      double v = valid ? cmd[k] : 0.0;
      if (!std::isfinite(v)) v = 0, ++refused_;
      v = std::clamp(v, -s.vmax[k], s.vmax[k]);
      const double q = d_->qpos[s.qadr[k]];
      s.q_sp[k] = std::clamp(std::clamp(s.q_sp[k] + v * dt, q - kWindup, q + kWindup), s.lower[k], s.upper[k]);
      d_->ctrl[s.act[k]] = s.q_sp[k] + s.kv_over_kp * v;
    }
  }
  mj_step1(m_, d_);
  mju_zero(d_->qfrc_applied, m_->nv);
  for (const Subsystem& s : subs_)
    if (s.gravity)
      for (int a : s.vadr) d_->qfrc_applied[a] = d_->qfrc_bias[a];
  mj_step2(m_, d_);
  if (bus_) {
    for (const Subsystem& s : subs_) {
      double q[kBusMaxJoints], v[kBusMaxJoints];
      for (int k = 0; k < s.dof; ++k) q[k] = d_->qpos[s.qadr[k]], v[k] = d_->qvel[s.vadr[k]];
      bus_->write_state(s.slot, now_ns, q, v);
    }
    bus_->header().unstable_steps.store(instabilities(), std::memory_order_relaxed);
    bus_->beat(now_ns);
  }
}

void World::wrenches(std::int64_t stamp_ns, std::vector<mw::Wrench>& out) const {
  out.resize(held_.size());
  for (std::size_t i = 0; i < held_.size(); ++i) {
    const Held& h = held_[i];
    mw::Wrench& w = out[i];
    w.header.stamp_ns = stamp_ns;
    w.header.frame_id = "world";
    ++w.header.seq;
    w.object = h.body;
    const mjtNum* q = d_->xquat + 4 * h.body_id;
    const mjtNum* p = d_->xpos + 3 * h.body_id;
    w.object_pose = mw::DualQuaternion::from(dq::from_rotation_translation({q[0], q[1], q[2], q[3]}, dq::Quaternion::pure(Vector3d(p[0], p[1], p[2]))));
    w.grasps = h.grasps;
    w.grasp_wrenches.assign(6 * h.grasps.size(), 0.0);
    // The force each weld exerts on the object: J^T f over the weld's constraint rows, on the object's free-joint
    // dofs (translation: world axes at the body origin; rotation: body axes, turned into world axes below).
    const Eigen::Matrix3d R = rotation(d_->xmat + 9 * h.body_id);
    for (std::size_t g = 0; g < h.eq.size(); ++g) {
      Eigen::Vector3d f = Eigen::Vector3d::Zero(), tau_local = Eigen::Vector3d::Zero();
      for (int r = 0; r < d_->nefc; ++r) {
        if (d_->efc_type[r] != mjCNSTR_EQUALITY || d_->efc_id[r] != h.eq[g]) continue;
        const mjtNum* J = d_->efc_J + static_cast<std::size_t>(r) * m_->nv;
        for (int a = 0; a < 3; ++a) f[a] += J[h.dof_adr + a] * d_->efc_force[r];
        for (int a = 0; a < 3; ++a) tau_local[a] += J[h.dof_adr + 3 + a] * d_->efc_force[r];
      }
      const Eigen::Vector3d tau = R * tau_local;
      for (int a = 0; a < 3; ++a) w.grasp_wrenches[6 * g + a] = f[a], w.grasp_wrenches[6 * g + 3 + a] = tau[a];
    }
    w.net.assign(6, 0.0);
    for (std::size_t g = 0; g < h.eq.size(); ++g)
      for (int a = 0; a < 6; ++a) w.net[a] += w.grasp_wrenches[6 * g + a];
    w.internal.clear();
    if (h.eq.size() == 2)
      for (int a = 0; a < 6; ++a) w.internal.push_back(0.5 * (w.grasp_wrenches[a] - w.grasp_wrenches[6 + a]));
  }
}

}  // namespace duet::physics
