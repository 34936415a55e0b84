// SPDX-License-Identifier: Apache-2.0
#include "duet/mw/participant.hpp"

#include <cstdlib>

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

const char* type_name(TypeId id) {
  switch (id) {
    case TypeId::kKinematicState: return TypeTraits<KinematicState>::name;
    case TypeId::kJointVelocityCommand: return TypeTraits<JointVelocityCommand>::name;
    case TypeId::kBaseOdometry: return TypeTraits<BaseOdometry>::name;
    case TypeId::kHumanState: return TypeTraits<HumanState>::name;
    case TypeId::kFesCommand: return TypeTraits<FesCommand>::name;
    case TypeId::kTaskStatus: return TypeTraits<TaskStatus>::name;
  }
  return "?";
}

std::unique_ptr<Participant> Participant::create(const ParticipantOptions& o) {
  DUET_THROW_UNLESS(ConfigError, o.domain >= 0 && o.domain <= 230, "DDS domain ", o.domain, ": expected 0..230");
  return o.backend == Backend::kFastDds ? backends::create_fastdds(o) : backends::create_cyclonedds(o);
}

}  // namespace duet::mw
