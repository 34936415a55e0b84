// SPDX-License-Identifier: Apache-2.0
// `duet topic` against a live publisher on the *other* vendor: a Fast DDS process publishes KinematicState at
// 100 Hz; `duet topic` runs on Cyclone DDS (and the reverse for echo). Domains 180-189.
#include <gtest/gtest.h>

#include <csignal>

#include "../../libs/middleware/test/canonical_samples.hpp"
#include "duet/mw/introspection.hpp"
#include "duet/testing/paths.hpp"
#include "duet/testing/process.hpp"

namespace {

using duet::testing::binary_path;
using duet::testing::ChildProcess;
using duet::testing::run_process;

std::vector<std::string> publisher(const std::string& backend, int domain) {
  return {binary_path("libs/middleware/duet_mw_peer"), "pub", "--backend", backend, "--domain", std::to_string(domain),
          "--qos", "state", "--period-us", "10000", "--count", "1000000", "--interface", "lo"};
}
std::vector<std::string> duet_topic(std::vector<std::string> a, const std::string& backend, int domain) {
  std::vector<std::string> v = {binary_path("tools/duet/duet"), "topic"};
  v.insert(v.end(), a.begin(), a.end());
  v.insert(v.end(), {"--backend", backend, "--domain", std::to_string(domain), "--interface", "lo"});
  return v;
}

TEST(TopicCli, ListShowsTheTopicTypeAndEndpointCounts) {
  ChildProcess pub(publisher("fastdds", 180));
  const auto r = run_process(duet_topic({"list", "--wait", "3"}, "cyclonedds", 180));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("duet/test/state"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("duet::msg::KinematicState"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("writers 1"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("DCPS"), std::string::npos) << "vendor built-in topics are hidden\n" << r.out;
}

TEST(TopicCli, EchoJsonPrintsTheLiveSamplesOfTheOtherVendorExactly) {
  for (const auto& [pub_backend, echo_backend, domain] :
       {std::tuple{"fastdds", "cyclonedds", 181}, std::tuple{"cyclonedds", "fastdds", 182}}) {
    SCOPED_TRACE(std::string(pub_backend) + " publisher, echo on " + echo_backend);
    ChildProcess pub(publisher(pub_backend, domain));
    const auto r = run_process(duet_topic({"echo", "duet/test/state", "--count", "3", "--json"}, echo_backend, domain));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    std::istringstream lines(r.out);
    std::string line;
    int n = 0;
    while (std::getline(lines, line)) {
      const auto at = line.find("\"seq\":");
      ASSERT_NE(at, std::string::npos) << line;
      const std::uint64_t seq = std::stoull(line.substr(at + 6));
      // The line is exactly the JSON of the sample the publisher built for this sequence number.
      EXPECT_EQ(line, duet::mw::to_json(duet::mw::test::kinematic_state(seq)));
      ++n;
    }
    EXPECT_EQ(n, 3) << r.out;
  }
}

TEST(TopicCli, EchoTextShowsPosesAsCoefficientsAndAxisAngle) {
  ChildProcess pub(publisher("fastdds", 183));
  const auto r = run_process(duet_topic({"echo", "duet/test/state", "--count", "1"}, "cyclonedds", 183));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("--- duet/test/state (duet::msg::KinematicState) #1"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("translation ["), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("deg about ["), std::string::npos) << r.out;
}

TEST(TopicCli, HzAndBwMeasureTheStream) {
  ChildProcess pub(publisher("fastdds", 184));
  auto r = run_process(duet_topic({"hz", "duet/test/state", "--duration", "2"}, "cyclonedds", 184));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto at = r.out.rfind("average rate ");
  ASSERT_NE(at, std::string::npos) << r.out;
  const double hz = std::stod(r.out.substr(at + 13));
  // Published at 100 Hz; a loaded 2-core CI machine may stretch periods, hence the wide band.
  EXPECT_GT(hz, 30.0) << r.out;
  EXPECT_LT(hz, 300.0) << r.out;
  r = run_process(duet_topic({"bw", "duet/test/state", "--duration", "1"}, "cyclonedds", 184));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("B/msg"), std::string::npos) << r.out;
}

TEST(TopicCli, InfoShowsQosAndFlagsIncompatiblePairs) {
  ChildProcess pub(publisher("fastdds", 185));
  // A reliable reader cannot match the best-effort state writer.
  ChildProcess sub({binary_path("libs/middleware/duet_mw_peer"), "sub", "--backend", "cyclonedds", "--domain", "185",
                    "--qos", "reliable", "--count", "1", "--timeout-s", "30", "--interface", "lo"});
  const auto r = run_process(duet_topic({"info", "duet/test/state", "--wait", "3"}, "cyclonedds", 185));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("writer "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("best effort, volatile, deadline 30"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("INCOMPATIBLE"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("reader wants reliable, writer offers best effort"), std::string::npos) << r.out;
}

TEST(TopicCli, MissingTopicAndBadArgumentsAreClearErrors) {
  auto r = run_process(duet_topic({"echo", "duet/none", "--wait", "0.5"}, "cyclonedds", 186));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("no writer of 'duet/none' found on domain 186"), std::string::npos) << r.err;
  r = run_process({binary_path("tools/duet/duet"), "topic", "list", "--backend", "rti"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("'rti'"), std::string::npos) << r.err;
  r = run_process({binary_path("tools/duet/duet"), "topic", "echo"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("missing TOPIC"), std::string::npos) << r.err;
}

}  // namespace

// The hostile pass: `--robot 'a b'` reached DDS as a raw "Bad Parameter", `a/b` and '' silently built other topics
// (duet/a/b/planner/event, duet/kuka//event). Both names are checked as topic names before anything starts.
namespace {
TEST(TaskEventCli, RobotAndPlannerMustBeNamesForTopics) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--robot", "a b"}, "--robot: 'a b', expected a name for topics"},
      {{"--robot", "a/b"}, "--robot: 'a/b', expected a name for topics"},
      {{"--robot", "kuka", "--planner", ""}, "--planner: '', expected a name for topics"},
      {{"--robot", "kuka", "--planner", "p/q"}, "--planner: 'p/q', expected a name for topics"},
  };
  for (const auto& [flags, expected] : cases) {
    std::vector<std::string> argv = {binary_path("tools/duet/duet"), "task", "event", "grasp"};
    argv.insert(argv.end(), flags.begin(), flags.end());
    argv.insert(argv.end(), {"--domain", "189", "--interface", "lo", "--timeout", "1"});
    const auto r = run_process(argv);
    EXPECT_EQ(r.exit_code, 2) << expected << "\n" << r.err;
    EXPECT_NE(r.err.find(expected), std::string::npos) << r.err;
  }
}
}  // namespace
