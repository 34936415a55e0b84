// SPDX-License-Identifier: Apache-2.0
#include "duet/kin/serial_chain.hpp"

#include <array>
#include <cmath>

#include "duet/error.hpp"

namespace duet::kin {
namespace {

using dq::DualQuaternion;
using dq::Quaternion;

DualQuaternion rz(double t) { return dq::dq_of({std::cos(0.5 * t), 0, 0, std::sin(0.5 * t)}); }
DualQuaternion rx(double t) { return dq::dq_of({std::cos(0.5 * t), std::sin(0.5 * t), 0, 0}); }
DualQuaternion pz(double d) { return dq::from_translation(Vector3d(0, 0, d)); }
DualQuaternion px(double a) { return dq::from_translation(Vector3d(a, 0, 0)); }

bool is_identity(const DualQuaternion& x) { return x == DualQuaternion::identity(); }

// r v r* for a pure v, via v + 2w (u × v) + 2 u × (u × v) with r = w + u.
inline Quaternion rotate(const Quaternion& r, const Vector3d& v) {
  const double tx = 2.0 * (r.y * v.z() - r.z * v.y());
  const double ty = 2.0 * (r.z * v.x() - r.x * v.z());
  const double tz = 2.0 * (r.x * v.y() - r.y * v.x());
  return {0.0, v.x() + r.w * tx + (r.y * tz - r.z * ty), v.y() + r.w * ty + (r.z * tx - r.x * tz),
          v.z() + r.w * tz + (r.x * ty - r.y * tx)};
}

// Motion of one joint at its (offset-corrected) variable.
inline DualQuaternion motion(const Joint& j, double v) {
  if (j.type == JointType::kRevolute) {
    const double s = std::sin(0.5 * v);
    return dq::dq_of({std::cos(0.5 * v), s * j.axis.x(), s * j.axis.y(), s * j.axis.z()});
  }
  return {Quaternion::identity(), {0.0, 0.5 * v * j.axis.x(), 0.5 * v * j.axis.y(), 0.5 * v * j.axis.z()}};
}

}  // namespace

SerialChain::SerialChain(std::string name, std::vector<Joint> joints, const dq::DualQuaternion& base,
                         const dq::DualQuaternion& effector)
    : name_(std::move(name)), joints_(std::move(joints)) {
  DUET_THROW_UNLESS(ModelError, dof() <= kMaxChainDof, name_, ": ", dof(), " joints, at most ", kMaxChainDof,
                    " are supported (kMaxChainDof)");
  for (std::size_t i = 0; i < joints_.size(); ++i) {
    Joint& j = joints_[i];
    const double n = j.axis.norm();
    DUET_THROW_UNLESS(ModelError, std::isfinite(n) && std::abs(n - 1.0) < 1e-6, name_, ": joints[", i, "] (",
                      j.name, ") axis has norm ", n, ", expected a unit vector");
    j.axis /= n;
    DUET_THROW_UNLESS(ModelError, dq::is_unit(j.pre, dq::kConfigUnitTolerance) &&
                                      dq::is_unit(j.post, dq::kConfigUnitTolerance),
                      name_, ": joints[", i, "] (", j.name, ") has a non-unit fixed transform");
    DUET_THROW_UNLESS(ModelError, std::isfinite(j.offset), name_, ": joints[", i, "] offset is ", j.offset);
    DUET_THROW_UNLESS(ModelError, !(j.limits.lower > j.limits.upper) && j.limits.velocity > 0.0, name_,
                      ": joints[", i, "] limits [", j.limits.lower, ", ", j.limits.upper, "], velocity ",
                      j.limits.velocity, ": expected lower <= upper and velocity > 0");
    j.pre = dq::normalize(j.pre);
    j.post = dq::normalize(j.post);
    has_pre_.push_back(is_identity(j.pre) ? 0 : 1);
    has_post_.push_back(is_identity(j.post) ? 0 : 1);
  }
  set_base(base);
  set_effector(effector);
}

SerialChain SerialChain::from_dh(std::string name, const std::vector<DhRow>& rows, DhConvention convention,
                                 const dq::DualQuaternion& base, const dq::DualQuaternion& effector) {
  std::vector<Joint> joints;
  joints.reserve(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const DhRow& r = rows[i];
    DUET_THROW_UNLESS(ModelError, std::isfinite(r.theta) && std::isfinite(r.d) && std::isfinite(r.a) &&
                                      std::isfinite(r.alpha),
                      name, ": D-H row ", i, " has a non-finite parameter");
    Joint j;
    j.name = "joint" + std::to_string(i + 1);
    j.type = r.type;
    const bool rev = r.type == JointType::kRevolute;
    if (convention == DhConvention::kStandard) {
      // r_z(θ) p_z(d) p_x(a) r_x(α); the joint variable is θ (revolute) or d (prismatic). r_z and p_z commute,
      // so a prismatic joint's fixed r_z(θ) can move behind its motion.
      j.offset = rev ? r.theta : r.d;
      j.post = rev ? pz(r.d) * px(r.a) * rx(r.alpha) : rz(r.theta) * px(r.a) * rx(r.alpha);
    } else {
      // r_x(α) p_x(a) r_z(θ) p_z(d).
      j.pre = rev ? rx(r.alpha) * px(r.a) : rx(r.alpha) * px(r.a) * rz(r.theta);
      j.offset = rev ? r.theta : r.d;
      j.post = rev ? pz(r.d) : DualQuaternion::identity();
    }
    joints.push_back(std::move(j));
  }
  return SerialChain(std::move(name), std::move(joints), base, effector);
}

void SerialChain::set_base(const dq::DualQuaternion& base) {
  dq::require_unit(base, (name_ + ": reference_frame").c_str(), dq::kConfigUnitTolerance);
  base_ = dq::normalize(base);
}
void SerialChain::set_effector(const dq::DualQuaternion& effector) {
  dq::require_unit(effector, (name_ + ": effector").c_str(), dq::kConfigUnitTolerance);
  effector_ = dq::normalize(effector);
}

void SerialChain::check_q(const Eigen::Ref<const Eigen::VectorXd>& q) const {
  DUET_THROW_UNLESS(ArgumentError, q.size() == dof(), name_, ": q has ", q.size(), " entries, expected ", dof());
}
void SerialChain::check_link(int to_link) const {
  DUET_THROW_UNLESS(ArgumentError, to_link >= 0 && to_link <= dof(), name_, ": link index ", to_link,
                    " out of range [0, ", dof(), "]");
}

dq::DualQuaternion SerialChain::forward(const Eigen::Ref<const Eigen::VectorXd>& q, int links, Quaternion* w,
                                        Quaternion* p) const {
  DualQuaternion x = base_;
  for (int i = 0; i < links; ++i) {
    const Joint& j = joints_[static_cast<std::size_t>(i)];
    if (has_pre_[static_cast<std::size_t>(i)]) x = x * j.pre;
    if (w != nullptr) {
      w[i] = rotate(x.p, j.axis);
      p[i] = dq::translation(x);
    }
    DualQuaternion m = motion(j, q[i] + j.offset);
    if (has_post_[static_cast<std::size_t>(i)]) m = m * j.post;
    x = x * m;
  }
  return x;
}

void SerialChain::columns(int links, const Quaternion* w, const Quaternion* p, const dq::DualQuaternion& x,
                          Jacobian8& J) const {
  J.setZero(8, dof());
  for (int i = 0; i < links; ++i) {
    const Joint& j = joints_[static_cast<std::size_t>(i)];
    DualQuaternion z;
    if (j.type == JointType::kRevolute) {
      z = {0.5 * w[i], 0.5 * dq::cross(p[i], w[i])};
    } else {
      z = {Quaternion{}, 0.5 * w[i]};
    }
    const DualQuaternion c = z * x;
    J.col(i) << c.p.w, c.p.x, c.p.y, c.p.z, c.d.w, c.d.x, c.d.y, c.d.z;
  }
}

dq::DualQuaternion SerialChain::fkm(const Eigen::Ref<const Eigen::VectorXd>& q) const {
  check_q(q);
  return forward(q, dof(), nullptr, nullptr) * effector_;
}

dq::DualQuaternion SerialChain::fkm(const Eigen::Ref<const Eigen::VectorXd>& q, int to_link) const {
  check_q(q);
  check_link(to_link);
  return forward(q, to_link, nullptr, nullptr);
}

void SerialChain::fkm_and_jacobian(const Eigen::Ref<const Eigen::VectorXd>& q, dq::DualQuaternion& x,
                                   Jacobian8& J) const {
  check_q(q);
  std::array<Quaternion, kMaxChainDof> w, p;
  x = forward(q, dof(), w.data(), p.data()) * effector_;
  columns(dof(), w.data(), p.data(), x, J);
}

Jacobian8 SerialChain::pose_jacobian(const Eigen::Ref<const Eigen::VectorXd>& q) const {
  Jacobian8 J;
  DualQuaternion x;
  fkm_and_jacobian(q, x, J);
  return J;
}

Jacobian8 SerialChain::pose_jacobian(const Eigen::Ref<const Eigen::VectorXd>& q, int to_link) const {
  check_q(q);
  check_link(to_link);
  std::array<Quaternion, kMaxChainDof> w, p;
  const DualQuaternion x = forward(q, to_link, w.data(), p.data());
  Jacobian8 J;
  columns(to_link, w.data(), p.data(), x, J);
  return J;
}

VectorXq SerialChain::lower_limits() const {
  VectorXq v(dof());
  for (int i = 0; i < dof(); ++i) v[i] = joints_[static_cast<std::size_t>(i)].limits.lower;
  return v;
}
VectorXq SerialChain::upper_limits() const {
  VectorXq v(dof());
  for (int i = 0; i < dof(); ++i) v[i] = joints_[static_cast<std::size_t>(i)].limits.upper;
  return v;
}
VectorXq SerialChain::velocity_limits() const {
  VectorXq v(dof());
  for (int i = 0; i < dof(); ++i) v[i] = joints_[static_cast<std::size_t>(i)].limits.velocity;
  return v;
}
std::vector<std::string> SerialChain::joint_names() const {
  std::vector<std::string> n;
  for (const Joint& j : joints_) n.push_back(j.name);
  return n;
}

}  // namespace duet::kin
