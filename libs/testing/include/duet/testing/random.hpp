// SPDX-License-Identifier: Apache-2.0
#pragma once
// Seeded random inputs for property tests. A local engine per test, never Eigen::Random (docs/architecture.md);
// the seed is printed on failure through SCOPED_TRACE(rng.describe()).
#include <cstdint>
#include <random>
#include <string>

#include "duet/dq/dual_quaternion.hpp"

namespace duet::testing {

class Rng {
 public:
  /// Seed from DUET_TEST_SEED if set (to replay a failure), else `default_seed`.
  explicit Rng(std::uint64_t default_seed = 20111201);
  std::uint64_t seed() const { return seed_; }
  std::string describe() const { return "seed " + std::to_string(seed_) + " (rerun with DUET_TEST_SEED)"; }

  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(engine_); }
  Vector3d vector3(double scale = 1.0);
  Vector3d unit_vector3();
  dq::Quaternion quaternion();        ///< any quaternion, coefficients in [−1, 1]
  dq::Quaternion unit_quaternion();   ///< uniform on S³
  dq::DualQuaternion dual_quaternion();   ///< any dual quaternion
  dq::DualQuaternion unit_dual_quaternion(double max_translation = 1.0);
  /// Vector of n uniform values in [lo, hi].
  VectorXq vector(int n, double lo, double hi);

 private:
  std::uint64_t seed_;
  std::mt19937_64 engine_;
};

}  // namespace duet::testing
