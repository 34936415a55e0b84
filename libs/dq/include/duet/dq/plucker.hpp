// SPDX-License-Identifier: Apache-2.0
#pragma once
// Plücker lines as dual quaternions l = l + ε m, m = p × l (section 3.3.1, appendix A.4).
#include "duet/dq/dual_quaternion.hpp"

namespace duet::dq {

/// The line through `point` with unit `direction` (both pure quaternions): l + ε (p × l).
/// Throws ArgumentError when direction is not unit within 1e-9.
inline DualQuaternion plucker_line(const Quaternion& direction, const Quaternion& point) {
  DUET_THROW_UNLESS(ArgumentError, std::abs(squared_norm(direction) - 1.0) < 1e-9 && direction.w == 0.0,
                    "dq::plucker_line: direction must be a pure unit quaternion, got ", direction);
  return {direction, cross(point, direction)};
}
/// Direction l = P(line).
constexpr Quaternion line_direction(const DualQuaternion& line) { return line.p; }
/// Moment m = D(line) = p × l.
constexpr Quaternion line_moment(const DualQuaternion& line) { return line.d; }
/// The point of the line closest to the origin: l × m (for unit l).
constexpr Quaternion line_closest_point(const DualQuaternion& line) { return cross(line.p, line.d); }
/// A line given in frame B expressed in frame A: l^A = x_AB l^B x_AB* (inverse of (A.16)).
constexpr DualQuaternion transform_line(const DualQuaternion& x_AB, const DualQuaternion& line_B) {
  return x_AB * line_B * conj(x_AB);
}

}  // namespace duet::dq
