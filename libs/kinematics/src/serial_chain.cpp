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

// x · motion(v) · post for one joint at its (offset-corrected) variable v. A revolute motion has no dual part
// and, about z (every D-H joint), only two non-zero coefficients: x · r_z costs 16 multiplications instead of 48.
// y · post with post = (1 + ε ½ t) r stored decomposed: y·t̂ is 12 multiplications, and · r_x(α) (every D-H
// link ends with one) 16, instead of 48 for a general product.
inline DualQuaternion times_post(const DualQuaternion& y, const Quaternion& t, const Quaternion& r, bool r_is_x) {
  const Quaternion& a = y.p;
  // y.d + ½ y.p t for a pure t
  const Quaternion d{y.d.w - 0.5 * (a.x * t.x + a.y * t.y + a.z * t.z), y.d.x + 0.5 * (a.w * t.x + a.y * t.z - a.z * t.y),
                     y.d.y + 0.5 * (a.w * t.y - a.x * t.z + a.z * t.x), y.d.z + 0.5 * (a.w * t.z + a.x * t.y - a.y * t.x)};
  if (r_is_x) {
    const double c = r.w, s = r.x;
    const auto mx = [c, s](const Quaternion& q) {
      return Quaternion{q.w * c - q.x * s, q.x * c + q.w * s, q.y * c + q.z * s, q.z * c - q.y * s};
    };
    return {mx(a), mx(d)};
  }
  return {a * r, d * r};
}

inline DualQuaternion advance(const DualQuaternion& x, const Joint& j, double v, bool axis_z, bool has_post,
                              const Quaternion& post_t, const Quaternion& post_r, bool post_rx) {
  DualQuaternion y;
  if (j.type == JointType::kRevolute) {
    double s, c;
    ::sincos(0.5 * v, &s, &c);
    if (axis_z) {
      const auto mz = [c, s](const Quaternion& q) {
        return Quaternion{q.w * c - q.z * s, q.x * c + q.y * s, q.y * c - q.x * s, q.z * c + q.w * s};
      };
      y = {mz(x.p), mz(x.d)};
    } else {
      const Quaternion r{c, s * j.axis.x(), s * j.axis.y(), s * j.axis.z()};
      y = {x.p * r, x.d * r};
    }
  } else {
    y = x * DualQuaternion{Quaternion::identity(), {0.0, 0.5 * v * j.axis.x(), 0.5 * v * j.axis.y(), 0.5 * v * j.axis.z()}};
  }
  return has_post ? times_post(y, post_t, post_r, post_rx) : y;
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
    axis_z_.push_back(j.axis == Vector3d(0, 0, 1) ? 1 : 0);
    post_t_.push_back(dq::translation(j.post));
    post_r_.push_back(j.post.p);
    post_rx_.push_back(j.post.p.y == 0.0 && j.post.p.z == 0.0 ? 1 : 0);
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
  has_effector_ = !is_identity(effector_);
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
      if (axis_z_[static_cast<std::size_t>(i)]) {  // r k r*: the third column of the rotation matrix
        const Quaternion& r = x.p;
        w[i] = {0.0, 2.0 * (r.x * r.z + r.w * r.y), 2.0 * (r.y * r.z - r.w * r.x), 1.0 - 2.0 * (r.x * r.x + r.y * r.y)};
      } else {
        w[i] = rotate(x.p, j.axis);
      }
      p[i] = dq::translation(x);
    }
    const std::size_t k = static_cast<std::size_t>(i);
    x = advance(x, j, q[i] + j.offset, axis_z_[k] != 0, has_post_[k] != 0, post_t_[k], post_r_[k], post_rx_[k] != 0);
  }
  return x;
}

namespace {
// a b for a pure quaternion a (12 multiplications instead of 16).
inline Quaternion pure_mul(const Quaternion& a, const Quaternion& b) {
  return {-a.x * b.x - a.y * b.y - a.z * b.z, a.x * b.w + a.y * b.z - a.z * b.y, -a.x * b.z + a.y * b.w + a.z * b.x,
          a.x * b.y - a.y * b.x + a.z * b.w};
}
}  // namespace

void SerialChain::columns(int links, const Quaternion* w, const Quaternion* p, const dq::DualQuaternion& x,
                          Jacobian8& J) const {
  if (links == dof()) {
    J.resize(8, dof());
  } else {
    J.setZero(8, dof());
  }
  double* out = J.data();
  for (int i = 0; i < links; ++i, out += 8) {
    // column = vec8(z x): z = ½ (w + ε p × w) (revolute) or ½ ε w (prismatic); all parts pure.
    Quaternion cp, cd;
    if (joints_[static_cast<std::size_t>(i)].type == JointType::kRevolute) {
      cp = pure_mul(w[i], x.p);
      cd = pure_mul(w[i], x.d) + pure_mul(dq::cross(p[i], w[i]), x.p);
    } else {
      cp = Quaternion{};
      cd = pure_mul(w[i], x.p);
    }
    out[0] = 0.5 * cp.w, out[1] = 0.5 * cp.x, out[2] = 0.5 * cp.y, out[3] = 0.5 * cp.z;
    out[4] = 0.5 * cd.w, out[5] = 0.5 * cd.x, out[6] = 0.5 * cd.y, out[7] = 0.5 * cd.z;
  }
}

dq::DualQuaternion SerialChain::fkm(const Eigen::Ref<const Eigen::VectorXd>& q) const {
  check_q(q);
  const DualQuaternion x = forward(q, dof(), nullptr, nullptr);
  return has_effector_ ? x * effector_ : x;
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
  x = forward(q, dof(), w.data(), p.data());
  if (has_effector_) x = x * effector_;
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

DualQuaternion SerialChain::joint_motion(const Joint& j, double v) {
  return j.type == JointType::kRevolute ? dq::from_rotation_translation(dq::rotation(v, j.axis), Quaternion{})
                                        : dq::from_translation(Vector3d(v * j.axis));
}

DualQuaternion SerialChain::joint_origin(std::size_t i) const {
  const Joint& j = joints_.at(i);
  return (i == 0 ? base_ : joints_[i - 1].post) * j.pre * joint_motion(j, j.offset);
}

}  // namespace duet::kin
