// SPDX-License-Identifier: Apache-2.0
#pragma once
// Dual quaternions h = P(h) + ε D(h), ε² = 0 (thesis §2.2, appendix A).
// vec8 order: [w x y z  w' x' y' z'] (primary part first), as in DQ Robotics.
#include <cmath>
#include <limits>
#include <ostream>

#include "duet/dq/quaternion.hpp"
#include "duet/error.hpp"

namespace duet::dq {

/// A dual number a + ε b: the value of a dual-quaternion norm (def. 2.14).
struct DualNumber {
  double primary{0.0};
  double dual{0.0};
};

struct DualQuaternion {
  Quaternion p{};  ///< primary part P(h)
  Quaternion d{};  ///< dual part D(h)

  static constexpr DualQuaternion identity() { return {Quaternion::identity(), Quaternion{}}; }
  static DualQuaternion from_vec8(const Vector8d& v) {
    return {{v[0], v[1], v[2], v[3]}, {v[4], v[5], v[6], v[7]}};
  }
  Vector8d vec8() const {
    Vector8d v;
    v << p.w, p.x, p.y, p.z, d.w, d.x, d.y, d.z;
    return v;
  }
  const Quaternion& primary() const { return p; }
  const Quaternion& dual() const { return d; }
  /// Re(h) = Re(P) + ε Re(D); Im(h) likewise (def. 2.11).
  DualQuaternion re() const { return {{p.w, 0, 0, 0}, {d.w, 0, 0, 0}}; }
  DualQuaternion im() const { return {p.im(), d.im()}; }
};

/// Pure dual quaternion from a quaternion primary part (no dual part).
constexpr DualQuaternion dq_of(const Quaternion& p) { return {p, Quaternion{}}; }

constexpr DualQuaternion operator+(const DualQuaternion& a, const DualQuaternion& b) {
  return {a.p + b.p, a.d + b.d};
}
constexpr DualQuaternion operator-(const DualQuaternion& a, const DualQuaternion& b) {
  return {a.p - b.p, a.d - b.d};
}
constexpr DualQuaternion operator-(const DualQuaternion& a) { return {-a.p, -a.d}; }
constexpr DualQuaternion operator*(double s, const DualQuaternion& a) { return {s * a.p, s * a.d}; }
constexpr DualQuaternion operator*(const DualQuaternion& a, double s) { return s * a; }
/// Product (2.3): h h' = P P' + ε (P D' + D P').
constexpr DualQuaternion operator*(const DualQuaternion& a, const DualQuaternion& b) {
  return {a.p * b.p, a.p * b.d + a.d * b.p};
}
constexpr bool operator==(const DualQuaternion& a, const DualQuaternion& b) {
  return a.p == b.p && a.d == b.d;
}

/// h* = P(h)* + ε D(h)*.
constexpr DualQuaternion conj(const DualQuaternion& a) { return {conj(a.p), conj(a.d)}; }

/// ‖h‖ = h h* = ‖P‖² + 2ε (P·D) (def. 2.14; a dual scalar).
constexpr DualNumber norm(const DualQuaternion& a) { return {squared_norm(a.p), 2.0 * dot(a.p, a.d)}; }

/// Inverse h⁻¹ = h* / ‖h‖ for any h with P(h) ≠ 0; for unit h it equals h*.
/// Throws ArgumentError when P(h) = 0 (no inverse exists).
inline DualQuaternion inverse(const DualQuaternion& a) {
  const DualNumber n = norm(a);
  DUET_THROW_UNLESS(ArgumentError, n.primary > 0.0 && std::isfinite(n.primary),
                    "dq::inverse: primary part has norm ", n.primary, ", expected > 0 (no inverse)");
  // 1/(a + εb) = 1/a − ε b/a².
  const double inv = 1.0 / n.primary;
  const double dual_inv = -n.dual * inv * inv;
  const DualQuaternion c = conj(a);
  return {inv * c.p, inv * c.d + dual_inv * c.p};
}

/// Translation p = 2 D(x) P(x)* of a unit dual quaternion (2.11), as a pure quaternion. The real part,
/// 2 P·D, is zero for unit x up to rounding; it is dropped so that the result is exactly pure.
constexpr Quaternion translation(const DualQuaternion& x) {
  Quaternion p = 2.0 * (x.d * conj(x.p));
  p.w = 0.0;
  return p;
}
/// Rotation r = P(x) of a unit dual quaternion.
constexpr const Quaternion& rotation(const DualQuaternion& x) { return x.p; }
/// x = r + ε ½ p r (2.10). `r` unit, `p` pure.
constexpr DualQuaternion from_rotation_translation(const Quaternion& r, const Quaternion& p) {
  return {r, 0.5 * (p * r)};
}
/// Pure translation 1 + ε ½ p.
constexpr DualQuaternion from_translation(const Quaternion& p) {
  return {Quaternion::identity(), 0.5 * p};
}
inline DualQuaternion from_translation(const Vector3d& p) { return from_translation(Quaternion::pure(p)); }
/// Replaces the translation of x, keeping its rotation.
constexpr DualQuaternion set_translation(const DualQuaternion& x, const Quaternion& p) {
  return from_rotation_translation(x.p, p);
}
/// Replaces the rotation of x, keeping its translation.
constexpr DualQuaternion set_rotation(const DualQuaternion& x, const Quaternion& r) {
  return from_rotation_translation(r, translation(x));
}

/// Rotation angle φ ∈ [0, 2π] of a unit quaternion r = cos(φ/2) + n sin(φ/2). Computed as
/// 2 atan2(‖Im r‖, Re r): equal to the thesis's 2 acos(Re r) on unit inputs, accurate near φ = 0 and
/// φ = 2π, and never NaN when rounding pushes |Re r| past 1 (the acos branch would need a clamp).
inline double rotation_angle(const Quaternion& r) {
  const double s = std::sqrt(r.x * r.x + r.y * r.y + r.z * r.z);
  return 2.0 * std::atan2(s, r.w);
}
inline double rotation_angle(const DualQuaternion& x) { return rotation_angle(x.p); }

/// Unit rotation axis n (pure quaternion). At φ = 0 (or 2π) the axis is undefined; k is returned, as
/// DQ Robotics does, so that φ n stays 0.
inline Quaternion rotation_axis(const Quaternion& r) {
  const double s = std::sqrt(r.x * r.x + r.y * r.y + r.z * r.z);
  if (s < 1e-15) return {0.0, 0.0, 0.0, 1.0};
  const double inv = 1.0 / s;
  return {0.0, inv * r.x, inv * r.y, inv * r.z};
}
inline Quaternion rotation_axis(const DualQuaternion& x) { return rotation_axis(x.p); }

/// Tolerance of is_unit(): both constraints (2.12) ‖P‖² = 1 and (2.13) P·D = 0 within 1e-9. Chains of
/// thousands of products stay below 1e-13; 1e-9 leaves room for data written with ~10 digits.
inline constexpr double kUnitTolerance = 1e-9;
/// Tolerance for unit dual quaternions typed by people in configuration files (≈7 digits); loaders
/// accept within it and then normalise explicitly.
inline constexpr double kConfigUnitTolerance = 1e-6;

inline bool is_finite(const DualQuaternion& x) { return x.vec8().allFinite(); }
/// True when x satisfies (2.12)–(2.13) within `tol` (and is finite).
inline bool is_unit(const DualQuaternion& x, double tol = kUnitTolerance) {
  const DualNumber n = norm(x);
  return is_finite(x) && std::abs(n.primary - 1.0) <= tol && std::abs(0.5 * n.dual) <= tol;
}

/// x / ‖x‖ with the dual-number norm: the nearest unit dual quaternion in the sense that the rotation
/// is scaled to unit and the dual part projected so that P·D = 0. Throws when P(x) = 0 or x is not finite.
inline DualQuaternion normalize(const DualQuaternion& x) {
  const double n2 = squared_norm(x.p);
  DUET_THROW_UNLESS(ArgumentError, n2 > 0.0 && is_finite(x),
                    "dq::normalize: cannot normalise a dual quaternion with primary norm² ", n2);
  const double inv = 1.0 / std::sqrt(n2);
  const double pd = dot(x.p, x.d);
  return {inv * x.p, inv * x.d - (pd * inv * inv * inv) * x.p};
}

/// Throws ArgumentError naming `what` unless x is a finite unit dual quaternion within `tol`.
inline void require_unit(const DualQuaternion& x, const char* what, double tol = kUnitTolerance) {
  const DualNumber n = norm(x);
  DUET_THROW_UNLESS(ArgumentError, is_unit(x, tol), what, ": expected a unit dual quaternion (|‖P‖²−1| and |P·D| ≤ ",
                    tol, "), got ‖P‖² = ", n.primary, ", P·D = ", 0.5 * n.dual);
}

/// C8 = diag(1,−1,−1,−1, 1,−1,−1,−1): vec8(h*) = C8 vec8(h) (3.13).
inline Matrix8d c8() {
  Vector8d v;
  v << 1, -1, -1, -1, 1, -1, -1, -1;
  return v.asDiagonal();
}
/// C4 = diag(1,−1,−1,−1).
inline Matrix4d c4() { return Vector4d(1, -1, -1, -1).asDiagonal(); }

inline std::ostream& operator<<(std::ostream& os, const Quaternion& q) {
  return os << '(' << q.w << ' ' << q.x << "i " << q.y << "j " << q.z << "k)";
}
inline std::ostream& operator<<(std::ostream& os, const DualQuaternion& x) {
  return os << x.p << " + ε" << x.d;
}

}  // namespace duet::dq
