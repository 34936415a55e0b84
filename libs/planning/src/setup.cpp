// SPDX-License-Identifier: Apache-2.0
#include "duet/cfg/file_paths.hpp"
#include "duet/plan/setup.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include "duet/cfg/yaml_proto.hpp"
#include "duet/config/calibration.pb.h"
#include "duet/ctrl/qp_law.hpp"
#include "duet/error.hpp"
#include "duet/kin/robot_description.hpp"
#include "duet/rt/rate.hpp"
#include "duet/rt/realtime.hpp"
#include "constraints.hpp"
#include "task_names.hpp"

namespace duet::plan {

CoherencePlan coherence_plan(const config::PlannerConfig& p) {
  const config::Coherence& co = p.coherence();
  const double period = p.rate_hz() > 0 ? 1.0 / p.rate_hz() : 0.001;
  const double stale = (p.stale_after_periods() > 0 ? p.stale_after_periods() : 3) * period + 0.002;
  const auto ns = [](double s) { return static_cast<std::int64_t>(s * 1e9); };
  CoherencePlan c;
  c.couple = co.couple().empty() ? "pair" : co.couple();
  // One period: a command computed now is applied in the subsystems' next common tick after the planner's next one,
  // which leaves the transport a whole period (p99 on this machine: 1-2.5 ms at 1 kHz).
  c.apply_delay_ns = ns(co.has_apply_delay_s() ? co.apply_delay_s() : std::min(0.02, std::max(0.0005, period)));
  c.max_skew_ns = ns(co.has_max_skew_s() ? co.max_skew_s() : std::max(0.0002, period / 4));
  c.max_wait_ns = ns(co.has_max_wait_s() ? co.max_wait_s() : stale);
  return c;
}

namespace {

using Index = std::map<std::string, int>;

// The planner file's own fields: defaults filled in, bounds checked.
void check_planner_fields(config::PlannerConfig& p, const std::string& path) {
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
  rt::check_realtime(p.realtime(), path);
}

// Coherent execution: defaults from the period, bounds that keep a cycle meaningful.
void check_coherence(config::PlannerConfig& p, const std::string& path) {
  config::Coherence& co = *p.mutable_coherence();
  const CoherencePlan cp = coherence_plan(p);
  co.set_couple(cp.couple);
  DUET_THROW_UNLESS(ConfigError, co.couple() == "pair" || co.couple() == "all" || co.couple() == "none", path,
                    ": coherence.couple: '", co.couple(), "', expected pair, all or none");
  DUET_THROW_UNLESS(ConfigError, !co.has_apply_delay_s() || (co.apply_delay_s() >= 0 && co.apply_delay_s() <= 0.02), path,
                    ": coherence.apply_delay_s: ", co.apply_delay_s(), ", expected 0..0.02 s (commands are valid for 0.05 s)");
  DUET_THROW_UNLESS(ConfigError, !co.has_max_skew_s() || (co.max_skew_s() > 0 && co.max_skew_s() <= 1), path,
                    ": coherence.max_skew_s: ", co.max_skew_s(), ", expected 0 < s <= 1");
  DUET_THROW_UNLESS(ConfigError, !co.has_max_wait_s() || (co.max_wait_s() > 0 && co.max_wait_s() <= 10), path,
                    ": coherence.max_wait_s: ", co.max_wait_s(), ", expected 0 < s <= 10");
}

// The subsystems and the cooperative pair; returns instance → index.
Index check_subsystems(const config::PlannerConfig& p, const std::string& path) {
  Index index;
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
    if (!sub.state_topic().empty()) cfg::check_name(sub.state_topic(), path, where + ".state_topic");
    DUET_THROW_UNLESS(ConfigError, sub.stale_after_s() >= 0 && sub.stale_after_s() <= 60, path, ": ", where, ".stale_after_s: ",
                      sub.stale_after_s(), ", expected 0..60 s (0: the planner's stale_after_periods)");
  }
  for (const auto& arm : {p.left_arm(), p.right_arm()})
    DUET_THROW_UNLESS(ConfigError, arm.empty() || index.count(arm), path, ": left_arm/right_arm: '", arm, "' is not a subsystem");
  DUET_THROW_UNLESS(ConfigError, p.left_arm().empty() == p.right_arm().empty(), path,
                    ": left_arm and right_arm: give both (cooperative variables) or neither");
  return index;
}

// Checks a task file against the planner's subsystems, with the file and field path in every error.
class TaskChecker {
 public:
  TaskChecker(config::Task& task, std::string task_path, const config::PlannerConfig& p, const Index& index)
      : task_(task), task_path_(std::move(task_path)), p_(p), index_(index), coop_pair_(!p.left_arm().empty()) {}
  void check() {
    DUET_THROW_UNLESS(ConfigError, task_.phases_size() > 0, task_path_, ": phases: expected at least one");
    for (int i = 0; i < task_.poses_size(); ++i) check_pose(i);
    detail::check_constraints(task_.constraints(), task_path_ + ": constraints", index_);
    for (int ph = 0; ph < task_.phases_size(); ++ph) check_phase(ph);
  }

 private:
  bool variable_ok(const std::string& v) const { return (v == "relative" || v == "absolute") ? coop_pair_ : index_.count(v) > 0; }
  void check_pose(int i);
  void check_primitive(const config::Primitive& prim, const std::string& w, bool measured) const;
  void check_from(const config::Primitive& prim, const std::string& w) const;
  void check_of(const config::Primitive& prim, const std::string& w, bool measured) const;
  void check_condition(const config::Condition& c, const std::string& w) const;
  void check_phase(int ph) const;
  void check_actions(const config::Phase& phase, const std::string& pw) const;
  void check_phase_constraints(const config::Phase& phase, const std::string& pw) const;

  config::Task& task_;
  const std::string task_path_;
  const config::PlannerConfig& p_;
  const Index& index_;
  const bool coop_pair_;
  Index poses_;
};

// Task poses: names, values (or a calibration file's x_task), mirrors, freezes.
void TaskChecker::check_pose(int i) {
  config::TaskPose& tp = *task_.mutable_poses(i);
  const std::string w = task_path_ + ": poses[" + std::to_string(i) + "]";
  DUET_THROW_UNLESS(ConfigError, !tp.name().empty(), w, ".name: missing");
  cfg::check_name(tp.name(), task_path_, w + ".name");
  DUET_THROW_UNLESS(ConfigError, poses_.emplace(tp.name(), i).second, w, ".name: '", tp.name(), "' appears twice");
  DUET_THROW_UNLESS(ConfigError, tp.value_size() == 0 || tp.file().empty(), w, ": give value or file, not both");
  if (!tp.file().empty()) {
    const std::string f = cfg::path_beside(task_path_, tp.file());
    config::BallInHoopCalibrationFile cal;
    cfg::load_yaml_file(f, cal);
    DUET_THROW_UNLESS(ConfigError, cal.x_task_size() == 8, f, ": x_task: ", cal.x_task_size(),
                      " numbers, expected 8 (a file written by duet calibrate)");
    *tp.mutable_value() = cal.x_task();
    kin::frame_from_config(tp.value(), f, "x_task");
  }
  kin::frame_from_config(tp.value(), w, "value");
  if (tp.has_mirror()) {
    DUET_THROW_UNLESS(ConfigError, index_.count(tp.mirror().of()), w, ".mirror.of: '", tp.mirror().of(), "' is not a subsystem");
    detail::axis_of(tp.mirror().from_axis(), 0, w + ".mirror.from_axis");
    detail::axis_of(tp.mirror().to_axis(), 2, w + ".mirror.to_axis");
    DUET_THROW_UNLESS(ConfigError, std::isfinite(tp.mirror().gain()) && std::abs(tp.mirror().gain()) <= 100, w,
                      ".mirror.gain: ", tp.mirror().gain(), ", expected a finite number within ±100 (omit it for 2)");
  }
  if (!tp.freeze_on().empty()) {
    cfg::check_name(tp.freeze_on(), task_path_, w + ".freeze_on");
    DUET_THROW_UNLESS(ConfigError, coop_pair_, w, ".freeze_on: freezing at the measured relative pose needs left_arm and right_arm");
  }
}

// One primitive (controlled, or a condition's measure when `measured`).
void TaskChecker::check_primitive(const config::Primitive& prim, const std::string& w, bool measured) const {
  detail::kind_of(prim.kind(), w);
  // The gain is a rate (1/s): one period applies Δq = J⁺ K T e, which overshoots for K T > 1.
  DUET_THROW_UNLESS(ConfigError, prim.gain() >= 0 && prim.gain() <= p_.rate_hz(), w, ".gain: ", prim.gain(),
                    ", expected 0 < gain <= rate_hz (", p_.rate_hz(), " /s; omit it for 1)");
  DUET_THROW_UNLESS(ConfigError, variable_ok(prim.variable()), w, ".variable: '", prim.variable(),
                    "', expected a subsystem or relative/absolute (with left_arm and right_arm)");
  const int refs = (prim.target_size() ? 1 : 0) + (prim.motion_size() ? 1 : 0) + (prim.hold() ? 1 : 0) +
                   (prim.has_from() ? 1 : 0) + (prim.has_of() ? 1 : 0) + (prim.pose().empty() ? 0 : 1);
  DUET_THROW_UNLESS(ConfigError, refs == 1, w, ": give exactly one of target, motion, hold, from, of, pose");
  DUET_THROW_UNLESS(ConfigError, !measured || prim.target_size() || prim.has_of() || !prim.pose().empty(), w,
                    ": a condition measures against target, of or pose (motion, hold and from need a phase's start or a frame)");
  kin::frame_from_config(prim.target(), w, "target");
  kin::frame_from_config(prim.motion(), w, "motion");
  if (prim.has_from()) check_from(prim, w);
  if (prim.has_of()) check_of(prim, w, measured);
  DUET_THROW_UNLESS(ConfigError, prim.pose().empty() || poses_.count(prim.pose()), w, ".pose: '", prim.pose(),
                    "' is not one of the task's poses");
  DUET_THROW_UNLESS(ConfigError, !prim.feedforward() || prim.has_from(), w,
                    ".feedforward: true needs a moving reference (`from`)");
}

void TaskChecker::check_from(const config::Primitive& prim, const std::string& w) const {
  DUET_THROW_UNLESS(ConfigError, !prim.from().instance().empty(), w, ".from.instance: missing (the component publishing the frame)");
  detail::part_of(prim.from().part(), w + ".from.part");
  kin::frame_from_config(prim.from().offset(), w, "from.offset");
}

void TaskChecker::check_of(const config::Primitive& prim, const std::string& w, bool measured) const {
  DUET_THROW_UNLESS(ConfigError, variable_ok(prim.of().variable()), w, ".of.variable: '", prim.of().variable(),
                    "', expected a subsystem or relative/absolute (with left_arm and right_arm)");
  DUET_THROW_UNLESS(ConfigError, prim.of().offset_size() == 0 || prim.of().pose().empty(), w, ".of: give offset or pose, not both");
  DUET_THROW_UNLESS(ConfigError, prim.of().pose().empty() || poses_.count(prim.of().pose()), w, ".of.pose: '", prim.of().pose(),
                    "' is not one of the task's poses");
  kin::frame_from_config(prim.of().offset(), w, "of.offset");
  if (!prim.of().has_cooperation()) return;
  const auto& c = prim.of().cooperation();
  DUET_THROW_UNLESS(ConfigError, c.posture().empty() || c.posture() == "mimicking" || c.posture() == "facing", w,
                    ".of.cooperation.posture: '", c.posture(), "', expected mimicking or facing");
  DUET_THROW_UNLESS(ConfigError, c.r_tv_m_size() == 0 || c.r_tv_m_size() == 4, w, ".of.cooperation.r_tv_m: ", c.r_tv_m_size(),
                    " numbers, expected 4 (a unit quaternion w x y z)");
  double n = 0;
  for (double v : c.r_tv_m()) n += v * v;
  DUET_THROW_UNLESS(ConfigError, c.r_tv_m_size() == 0 || std::abs(n - 1) < 1e-6, w, ".of.cooperation.r_tv_m: norm² ", n,
                    ", expected a unit quaternion");
  DUET_THROW_UNLESS(ConfigError, !measured, w, ".of.cooperation: not in a condition (it needs the phase's start)");
}

void TaskChecker::check_condition(const config::Condition& c, const std::string& w) const {
  DUET_THROW_UNLESS(ConfigError, c.has_measure() != !c.event().empty(), w,
                    ": give measure (a primitive whose error is compared with `below`) or event, one of them");
  if (!c.event().empty()) {
    cfg::check_name(c.event(), task_path_, w + ".event");
    return;
  }
  check_primitive(c.measure(), w + ".measure", true);
  DUET_THROW_UNLESS(ConfigError, c.below() > 0 && std::isfinite(c.below()), w, ".below: ", c.below(), ", expected a positive error norm");
}

void TaskChecker::check_phase(int ph) const {
  const auto& phase = task_.phases(ph);
  const std::string pw = task_path_ + ": phases[" + std::to_string(ph) + "]";
  DUET_THROW_UNLESS(ConfigError, phase.levels_size() > 0, pw, ".levels: expected at least one");
  DUET_THROW_UNLESS(ConfigError, phase.inverse().empty() || phase.inverse() == "pinv" || phase.inverse() == "dls", pw,
                    ".inverse: '", phase.inverse(), "', expected pinv or dls");
  DUET_THROW_UNLESS(ConfigError, phase.law().empty() || phase.law() == "prioritized" || phase.law() == "qp", pw, ".law: '",
                    phase.law(), "', expected prioritized or qp");
  for (const auto& m : phase.move()) DUET_THROW_UNLESS(ConfigError, index_.count(m), pw, ".move: '", m, "' is not a subsystem");
  for (const auto& h : phase.hold_joints()) detail::held_joint(h, index_, pw + ".hold_joints");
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
  for (int l = 0; l < phase.levels_size(); ++l) {
    const auto& level = phase.levels(l);
    const std::string lw = pw + ".levels[" + std::to_string(l) + "]";
    DUET_THROW_UNLESS(ConfigError, level.primitives_size() > 0, lw, ".primitives: expected at least one");
    for (int k = 0; k < level.primitives_size(); ++k)
      check_primitive(level.primitives(k), lw + ".primitives[" + std::to_string(k) + "]", false);
    if (level.has_when()) check_condition(level.when(), lw + ".when");
    for (const auto& m : level.move()) DUET_THROW_UNLESS(ConfigError, index_.count(m), lw, ".move: '", m, "' is not a subsystem");
  }
  if (phase.has_until()) check_condition(phase.until(), pw + ".until");
  check_actions(phase, pw);
  check_phase_constraints(phase, pw);
}

// A phase's constraints with the task's: only the qp law has hard rows; the solver takes at most
// ctrl::kMaxConstraintRows distances; one joint_limits.
void TaskChecker::check_phase_constraints(const config::Phase& phase, const std::string& pw) const {
  detail::check_constraints(phase.constraints(), pw + ".constraints", index_);
  const int all = task_.constraints_size() + phase.constraints_size();
  DUET_THROW_UNLESS(ConfigError, all == 0 || phase.law() == "qp", pw, ".law: '", phase.law().empty() ? "prioritized" : phase.law(),
                    "' with ", all, " constraint(s) (the task's and the phase's): constraints need law: qp");
  int distances = 0, joint_limits = 0;
  for (const auto* cs : {&task_.constraints(), &phase.constraints()})
    for (const auto& c : *cs) {
      // A tracked person's point is two rows (planner.cpp, constraint_rows).
      distances += (c.kind().empty() || c.kind() == "distance") ? (c.other().person().empty() ? 1 : 2) : 0;
      joint_limits += c.kind() == "joint_limits";
    }
  DUET_THROW_UNLESS(ConfigError, distances <= ctrl::kMaxConstraintRows, pw, ".constraints: ", distances,
                    " distance rows with the task's (a person's point counts twice), expected at most ", ctrl::kMaxConstraintRows);
  DUET_THROW_UNLESS(ConfigError, joint_limits <= 1, pw, ".constraints: ", joint_limits, " joint_limits with the task's, expected at most one");
}

void TaskChecker::check_actions(const config::Phase& phase, const std::string& pw) const {
  for (int a = 0; a < phase.on_done_size(); ++a) {
    const auto& act = phase.on_done(a);
    const std::string aw = pw + ".on_done[" + std::to_string(a) + "]";
    DUET_THROW_UNLESS(ConfigError, !act.fes().empty() || !act.event().empty(), aw, ": give fes (a human_perception instance) or event");
    DUET_THROW_UNLESS(ConfigError, !act.hand_open() || !act.fes().empty(), aw,
                      ".hand_open: needs fes (the human_perception instance whose hand opens)");
    if (!act.fes().empty()) cfg::check_name(act.fes(), task_path_, aw + ".fes");
    if (!act.event().empty()) cfg::check_name(act.event(), task_path_, aw + ".event");
  }
}

}  // namespace

PlannerSetup load_planner(const std::string& path) {
  PlannerSetup s;
  s.origin = path;
  cfg::load_yaml_file(path, s.planner);
  config::PlannerConfig& p = s.planner;
  check_planner_fields(p, path);
  check_coherence(p, path);
  const Index index = check_subsystems(p, path);
  DUET_THROW_UNLESS(ConfigError, !p.task().empty(), path, ": task: missing (a file in config/tasks/)");
  const std::string task_path = cfg::path_beside(path, p.task());
  cfg::load_yaml_file(task_path, s.task);
  TaskChecker(s.task, task_path, p, index).check();
  return s;
}

}  // namespace duet::plan
