// SPDX-License-Identifier: Apache-2.0
#pragma once
// Duet's topic scheme, in one place: duet/<robot>/<instance>/<leaf>. The leaf is what the topic carries (`state`,
// `command`, `health`, `odometry`, `status`, `event`, `fes`, `hand_state`, `<object>/wrench`); robot and instance
// are names for topics (cfg::check_name: a letter, then letters, digits or '_'), checked where they are read.
#include <string>
#include <string_view>

namespace duet::mw {

/// "duet/<robot>/<instance>/" — the prefix of one component's topics.
inline std::string instance_prefix(std::string_view robot, std::string_view instance) {
  std::string t = "duet/";
  t.append(robot).append("/").append(instance).append("/");
  return t;
}
/// "duet/<robot>/<instance>/<leaf>".
inline std::string topic(std::string_view robot, std::string_view instance, std::string_view leaf) {
  return instance_prefix(robot, instance).append(leaf);
}
/// "duet/<robot>/*" — every topic of one robot (a permissions pattern).
inline std::string robot_pattern(std::string_view robot) {
  std::string t = "duet/";
  t.append(robot).append("/*");
  return t;
}

}  // namespace duet::mw
