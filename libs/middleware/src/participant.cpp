// SPDX-License-Identifier: Apache-2.0
#include "duet/mw/participant.hpp"

#include "duet/mw/domain_log.hpp"
#include "duet/mw/shared_memory.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <filesystem>

namespace duet::mw {

namespace backends {
std::unique_ptr<Participant> create_fastdds(const ParticipantOptions& o);
std::unique_ptr<Participant> create_cyclonedds(const ParticipantOptions& o);
}  // namespace backends

const char* backend_name(Backend b) { return b == Backend::kFastDds ? "fastdds" : "cyclonedds"; }

Backend parse_backend(const std::string& s) {
  if (s == "fastdds") return Backend::kFastDds;
  if (s == "cyclonedds") return Backend::kCycloneDds;
  throw ConfigError("DDS backend '" + s + "': expected fastdds or cyclonedds");
}

Backend backend_from_env(Backend fallback) {
  const char* v = std::getenv("DUET_DDS");
  if (v == nullptr || *v == '\0') return fallback;
  try {
    return parse_backend(v);
  } catch (const ConfigError& e) {
    throw ConfigError(std::string("DUET_DDS: ") + e.what());
  }
}

std::vector<std::string> split_peers(const std::string& s) {
  std::vector<std::string> v;
  for (std::size_t at = 0; at <= s.size();) {
    const std::size_t comma = std::min(s.find(',', at), s.size());
    if (comma > at) v.push_back(s.substr(at, comma - at));
    at = comma + 1;
  }
  return v;
}

void fill_from_environment(ParticipantOptions& o, bool backend_too) {
  const auto env = [](const char* name) -> std::string {
    const char* v = std::getenv(name);
    return v ? v : "";
  };
  if (backend_too) o.backend = backend_from_env(o.backend);
  if (const std::string d = env("DUET_DOMAIN"); !d.empty() && o.domain == 0) {
    char* end = nullptr;
    const long v = std::strtol(d.c_str(), &end, 10);
    if (*end != 0 || v < 0 || v > 230) throw ConfigError("DUET_DOMAIN: '" + d + "', expected a DDS domain 0..230");
    o.domain = static_cast<int>(v);
  }
  if (o.interface.empty()) o.interface = env("DUET_INTERFACE");
  if (o.peers.empty()) o.peers = split_peers(env("DUET_PEERS"));
  if (o.security_enclave.empty()) o.security_enclave = env("DUET_SECURITY");
  if (!o.shared_memory) o.shared_memory = shared_memory_from_env();
}

bool shared_memory_from_env() {
  const char* v = std::getenv("DUET_SHARED_MEMORY");
  const std::string s = v ? v : "";
  if (s.empty() || s == "0" || s == "false") return false;
  if (s == "1" || s == "true") return true;
  throw ConfigError("DUET_SHARED_MEMORY: '" + s + "', expected 1, 0, true or false");
}

const char* type_name(TypeId id) {
  switch (id) {
    case TypeId::kKinematicState: return TypeTraits<KinematicState>::name;
    case TypeId::kJointVelocityCommand: return TypeTraits<JointVelocityCommand>::name;
    case TypeId::kBaseOdometry: return TypeTraits<BaseOdometry>::name;
    case TypeId::kHumanState: return TypeTraits<HumanState>::name;
    case TypeId::kFesCommand: return TypeTraits<FesCommand>::name;
    case TypeId::kTaskStatus: return TypeTraits<TaskStatus>::name;
    case TypeId::kComponentHealth: return TypeTraits<ComponentHealth>::name;
    case TypeId::kWrench: return TypeTraits<Wrench>::name;
    case TypeId::kTaskEvent: return TypeTraits<TaskEvent>::name;
  }
  return "?";
}

bool type_from_name(const std::string& name, TypeId& id) {
  for (TypeId t : {TypeId::kKinematicState, TypeId::kJointVelocityCommand, TypeId::kBaseOdometry, TypeId::kHumanState,
                   TypeId::kFesCommand, TypeId::kTaskStatus, TypeId::kComponentHealth, TypeId::kWrench, TypeId::kTaskEvent}) {
    if (name == type_name(t)) {
      id = t;
      return true;
    }
  }
  return false;
}

std::string incompatibility(const Qos& w, const Qos& r) {
  std::string why;
  const auto add = [&](const std::string& s) { why += (why.empty() ? "" : "; ") + s; };
  if (w.reliability == Reliability::kBestEffort && r.reliability == Reliability::kReliable)
    add("reader wants reliable, writer offers best effort");
  if (w.durability == Durability::kVolatile && r.durability == Durability::kTransientLocal)
    add("reader wants transient-local, writer offers volatile");
  const auto inf = [](std::int64_t ns) { return ns <= 0 ? INT64_MAX : ns; };
  if (inf(w.deadline_ns) > inf(r.deadline_ns)) add("writer deadline longer than the reader's");
  if (inf(w.liveliness_lease_ns) > inf(r.liveliness_lease_ns)) add("writer liveliness lease longer than the reader's");
  return why;
}

SecurityFiles security_files(const std::string& enclave_dir) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::absolute(enclave_dir);
  const auto file = [&](const char* name) {
    const fs::path p = dir / name;
    DUET_THROW_UNLESS(ConfigError, fs::is_regular_file(p), "DDS security enclave ", dir.string(), ": ", name,
                      " missing (an enclave is what `duet keys issue` writes)");
    return p.string();
  };
  return {file("identity_ca.cert.pem"), file("cert.pem"),       file("key.pem"),
          file("permissions_ca.cert.pem"), file("governance.p7s"), file("permissions.p7s")};
}

std::unique_ptr<Participant> Participant::create(const ParticipantOptions& given) {
  DUET_THROW_UNLESS(ConfigError, given.domain >= 0 && given.domain <= 230, "DDS domain ", given.domain, ": expected 0..230");
  // The network is one rule for every participant: one that names no interface or peers takes the environment's
  // (a suite run with DUET_INTERFACE=lo keeps every participant on loopback, tools' and tests' own included).
  ParticipantOptions o = given;
  if (o.interface.empty()) {
    const char* v = std::getenv("DUET_INTERFACE");
    o.interface = v ? v : "";
  }
  if (o.peers.empty()) {
    const char* v = std::getenv("DUET_PEERS");
    o.peers = split_peers(v ? v : "");
  }
  if (!o.shared_memory) o.shared_memory = shared_memory_from_env();
  if (const std::string why = shared_memory_problem(o); !why.empty()) throw ConfigError(why);
  note_domain_use(o.domain);
  return o.backend == Backend::kFastDds ? backends::create_fastdds(o) : backends::create_cyclonedds(o);
}

}  // namespace duet::mw
