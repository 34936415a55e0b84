// SPDX-License-Identifier: Apache-2.0
#include "planner_component.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include "duet/cfg/yaml_proto.hpp"
#include "duet/ctrl/task_solver.hpp"
#include "duet/dq/decompositional.hpp"
#include "duet/error.hpp"
#include "duet/kin/cdts.hpp"
#include "duet/kin/coupled_chain.hpp"
#include "duet/kin/robot_description.hpp"
#include "duet/mw/participant.hpp"
#include "duet/mw/sample_check.hpp"
#include "duet/rt/clock.hpp"
#include "duet/rt/dds_settings.hpp"
#include "duet/rt/health_reporter.hpp"
#include "duet/rt/log.hpp"
#include "duet/rt/periodic_loop.hpp"
#include "duet/rt/rate.hpp"
#include "duet/rt/sole_writer_guard.hpp"

namespace duet::components {
namespace {

ctrl::PrimitiveKind kind_of(const std::string& k, const std::string& where) {
  if (k == "dual_position" || k.empty()) return ctrl::PrimitiveKind::kDualPosition;
  if (k == "orientation") return ctrl::PrimitiveKind::kOrientation;
  if (k == "position") return ctrl::PrimitiveKind::kPosition;
  if (k == "distance") return ctrl::PrimitiveKind::kDistance;
  throw ConfigError(where + ".kind: '" + k + "', expected dual_position, orientation, position or distance");
}

// "instance:index" → (subsystem index, joint index).
std::pair<int, int> held_joint(const std::string& h, const std::map<std::string, int>& index, const std::string& where) {
  const auto colon = h.rfind(':');
  int joint = -1;
  if (colon != std::string::npos && colon + 1 < h.size()) {
    try {
      std::size_t used = 0;
      joint = std::stoi(h.substr(colon + 1), &used);
      if (used != h.size() - colon - 1) joint = -1;
    } catch (const std::exception&) {
      joint = -1;
    }
  }
  const auto it = colon == std::string::npos ? index.end() : index.find(h.substr(0, colon));
  if (it == index.end() || joint < 0)
    throw ConfigError(where + ": '" + h + "', expected SUBSYSTEM:JOINT_INDEX with a subsystem of the chain (e.g. arm_left:5)");
  return {it->second, joint};
}

enum class Part { kHand, kWrist, kElbow };
Part part_of(const std::string& p, const std::string& where) {
  if (p.empty() || p == "hand") return Part::kHand;
  if (p == "wrist") return Part::kWrist;
  if (p == "elbow") return Part::kElbow;
  throw ConfigError(where + ": '" + p + "', expected hand, wrist or elbow");
}

// A frame another component publishes (the person's hand...): the latest and the previous sample, for the
// reference and its feed-forward rate.
struct FrameSource {
  std::string instance;
  std::unique_ptr<mw::Subscriber<mw::HumanState>> sub;
  mw::HumanState msg, prev, incoming;
  bool have{false}, have_prev{false};
  std::int64_t received_mono{0};
  mw::SampleProblem problem;  // of the newest sample, which was then not used
  std::uint64_t rejected{0};
  // The part of a sample, or false when the tracker does not provide it.
  static bool part(const mw::HumanState& m, Part p, dq::DualQuaternion& x) {
    switch (p) {
      case Part::kHand: x = m.hand.to_dq(); return true;
      case Part::kWrist: x = m.wrist.to_dq(); return m.has_wrist;
      case Part::kElbow: x = m.elbow.to_dq(); return m.has_elbow;
    }
    return false;
  }
};

// A primitive with everything parsed once (the loop must not parse configuration at 1 kHz).
struct PrimitivePlan {
  ctrl::PrimitiveKind kind{ctrl::PrimitiveKind::kDualPosition};
  int variable{-1};  // slot index, or kRelative / kAbsolute
  dq::DualQuaternion target, motion, offset;
  Part part{Part::kHand};
  int frame{-1};     // index in `frames` for a `from` reference
};
constexpr int kRelative = -1, kAbsolute = -2;

// A phase with its names resolved to indices once.
struct PhasePlan {
  std::vector<PrimitivePlan> primitives;  // in level order
  std::vector<int> move;                  // slot indices allowed to move (empty = all)
  std::vector<std::pair<int, int>> hold;  // (slot, joint) held still
  std::vector<bool> needs_frame;          // per frame source: referenced by this phase
};

struct Slot {
  std::string instance;
  int parent{-1};
  dq::DualQuaternion mount{dq::DualQuaternion::identity()};
  std::unique_ptr<mw::Subscriber<mw::KinematicState>> state;
  std::unique_ptr<mw::Publisher<mw::JointVelocityCommand>> command;
  std::unique_ptr<rt::SoleWriterGuard<mw::JointVelocityCommand>> commanders;  // one commander per subsystem
  mw::KinematicState msg, incoming;
  bool have{false};
  std::int64_t received_mono{0};
  mw::SampleProblem problem;  // of the newest sample, which was then not used
  std::uint64_t rejected{0};
  std::uint64_t command_seq{0};  // Header.seq of this slot's command writer: +1 per published command
  int dof{0}, column{0};
  dq::DualQuaternion x;
  Jacobian8 J;
  VectorXq vmax;
};

// Zero velocity to every subsystem whose size is known (the safe stop).
void publish_zero(std::vector<Slot>& slots, std::int64_t now) {
  for (Slot& s : slots) {
    if (s.dof <= 0) continue;
    mw::JointVelocityCommand c;
    c.header.stamp_ns = now;
    c.header.seq = ++s.command_seq;
    c.target = s.instance;
    c.qdot.assign(static_cast<std::size_t>(s.dof), 0.0);
    c.valid_until_ns = now + 50000000;
    s.command->publish(c);
  }
}

}  // namespace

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
    for (const auto& h : phase.hold_joints()) held_joint(h, index, pw + ".hold_joints");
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
        kind_of(prim.kind(), w);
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
          part_of(prim.from().part(), w + ".from.part");
          kin::frame_from_config(prim.from().offset(), w, "from.offset");
        }
        DUET_THROW_UNLESS(ConfigError, !prim.feedforward() || prim.has_from(), w,
                          ".feedforward: true needs a moving reference (`from`)");
      }
  }
  return s;
}

int run_planner(const PlannerSetup& setup, const std::atomic<bool>& stop) {
  const config::PlannerConfig& pc = setup.planner;
  const std::string& me = pc.instance();
  auto participant = mw::Participant::create(rt::participant_options(pc.dds(), setup.origin));
  rt::PeriodicLoop loop(pc.rate_hz(), &stop);
  const double period = 1.0 / pc.rate_hz();
  std::vector<Slot> slots(static_cast<std::size_t>(pc.subsystems_size()));
  std::map<std::string, int> index;
  for (int i = 0; i < pc.subsystems_size(); ++i) {
    Slot& s = slots[static_cast<std::size_t>(i)];
    const auto& ref = pc.subsystems(i);
    s.instance = ref.instance();
    s.parent = ref.parent().empty() ? -1 : index.at(ref.parent());
    s.mount = kin::frame_from_config(ref.mount(), setup.origin, "mount");
    const std::string base = "duet/" + pc.robot_name() + "/" + s.instance + "/";
    s.state = std::make_unique<mw::Subscriber<mw::KinematicState>>(*participant, base + "state", mw::state_qos(loop.period_ns()));
    // With a liveliness lease, a dead planner stops counting as a commander after kCommandLeaseNs.
    mw::Qos cq = mw::command_qos();
    cq.liveliness_lease_ns = rt::kCommandLeaseNs;
    s.command = std::make_unique<mw::Publisher<mw::JointVelocityCommand>>(*participant, base + "command", cq);
    s.commanders = std::make_unique<rt::SoleWriterGuard<mw::JointVelocityCommand>>(*participant, base + "command", rt::mono_ns());
    index[s.instance] = i;
  }
  // Frames of other components named by `from` references, one subscription per component. No deadline or
  // lease is requested: a tracker's rate is its own (10 Hz here), and the age check below is the planner's.
  std::vector<FrameSource> frames;
  std::map<std::string, int> frame_index;
  for (const auto& ph : setup.task.phases())
    for (const auto& l : ph.levels())
      for (const auto& p : l.primitives()) {
        if (!p.has_from() || frame_index.count(p.from().instance())) continue;
        frame_index[p.from().instance()] = static_cast<int>(frames.size());
        FrameSource& f = frames.emplace_back();
        f.instance = p.from().instance();
        f.sub = std::make_unique<mw::Subscriber<mw::HumanState>>(
            *participant, "duet/" + pc.robot_name() + "/" + f.instance + "/state",
            mw::Qos{mw::Reliability::kBestEffort, mw::Durability::kVolatile, 1, 0, 0});
      }
  std::vector<PhasePlan> plans;
  for (const auto& ph : setup.task.phases()) {
    PhasePlan& plan = plans.emplace_back();
    plan.needs_frame.assign(frames.size(), false);
    for (const auto& l : ph.levels())
      for (const auto& p : l.primitives()) {
        PrimitivePlan pp;
        pp.kind = kind_of(p.kind(), "primitive");
        pp.variable = p.variable() == "relative" ? kRelative : p.variable() == "absolute" ? kAbsolute : index.at(p.variable());
        pp.target = kin::frame_from_config(p.target(), setup.origin, "target");
        pp.motion = kin::frame_from_config(p.motion(), setup.origin, "motion");
        if (p.has_from()) {
          pp.offset = kin::frame_from_config(p.from().offset(), setup.origin, "from.offset");
          pp.part = part_of(p.from().part(), "from.part");
          pp.frame = frame_index.at(p.from().instance());
          plan.needs_frame[static_cast<std::size_t>(pp.frame)] = true;
        }
        plan.primitives.push_back(pp);
      }
    for (const auto& m : ph.move()) plan.move.push_back(index.at(m));
    for (const auto& h : ph.hold_joints()) plan.hold.push_back(held_joint(h, index, "hold_joints"));
  }
  mw::Publisher<mw::TaskStatus> status_pub(*participant, "duet/" + pc.robot_name() + "/" + me + "/status", mw::command_qos());
  rt::HealthReporter health(*participant, "duet/" + pc.robot_name() + "/" + me + "/health", me, "planner", pc.rate_hz());
  const auto path_of = [&](int i) {  // indices from the world to subsystem i
    std::vector<int> p;
    for (int k = i; k >= 0; k = slots[static_cast<std::size_t>(k)].parent) p.push_back(k);
    std::reverse(p.begin(), p.end());
    return p;
  };
  std::vector<std::vector<int>> paths(slots.size());
  for (std::size_t i = 0; i < slots.size(); ++i) paths[i] = path_of(static_cast<int>(i));
  std::vector<kin::SubsystemBlock> blocks;
  blocks.reserve(slots.size());
  std::vector<ctrl::Task> levels, prims;
  levels.reserve(8);
  prims.reserve(8);
  int total = 0;
  std::size_t phase = 0;
  std::int64_t phase_start = 0, within_since = 0, stale_since = 0;
  std::vector<dq::DualQuaternion> x0;  // per primitive, captured at phase start
  mw::TaskStatus st;
  st.task = setup.task.name();
  std::string last_reason;
  int verdict = -1;
  // "running" status at 25 Hz of the clock, not every Nth cycle: a planner slowed by load still reports at its rate
  // (a 2-core CI run saw a third of the samples when counted in cycles).
  constexpr std::int64_t kRunningStatusPeriodNs = 40000000;
  std::int64_t last_running_status = 0;
  std::uint64_t guard_cycle = 0;
  std::string refusal, duplicate;
  int reported_commanders = 1;
  rt::log_info(me, "waiting for " + std::to_string(slots.size()) + " subsystem(s); task '" + setup.task.name() + "' with " +
                       std::to_string(setup.task.phases_size()) + " phase(s)");
  while (!stop && verdict < 0) {
    const std::int64_t wake = loop.wait_next();
    const std::int64_t now = rt::wall_ns();
    const auto t0 = rt::mono_ns();
    health.maybe_publish(wake, loop, 0, 0, verdict < 0 ? "active" : "stopped", last_reason);
    // 1. Latest states; freshness.
    std::string stale;
    // Every received sample is checked before use (issue #11): a bad one is counted, named in the status and
    // health, and makes its source stale (all commands zero) until a good one arrives.
    std::string rejected, rejected_count;
    // One commander and one publisher per subsystem (issue #11, class 4), checked every 50 cycles.
    if (++guard_cycle % 50 == 1) {
      duplicate.clear();
      for (Slot& s : slots) {
        const rt::WriterVerdict w = s.commanders->check(wake);
        if (w == rt::WriterVerdict::kNewcomer) {
          refusal = "another commander writes " + s.commanders->topic() + " (" + std::to_string(s.commanders->last_count()) +
                    " live writers): refusing to command alongside it";
          break;
        }
        if (w == rt::WriterVerdict::kIntruded && s.commanders->last_count() != reported_commanders) {
          rt::log_warn(me, "a second commander appeared on " + s.commanders->topic() + " (" +
                               std::to_string(s.commanders->last_count()) + " live writers); the subsystems refuse its commands");
          reported_commanders = s.commanders->last_count();
        }
        const int publishers = s.state->status().alive_writers;
        if (publishers > 1 && duplicate.empty())
          duplicate = std::to_string(publishers) + " live writers publish the state of '" + s.instance +
                      "' (two processes of one instance, or a replay onto a live domain)";
      }
      if (!refusal.empty()) {
        publish_zero(slots, now);
        verdict = 1;
        break;
      }
    }
    if (!duplicate.empty()) rejected = duplicate;
    for (Slot& s : slots) {
      while (s.state->take(s.incoming)) {
        mw::SampleProblem problem = mw::check_sample(s.incoming, kMaxChainDof, s.instance.c_str());
        if (problem) {
          ++s.rejected;
          s.problem = problem;
          s.have = false;
        } else {
          std::swap(s.msg, s.incoming);
          s.problem = {};
          s.have = true;
          s.received_mono = wake;
        }
      }
      if (s.problem && rejected.empty()) {
        rejected = "state of '" + s.instance + "' rejected: " + s.problem.str();
        rejected_count = " (" + std::to_string(s.rejected) + " rejected so far)";
      }
      if (!s.have || static_cast<double>(wake - s.received_mono) * 1e-9 > pc.stale_after_periods() * period + 0.002) {
        if (stale.empty()) stale = s.instance;
      }
    }
    for (FrameSource& f : frames) {
      while (f.sub->take(f.incoming)) {
        mw::SampleProblem problem = mw::check_sample(f.incoming);
        if (problem) {
          ++f.rejected;
          f.problem = problem;
          continue;
        }
        f.problem = {};
        std::swap(f.prev, f.msg);
        std::swap(f.msg, f.incoming);
        f.have_prev = f.have;
        f.have = true;
        f.received_mono = wake;
      }
      // Only a phase that references the frame needs it fresh (filling the glass does not need the person).
      const bool needed = phase < plans.size() && plans[phase].needs_frame[static_cast<std::size_t>(&f - frames.data())];
      if (needed && f.problem && rejected.empty()) {
        rejected = "frame of '" + f.instance + "' rejected: " + f.problem.str();
        rejected_count = " (" + std::to_string(f.rejected) + " rejected so far)";
      }
      if (needed && (f.problem || !f.have || static_cast<double>(wake - f.received_mono) * 1e-9 > pc.frame_stale_s())) {
        if (stale.empty()) stale = f.instance;
      }
    }
    // TaskStatus is numbered per published sample (a receiver counts gaps in Header.seq as losses).
    // `detail` (a running count) is published but does not make a new log line.
    const auto status = [&](const std::string& state, const std::string& reason, const std::string& detail = "") {
      st.header.stamp_ns = now;
      ++st.header.seq;
      st.state = state;
      st.reason = reason + detail;
      st.phase_index = static_cast<std::uint32_t>(phase);
      st.phase = phase < static_cast<std::size_t>(setup.task.phases_size()) ? setup.task.phases(static_cast<int>(phase)).name() : "";
      status_pub.publish(st);
      if ((reason != last_reason || (state == "stale" && stale_since == 0)) && !reason.empty()) rt::log_info(me, state + ": " + reason);
      last_reason = reason;
    };
    if (!rejected.empty()) {
      publish_zero(slots, now);
      status("stale", rejected + ": all commands zero", rejected_count);
      if (stale_since == 0) stale_since = wake;
      within_since = 0;
      continue;
    }
    if (!stale.empty()) {
      publish_zero(slots, now);
      status("stale", frame_index.count(stale)
                          ? "frame of '" + stale + "' is missing or older than " + std::to_string(pc.frame_stale_s()) +
                                " s: all commands zero"
                          : "state of '" + stale + "' is missing or older than " + std::to_string(pc.stale_after_periods()) +
                                " periods: all commands zero");
      // x_0 of the phase is kept (a `motion` reference must not shift), and stale time does not count towards
      // the phase's timeout.
      if (stale_since == 0) stale_since = wake;
      within_since = 0;
      continue;
    }
    if (stale_since != 0) {
      if (phase_start != 0) phase_start += wake - stale_since;
      stale_since = 0;
      rt::log_info(me, "states fresh again: resuming phase " + std::to_string(phase + 1));
    }
    // 2. Subsystem blocks from the published x_i, J_i. (compute_time_us measures from here to the solution.)
    const auto t_math = rt::mono_ns();
    total = 0;
    for (const Slot& s : slots) total += static_cast<int>(s.msg.qdot.size());
    if (total > kMaxBodyDof) {
      publish_zero(slots, now);
      status("failed", "the subsystems have " + std::to_string(total) + " joints together, more than the " +
                           std::to_string(kMaxBodyDof) + " a whole body may have");
      verdict = 1;
      break;
    }
    total = 0;
    for (Slot& s : slots) {
      s.dof = static_cast<int>(s.msg.qdot.size());
      s.column = total;
      total += s.dof;
      s.x = s.msg.pose.to_dq();
      s.J.resize(8, s.dof);
      for (int r = 0; r < 8; ++r)
        for (int c = 0; c < s.dof; ++c) s.J(r, c) = s.msg.jacobian[static_cast<std::size_t>(r * s.dof + c)];
      s.vmax = VectorXq::Map(s.msg.velocity_limits.data(), s.dof);
    }
    const auto pose_of = [&](int i, dq::DualQuaternion& x, Jacobian8& J) {
      blocks.clear();
      for (int k : paths[static_cast<std::size_t>(i)]) {
        const Slot& s = slots[static_cast<std::size_t>(k)];
        blocks.push_back({s.mount, s.x, &s.J, s.column});
      }
      kin::compose_chain(blocks, total, x, J);
    };
    kin::CdtsState cdts;
    dq::DualQuaternion x1, x2;
    Jacobian8 J1, J2;
    if (!pc.left_arm().empty()) {
      pose_of(index.at(pc.left_arm()), x1, J1);
      pose_of(index.at(pc.right_arm()), x2, J2);
      kin::cooperative_task_space(x1, J1, x2, J2, cdts);
      st.x_r = mw::DualQuaternion::from(cdts.x_r);
      st.x_a = mw::DualQuaternion::from(cdts.x_a);
    }
    const config::Phase& ph = setup.task.phases(static_cast<int>(phase));
    const auto variable = [&](const std::string& v, dq::DualQuaternion& x, Jacobian8& J) {
      if (v == "relative") x = cdts.x_r, J = cdts.J_r;
      else if (v == "absolute") x = cdts.x_a, J = cdts.J_a;
      else pose_of(index.at(v), x, J);
    };
    // 3. Phase start: capture x_0 of every primitive.
    if (phase_start == 0) {
      phase_start = wake;
      within_since = 0;
      x0.clear();
      for (const auto& l : ph.levels())
        for (const auto& p : l.primitives()) {
          dq::DualQuaternion x;
          Jacobian8 J;
          variable(p.variable(), x, J);
          x0.push_back(x);
        }
      st.errors.clear();
      for (const auto& l : ph.levels())
        for (const auto& p : l.primitives()) st.errors.push_back({p.variable() + ":" + (p.kind().empty() ? "dual_position" : p.kind()), 0.0, {}, {}});
      rt::log_info(me, "phase " + std::to_string(phase + 1) + "/" + std::to_string(setup.task.phases_size()) + " '" + ph.name() + "'");
    }
    // 4. Tasks per level; columns of subsystems not allowed to move are removed.
    VectorXq mask = VectorXq::Ones(total);  // fixed capacity: no allocation
    const PhasePlan& plan = plans[phase];
    if (!plan.move.empty()) {
      mask.setZero();
      for (const int m : plan.move) {
        const Slot& s = slots[static_cast<std::size_t>(m)];
        mask.segment(s.column, s.dof).setOnes();
      }
    }
    std::string bad_hold;
    for (std::size_t h = 0; h < plan.hold.size(); ++h) {
      const auto [sub, joint] = plan.hold[h];
      const Slot& s = slots[static_cast<std::size_t>(sub)];
      if (joint < s.dof) mask[s.column + joint] = 0.0;
      else bad_hold = ph.hold_joints(static_cast<int>(h)) + " (the subsystem has " + std::to_string(s.dof) + " joints)";
    }
    if (!bad_hold.empty()) {
      publish_zero(slots, now);
      status("failed", "phase '" + ph.name() + "': hold_joints " + bad_hold);
      verdict = 1;
      break;
    }
    levels.clear();
    double worst = 0;
    std::string missing_part;
    std::size_t k = 0;
    for (const auto& l : ph.levels()) {
      prims.clear();
      for (const auto& p : l.primitives()) {
        const PrimitivePlan& pp = plans[phase].primitives[k];
        dq::DualQuaternion x;
        Jacobian8 J;
        if (pp.variable == kRelative) x = cdts.x_r, J = cdts.J_r;
        else if (pp.variable == kAbsolute) x = cdts.x_a, J = cdts.J_a;
        else pose_of(pp.variable, x, J);
        const ctrl::PrimitiveKind kind = pp.kind;
        dq::DualQuaternion xd;
        ctrl::VectorXt feedforward;
        if (p.target_size()) xd = pp.target;
        else if (p.motion_size()) xd = dq::dec_mul(x0[k], pp.motion);
        else if (pp.frame >= 0) {
          const FrameSource& f = frames[static_cast<std::size_t>(pp.frame)];
          dq::DualQuaternion frame, before;
          if (!FrameSource::part(f.msg, pp.part, frame)) {
            missing_part = p.from().instance() + "." + (p.from().part().empty() ? "hand" : p.from().part());
            frame = dq::DualQuaternion::identity();
          }
          xd = frame * pp.offset;
          // u̇_d from the last two frame samples, by their source stamps (held between tracker samples).
          const double dt = static_cast<double>(f.msg.header.stamp_ns - f.prev.header.stamp_ns) * 1e-9;
          if (p.feedforward() && f.have_prev && dt > 0 && dt <= 1.0 && FrameSource::part(f.prev, pp.part, before))
            feedforward = (ctrl::primitive_value(kind, xd) - ctrl::primitive_value(kind, before * pp.offset)) / dt;
        } else xd = x0[k];
        ++k;
        ctrl::Task t = ctrl::make_task(kind, x, J, xd, p.gain() > 0 ? p.gain() : 1.0);
        t.J = t.J * mask.asDiagonal();
        t.feedforward = feedforward;
        const double e = t.error.norm();
        if (!(e <= worst)) worst = e;  // NaN propagates (std::max would drop it) and then never reads as done
        mw::PrimitiveError& pe = st.errors[k - 1];
        pe.error_norm = e;
        const ctrl::VectorXt u = ctrl::primitive_value(kind, x), ud = ctrl::primitive_value(kind, xd);
        pe.value.assign(u.data(), u.data() + u.size());
        pe.reference.assign(ud.data(), ud.data() + ud.size());
        prims.push_back(std::move(t));
      }
      if (prims.size() == 1) levels.push_back(prims[0]);
      else {
        ctrl::Task s = prims[0];
        for (std::size_t i = 1; i < prims.size(); ++i) s = ctrl::stack_tasks({&s, &prims[i]});
        levels.push_back(s);
      }
    }
    ctrl::SolverOptions so;
    so.inverse.kind = ph.inverse() == "pinv" ? ctrl::InverseKind::kPseudoInverse : ctrl::InverseKind::kDampedLeastSquares;
    so.inverse.damping = ph.damping() > 0 ? ph.damping() : 0.01;
    if (!missing_part.empty()) {
      publish_zero(slots, now);
      status("stale", "frame '" + missing_part + "' is not provided by its tracker: all commands zero");
      if (stale_since == 0) stale_since = wake;
      within_since = 0;
      continue;
    }
    // Velocity limits scale the whole solution; position limits lock a joint that would reach its limit within
    // limit_horizon_s (q + q̇·h beyond the limit). The solver tests q + Δq, so q and the limits are given over h.
    ctrl::StepLimits lim;
    lim.max_step.resize(total);
    lim.q.resize(total);
    lim.lower.resize(total);
    lim.upper.resize(total);
    const double h = pc.limit_horizon_s();
    for (const Slot& s : slots) {
      lim.max_step.segment(s.column, s.dof) = s.vmax;
      const bool limited = static_cast<int>(s.msg.lower_limits.size()) == s.dof &&
                           static_cast<int>(s.msg.upper_limits.size()) == s.dof && static_cast<int>(s.msg.q.size()) == s.dof;
      for (int j = 0; j < s.dof; ++j) {
        const auto u = static_cast<std::size_t>(j);
        lim.q[s.column + j] = limited ? s.msg.q[u] / h : 0.0;
        lim.lower[s.column + j] = limited ? s.msg.lower_limits[u] / h : -HUGE_VAL;
        lim.upper[s.column + j] = limited ? s.msg.upper_limits[u] / h : HUGE_VAL;
      }
    }
    // The solution is a joint velocity: the gains are in 1/s (continuous law 3.53 with ẋ_d = 0).
    const ctrl::SolveResult r = ctrl::solve(levels, so, lim);
    st.compute_time_us = static_cast<double>(rt::mono_ns() - t_math) / 1e3;
    // Inputs are checked, but a degenerate configuration could still give a non-finite error or solution: never
    // publish one, never count it as progress.
    if (!std::isfinite(worst) || !r.dq.head(total).allFinite()) {
      publish_zero(slots, now);
      status("stale", std::string("the ") + (std::isfinite(worst) ? "solution" : "task error") +
                          " is not finite this cycle: all commands zero");
      if (stale_since == 0) stale_since = wake;
      within_since = 0;
      continue;
    }
    // 5. Commands.
    for (Slot& s : slots) {
      mw::JointVelocityCommand c;
      // The stamp of the state this command was computed from (the subsystem measures state → command latency
      // from it); validity is counted from now.
      c.header.stamp_ns = s.msg.header.stamp_ns;
      c.header.seq = ++s.command_seq;
      c.target = s.instance;
      c.qdot.assign(r.dq.data() + s.column, r.dq.data() + s.column + s.dof);
      c.valid_until_ns = now + 50000000;
      s.command->publish(c);
    }
    (void)t0;
    // 6. Completion, timeout.
    const double tol = ph.tolerance() > 0 ? ph.tolerance() : 1e-3;
    const double dwell = ph.dwell_s() > 0 ? ph.dwell_s() : 0.2;
    const double timeout = ph.timeout_s() > 0 ? ph.timeout_s() : 60;
    const double t_phase = static_cast<double>(wake - phase_start) * 1e-9;
    const bool timed = ph.duration_s() > 0;
    if (timed ? t_phase >= ph.duration_s() : worst < tol) {
      if (within_since == 0) within_since = wake;
      if (timed || static_cast<double>(wake - within_since) * 1e-9 >= dwell) {
        rt::log_info(me, "phase '" + ph.name() + "' done in " + std::to_string(t_phase) + " s, error " + std::to_string(worst));
        ++phase;
        phase_start = 0;
        if (phase == static_cast<std::size_t>(setup.task.phases_size())) {
          publish_zero(slots, now);
          status("done", "all phases complete");
          verdict = 0;
        }
        continue;
      }
    } else {
      within_since = 0;
    }
    if (!timed && t_phase > timeout) {
      publish_zero(slots, now);
      status("failed", "phase '" + ph.name() + "' timed out after " + std::to_string(timeout) + " s, error " + std::to_string(worst));
      verdict = 1;
      break;
    }
    if (wake - last_running_status >= kRunningStatusPeriodNs) {
      last_running_status = wake;
      status("running", "");
    }
    loop.end_cycle(rt::mono_ns());
  }
  publish_zero(slots, rt::wall_ns());
  if (!refusal.empty()) {
    st.header.stamp_ns = rt::wall_ns();
    ++st.header.seq;
    st.state = "failed";
    st.reason = refusal;
    status_pub.publish(st);
    rt::log_error(me, refusal);
  }
  return verdict < 0 ? 0 : verdict;
}

}  // namespace duet::components
