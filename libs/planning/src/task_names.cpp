// SPDX-License-Identifier: Apache-2.0
#include "task_names.hpp"

#include "duet/error.hpp"

namespace duet::plan::detail {

ctrl::PrimitiveKind kind_of(const std::string& k, const std::string& where) {
  if (k == "dual_position" || k.empty()) return ctrl::PrimitiveKind::kDualPosition;
  if (k == "orientation") return ctrl::PrimitiveKind::kOrientation;
  if (k == "position") return ctrl::PrimitiveKind::kPosition;
  if (k == "distance") return ctrl::PrimitiveKind::kDistance;
  throw ConfigError(where + ".kind: '" + k + "', expected dual_position, orientation, position or distance");
}

std::pair<int, int> held_joint(const std::string& h, const std::map<std::string, int>& index, const std::string& where) {
  const auto colon = h.rfind(':');
  int joint = -1;
  if (colon != std::string::npos && colon + 1 < h.size()) {
    try {
      std::size_t used = 0;
      joint = std::stoi(h.substr(colon + 1), &used);
      if (used != h.size() - colon - 1) joint = -1;
    } catch (const std::exception&) {
      joint = -1;
    }
  }
  const auto it = colon == std::string::npos ? index.end() : index.find(h.substr(0, colon));
  if (it == index.end() || joint < 0)
    throw ConfigError(where + ": '" + h + "', expected SUBSYSTEM:JOINT_INDEX with a subsystem of the chain (e.g. arm_left:5)");
  return {it->second, joint};
}

Part part_of(const std::string& p, const std::string& where) {
  if (p.empty() || p == "hand") return Part::kHand;
  if (p == "wrist") return Part::kWrist;
  if (p == "elbow") return Part::kElbow;
  throw ConfigError(where + ": '" + p + "', expected hand, wrist or elbow");
}

int axis_of(const std::string& a, int fallback, const std::string& where) {
  if (a.empty()) return fallback;
  if (a == "x") return 0;
  if (a == "y") return 1;
  if (a == "z") return 2;
  throw ConfigError(where + ": '" + a + "', expected x, y or z");
}

}  // namespace duet::plan::detail
