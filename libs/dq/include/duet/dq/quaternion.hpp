// SPDX-License-Identifier: Apache-2.0
#pragma once
// Quaternions h = w + i x + j y + k z (thesis §2.1). A plain value type with hand-written products:
// the 1 kHz paths are dominated by these, and Eigen's expression templates buy nothing at 4 elements.
#include <cmath>

#include "duet/dq/types.hpp"

namespace duet::dq {

struct Quaternion {
  double w{0.0}, x{0.0}, y{0.0}, z{0.0};

  static constexpr Quaternion identity() { return {1.0, 0.0, 0.0, 0.0}; }
  /// A pure quaternion i v0 + j v1 + k v2.
  static Quaternion pure(const Vector3d& v) { return {0.0, v.x(), v.y(), v.z()}; }
  static Quaternion from_vec4(const Vector4d& v) { return {v[0], v[1], v[2], v[3]}; }

  /// vec4 = [w x y z]ᵀ.
  Vector4d vec4() const { return {w, x, y, z}; }
  /// The imaginary part as a 3-vector.
  Vector3d vec3() const { return {x, y, z}; }
  double re() const { return w; }
  Quaternion im() const { return {0.0, x, y, z}; }
};

constexpr Quaternion operator+(const Quaternion& a, const Quaternion& b) {
  return {a.w + b.w, a.x + b.x, a.y + b.y, a.z + b.z};
}
constexpr Quaternion operator-(const Quaternion& a, const Quaternion& b) {
  return {a.w - b.w, a.x - b.x, a.y - b.y, a.z - b.z};
}
constexpr Quaternion operator-(const Quaternion& a) { return {-a.w, -a.x, -a.y, -a.z}; }
constexpr Quaternion operator*(double s, const Quaternion& a) { return {s * a.w, s * a.x, s * a.y, s * a.z}; }
constexpr Quaternion operator*(const Quaternion& a, double s) { return s * a; }
/// Hamilton product (2.2).
constexpr Quaternion operator*(const Quaternion& a, const Quaternion& b) {
  return {a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z,
          a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
          a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
          a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}
constexpr bool operator==(const Quaternion& a, const Quaternion& b) {
  return a.w == b.w && a.x == b.x && a.y == b.y && a.z == b.z;
}

constexpr Quaternion conj(const Quaternion& a) { return {a.w, -a.x, -a.y, -a.z}; }
constexpr double dot(const Quaternion& a, const Quaternion& b) {
  return a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z;
}
constexpr double squared_norm(const Quaternion& a) { return dot(a, a); }
inline double norm(const Quaternion& a) { return std::sqrt(squared_norm(a)); }
/// Cross product of the imaginary parts, as a pure quaternion (def. A.1 on quaternions).
constexpr Quaternion cross(const Quaternion& a, const Quaternion& b) {
  return {0.0, a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

/// Rotation of `angle` rad about the unit axis `n` (a pure unit quaternion): cos(φ/2) + n sin(φ/2).
inline Quaternion rotation(double angle, const Vector3d& n) {
  const double s = std::sin(0.5 * angle);
  return {std::cos(0.5 * angle), s * n.x(), s * n.y(), s * n.z()};
}

}  // namespace duet::dq
