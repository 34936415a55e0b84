// SPDX-License-Identifier: Apache-2.0
#include "duet/cfg/file_paths.hpp"
#include "duet/kin/robot_description.hpp"

#include <filesystem>

#include "duet/cfg/yaml_proto.hpp"
#include "duet/error.hpp"
#include "duet/kin/urdf_chain.hpp"

namespace duet::kin {

dq::DualQuaternion frame_from_config(const google::protobuf::RepeatedField<double>& values, const std::string& origin,
                                     const std::string& field) {
  if (values.empty()) return dq::DualQuaternion::identity();
  DUET_THROW_UNLESS(ConfigError, values.size() == 8, origin, ": ", field, ": expected 8 numbers (w x y z w' x' y' z'), got ",
                    values.size());
  Vector8d v;
  for (int i = 0; i < 8; ++i) v[i] = values[i];
  const dq::DualQuaternion x = dq::DualQuaternion::from_vec8(v);
  const dq::DualNumber n = dq::norm(x);
  DUET_THROW_UNLESS(ConfigError, dq::is_unit(x, dq::kConfigUnitTolerance), origin, ": ", field,
                    ": expected a unit dual quaternion (‖P‖² = 1 and P·D = 0 within ", dq::kConfigUnitTolerance,
                    "), got ‖P‖² = ", n.primary, ", P·D = ", 0.5 * n.dual);
  return dq::normalize(x);
}

namespace {

void check_length(int got, int want, const std::string& origin, const std::string& field, bool optional) {
  if (optional && got == 0) return;
  DUET_THROW_UNLESS(ConfigError, got == want, origin, ": ", field, ": has ", got, " entries, expected ", want,
                    " (one per joint", optional ? ", or none" : "", ")");
}

}  // namespace

SerialChain robot_from_description(const config::RobotDescription& d, const std::string& origin,
                                   const std::string& dir) {
  const dq::DualQuaternion base = frame_from_config(d.reference_frame(), origin, "reference_frame");
  const dq::DualQuaternion effector = frame_from_config(d.effector(), origin, "effector");
  const std::string name = d.name().empty() ? origin : d.name();
  std::vector<Joint> joints;
  dq::DualQuaternion tail = dq::DualQuaternion::identity();
  if (d.has_dh()) {
    const config::DhModel& t = d.dh();
    const int n = t.theta_size();
    DUET_THROW_UNLESS(ConfigError, n > 0, origin, ": dh.theta: expected one entry per joint, got none");
    check_length(t.d_size(), n, origin, "dh.d", false);
    check_length(t.a_size(), n, origin, "dh.a", false);
    check_length(t.alpha_size(), n, origin, "dh.alpha", false);
    check_length(t.joint_types_size(), n, origin, "dh.joint_types", true);
    DUET_THROW_UNLESS(ConfigError, t.convention() != config::CONVENTION_UNSPECIFIED, origin,
                      ": dh.convention: missing, expected standard|modified");
    std::vector<DhRow> rows;
    for (int i = 0; i < n; ++i) {
      DhRow r{t.theta(i), t.d(i), t.a(i), t.alpha(i), JointType::kRevolute};
      if (t.joint_types_size() > 0 && t.joint_types(i) == config::PRISMATIC) r.type = JointType::kPrismatic;
      rows.push_back(r);
    }
    const auto conv = t.convention() == config::STANDARD ? DhConvention::kStandard : DhConvention::kModified;
    joints = SerialChain::from_dh(name, rows, conv).joints();
  } else if (d.has_urdf()) {
    const config::UrdfModel& u = d.urdf();
    DUET_THROW_UNLESS(ConfigError, !u.file().empty(), origin, ": urdf.file: missing");
    DUET_THROW_UNLESS(ConfigError, !u.base_link().empty(), origin, ": urdf.base_link: missing");
    DUET_THROW_UNLESS(ConfigError, !u.tip_link().empty(), origin, ": urdf.tip_link: missing");
    const SerialChain c = load_urdf_chain(cfg::path_in(dir, u.file()), u.base_link(), u.tip_link());
    joints = c.joints();
    tail = c.effector();  // fixed joints after the last moving one
  } else {
    throw ConfigError(origin + ": expected either 'dh' or 'urdf'");
  }
  const int n = static_cast<int>(joints.size());
  const config::JointLimitList& l = d.limits();
  check_length(l.lower_size(), n, origin, "limits.lower", true);
  check_length(l.upper_size(), n, origin, "limits.upper", true);
  check_length(l.velocity_size(), n, origin, "limits.velocity", true);
  check_length(d.joint_names_size(), n, origin, "joint_names", true);
  for (int i = 0; i < n; ++i) {
    if (l.lower_size()) joints[i].limits.lower = l.lower(i);
    if (l.upper_size()) joints[i].limits.upper = l.upper(i);
    if (l.velocity_size()) joints[i].limits.velocity = l.velocity(i);
    if (d.joint_names_size()) joints[i].name = d.joint_names(i);
  }
  try {
    return SerialChain(name, std::move(joints), base, tail * effector);
  } catch (const Error& e) {
    throw ConfigError(origin + ": " + e.what());
  }
}

SerialChain load_robot(const std::string& path) {
  config::RobotDescription d;
  cfg::load_yaml_file(path, d);
  return robot_from_description(d, path, std::filesystem::path(path).parent_path().string());
}

}  // namespace duet::kin
