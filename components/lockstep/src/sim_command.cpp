// SPDX-License-Identifier: Apache-2.0
// `duet sim DEPLOYMENT ...`: the options, checked, then run_simulation.
#include <algorithm>
#include <cmath>
#include <iterator>
#include <ostream>

#include "duet/cfg/number.hpp"
#include "duet/error.hpp"
#include "duet/cfg/yaml_proto.hpp"
#include "duet/lockstep/simulation.hpp"
#include "duet/mw/sample_check.hpp"

namespace duet::lockstep {

TimedEvent parse_timed_event(const std::string& option, const std::string& value) {
  const std::size_t colon = value.find(':');
  DUET_THROW_UNLESS(ConfigError, colon != std::string::npos, option, ": '", value, "': expected T:NAME or T:PLANNER/NAME");
  TimedEvent e;
  e.t_s = cfg::parse_number(option, value.substr(0, colon), 0, 86400);
  std::string name = value.substr(colon + 1);
  if (const std::size_t slash = name.find('/'); slash != std::string::npos) {
    e.planner = name.substr(0, slash);
    name = name.substr(slash + 1);
    cfg::check_name(e.planner, "duet sim", option);
  }
  mw::TaskEvent msg;
  msg.name = name;
  const mw::SampleProblem bad = mw::check_sample(msg);
  DUET_THROW_UNLESS(ConfigError, bad.ok(), option, ": '", value, "': event ", bad.text());
  e.name = name;
  return e;
}

int sim_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  try {
    DUET_THROW_UNLESS(ConfigError, !args.empty() && args[0].rfind("--", 0) != 0,
                      "usage: duet sim DEPLOYMENT [--until-task-done] [--duration S] [--out DIR] [--record FILE.mcap] [--seed N] "
                      "[--delay-ticks K] [--realtime] [--event T:NAME]... [--domain D] [--backend B]");
    SimOptions o;
    int domain = -1;
    std::string backend;
    for (std::size_t i = 1; i < args.size(); ++i) {
      const std::string& a = args[i];
      if (a == "--until-task-done") o.until_task_done = true;
      else if (a == "--realtime") o.realtime = true;
      else {
        static const char* with_value[] = {"--duration", "--out", "--record", "--seed", "--delay-ticks", "--event", "--domain", "--backend"};
        DUET_THROW_UNLESS(ConfigError, std::find(std::begin(with_value), std::end(with_value), a) != std::end(with_value),
                          "unknown option '", a, "' (expected --until-task-done, --duration, --out, --record, --seed, "
                          "--delay-ticks, --realtime, --event, --domain, --backend)");
        DUET_THROW_UNLESS(ConfigError, i + 1 < args.size(), a, ": missing value");
        const std::string& v = args[++i];
        if (a == "--duration") o.duration_s = cfg::parse_number(a, v, -1e300, 1e300);  // (range: run_simulation says why)
        else if (a == "--out") o.out_dir = v;
        else if (a == "--record") o.record = v;
        else if (a == "--seed") o.has_seed = true, o.seed = static_cast<std::uint32_t>(cfg::parse_integer(a, v, 0, 2147483647));
        else if (a == "--delay-ticks") o.delay_ticks = cfg::parse_integer(a, v, 0, 1000);
        else if (a == "--event") o.events.push_back(parse_timed_event(a, v));
        else if (a == "--domain") domain = cfg::parse_integer(a, v, 0, 230);
        else backend = v;
      }
    }
    launch::ResolvedDeployment d = launch::load_deployment(args[0]);
    launch::override_dds(d, domain, backend);
    return run_simulation(d, o, out).exit_code;
  } catch (const ConfigError& e) {
    err << "duet sim: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    err << "duet sim: " << e.what() << '\n';
    return 1;
  }
}

}  // namespace duet::lockstep
