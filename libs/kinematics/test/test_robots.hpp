// SPDX-License-Identifier: Apache-2.0
#pragma once
// Robot models shared by the kinematics tests: the files in config/robots/ and a few synthetic chains.
#include <cstdlib>
#include <string>

#include "duet/kin/robot_description.hpp"
#include "duet/kin/serial_chain.hpp"
#include "duet/testing/paths.hpp"

namespace duet::kin::test {

inline std::string robot_file(const std::string& name) { return duet::testing::source_path("config/robots/" + name); }
inline SerialChain lwr4() { return load_robot(robot_file("kuka_lwr4.yaml")); }
inline SerialChain hoap3_left() { return load_robot(robot_file("hoap3_left_arm.yaml")); }

/// D-H rows mixing revolute and prismatic joints with θ/d offsets.
inline const std::vector<DhRow> kMixedRows = {{0.3, 0.2, 0.1, 0.7, JointType::kRevolute},
                                              {-0.4, 0.15, 0.05, -1.1, JointType::kPrismatic},
                                              {0.2, -0.1, 0.3, 0.4, JointType::kRevolute},
                                              {1.0, 0.25, -0.2, 1.5, JointType::kPrismatic},
                                              {0.0, 0.0, 0.12, -0.6, JointType::kRevolute}};

/// A chain of kMixedRows with a base and an effector frame.
inline SerialChain mixed_chain(DhConvention c) {
  const std::vector<DhRow>& rows = kMixedRows;
  const dq::DualQuaternion base =
      dq::from_rotation_translation(dq::rotation(0.5, Vector3d(1, 2, 3).normalized()), {0, 0.1, -0.2, 0.3});
  const dq::DualQuaternion eff =
      dq::from_rotation_translation(dq::rotation(-0.8, Vector3d(0, 1, 1).normalized()), {0, 0.0, 0.05, 0.1});
  return SerialChain::from_dh("mixed", rows, c, base, eff);
}

}  // namespace duet::kin::test
