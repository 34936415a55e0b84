// SPDX-License-Identifier: Apache-2.0
// duet view [--port 8765] [--bind ADDR (default 127.0.0.1)] [--allow-origin URL] [--token T] [--max-clients N] [--domain D] [--backend B] [--topics REGEX] [--throttle TOPIC=HZ ...]
//           [--deployment FILE] [--tf-hz HZ] [--robot-description FILE.urdf] [--www DIR] [--duration S] [--send-buffer MB]
#include <fstream>
#include <iostream>
#include <sstream>

#include "dds_verb.hpp"
#include "duet/cfg/number.hpp"
#include "duet/cli/commands.hpp"
#include "duet/view/bridge.hpp"

namespace duet::cli {

int view_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  using namespace detail;
  return guarded(err, "view", [&] {
    view::ViewOptions o;
    o.dds = dds_defaults();
    const char* src = std::getenv("DUET_SOURCE_DIR");
    // The page: from the source tree (a build), else where the container image and an install put it.
    for (const std::string& www : {std::string(src ? src : DUET_SOURCE_DIR_FALLBACK) + "/tools/view/www", std::string("/usr/share/duet/www")})
      if (o.www_dir.empty() && std::ifstream(www + "/index.html")) o.www_dir = www;
    for (std::size_t i = 0; i < args.size(); ++i) {
      const std::string& a = args[i];
      DUET_THROW_UNLESS(ConfigError, i + 1 < args.size(), a, ": missing value (usage: duet view [--port P] [--domain D] ",
                        "[--backend B] [--topics REGEX] [--throttle TOPIC=HZ] [--robot-description F] [--duration S])");
      const std::string& v = args[++i];
      if (dds_flag(a, v, o.dds)) continue;
      if (a == "--port") o.port = static_cast<std::uint16_t>(cfg::parse_integer(a, v, 1, 65535));
      else if (a == "--bind") o.bind = v;
      else if (a == "--allow-origin") o.allowed_origins.push_back(v);
      else if (a == "--token") {
        DUET_THROW_UNLESS(ConfigError, v.size() >= 16 && v.find_first_of("&#?/ ") == std::string::npos, "--token: expected at least 16 ",
                          "characters, none of & # ? / or space (e.g. `openssl rand -hex 16`)");
        o.token = v;
      } else if (a == "--max-clients") o.max_clients = static_cast<std::size_t>(cfg::parse_integer(a, v, 1, 1000));
      else if (a == "--topics") o.topics_regex = v;
      else if (a == "--throttle") {
        const auto eq = v.rfind('=');
        DUET_THROW_UNLESS(ConfigError, eq != std::string::npos && eq > 0, "--throttle: '", v, "', expected TOPIC=HZ");
        o.throttle_hz[v.substr(0, eq)] = cfg::parse_number("--throttle " + v.substr(0, eq), v.substr(eq + 1), 0.01, 100000);
      } else if (a == "--robot-description") {
        std::ifstream in(v);
        DUET_THROW_UNLESS(ConfigError, in.good(), "--robot-description: ", v, ": cannot open");
        std::ostringstream b;
        b << in.rdbuf();
        o.robot_description = b.str();
      } else if (a == "--www") o.www_dir = v;
      else if (a == "--deployment") o.deployment = v;
      else if (a == "--tf-hz") o.tf_hz = cfg::parse_number(a, v, 1, 1000);
      else if (a == "--duration") o.duration_s = cfg::parse_number(a, v, 0.001, 1e7);
      else if (a == "--send-buffer") o.send_buffer_bytes = static_cast<std::size_t>(cfg::parse_number(a, v, 0.01, 1024) * 1e6);
      else if (a == "--status-period") o.status_period_s = cfg::parse_number(a, v, 0, 3600);
      else throw ConfigError("unknown option '" + a + "' (expected --port, --bind, --domain, --backend, --interface, --peer, --identity, "
                             "--topics, --throttle, --deployment, --tf-hz, --robot-description, --www, --duration, --send-buffer, --status-period, "
                             "--allow-origin, --token, --max-clients)");
    }
    install_signals();
    const view::ViewSummary s = view::run_view(o, g_stop, err);
    char line[256];
    std::snprintf(line, sizeof line, "view: received %llu, sent %llu, dropped %llu; DDS receive -> WebSocket send p50 %.0f us, p99 %.0f us, max %.0f us\n",
                  static_cast<unsigned long long>(s.received), static_cast<unsigned long long>(s.sent),
                  static_cast<unsigned long long>(s.dropped), s.latency_p50_us, s.latency_p99_us, s.latency_max_us);
    out << line;
    return 0;
  });
}

}  // namespace duet::cli
