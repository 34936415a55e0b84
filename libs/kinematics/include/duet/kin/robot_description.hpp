// SPDX-License-Identifier: Apache-2.0
#pragma once
// Robot descriptions as data (config/robots/*.yaml), validated against proto/duet/config/robot.proto.
#include <string>

#include "duet/config/robot.pb.h"
#include "duet/kin/serial_chain.hpp"

namespace duet::kin {

/// Loads a serial robot (D-H table or URDF cut) from a YAML file. Throws ConfigError naming the file and the
/// field path (unknown keys, list lengths, non-unit frames, …) or ModelError for URDF problems.
SerialChain load_robot(const std::string& path);

/// Builds the chain from an already-parsed description; `origin` names it in errors and `dir` resolves
/// relative URDF paths.
SerialChain robot_from_description(const config::RobotDescription& d, const std::string& origin,
                                   const std::string& dir);

/// Reads `values` (8 numbers) as a unit dual quaternion; empty → identity. Accepts |‖P‖²−1|, |P·D| within
/// dq::kConfigUnitTolerance and then normalises explicitly. Throws ConfigError naming origin and field.
dq::DualQuaternion frame_from_config(const google::protobuf::RepeatedField<double>& values, const std::string& origin,
                                     const std::string& field);

}  // namespace duet::kin
