// SPDX-License-Identifier: Apache-2.0
// `duet task event NAME --robot R [--planner P] [--timeout S] [DDS flags]`: a named event for a running task, on
// duet/<robot>/<planner>/event (thesis §5.5.3: x_task frozen at the grasp when the operator says so). The verb waits
// for the planner's reader, publishes once (reliable), then waits for the planner's next status so the sample had
// time to be delivered and acknowledged before the participant leaves; it prints the phase the planner is in.
#include <chrono>
#include <ostream>
#include <thread>

#include "dds_verb.hpp"
#include "duet/cfg/yaml_proto.hpp"
#include "duet/cli/commands.hpp"
#include "duet/mw/sample_check.hpp"
#include "duet/rt/clock.hpp"
#include "duet/mw/topics.hpp"

namespace duet::cli {

int task_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  return detail::guarded(err, "task", [&] {
    DUET_THROW_UNLESS(ConfigError, args.size() >= 2 && args[0] == "event",
                      "usage: duet task event NAME --robot ROBOT [--planner INSTANCE] [--timeout S] [--backend B] [--domain D] "
                      "[--interface IF] [--peer ADDR] [--identity ENCLAVE]");
    mw::TaskEvent e;
    e.name = args[1];
    const mw::SampleProblem bad = mw::check_sample(e);
    DUET_THROW_UNLESS(ConfigError, bad.ok(), "event ", bad.text());
    std::string robot, planner = "planner";
    double timeout = 10;
    mw::ParticipantOptions po = detail::dds_defaults();
    for (std::size_t i = 2; i < args.size(); ++i) {
      DUET_THROW_UNLESS(ConfigError, i + 1 < args.size(), args[i], ": missing value");
      const std::string& a = args[i];
      const std::string& v = args[++i];
      if (a == "--robot") robot = v;
      else if (a == "--planner") planner = v;
      else if (a == "--timeout") timeout = detail::number(a, v);
      else if (!detail::dds_flag(a, v, po))
        throw ConfigError("unknown option '" + a + "' (expected --robot, --planner, --timeout, --backend, --domain, --interface, --peer, --identity)");
    }
    DUET_THROW_UNLESS(ConfigError, !robot.empty(), "--robot: missing (the robot_name of the planner's file)");
    cfg::check_name(robot, "duet task event", "--robot");  // they become one topic name: no '/', space or ''
    cfg::check_name(planner, "duet task event", "--planner");
    DUET_THROW_UNLESS(ConfigError, timeout > 0 && timeout <= 3600, "--timeout: ", timeout, ", expected 0 < S <= 3600");
    auto p = mw::Participant::create(po);
    const std::string topic = mw::topic(robot, planner, "event");
    mw::Qos q = mw::command_qos();
    q.depth = 16;
    mw::Publisher<mw::TaskEvent> pub(*p, topic, q);
    mw::Subscriber<mw::TaskStatus> status(*p, mw::topic(robot, planner, "status"), mw::command_qos());
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout);
    while (pub.status().matched_readers < 1) {
      DUET_THROW_UNLESS(Error, std::chrono::steady_clock::now() < deadline, "no planner reads ", topic, " within ", timeout,
                        " s (is the task running, on this domain and vendor?)");
      status.wait_for_data(20000000);
    }
    e.header.stamp_ns = rt::wall_ns();
    e.header.seq = 1;
    DUET_THROW_UNLESS(Error, pub.publish(e), "publishing on ", topic, " failed");
    mw::TaskStatus s;
    bool heard = false;
    while (!heard && std::chrono::steady_clock::now() < deadline)
      if (status.wait_for_data(50000000))
        while (status.take(s)) heard = heard || s.header.stamp_ns > e.header.stamp_ns;
    out << "event '" << e.name << "' sent on " << topic << " (" << pub.status().matched_readers << " reader(s))";
    if (heard) out << "; the planner is " << s.state << (s.phase.empty() ? "" : ", phase '" + s.phase + "'");
    out << '\n';
    return 0;
  });
}

}  // namespace duet::cli
