// SPDX-License-Identifier: Apache-2.0
#pragma once
// A deployment, loaded and checked before anything starts: every component's configuration is parsed with its
// own schema (so a typo fails the launch, not a running robot), instances are unique, dependencies exist and
// have no cycle, and the start order follows them.
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "duet/config/deployment.pb.h"
#include "duet/mw/participant.hpp"

namespace duet::launch {

struct ResolvedComponent {
  std::string host, kind, instance, robot_name;
  std::string executable;   ///< file name, e.g. duet_arm
  std::string config_path;  ///< absolute
  std::string backend;
  int domain{0};
  std::string restart;      ///< no | on-failure | always
  bool optional{false};
  std::vector<std::string> after;
  std::vector<std::pair<std::string, std::string>> env;  ///< DUET_DDS, DUET_DOMAIN, then the spec's env
  std::string health_topic;
};

struct ResolvedDeployment {
  std::string name, path;
  /// DDS-Security keystore (absolute) of a secure deployment, empty otherwise. Components get their enclave
  /// through DUET_SECURITY; `duet launch` itself watches with the enclave named "launch".
  std::string keystore;
  std::string enclave(const std::string& identity) const {
    return keystore.empty() ? std::string() : keystore + "/enclaves/" + name + "/" + identity;
  }
  std::vector<std::string> hosts;
  std::vector<ResolvedComponent> components;  ///< in a valid start order (dependencies first)
  /// dds.shared_memory: components get DUET_SHARED_MEMORY=1; a host with a Cyclone DDS component needs RouDi.
  bool shared_memory{false};
};

/// The RouDi that `duet launch` (or the rendered units) run on a host of a shared-memory deployment.
inline constexpr const char* kRoudiService = "iox-roudi";

/// True when `host` (every host with an empty name) runs a Cyclone DDS component of a shared-memory deployment,
/// i.e. needs iceoryx's RouDi.
bool needs_roudi(const ResolvedDeployment& d, const std::string& host);

/// ConfigError (naming the deployment file and a component) when shared memory meets what it cannot combine with:
/// DDS-Security on a Cyclone DDS component (iceoryx bypasses the security plugins).
void check_shared_memory(const ResolvedDeployment& d);

/// The keystore identities of Duet's own tools (launch's watcher, the recorder, the view, `duet task event`'s
/// operator, replay): no component instance may carry one of these names, or it would be given the tool's identity.
inline constexpr const char* kToolIdentities[] = {"launch", "recorder", "view", "operator", "replay"};
/// ConfigError (naming `origin`) when `instance` is one of kToolIdentities.
void check_not_a_tool_identity(const std::string& instance, const std::string& origin);

/// Loads FILE. Throws ConfigError naming the deployment file (and the component file) and the field path.
ResolvedDeployment load_deployment(const std::string& path);

/// Moves every component to `domain` (< 0 keeps each one's) and, when `backend` is not empty, to that DDS vendor
/// — for tests and demos that must not collide with a running deployment. Throws ConfigError on a bad value.
void override_dds(ResolvedDeployment& d, int domain, const std::string& backend);

/// One DDS participant per (backend, domain) of a deployment, to watch its components' health topics.
class ParticipantPool {
 public:
  /// `security_enclave`: for a secure deployment, the watcher's identity (ResolvedDeployment::enclave("launch")).
  explicit ParticipantPool(std::string security_enclave = "") : enclave_(std::move(security_enclave)) {}
  mw::Participant& get(const ResolvedComponent& c);

 private:
  std::string enclave_;
  std::map<std::pair<std::string, int>, std::unique_ptr<mw::Participant>> pool_;
};

/// Makes `d` a secure deployment with the keystore at `keystore` (or moves it there): every component gets its enclave
/// (DUET_SECURITY). Throws ConfigError when the components do not share one DDS vendor or use a tool's name.
void use_keystore(ResolvedDeployment& d, const std::string& keystore);

/// Empty when every component (and the launcher's watcher) of a secure deployment has a usable enclave in the
/// keystore for its domain; else a ConfigError naming the enclave and what is wrong. Nothing for a plain deployment.
void check_security(const ResolvedDeployment& d);

/// The components of one host (or all with host empty), in start order.
std::vector<ResolvedComponent> components_of(const ResolvedDeployment& d, const std::string& host);

}  // namespace duet::launch
