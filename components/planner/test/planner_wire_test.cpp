// SPDX-License-Identifier: Apache-2.0
// The planner does not trust the wire (issue #11, classes 2 and 3). A real duet_planner process (kuka_setpoint:
// one subsystem "arm", 500 Hz) is fed by this test, which plays the arm on the other vendor: good states first
// (the planner commands motion), then one malformed variant after another. For each, the planner must stay
// alive, report `stale` with a reason naming the field, publish only zero commands while the bad samples keep
// coming, and resume when good ones return. A NaN in the pose, held for longer than the phase's dwell, must
// never read as "done". Domains 220-221.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <thread>

#include "duet/kin/robot_description.hpp"
#include "duet/mw/participant.hpp"
#include "duet/testing/paths.hpp"
#include "duet/testing/process.hpp"

namespace {

using duet::mw::JointVelocityCommand;
using duet::mw::KinematicState;
using duet::mw::TaskStatus;
using duet::testing::binary_path;
using duet::testing::ChildProcess;
using duet::testing::source_path;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Variant {
  const char* name;
  void (*spoil)(KinematicState&);
  const char* reason;  // in TaskStatus.reason
};

const Variant kVariants[] = {
    {"2000 joints",
     [](KinematicState& s) {
       s.qdot.assign(2000, 0.0);
       s.q.assign(2000, 0.0);
       s.velocity_limits.assign(2000, 1.0);
       s.jacobian.assign(16000, 0.0);
       s.lower_limits.clear();
       s.upper_limits.clear();
       s.joint_names.clear();
     },
     "qdot: 2000 joints, expected at most 16"},
    {"short jacobian", [](KinematicState& s) { s.jacobian.resize(13); }, "jacobian: 13 entries, expected 56"},
    {"no velocity limits", [](KinematicState& s) { s.velocity_limits.clear(); }, "velocity_limits: 0 entries, expected 7"},
    {"negative velocity limit", [](KinematicState& s) { s.velocity_limits[3] = -1; },
     "velocity_limits[3]: -1, expected a finite positive number"},
    {"infinite velocity limit", [](KinematicState& s) { s.velocity_limits[0] = HUGE_VAL; },
     "velocity_limits[0]: inf, expected a finite positive number"},
    {"NaN in the pose", [](KinematicState& s) { s.pose.dx = kNaN; }, "pose: component 5 is nan"},
    {"non-unit pose", [](KinematicState& s) { s.pose.w *= 1.01; }, "pose: |P|^2"},
    {"NaN in the Jacobian", [](KinematicState& s) { s.jacobian[20] = kNaN; }, "jacobian[20]: nan"},
    {"NaN in q", [](KinematicState& s) { s.q[6] = kNaN; }, "q[6]: nan"},
    {"limits out of order", [](KinematicState& s) { std::swap(s.lower_limits[2], s.upper_limits[2]); },
     "lower_limits[2], upper_limits[2]"},
    {"NaN limit", [](KinematicState& s) { s.upper_limits[1] = kNaN; }, "lower_limits[1], upper_limits[1]"},
    {"q shorter than qdot", [](KinematicState& s) { s.q.pop_back(); }, "q: 6 entries, expected 7"},
    {"limits of another size", [](KinematicState& s) { s.lower_limits.pop_back(); }, "lower_limits: 6 entries, expected 7"},
    {"another subsystem", [](KinematicState& s) { s.subsystem = "arm_right"; },
     "subsystem: 'arm_right', expected 'arm'"},
};

class FakeArm {
 public:
  FakeArm(int domain, duet::mw::Backend backend) {
    duet::mw::ParticipantOptions o;
    o.domain = domain;
    o.backend = backend;
    p_ = duet::mw::Participant::create(o);
    state_ = std::make_unique<duet::mw::Publisher<KinematicState>>(*p_, "duet/kuka/arm/state", duet::mw::state_qos(2000000));
    cmd_ = std::make_unique<duet::mw::Subscriber<JointVelocityCommand>>(*p_, "duet/kuka/arm/command", duet::mw::command_qos());
    status_ = std::make_unique<duet::mw::Subscriber<TaskStatus>>(*p_, "duet/kuka/planner/status", duet::mw::command_qos());
    const auto arm = duet::kin::load_robot(source_path("config/robots/kuka_lwr4.yaml"));
    Eigen::VectorXd q = Eigen::VectorXd::Zero(7);
    q << 0.1, 0.3, 0.0, -0.8, 0.0, 0.5, 0.0;  // away from the task's set-point: the planner must command motion
    duet::dq::DualQuaternion x;
    duet::Jacobian8 J;
    arm.fkm_and_jacobian(q, x, J);
    good_.subsystem = "arm";
    good_.pose = duet::mw::DualQuaternion::from(x);
    for (int r = 0; r < 8; ++r)
      for (int c = 0; c < 7; ++c) good_.jacobian.push_back(J(r, c));
    good_.q.assign(q.data(), q.data() + 7);
    good_.qdot.assign(7, 0.0);
    good_.joint_names = arm.joint_names();
    for (int i = 0; i < 7; ++i) {
      good_.lower_limits.push_back(arm.lower_limits()[i]);
      good_.upper_limits.push_back(arm.upper_limits()[i]);
      good_.velocity_limits.push_back(arm.velocity_limits()[i]);
    }
  }
  const KinematicState& good() const { return good_; }
  /// A second process publishing this arm's state (here: a second participant of the other vendor).
  void add_second_writer(duet::mw::Backend backend, int domain) {
    duet::mw::ParticipantOptions o;
    o.domain = domain;
    o.backend = backend;
    p2_ = duet::mw::Participant::create(o);
    state2_ = std::make_unique<duet::mw::Publisher<KinematicState>>(*p2_, "duet/kuka/arm/state", duet::mw::state_qos(2000000));
  }

  /// Publishes `s` at 500 Hz until `done` holds (checked after each publish with the newest status and the
  /// commands received since the last call); false after `timeout_s`.
  template <typename Done>
  bool play(const KinematicState& s, Done&& done, double timeout_s = 20) {
    KinematicState out = s;
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (std::chrono::steady_clock::now() < end) {
      out.header.seq = ++seq_;
      out.header.stamp_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                                std::chrono::system_clock::now().time_since_epoch()).count();
      state_->publish(out);
      if (state2_) state2_->publish(out);
      std::this_thread::sleep_for(std::chrono::milliseconds(2));  // the arm's rate, not a synchronisation
      std::vector<JointVelocityCommand> cmds;
      JointVelocityCommand c;
      while (cmd_->take(c)) cmds.push_back(c);
      TaskStatus st;
      while (status_->take(st)) {
        status_seen_ = st;
        if (st.state == "done") saw_done_ = true;
      }
      if (done(status_seen_, cmds)) return true;
    }
    return false;
  }
  bool saw_done() const { return saw_done_; }

 private:
  std::unique_ptr<duet::mw::Participant> p_;
  std::unique_ptr<duet::mw::Publisher<KinematicState>> state_;
  std::unique_ptr<duet::mw::Participant> p2_;
  std::unique_ptr<duet::mw::Publisher<KinematicState>> state2_;
  std::unique_ptr<duet::mw::Subscriber<JointVelocityCommand>> cmd_;
  std::unique_ptr<duet::mw::Subscriber<TaskStatus>> status_;
  KinematicState good_;
  std::uint64_t seq_{0};
  TaskStatus status_seen_;
  bool saw_done_{false};
};

bool moving(const std::vector<JointVelocityCommand>& cmds) {
  for (const auto& c : cmds)
    for (double v : c.qdot)
      if (v != 0.0) return true;
  return false;
}

void run_all_variants(int domain, const char* planner_backend, duet::mw::Backend arm_backend) {
  setenv("DUET_DOMAIN", std::to_string(domain).c_str(), 1);
  setenv("DUET_DDS", planner_backend, 1);
  ChildProcess planner({binary_path("components/planner/duet_planner"), source_path("config/planner/kuka_setpoint.yaml")});
  unsetenv("DUET_DOMAIN");
  unsetenv("DUET_DDS");
  FakeArm arm(domain, arm_backend);
  for (const Variant& v : kVariants) {
    SCOPED_TRACE(v.name);
    // Good states: the planner runs and commands motion.
    ASSERT_TRUE(arm.play(arm.good(), [](const TaskStatus& st, const auto& cmds) { return st.state == "running" && moving(cmds); }))
        << planner.output();
    KinematicState bad = arm.good();
    v.spoil(bad);
    // The bad sample is named ...
    std::string reason;
    ASSERT_TRUE(arm.play(bad, [&](const TaskStatus& st, const auto&) {
      reason = st.reason;
      return st.state == "stale" && st.reason.find(v.reason) != std::string::npos;
    })) << "last reason: " << reason << "\n" << planner.output();
    EXPECT_NE(reason.find("rejected"), std::string::npos) << reason;
    // ... and while bad samples keep coming, every command is zero (50 of them: 0.1 s at 500 Hz).
    std::size_t zeros = 0;
    bool any_motion = false;
    ASSERT_TRUE(arm.play(bad, [&](const TaskStatus&, const auto& cmds) {
      any_motion = any_motion || moving(cmds);
      zeros += cmds.size();
      return zeros >= 50;
    }));
    EXPECT_FALSE(any_motion);
  }
  // A NaN pose for 1 s (five times the phase's dwell) never completes the task.
  KinematicState nan_pose = arm.good();
  nan_pose.pose.w = kNaN;
  const auto t0 = std::chrono::steady_clock::now();
  arm.play(nan_pose, [&](const TaskStatus&, const auto&) { return std::chrono::steady_clock::now() - t0 > std::chrono::seconds(1); });
  EXPECT_FALSE(arm.saw_done());
  EXPECT_EQ(planner.wait(0.05), -1) << "the planner exited: " << planner.output();
  // Issue #11, class 4: two live publishers of one subsystem's state (good samples, both) stop the planner.
  ASSERT_TRUE(arm.play(arm.good(), [](const TaskStatus& st, const auto& cmds) { return st.state == "running" && moving(cmds); }))
      << planner.output();
  arm.add_second_writer(arm_backend == duet::mw::Backend::kFastDds ? duet::mw::Backend::kCycloneDds : duet::mw::Backend::kFastDds,
                        domain);
  ASSERT_TRUE(arm.play(arm.good(), [](const TaskStatus& st, const auto&) {
    return st.state == "stale" && st.reason.find("2 live writers publish the state of 'arm'") != std::string::npos;
  })) << planner.output();
  std::size_t zeros = 0;
  bool any_motion = false;
  ASSERT_TRUE(arm.play(arm.good(), [&](const TaskStatus&, const auto& cmds) {
    any_motion = any_motion || moving(cmds);
    zeros += cmds.size();
    return zeros >= 50;
  }));
  EXPECT_FALSE(any_motion);
  planner.send_signal(SIGTERM);
  EXPECT_EQ(planner.wait(10), 0) << planner.output();
}

TEST(PlannerWire, MalformedStatesAreRejectedNamedAndGiveZeroCommands_PlannerOnFastDds) {
  run_all_variants(220, "fastdds", duet::mw::Backend::kCycloneDds);
}

TEST(PlannerWire, MalformedStatesAreRejectedNamedAndGiveZeroCommands_PlannerOnCycloneDds) {
  run_all_variants(221, "cyclonedds", duet::mw::Backend::kFastDds);
}

}  // namespace
