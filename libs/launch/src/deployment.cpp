// SPDX-License-Identifier: Apache-2.0
#include "duet/cfg/file_paths.hpp"
#include "duet/launch/deployment.hpp"

#include <algorithm>
#include <filesystem>
#include <set>

#include "duet/cfg/yaml_proto.hpp"
#include "duet/config/components.pb.h"
#include "duet/config/emulators.pb.h"
#include "duet/config/planner.pb.h"
#include "duet/config/world.pb.h"
#include "duet/error.hpp"
#include "duet/mw/topics.hpp"

namespace duet::launch {
namespace {

struct KindInfo {
  const char* executable;
};
const std::map<std::string, KindInfo>& kinds() {
  static const std::map<std::string, KindInfo> k = {{"arm", {"duet_arm"}},
                                                    {"torso", {"duet_arm"}},
                                                    {"base_odometry", {"duet_base_odometry"}},
                                                    {"human_perception", {"duet_human_perception"}},
                                                    {"planner", {"duet_planner"}},
                                                    {"fri_emulator", {"duet_fri_emulator"}},
                                                    {"kobuki_emulator", {"duet_kobuki_emulator"}},
                                                    {"natnet_emulator", {"duet_natnet_emulator"}},
                                                    {"mujoco_world", {"duet_mujoco_world"}}};
  return k;
}

std::pair<std::string, std::string> read_names(const std::string& kind, const std::string& file);

// Reads the component file with its own schema and returns (instance, robot_name), both valid topic names (an
// empty or odd name would otherwise reach DDS as a raw error, or start a component under an empty name).
std::pair<std::string, std::string> identify(const std::string& kind, const std::string& file) {
  auto names = read_names(kind, file);
  cfg::check_name(names.first, file, "instance");
  cfg::check_name(names.second, file, "robot_name");
  return names;
}

std::pair<std::string, std::string> read_names(const std::string& kind, const std::string& file) {
  if (kind == "arm" || kind == "torso") {
    config::ArmComponentConfig c;
    cfg::load_yaml_file(file, c);
    return {c.instance(), c.robot_name()};
  }
  if (kind == "base_odometry") {
    config::BaseComponentConfig c;
    cfg::load_yaml_file(file, c);
    return {c.instance().empty() ? "base" : c.instance(), c.robot_name()};
  }
  if (kind == "planner") {
    config::PlannerConfig c;
    cfg::load_yaml_file(file, c);
    return {c.instance().empty() ? "planner" : c.instance(), c.robot_name()};
  }
  // The device emulators (the hardware's side of the real drivers' protocols) report health like components.
  const auto emulator = [&](auto c, const char* fallback) -> std::pair<std::string, std::string> {
    cfg::load_yaml_file(file, c);
    return {c.instance().empty() ? fallback : c.instance(), c.robot_name()};
  };
  if (kind == "fri_emulator") return emulator(config::FriEmulatorConfig{}, "krc");
  if (kind == "kobuki_emulator") return emulator(config::KobukiEmulatorConfig{}, "kobuki");
  if (kind == "natnet_emulator") return emulator(config::NatNetEmulatorConfig{}, "motive");
  if (kind == "mujoco_world") return emulator(config::WorldConfig{}, "world");
  config::HumanComponentConfig c;
  cfg::load_yaml_file(file, c);
  return {c.instance().empty() ? "human" : c.instance(), c.robot_name()};
}

// A secure deployment: one vendor (cross-vendor secure handshakes fail when Fast DDS 2.9 initiates: docs/dds-vendors.md §5),
// an enclave per component, handed over in DUET_SECURITY.
void secure_components(std::vector<ResolvedComponent>& all, const std::string& keystore, ResolvedDeployment& r,
                       const std::string& origin) {
  r.keystore = keystore;
  for (const auto& c : all)
    DUET_THROW_UNLESS(ConfigError, c.backend == all.front().backend, origin, ": security: ", all.front().instance, " runs on ",
                      all.front().backend, " but ", c.instance, " on ", c.backend,
                      "; a secure deployment uses one DDS vendor (secure handshakes between Fast DDS 2.9 and Cyclone DDS "
                      "0.10 fail when Fast DDS initiates: its DH public key is not ASN.1 encoded, upstream issues "
                      "eProsima/Fast-DDS#3802, eclipse-cyclonedds/cyclonedds#1547)");
  for (auto& c : all) {
    check_not_a_tool_identity(c.instance, origin + ": security");
    std::erase_if(c.env, [](const auto& e) { return e.first == "DUET_SECURITY"; });
    c.env.emplace_back("DUET_SECURITY", r.enclave(c.instance));
  }
}

}  // namespace

void check_not_a_tool_identity(const std::string& instance, const std::string& origin) {
  std::string all;
  for (const char* tool : kToolIdentities) all += (all.empty() ? "" : ", ") + std::string(tool);
  for (const char* tool : kToolIdentities)
    DUET_THROW_UNLESS(ConfigError, instance != tool, origin, ": instance '", instance, "' is the name of a tool's identity in the keystore (",
                      all, "): rename it");
}

void use_keystore(ResolvedDeployment& d, const std::string& keystore) {
  secure_components(d.components, std::filesystem::absolute(keystore).lexically_normal().string(), d, d.path);
  check_shared_memory(d);
}

ResolvedDeployment load_deployment(const std::string& path) {
  config::Deployment d;
  cfg::load_yaml_file(path, d);
  const std::filesystem::path dir = std::filesystem::absolute(path).parent_path();
  ResolvedDeployment r;
  r.path = std::filesystem::absolute(path).string();
  r.name = d.name().empty() ? std::filesystem::path(path).stem().string() : d.name();
  r.shared_memory = d.dds().shared_memory();
  const std::string default_backend = d.dds().backend().empty() ? "cyclonedds" : d.dds().backend();
  DUET_THROW_UNLESS(ConfigError, default_backend == "fastdds" || default_backend == "cyclonedds", path, ": dds.backend: '",
                    default_backend, "', expected fastdds or cyclonedds");
  DUET_THROW_UNLESS(ConfigError, d.dds().domain() >= 0 && d.dds().domain() <= 230, path, ": dds.domain: ", d.dds().domain(),
                    ", expected 0..230");
  const std::string discovery = d.dds().discovery().empty() ? "multicast" : d.dds().discovery();
  DUET_THROW_UNLESS(ConfigError, discovery == "multicast" || discovery == "peers", path, ": dds.discovery: '", discovery,
                    "', expected multicast or peers");
  DUET_THROW_UNLESS(ConfigError, d.hosts_size() > 0, path, ": hosts: expected at least one host");
  // Discovery settings reach every component through its environment.
  std::string peers;
  if (discovery == "peers")
    for (const auto& h : d.hosts()) {
      DUET_THROW_UNLESS(ConfigError, !h.address().empty(), path, ": hosts: '", h.name(),
                        "' has no address, but dds.discovery is peers");
      peers += (peers.empty() ? "" : ",") + h.address();
    }
  std::vector<ResolvedComponent> all;
  std::set<std::string> host_names;
  for (int h = 0; h < d.hosts_size(); ++h) {
    const config::Host& host = d.hosts(h);
    const std::string hp = "hosts[" + std::to_string(h) + "]";
    DUET_THROW_UNLESS(ConfigError, !host.name().empty(), path, ": ", hp, ".name: missing");
    DUET_THROW_UNLESS(ConfigError, host_names.insert(host.name()).second, path, ": ", hp, ".name: '", host.name(),
                      "' is used twice");
    r.hosts.push_back(host.name());
    for (int c = 0; c < host.components_size(); ++c) {
      const config::ComponentSpec& s = host.components(c);
      const std::string cp = hp + ".components[" + std::to_string(c) + "]";
      const auto k = kinds().find(s.kind());
      if (k == kinds().end()) {
        std::string known;
        for (const auto& [name, info] : kinds()) known += (known.empty() ? "" : ", ") + name;
        throw ConfigError(path + ": " + cp + ".kind: '" + s.kind() + "', expected one of: " + known);
      }
      DUET_THROW_UNLESS(ConfigError, !s.config().empty(), path, ": ", cp, ".config: missing");
      ResolvedComponent rc;
      rc.host = host.name();
      rc.kind = s.kind();
      rc.executable = k->second.executable;
      rc.config_path = cfg::path_in(dir.string(), s.config());
      const auto [instance, robot] = identify(s.kind(), rc.config_path);
      rc.instance = s.instance().empty() ? instance : s.instance();
      DUET_THROW_UNLESS(ConfigError, rc.instance == instance, path, ": ", cp, ".instance: '", s.instance(), "' but ",
                        rc.config_path, " says instance '", instance, "'");
      rc.robot_name = robot;
      rc.backend = s.backend().empty() ? default_backend : s.backend();
      DUET_THROW_UNLESS(ConfigError, rc.backend == "fastdds" || rc.backend == "cyclonedds", path, ": ", cp, ".backend: '",
                        rc.backend, "', expected fastdds or cyclonedds");
      rc.domain = s.domain() != 0 ? s.domain() : d.dds().domain();
      rc.restart = s.restart().empty() ? "on-failure" : s.restart();
      DUET_THROW_UNLESS(ConfigError, rc.restart == "no" || rc.restart == "on-failure" || rc.restart == "always", path, ": ",
                        cp, ".restart: '", rc.restart, "', expected no, on-failure or always");
      rc.optional = s.optional();
      for (const auto& a : s.after()) rc.after.push_back(a);
      rc.env = {{"DUET_DDS", rc.backend}, {"DUET_DOMAIN", std::to_string(rc.domain)}};
      if (!d.dds().interface().empty()) rc.env.emplace_back("DUET_INTERFACE", d.dds().interface());
      if (!peers.empty()) rc.env.emplace_back("DUET_PEERS", peers);
      if (d.dds().shared_memory()) rc.env.emplace_back("DUET_SHARED_MEMORY", "1");
      for (const auto& e : s.env()) rc.env.emplace_back(e.name(), e.value());
      rc.health_topic = mw::topic(robot, rc.instance, "health");
      all.push_back(std::move(rc));
    }
  }
  if (!d.security().keystore().empty()) {
    secure_components(all, cfg::path_in(dir.string(), d.security().keystore()), r, path);
  }
  // Unique instances, existing dependencies, start order by depth-first topological sort (cycles rejected).
  std::map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < all.size(); ++i)
    DUET_THROW_UNLESS(ConfigError, index.emplace(all[i].instance, i).second, path, ": instance '", all[i].instance,
                      "' appears twice");
  for (const auto& c : all)
    for (const auto& a : c.after)
      DUET_THROW_UNLESS(ConfigError, index.count(a), path, ": ", c.instance, ".after: unknown instance '", a, "'");
  // A `mujoco` driver reaches its world through shared memory named by the DDS domain: the world must be a component
  // of this deployment on the same host and domain (a world elsewhere would leave the subsystem in fault forever).
  for (const auto& c : all) {
    std::string driver, world, bus;
    if (c.kind == "arm" || c.kind == "torso") {
      config::ArmComponentConfig a;
      cfg::load_yaml_file(c.config_path, a);
      driver = a.driver(), world = a.mujoco().world(), bus = a.mujoco().bus();
    } else if (c.kind == "base_odometry") {
      config::BaseComponentConfig b;
      cfg::load_yaml_file(c.config_path, b);
      driver = b.driver(), world = b.mujoco().world(), bus = b.mujoco().bus();
    }
    if (driver != "mujoco" || !bus.empty()) continue;  // an explicit bus is the user's to place
    if (world.empty()) world = "world";
    const auto w = index.find(world);
    DUET_THROW_UNLESS(ConfigError, w != index.end() && all[w->second].kind == "mujoco_world", path, ": ", c.instance,
                      " has driver: mujoco (", c.config_path, "), but the deployment has no mujoco_world component '", world, "'");
    const ResolvedComponent& wc = all[w->second];
    DUET_THROW_UNLESS(ConfigError, wc.host == c.host && wc.domain == c.domain, path, ": ", c.instance, " (host ", c.host, ", domain ",
                      c.domain, ") drives world '", world, "' on host ", wc.host, ", domain ", wc.domain,
                      ": a MuJoCo world and its drivers share a host and a domain (shared memory)");
  }
  std::vector<int> state(all.size(), 0);  // 0 new, 1 visiting, 2 done
  std::function<void(std::size_t)> visit = [&](std::size_t i) {
    DUET_THROW_UNLESS(ConfigError, state[i] != 1, path, ": dependency cycle through '", all[i].instance, "'");
    if (state[i] == 2) return;
    state[i] = 1;
    for (const auto& a : all[i].after) visit(index[a]);
    state[i] = 2;
    r.components.push_back(all[i]);
  };
  for (std::size_t i = 0; i < all.size(); ++i) visit(i);
  check_shared_memory(r);
  return r;
}

bool needs_roudi(const ResolvedDeployment& d, const std::string& host) {
  return d.shared_memory && std::any_of(d.components.begin(), d.components.end(), [&](const ResolvedComponent& c) {
           return (host.empty() || c.host == host) && c.backend == "cyclonedds";
         });
}

void check_shared_memory(const ResolvedDeployment& d) {
  if (!d.shared_memory || d.keystore.empty()) return;
  for (const ResolvedComponent& c : d.components)
    DUET_THROW_UNLESS(ConfigError, c.backend != "cyclonedds", d.path, ": dds.shared_memory with security: ", c.instance,
                      " runs on Cyclone DDS, whose shared memory (iceoryx) hands samples from process to process outside the "
                      "DDS-Security plugins — no access control, no encryption; use Fast DDS for a secure deployment with "
                      "shared memory, or turn shared_memory off");
}

void override_dds(ResolvedDeployment& d, int domain, const std::string& backend) {
  DUET_THROW_UNLESS(ConfigError, domain < 233, "--domain: ", domain, ", expected 0..232");
  if (!backend.empty()) mw::parse_backend(backend);  // throws with the known names
  for (ResolvedComponent& c : d.components) {
    if (domain >= 0) c.domain = domain;
    if (!backend.empty()) c.backend = backend;
    for (auto& [k, v] : c.env) {
      if (k == "DUET_DOMAIN") v = std::to_string(c.domain);
      if (k == "DUET_DDS") v = c.backend;
    }
  }
  check_shared_memory(d);
}

mw::Participant& ParticipantPool::get(const ResolvedComponent& c) {
  auto& p = pool_[{c.backend, c.domain}];
  if (!p) {
    // On the network its components use: the deployment's interface and peers as they are given to them (else
    // Participant::create takes this process's environment, as for every participant).
    mw::ParticipantOptions o;
    o.backend = mw::parse_backend(c.backend);
    o.domain = c.domain;
    o.security_enclave = enclave_;
    for (const auto& [k, v] : c.env) {
      if (k == "DUET_INTERFACE") o.interface = v;
      if (k == "DUET_PEERS") o.peers = mw::split_peers(v);
    }
    p = mw::Participant::create(o);
  }
  return *p;
}

std::vector<ResolvedComponent> components_of(const ResolvedDeployment& d, const std::string& host) {
  std::vector<ResolvedComponent> v;
  for (const auto& c : d.components)
    if (host.empty() || c.host == host) v.push_back(c);
  return v;
}

}  // namespace duet::launch
