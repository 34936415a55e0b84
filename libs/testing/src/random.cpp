// SPDX-License-Identifier: Apache-2.0
#include "duet/testing/random.hpp"

#include <cstdlib>

namespace duet::testing {

Rng::Rng(std::uint64_t default_seed) : seed_(default_seed), engine_() {
  if (const char* s = std::getenv("DUET_TEST_SEED")) seed_ = std::strtoull(s, nullptr, 10);
  engine_.seed(seed_);
}

Vector3d Rng::vector3(double scale) { return {uniform(-scale, scale), uniform(-scale, scale), uniform(-scale, scale)}; }

Vector3d Rng::unit_vector3() {
  std::normal_distribution<double> n(0.0, 1.0);
  Vector3d v;
  do {
    v = {n(engine_), n(engine_), n(engine_)};
  } while (v.norm() < 1e-6);
  return v.normalized();
}

dq::Quaternion Rng::quaternion() { return {uniform(-1, 1), uniform(-1, 1), uniform(-1, 1), uniform(-1, 1)}; }

dq::Quaternion Rng::unit_quaternion() {
  std::normal_distribution<double> n(0.0, 1.0);
  dq::Quaternion q;
  do {
    q = {n(engine_), n(engine_), n(engine_), n(engine_)};
  } while (dq::norm(q) < 1e-6);
  return (1.0 / dq::norm(q)) * q;
}

dq::DualQuaternion Rng::dual_quaternion() { return {quaternion(), quaternion()}; }

dq::DualQuaternion Rng::unit_dual_quaternion(double max_translation) {
  return dq::from_rotation_translation(unit_quaternion(), dq::Quaternion::pure(vector3(max_translation)));
}

VectorXq Rng::vector(int n, double lo, double hi) {
  VectorXq v(n);
  for (int i = 0; i < n; ++i) v[i] = uniform(lo, hi);
  return v;
}

}  // namespace duet::testing
