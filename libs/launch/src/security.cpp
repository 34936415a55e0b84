// SPDX-License-Identifier: Apache-2.0
#include "duet/cfg/file_paths.hpp"
#include "duet/launch/security.hpp"

#include <ctime>
#include <filesystem>
#include <set>

#include "duet/cfg/yaml_proto.hpp"
#include "duet/config/planner.pb.h"
#include "duet/security/keystore.hpp"
#include "duet/mw/topics.hpp"

namespace duet::launch {

std::vector<security::Grant> grants_of(const ResolvedDeployment& d) {
  std::vector<security::Grant> grants;
  std::set<std::string> robots;
  for (const ResolvedComponent& c : d.components) {
    check_not_a_tool_identity(c.instance, d.path);
    const std::string own = mw::instance_prefix(c.robot_name, c.instance);
    robots.insert(c.robot_name);
    security::Grant g;
    g.name = c.instance;
    if (c.kind == "planner") {
      config::PlannerConfig p;
      cfg::load_yaml_file(c.config_path, p);
      for (const auto& s : p.subsystems()) g.publish.push_back(mw::topic(c.robot_name, s.instance(), "command"));
      // The FES its task's actions command (chapter 5: the hand opened at the end of the reaching).
      if (!p.task().empty()) {
        const std::filesystem::path task = cfg::path_beside(c.config_path, p.task());
        config::Task t;
        cfg::load_yaml_file(task.string(), t);
        std::set<std::string> fes;
        for (const auto& ph : t.phases())
          for (const auto& a : ph.on_done())
            if (!a.fes().empty() && fes.insert(a.fes()).second) g.publish.push_back(mw::topic(c.robot_name, a.fes(), "fes"));
      }
      g.publish.push_back(own + "status");
      g.publish.push_back(own + "health");
      // It reads the states, health and frames of its robot, and its command topics (the sole-commander check).
      g.subscribe.push_back(mw::robot_pattern(c.robot_name));
    } else {
      g.publish = {own + "state", own + "hand_state", own + "health", own + "odometry", own + "*/wrench"};
      // Its own state too: a second writer of it (a duplicated component) is detected by reading it.
      g.subscribe = {own + "command", own + "fes", own + "state"};
    }
    grants.push_back(std::move(g));
  }
  grants.push_back({"launch", "", {}, {"duet/*"}});
  grants.push_back({"recorder", "", {}, {"duet/*"}});
  grants.push_back({"view", "", {}, {"duet/*"}});
  // `duet task event NAME --identity …/operator`: raises task events, reads the planners' status; commands nothing.
  grants.push_back({"operator", "", {"duet/*/*/event"}, {"duet/*/*/status"}});
  // A recording played back onto a secure domain shows what happened; it never moves a robot.
  grants.push_back({"replay", "", {"duet/*/state", "duet/*/hand_state", "duet/*/health", "duet/*/status", "duet/*/odometry", "duet/*/wrench"}, {}});
  return grants;
}

std::vector<int> domains_of(const ResolvedDeployment& d) {
  std::set<int> s;
  for (const ResolvedComponent& c : d.components) s.insert(c.domain);
  return {s.begin(), s.end()};
}

void check_security(const ResolvedDeployment& d) {
  if (d.keystore.empty()) return;
  const auto now = static_cast<std::int64_t>(std::time(nullptr));
  std::string trusted;
  try {
    trusted = security::Keystore(d.keystore).ca_certificate();
  } catch (const security::SecurityError& e) {
    throw ConfigError(d.path + ": security: the keystore's CA certificate: " + e.what());
  }
  std::vector<std::pair<std::string, int>> who;
  for (const ResolvedComponent& c : d.components) who.emplace_back(c.instance, c.domain);
  for (const int dom : domains_of(d)) who.emplace_back("launch", dom);
  for (const auto& [identity, domain] : who) {
    const std::string dir = d.enclave(identity);
    const std::string why = security::check_enclave(dir, now, domain, trusted);
    DUET_THROW_UNLESS(ConfigError, why.empty(), d.path, ": security: ", identity, ": ", why,
                      " (issue the deployment's identities with `duet keys issue ", d.keystore, " ", d.path,
                      "`, adding --domain D when launching with --domain D)");
  }
}

}  // namespace duet::launch
