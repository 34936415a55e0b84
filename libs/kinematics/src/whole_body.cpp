// SPDX-License-Identifier: Apache-2.0
#include "duet/cfg/file_paths.hpp"
#include "duet/kin/whole_body.hpp"

#include <array>
#include <filesystem>

#include "duet/cfg/yaml_proto.hpp"
#include "duet/error.hpp"
#include "duet/kin/coupled_chain.hpp"
#include "duet/kin/robot_description.hpp"

namespace duet::kin {

using dq::DualQuaternion;

WholeBody::WholeBody(std::string name, std::optional<BaseModel> base, const DualQuaternion& base_mount,
                     std::optional<SerialChain> torso, const DualQuaternion& torso_mount, SerialChain left,
                     const DualQuaternion& left_mount, SerialChain right, const DualQuaternion& right_mount)
    : name_(std::move(name)),
      base_(std::move(base)),
      base_mount_(base_mount),
      torso_(std::move(torso)),
      torso_mount_(torso_mount),
      left_(std::move(left)),
      right_(std::move(right)),
      left_mount_(left_mount),
      right_mount_(right_mount) {
  if (base_) base_dof_ = std::holds_alternative<HolonomicBase>(*base_) ? 3 : 2;
  if (torso_) torso_dof_ = torso_->dof();
  DUET_THROW_UNLESS(ModelError, dof() <= kMaxBodyDof, name_, ": ", dof(), " DOF exceed kMaxBodyDof = ", kMaxBodyDof);
}

void WholeBody::evaluate(const BodyConfiguration& c, BodyKinematics& out, dq::SqrtBranch branch) const {
  // Subsystem states, as the components would publish them.
  DualQuaternion x_base = DualQuaternion::identity(), x_torso = DualQuaternion::identity(), x_left, x_right;
  Jacobian8 J_base, J_torso, J_left, J_right;
  if (base_) {
    std::visit(
        [&](const auto& b) {
          x_base = b.fkm(c.base);
          J_base = b.pose_jacobian(c.base);
        },
        *base_);
  }
  if (torso_) torso_->fkm_and_jacobian(c.torso, x_torso, J_torso);
  left_.fkm_and_jacobian(c.left, x_left, J_left);
  right_.fkm_and_jacobian(c.right, x_right, J_right);

  const int n = dof();
  std::array<SubsystemBlock, 3> path;
  std::size_t k = 0;
  if (base_) path[k++] = {base_mount_, x_base, &J_base, 0};
  if (torso_) path[k++] = {torso_mount_, x_torso, &J_torso, base_dof_};
  path[k] = {left_mount_, x_left, &J_left, base_dof_ + torso_dof_};
  compose_chain(std::span<const SubsystemBlock>(path.data(), k + 1), n, out.x1, out.J1);
  path[k] = {right_mount_, x_right, &J_right, base_dof_ + torso_dof_ + left_.dof()};
  compose_chain(std::span<const SubsystemBlock>(path.data(), k + 1), n, out.x2, out.J2);

  CdtsState cdts;
  cooperative_task_space(out.x1, out.J1, out.x2, out.J2, cdts, branch);
  out.x_r = cdts.x_r;
  out.x_a = cdts.x_a;
  out.J_r = cdts.J_r;
  out.J_a = cdts.J_a;
}

WholeBody load_body(const std::string& path) {
  config::BodyDescription d;
  cfg::load_yaml_file(path, d);
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  const auto load = [&](const config::MountedRobot& m, const std::string& field) {
    DUET_THROW_UNLESS(ConfigError, !m.file().empty(), path, ": ", field, ".file: missing");
    return load_robot(cfg::path_beside(path, m.file()));
  };
  std::optional<BaseModel> base;
  switch (d.base().kind()) {
    case config::BaseDescription::HOLONOMIC: base = HolonomicBase{}; break;
    case config::BaseDescription::DIFFERENTIAL:
      try {
        base = DifferentialDriveBase(d.base().wheel_radius(), d.base().half_track());
      } catch (const ModelError& e) {
        throw ConfigError(path + ": base: " + e.what());
      }
      break;
    default: break;
  }
  std::optional<SerialChain> torso;
  if (d.has_torso()) torso = load(d.torso(), "torso");
  DUET_THROW_UNLESS(ConfigError, d.has_left_arm() && d.has_right_arm(), path,
                    ": left_arm and right_arm: both are required");
  return WholeBody(d.name().empty() ? path : d.name(), base, frame_from_config(d.base_mount(), path, "base_mount"),
                   torso, frame_from_config(d.torso().mount(), path, "torso.mount"), load(d.left_arm(), "left_arm"),
                   frame_from_config(d.left_arm().mount(), path, "left_arm.mount"), load(d.right_arm(), "right_arm"),
                   frame_from_config(d.right_arm().mount(), path, "right_arm.mount"));
}

}  // namespace duet::kin
