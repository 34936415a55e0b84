// SPDX-License-Identifier: Apache-2.0
#include "duet/plan/setup.hpp"

#include <cmath>
#include <filesystem>
#include <map>

#include "duet/cfg/yaml_proto.hpp"
#include "duet/error.hpp"
#include "duet/kin/robot_description.hpp"
#include "duet/rt/rate.hpp"
#include "task_names.hpp"

namespace duet::plan {

PlannerSetup load_planner(const std::string& path) {
  PlannerSetup s;
  s.origin = path;
  cfg::load_yaml_file(path, s.planner);
  config::PlannerConfig& p = s.planner;
  if (p.instance().empty()) p.set_instance("planner");
  DUET_THROW_UNLESS(ConfigError, !p.robot_name().empty(), path, ": robot_name: missing");
  cfg::check_name(p.instance(), path, "instance");
  cfg::check_name(p.robot_name(), path, "robot_name");
  DUET_THROW_UNLESS(ConfigError, p.subsystems_size() > 0, path, ": subsystems: expected at least one");
  p.set_rate_hz(rt::resolve_rate_hz(p.has_rate_hz(), p.rate_hz(), 1000, path));
  if (p.trigger().empty()) p.set_trigger("states");
  DUET_THROW_UNLESS(ConfigError, p.trigger() == "states" || p.trigger() == "timer", path, ": trigger: '", p.trigger(),
                    "', expected states or timer");
  if (p.stale_after_periods() == 0) p.set_stale_after_periods(3);
  if (p.frame_stale_s() == 0) p.set_frame_stale_s(0.5);
  if (p.limit_horizon_s() == 0) p.set_limit_horizon_s(0.1);
  DUET_THROW_UNLESS(ConfigError, p.frame_stale_s() > 0 && std::isfinite(p.frame_stale_s()), path, ": frame_stale_s: ",
                    p.frame_stale_s(), ", expected > 0 s");
  DUET_THROW_UNLESS(ConfigError, p.limit_horizon_s() > 0 && std::isfinite(p.limit_horizon_s()), path, ": limit_horizon_s: ",
                    p.limit_horizon_s(), ", expected > 0 s");
  std::map<std::string, int> index;
  for (int i = 0; i < p.subsystems_size(); ++i) {
    const auto& sub = p.subsystems(i);
    const std::string where = "subsystems[" + std::to_string(i) + "]";
    DUET_THROW_UNLESS(ConfigError, !sub.instance().empty(), path, ": ", where, ".instance: missing");
    cfg::check_name(sub.instance(), path, where + ".instance");
    DUET_THROW_UNLESS(ConfigError, sub.parent().empty() || index.count(sub.parent()), path, ": ", where, ".parent: '",
                      sub.parent(), "' is not an earlier subsystem");
    DUET_THROW_UNLESS(ConfigError, index.emplace(sub.instance(), i).second, path, ": ", where, ".instance: '", sub.instance(),
                      "' appears twice");
    kin::frame_from_config(sub.mount(), path, where + ".mount");
  }
  for (const auto& arm : {p.left_arm(), p.right_arm()})
    DUET_THROW_UNLESS(ConfigError, arm.empty() || index.count(arm), path, ": left_arm/right_arm: '", arm, "' is not a subsystem");
  DUET_THROW_UNLESS(ConfigError, p.left_arm().empty() == p.right_arm().empty(), path,
                    ": left_arm and right_arm: give both (cooperative variables) or neither");
  DUET_THROW_UNLESS(ConfigError, !p.task().empty(), path, ": task: missing (a file in config/tasks/)");
  const std::string task_path = std::filesystem::path(p.task()).is_absolute()
                                    ? p.task()
                                    : (std::filesystem::path(path).parent_path() / p.task()).string();
  cfg::load_yaml_file(task_path, s.task);
  DUET_THROW_UNLESS(ConfigError, s.task.phases_size() > 0, task_path, ": phases: expected at least one");
  for (int ph = 0; ph < s.task.phases_size(); ++ph) {
    const auto& phase = s.task.phases(ph);
    const std::string pw = task_path + ": phases[" + std::to_string(ph) + "]";
    DUET_THROW_UNLESS(ConfigError, phase.levels_size() > 0, pw, ".levels: expected at least one");
    DUET_THROW_UNLESS(ConfigError, phase.inverse().empty() || phase.inverse() == "pinv" || phase.inverse() == "dls", pw,
                      ".inverse: '", phase.inverse(), "', expected pinv or dls");
    for (const auto& m : phase.move()) DUET_THROW_UNLESS(ConfigError, index.count(m), pw, ".move: '", m, "' is not a subsystem");
    for (const auto& h : phase.hold_joints()) detail::held_joint(h, index, pw + ".hold_joints");
    DUET_THROW_UNLESS(ConfigError, std::isfinite(phase.duration_s()) && phase.duration_s() >= 0, pw, ".duration_s: ",
                      phase.duration_s(), ", expected >= 0 s");
    // Bounds on what the law can use (0 = the default); each test fails on NaN.
    DUET_THROW_UNLESS(ConfigError, phase.damping() >= 0 && phase.damping() <= 1, pw, ".damping: ", phase.damping(),
                      ", expected 0 < damping <= 1 (omit it for 0.01)");
    DUET_THROW_UNLESS(ConfigError, phase.tolerance() >= 0 && phase.tolerance() <= 1, pw, ".tolerance: ", phase.tolerance(),
                      ", expected 0 < tolerance <= 1 (omit it for 1e-3)");
    DUET_THROW_UNLESS(ConfigError, phase.dwell_s() >= 0 && phase.dwell_s() <= 60, pw, ".dwell_s: ", phase.dwell_s(),
                      ", expected 0..60 s");
    DUET_THROW_UNLESS(ConfigError, phase.timeout_s() >= 0 && phase.timeout_s() <= 86400, pw, ".timeout_s: ", phase.timeout_s(),
                      ", expected 0..86400 s");
    for (int l = 0; l < phase.levels_size(); ++l)
      for (int k = 0; k < phase.levels(l).primitives_size(); ++k) {
        const auto& prim = phase.levels(l).primitives(k);
        const std::string w = pw + ".levels[" + std::to_string(l) + "].primitives[" + std::to_string(k) + "]";
        detail::kind_of(prim.kind(), w);
        // The gain is a rate (1/s): one period applies Δq = J⁺ K T e, which overshoots for K T > 1.
        DUET_THROW_UNLESS(ConfigError, prim.gain() >= 0 && prim.gain() <= p.rate_hz(), w, ".gain: ", prim.gain(),
                          ", expected 0 < gain <= rate_hz (", p.rate_hz(), " /s; omit it for 1)");
        const bool coop = prim.variable() == "relative" || prim.variable() == "absolute";
        DUET_THROW_UNLESS(ConfigError, coop ? !p.left_arm().empty() : index.count(prim.variable()) > 0, w, ".variable: '",
                          prim.variable(), "', expected a subsystem or relative/absolute (with left_arm and right_arm)");
        const int refs = (prim.target_size() ? 1 : 0) + (prim.motion_size() ? 1 : 0) + (prim.hold() ? 1 : 0) +
                         (prim.has_from() ? 1 : 0);
        DUET_THROW_UNLESS(ConfigError, refs == 1, w, ": give exactly one of target, motion, hold, from");
        kin::frame_from_config(prim.target(), w, "target");
        kin::frame_from_config(prim.motion(), w, "motion");
        if (prim.has_from()) {
          DUET_THROW_UNLESS(ConfigError, !prim.from().instance().empty(), w, ".from.instance: missing (the component publishing the frame)");
          detail::part_of(prim.from().part(), w + ".from.part");
          kin::frame_from_config(prim.from().offset(), w, "from.offset");
        }
        DUET_THROW_UNLESS(ConfigError, !prim.feedforward() || prim.has_from(), w,
                          ".feedforward: true needs a moving reference (`from`)");
      }
  }
  return s;
}

}  // namespace duet::plan
