// SPDX-License-Identifier: Apache-2.0
#pragma once
// Distances from the origin of a frame x (pose Jacobian J) to fixed primitives, and their Jacobians — the rows of
// vector-field inequalities (Marinho, Adorno, Harada and Mitsuishi, "Dynamic active constraints for surgical robots
// using vector-field inequalities", IEEE T-RO 35(5), 2019): point–point (squared distance), point–plane (signed
// distance), point–line (squared distance). A primitive that moves (a tracked person's hand) enters with its value of
// this cycle; its own motion is not in the Jacobian (the residual term of the paper), so keep its margin.
#include "duet/dq/hamilton.hpp"
#include "duet/dq/types.hpp"
#include "duet/kin/task_jacobians.hpp"

namespace duet::kin {

/// A distance and its Jacobian (1 × n): Ḋ = J q̇.
struct DistanceValue {
  double value{0};
  Jacobian1 J;
};

/// D = ‖t − p‖² (squared: smooth where the points meet), J = 2 vec4(t − p)ᵀ J_t.
inline DistanceValue point_point_distance(const Jacobian8& J, const dq::DualQuaternion& x, const Vector3d& p) {
  const Vector4d d = dq::translation(x).vec4() - dq::Quaternion::pure(p).vec4();
  return {d.squaredNorm(), 2.0 * d.transpose() * translation_jacobian(J, x)};
}

/// The plane of points y with n·y = offset (n unit): D = n·t − offset, positive on n's side; J = vec4(n)ᵀ J_t.
inline DistanceValue point_plane_distance(const Jacobian8& J, const dq::DualQuaternion& x, const Vector3d& normal, double offset) {
  const Vector4d n = dq::Quaternion::pure(normal).vec4();
  return {n.dot(dq::translation(x).vec4()) - offset, n.transpose() * translation_jacobian(J, x)};
}

/// The line through point a along the unit direction l (Plücker: l + ε m, m = a × l): D = ‖t × l − m‖², the squared
/// distance from t to the line; J = 2 vec4(t × l − m)ᵀ (−[l]×) J_t with [l]× = hcross4(l).
inline DistanceValue point_line_distance(const Jacobian8& J, const dq::DualQuaternion& x, const Vector3d& a, const Vector3d& l) {
  const dq::Quaternion lq = dq::Quaternion::pure(l), t = dq::translation(x);
  const Vector4d e = dq::cross(t, lq).vec4() - dq::cross(dq::Quaternion::pure(a), lq).vec4();
  return {e.squaredNorm(), -2.0 * e.transpose() * dq::hcross4(lq) * translation_jacobian(J, x)};
}

}  // namespace duet::kin
