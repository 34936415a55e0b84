// SPDX-License-Identifier: Apache-2.0
// `duet keys init KEYSTORE [--days N]`, `duet keys issue KEYSTORE DEPLOYMENT [--days N] [--domain D]`,
// `duet keys check KEYSTORE DEPLOYMENT [--domain D]`: DDS-Security keystores (libs/security), the permissions
// derived from the deployment (libs/launch/security).
#include <ctime>
#include <ostream>

#include "duet/cfg/number.hpp"
#include "duet/cli/commands.hpp"
#include "duet/error.hpp"
#include "duet/launch/security.hpp"
#include "duet/security/keystore.hpp"
#include "dds_verb.hpp"

namespace duet::cli {

int keys_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  constexpr const char* kUsage =
      "usage: duet keys init KEYSTORE [--days N] | duet keys issue KEYSTORE DEPLOYMENT [--days N] [--domain D] | "
      "duet keys check KEYSTORE DEPLOYMENT [--domain D]";
  return detail::guarded(err, "keys", [&]() -> int {
    DUET_THROW_UNLESS(ConfigError, args.size() >= 2 && (args[0] == "init" || args[0] == "issue" || args[0] == "check"), kUsage);
    const bool init = args[0] == "init";
    DUET_THROW_UNLESS(ConfigError, init || args.size() >= 3, kUsage);
    int days = init ? 3650 : 365;
    int domain = -1;
    for (std::size_t i = init ? 2 : 3; i < args.size(); ++i) {
      const std::string& a = args[i];
      DUET_THROW_UNLESS(ConfigError, i + 1 < args.size(), a, ": missing value (", kUsage, ")");
      const std::string& v = args[++i];
      if (a == "--days") days = cfg::parse_integer(a, v, 1, 36500);
      else if (a == "--domain" && !init) domain = cfg::parse_integer(a, v, 0, 230);
      else throw ConfigError("unknown option '" + a + "' (" + kUsage + ")");
    }
    security::Keystore ks(args[1]);
    if (init) {
      ks.init(days);
      out << "keys: CA in " << (ks.root() / "public" / "ca.cert.pem").string() << ", its key in "
          << (ks.root() / "private" / "ca.key.pem").string() << " (keep that directory off the robot), valid " << days << " days\n";
      return 0;
    }
    launch::ResolvedDeployment d = launch::load_deployment(args[2]);
    launch::override_dds(d, domain, "");
    if (args[0] == "check") {
      d.keystore = std::filesystem::absolute(args[1]).lexically_normal().string();
      launch::check_security(d);
      out << "keys: every enclave of " << d.name << " is valid\n";
      return 0;
    }
    const std::vector<int> domains = launch::domains_of(d);
    const auto dirs = ks.issue(d.name, domains, launch::grants_of(d), days);
    std::string list;
    for (const int x : domains) list += (list.empty() ? "" : ", ") + std::to_string(x);
    out << "keys: " << dirs.size() << " identities of " << d.name << " (domain " << list << ", valid " << days << " days) in "
        << (ks.root() / "enclaves" / d.name).string() << ":\n";
    for (const auto& p : dirs) out << "  " << p.filename().string() << '\n';
    if (d.keystore.empty())
      out << "keys: note: " << args[2] << " has no `security: {keystore: ...}` section yet; `duet launch` runs it without security\n";
    return 0;
  });
}

}  // namespace duet::cli
