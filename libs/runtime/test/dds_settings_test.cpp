// SPDX-License-Identifier: Apache-2.0
// The one network rule (docs/dds-vendors.md, "Which network interface"): a component's file first, then the
// environment (DUET_INTERFACE, DUET_PEERS, DUET_DOMAIN, DUET_DDS, DUET_SECURITY); a bad variable is an error naming
// it. The hostile pass found the `duet` CLI ignoring DUET_INTERFACE / DUET_PEERS that the components honoured.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "duet/config/components.pb.h"
#include "duet/error.hpp"
#include "duet/mw/participant.hpp"
#include "duet/rt/dds_settings.hpp"

namespace {

struct Env {
  Env() {
    ::setenv("DUET_INTERFACE", "lo", 1);
    ::setenv("DUET_PEERS", "10.0.0.2,,10.0.0.3", 1);
    ::setenv("DUET_DOMAIN", "77", 1);
    ::setenv("DUET_DDS", "fastdds", 1);
  }
  ~Env() {
    for (const char* v : {"DUET_INTERFACE", "DUET_PEERS", "DUET_DOMAIN", "DUET_DDS"}) ::unsetenv(v);
  }
};

TEST(NetworkRule, ToolsTakeTheEnvironmentAndComponentFilesWinOverIt) {
  Env env;
  const duet::mw::ParticipantOptions tool = duet::mw::options_from_environment();
  EXPECT_EQ(tool.interface, "lo");
  EXPECT_EQ(tool.peers, (std::vector<std::string>{"10.0.0.2", "10.0.0.3"}));
  EXPECT_EQ(tool.domain, 77);
  EXPECT_EQ(tool.backend, duet::mw::Backend::kFastDds);
  duet::config::DdsSettings file;
  file.set_interface("eth1");
  file.add_peers("192.168.1.9");
  file.set_domain(5);
  const duet::mw::ParticipantOptions component = duet::rt::participant_options(file, "arm.yaml");
  EXPECT_EQ(component.interface, "eth1");
  EXPECT_EQ(component.peers, (std::vector<std::string>{"192.168.1.9"}));
  EXPECT_EQ(component.domain, 5);
  const duet::mw::ParticipantOptions bare = duet::rt::participant_options(duet::config::DdsSettings{}, "arm.yaml");
  EXPECT_EQ(bare.interface, "lo");
  EXPECT_EQ(bare.domain, 77);
}

TEST(NetworkRule, ABadDomainVariableIsAnErrorNamingIt) {
  Env env;
  for (const char* bad : {"x", "231", "-1", "7a"}) {
    ::setenv("DUET_DOMAIN", bad, 1);
    try {
      duet::mw::options_from_environment();
      ADD_FAILURE() << bad << " accepted";
    } catch (const duet::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("DUET_DOMAIN: '" + std::string(bad) + "'"), std::string::npos) << e.what();
    }
  }
}

}  // namespace

// `dds.security` names an enclave folder by the rule of every file named in a file (beside the file, as written when
// absolute), made absolute for the security plugins' file: URIs — whatever the working directory.
TEST(NetworkRule, TheSecurityEnclaveIsBesideTheFileAndAbsolute) {
  const std::filesystem::path cwd = std::filesystem::current_path();
  duet::config::DdsSettings file;
  file.set_security("../keys/./enclaves/arm");
  EXPECT_EQ(duet::rt::participant_options(file, "deploy/components/arm.yaml").security_enclave,
            (cwd / "deploy/keys/enclaves/arm").string());
  EXPECT_EQ(duet::rt::participant_options(file, "/etc/duet/arm.yaml").security_enclave, "/etc/keys/enclaves/arm");
  file.set_security("/srv/keys/arm");
  EXPECT_EQ(duet::rt::participant_options(file, "deploy/arm.yaml").security_enclave, "/srv/keys/arm");
}
