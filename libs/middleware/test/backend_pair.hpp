// SPDX-License-Identifier: Apache-2.0
#pragma once
// A test parameterized by a publisher and a subscriber vendor inside one process, on loopback, on its own domain.
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "duet/mw/participant.hpp"

namespace duet::mw::test {

struct Pair {
  Backend pub, sub;
  int domain;
};

inline std::string pair_name(const ::testing::TestParamInfo<Pair>& p) {
  return std::string(backend_name(p.param.pub)) + "_to_" + backend_name(p.param.sub);
}

/// The four vendor pairs on domains base .. base + 3.
inline auto all_pairs(int base) {
  return ::testing::Values(Pair{Backend::kFastDds, Backend::kFastDds, base}, Pair{Backend::kCycloneDds, Backend::kCycloneDds, base + 1},
                           Pair{Backend::kFastDds, Backend::kCycloneDds, base + 2},
                           Pair{Backend::kCycloneDds, Backend::kFastDds, base + 3});
}

class BackendPairTest : public ::testing::TestWithParam<Pair> {
 protected:
  std::unique_ptr<Participant> make(Backend b) {
    ParticipantOptions o;
    o.domain = GetParam().domain;
    o.backend = b;
    o.interface = "lo";
    return Participant::create(o);
  }
};

}  // namespace duet::mw::test
