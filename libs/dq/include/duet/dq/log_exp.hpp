// SPDX-License-Identifier: Apache-2.0
#pragma once
// Logarithm, exponential and power with the thesis's decoupled conventions (prop. 2.1, 2.2, def. 2.15).
//
// log x = φ n / 2 + ε p / 2, with φ ∈ [0, 2π] taken from x as given: the thesis does *not* flip x to the
// Re P ≥ 0 hemisphere, so log(x) and log(−x) differ although x and −x are the same rigid motion. Powers
// use the same convention, so x^{1/2} of the relative pose matches the thesis and DQ Robotics. Where a
// short-branch root is wanted (the half rotation of at most π/2), use sqrt(x, SqrtBranch::kShort).
#include <cmath>

#include "duet/dq/dual_quaternion.hpp"

namespace duet::dq {

/// log of a unit dual quaternion (prop. 2.1): a pure dual quaternion φn/2 + ε p/2.
/// φ = 0 gives primary 0 (any axis); φ = 2π gives π n with n from the imaginary part (k if none).
inline DualQuaternion log(const DualQuaternion& x) {
  const double phi = rotation_angle(x.p);
  const Quaternion n = rotation_axis(x.p);
  const Quaternion p = translation(x);
  return {0.5 * phi * n, 0.5 * p};
}

/// exp of a pure dual quaternion g (prop. 2.2, (2.4)–(2.5)): P = cos‖P(g)‖ + P(g) sin‖P(g)‖/‖P(g)‖ and
/// D = D(g) P — the decoupled exponential, inverse of log(). Throws ArgumentError on a non-pure g.
inline DualQuaternion exp(const DualQuaternion& g) {
  DUET_THROW_UNLESS(ArgumentError, g.p.w == 0.0 && g.d.w == 0.0,
                    "dq::exp: expected a pure dual quaternion (zero real parts), got Re = ", g.p.w, " + ε", g.d.w);
  const double theta = norm(g.p);
  // sin(θ)/θ by its Taylor series below 1e-4 (error < θ⁴/120 < 1e-18).
  const double sinc = theta < 1e-4 ? 1.0 - theta * theta / 6.0 : std::sin(theta) / theta;
  const Quaternion r{std::cos(theta), sinc * g.p.x, sinc * g.p.y, sinc * g.p.z};
  return {r, g.d * r};
}

/// x^t = exp(t log x) (def. 2.15): rotation angle and translation scaled separately (3.6). So
/// pow(x, ½)² ≠ x in general: only the primary parts square back.
inline DualQuaternion pow(const DualQuaternion& x, double t) { return exp(t * log(x)); }

/// Which root of x to take. kThesis: as the product returned x (thesis and DQ Robotics). kShort: flip x to
/// Re P ≥ 0 first, so the half rotation is at most π/2 (continuous near φ = π if x's sign is tracked).
enum class SqrtBranch { kThesis, kShort };

/// x^{1/2} with the chosen branch (see SqrtBranch). Default matches the thesis (section 3.1, (3.2)).
inline DualQuaternion sqrt(const DualQuaternion& x, SqrtBranch branch = SqrtBranch::kThesis) {
  if (branch == SqrtBranch::kShort && x.p.w < 0.0) return pow(-x, 0.5);
  return pow(x, 0.5);
}

}  // namespace duet::dq
