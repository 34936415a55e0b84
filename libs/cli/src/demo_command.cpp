// SPDX-License-Identifier: Apache-2.0
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <numbers>
#include <ostream>

#include "duet/cli/commands.hpp"
#include "duet/error.hpp"
#include "duet/scenarios/broom.hpp"
#include "ball_in_hoop_demo.hpp"
#include "broom_physics_demo.hpp"
#include "duet/cfg/number.hpp"
#include "mobile_pouring_demo.hpp"

namespace duet::cli {
namespace {

std::string find_config(const std::string& rel) {
  // Run from the source tree, or from anywhere with DUET_SOURCE_DIR set.
  if (const char* s = std::getenv("DUET_SOURCE_DIR")) return std::string(s) + "/" + rel;
  for (std::filesystem::path p = std::filesystem::current_path(); !p.empty(); p = p.parent_path()) {
    if (std::filesystem::exists(p / rel)) return (p / rel).string();
    if (p == p.parent_path()) break;
  }
  return DUET_SOURCE_DIR_FALLBACK "/" + rel;
}

int broom(const std::vector<std::string>& args, std::ostream& out) {
  scen::BroomOptions o;
  o.body_file = find_config("config/robots/broom_two_lwr4.yaml");
  std::string dir = "out/broom";
  // --physics mujoco: the deployments under MuJoCo instead of the kinematic loop (issue #14).
  for (std::size_t i = 0; i + 1 < args.size(); ++i)
    if (args[i] == "--physics") {
      DUET_THROW_UNLESS(ConfigError, args[i + 1] == "mujoco", "--physics: '", args[i + 1], "', expected mujoco");
      BroomPhysicsOptions p;
      p.source_dir = std::filesystem::path(find_config("deployments/broom_mujoco_augmented.yaml")).parent_path().parent_path().string();
      for (std::size_t k = 0; k < args.size(); ++k) {
        DUET_THROW_UNLESS(ConfigError, k + 1 < args.size(), args[k], ": missing value");
        if (args[k] == "--physics") ++k;
        else if (args[k] == "--out") p.out_dir = args[++k];
        else if (args[k] == "--domain") p.domain = std::stoi(args[++k]);
        else if (args[k] == "--backend") p.backend = args[++k];
        else if (args[k] == "--timeout") p.timeout_s = std::stod(args[++k]);
        else throw ConfigError("unknown argument '" + args[k] + "' with --physics (expected --out, --domain, --backend, --timeout)");
      }
      return broom_physics_demo(p, out);
    }
  for (std::size_t i = 0; i < args.size(); ++i) {
    DUET_THROW_UNLESS(ConfigError, i + 1 < args.size(), args[i], ": missing value");
    if (args[i] == "--out") dir = args[++i];
    else if (args[i] == "--gain") o.gain = std::stod(args[++i]);
    else if (args[i] == "--steps") o.steps_per_phase = std::stoi(args[++i]);
    else throw ConfigError("unknown argument '" + args[i] + "' (expected --out, --gain, --steps, --physics mujoco)");
  }
  DUET_THROW_UNLESS(ConfigError, o.gain > 0 && o.gain <= 1 && o.steps_per_phase > 0, "--gain must be in (0, 1] and --steps > 0");
  const double deg = 180.0 / std::numbers::pi;
  char line[256];
  out << "Broom task (examples 3.4-3.5): two KUKA LWR 4, x_a,d = x_a0 (x) (cos(pi/16) + j sin(pi/16)) and back,\n"
      << "relative pose held. Gain " << o.gain << ", " << o.steps_per_phase << " steps per phase, exact J_a.\n\n"
      << "case                          law           peak |dp_r| [mm]  peak angle [deg]  final |e_a|\n";
  for (const int joints : {7, 5}) {
    o.active_joints_per_arm = joints;
    const scen::BroomRun aug = scen::run_broom(o, scen::BroomLaw::kAugmented);
    const scen::BroomRun pri = scen::run_broom(o, scen::BroomLaw::kPrioritized);
    const std::string sub = dir + (joints == 7 ? "/seven_joints" : "/wrists_held");
    const std::vector<std::string> files = scen::write_broom_report(aug, pri, sub);
    for (const scen::BroomRun* r : {&aug, &pri}) {
      std::snprintf(line, sizeof line, "%-29s %-13s %16.3f  %16.4f  %11.2e\n",
                    joints == 7 ? "thesis set-up (7 joints/arm)" : "wrists held (5 joints/arm)",
                    r->law == scen::BroomLaw::kAugmented ? "augmented" : "prioritized",
                    1e3 * r->peak_translation_deviation, deg * r->peak_angle_deviation, r->final_absolute_error);
      out << line;
    }
    std::snprintf(line, sizeof line, "%-29s ratio aug/pri %16.1f  %16.1f\n", "",
                  aug.peak_translation_deviation / pri.peak_translation_deviation,
                  aug.peak_angle_deviation / pri.peak_angle_deviation);
    out << line;
    out << "  wrote:";
    for (const std::string& f : files) out << ' ' << f;
    out << '\n';
  }
  out << "\nThesis (figs. 28-29): augmented 27 mm / 0.4 deg, prioritized about 1 mm / 0.025 deg.\n"
      << "With 7 joints per arm the 12-dimensional task is feasible and both laws keep x_r alike (see README).\n";
  return 0;
}

int mobile_pouring(const std::vector<std::string>& args, std::ostream& out) {
  PouringDemoOptions o;
  o.deployment = find_config("deployments/mobile_pouring.yaml");
  for (std::size_t i = 0; i < args.size(); ++i) {
    DUET_THROW_UNLESS(ConfigError, i + 1 < args.size(), args[i], ": missing value");
    if (args[i] == "--out") o.out_dir = args[++i];
    else if (args[i] == "--deployment") o.deployment = args[++i];
    else if (args[i] == "--domain") o.domain = std::stoi(args[++i]);
    else if (args[i] == "--backend") o.backend = args[++i];
    else if (args[i] == "--timeout") o.timeout_s = std::stod(args[++i]);
    else throw ConfigError("unknown argument '" + args[i] + "' (expected --out, --deployment, --domain, --backend, --timeout)");
  }
  return mobile_pouring_demo(o, out);
}

int ball_in_hoop(const std::vector<std::string>& args, std::ostream& out) {
  BallInHoopBatchOptions o;
  o.source_dir = std::filesystem::path(find_config("deployments/hrc_ball_in_hoop.yaml")).parent_path().parent_path().string();
  for (std::size_t i = 0; i < args.size(); ++i) {
    DUET_THROW_UNLESS(ConfigError, i + 1 < args.size(), args[i], ": missing value");
    const std::string& a = args[i];
    const std::string& v = args[++i];
    if (a == "--out") o.out_dir = v;
    else if (a == "--subjects") o.subjects = cfg::parse_integer(a, v, 1, 100);
    else if (a == "--trials") o.trials = cfg::parse_integer(a, v, 1, 1000);
    else if (a == "--seed") o.seed = static_cast<std::uint32_t>(cfg::parse_integer(a, v, 0, 2147483647));
    else throw ConfigError("unknown argument '" + a + "' (expected --subjects, --trials, --out, --seed)");
  }
  return ball_in_hoop_demo(o, out);
}

}  // namespace

int demo_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  // A demo runs on this machine: loopback unless the user names a network (every process it starts inherits this).
  ::setenv("DUET_INTERFACE", "lo", 0);
  try {
    const std::vector<std::string> rest(args.begin() + (args.empty() ? 0 : 1), args.end());
    if (!args.empty() && args[0] == "broom") return broom(rest, out);
    if (!args.empty() && args[0] == "mobile_pouring") return mobile_pouring(rest, out);
    if (!args.empty() && args[0] == "ball_in_hoop") return ball_in_hoop(rest, out);
    err << "duet demo: expected broom, mobile_pouring or ball_in_hoop\n";
    return 2;
  } catch (const ConfigError& e) {
    err << "duet demo: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    err << "duet demo: " << e.what() << '\n';
    return 1;
  }
}

}  // namespace duet::cli
