// SPDX-License-Identifier: Apache-2.0
// The container image (issue #18), with podman as a Docker user would use Docker: the image builds from
// docker/Dockerfile (scripts/container image), runs as a non-root user, answers every verb and component, computes
// `duet kinematics` exactly as the host does, and runs the mobile_pouring deployment from the compose file `duet
// deploy render --image duet:latest` writes — its containers.sh (Debian 12's podman-compose cannot run host-network
// services), host networking — until the planner's container exits 0, while a Cyclone recorder on the host records it (containers and host talk DDS as machines would).
// Label `container`; .ci/run runs it after the tests-off build (scripts/bootstrap container). Domain 228.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>

#include "duet/testing/paths.hpp"
#include "duet/testing/process.hpp"

namespace {

using duet::testing::binary_path;
using duet::testing::ChildProcess;
using duet::testing::run_process;
using duet::testing::source_path;

const char* kImage = "duet:latest";

duet::testing::ProcessResult podman(const std::vector<std::string>& args, const std::string& input = "", double timeout = 120) {
  std::vector<std::string> argv = {"podman"};
  argv.insert(argv.end(), args.begin(), args.end());
  return run_process(argv, input, timeout);
}

class Container : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!std::getenv("DUET_CONTAINER_TEST") && (std::system("command -v podman >/dev/null 2>&1") != 0 ||
                                               !std::filesystem::exists(source_path("build-minimal/tools/duet/duet"))))
      return;
    const auto t0 = std::chrono::steady_clock::now();
    built_ = run_process({source_path("scripts/container"), "image"}, "", 1200);
    build_s_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  void SetUp() override {
    // `scripts/bootstrap container` (and so .ci/run) sets DUET_CONTAINER_TEST=required: there, nothing is skipped.
    if (!std::getenv("DUET_CONTAINER_TEST") && (std::system("command -v podman >/dev/null 2>&1") != 0 ||
                                               !std::filesystem::exists(source_path("build-minimal/tools/duet/duet"))))
      GTEST_SKIP() << "no podman or no build-minimal/: run scripts/bootstrap container";
    ASSERT_EQ(built_.exit_code, 0) << built_.out << built_.err;
  }
  static duet::testing::ProcessResult built_;
  static double build_s_;
};
duet::testing::ProcessResult Container::built_;
double Container::build_s_ = 0;

TEST_F(Container, TheImageIsSmallRunsAsANonRootUserAndAnswersEveryVerbAndComponent) {
  const auto size = podman({"image", "inspect", kImage, "--format", "{{.Size}}"});
  ASSERT_EQ(size.exit_code, 0) << size.err;
  const double mb = std::stod(size.out) / 1e6;
  std::printf("image %s: %.0f MB, built in %.0f s\n", kImage, mb, build_s_);
  EXPECT_LT(mb, 250) << "runtime packages only";
  const auto id = podman({"run", "--rm", "--entrypoint", "id", kImage, "-u"});
  EXPECT_EQ(id.out, "1000\n") << id.err;
  const auto help = podman({"run", "--rm", kImage, "--help"});
  EXPECT_EQ(help.exit_code, 0) << help.err;
  for (const char* verb : {"kinematics", "demo", "record", "replay", "bag", "topic", "launch", "sim", "deploy"})
    EXPECT_NE(help.out.find(std::string("  ") + verb), std::string::npos) << verb;
  for (const char* exe : {"duet_arm", "duet_base_odometry", "duet_human_perception", "duet_planner"}) {
    const auto r = podman({"run", "--rm", "--entrypoint", exe, kImage});
    EXPECT_EQ(r.exit_code, 2) << exe << ": " << r.out << r.err;  // usage, not "not found" (127) or a crash
    EXPECT_NE(r.err.find("usage: " + std::string(exe)), std::string::npos) << r.err;
  }
  // The configuration shipped in the image is what the host has: a lockstep run completes inside.
  const auto sim = podman({"run", "--rm", kImage, "sim", "/usr/share/duet/deployments/kuka_setpoint.yaml", "--until-task-done"});
  EXPECT_EQ(sim.exit_code, 0) << sim.out << sim.err;
  EXPECT_NE(sim.out.find("[sim] task done: planner"), std::string::npos) << sim.out;
}

TEST_F(Container, KinematicsInTheImageEqualsTheHostByteForByte) {
  const std::string queries = "{\"q\":[0.1,0.2,0.3,0.4,0.5,0.6,0.7]}\n{\"q\":[-0.6,0.9,0.4,-0.6,-0.5,1.1,-0.7]}\n";
  const auto host = run_process({binary_path("tools/duet/duet"), "kinematics", "--robot", source_path("config/robots/kuka_lwr4.yaml")}, queries);
  const auto image = podman({"run", "--rm", "-i", kImage, "kinematics", "--robot", "/usr/share/duet/config/robots/kuka_lwr4.yaml"}, queries);
  ASSERT_EQ(host.exit_code, 0) << host.err;
  ASSERT_EQ(image.exit_code, 0) << image.err;
  EXPECT_GT(host.out.size(), 1000u);
  EXPECT_EQ(image.out, host.out);
}

TEST_F(Container, TheRenderedComposeFileRunsMobilePouringToCompletionWithAHostRecorder) {
  // A copy of the checkout's deployment and config on domain 228, on loopback, readable by the image's user (uid 1000).
  // The containers get only the environment the rendered files give them (not the suite's DUET_INTERFACE=lo): the
  // deployment's `dds.interface` says lo, as an operator's would name the robot's network — without it each
  // container picks the first multicast interface and the host recorder, on lo, heard nothing (a CI failure).
  const std::string root = (std::filesystem::temp_directory_path() / ("duet_compose_" + std::to_string(getpid()))).string();
  std::filesystem::remove_all(root);
  std::filesystem::create_directories(root + "/deployments");
  std::filesystem::copy(source_path("config"), root + "/config", std::filesystem::copy_options::recursive);
  std::ifstream in(source_path("deployments/mobile_pouring.yaml"));
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::ofstream(root + "/deployments/mobile_pouring.yaml") << std::regex_replace(text, std::regex("domain: 46"), "domain: 228, interface: lo");
  ASSERT_EQ(::chmod(root.c_str(), 0755), 0);
  const auto render = run_process({binary_path("tools/duet/duet"), "deploy", "render", root + "/deployments/mobile_pouring.yaml", "--out",
                                   root + "/rendered", "--root", root, "--image", kImage});
  ASSERT_EQ(render.exit_code, 0) << render.out << render.err;
  const std::string compose = root + "/rendered/robot/compose.yaml";
  ASSERT_TRUE(std::filesystem::exists(compose)) << render.out;
  // The host records every topic of the domain with Cyclone DDS while the containers run.
  const std::string bag = root + "/pouring.mcap";
  ChildProcess recorder({binary_path("tools/duet/duet"), "record", "-a", "--backend", "cyclonedds", "--domain", "228", "-o", bag});
  ASSERT_TRUE(recorder.wait_for_output("record:", 30)) << recorder.output();
  // Debian 12's podman-compose (1.0.3) cannot start `network_mode: host` services (it adds --net
  // <project>_default, which podman refuses); the rendered containers.sh runs the same services.
  const std::string runner = root + "/rendered/robot/containers.sh";
  run_process({runner, "down"}, "", 120);  // a leftover of an interrupted run
  const auto up = run_process({runner, "up"}, "", 300);
  ASSERT_EQ(up.exit_code, 0) << up.out << up.err;
  const std::string planner = "duet-mobile_pouring-robot-planner";
  const auto ps = run_process({runner, "ps"});
  EXPECT_NE(ps.out.find(planner), std::string::npos) << ps.out << ps.err;
  // The planner's container ends the task: its exit status is the verdict (as under duet launch).
  const auto wait = podman({"wait", planner}, "", 240);
  const auto logs = podman({"logs", planner});
  EXPECT_EQ(wait.out, "0\n") << wait.err << logs.out << logs.err;
  EXPECT_NE(logs.err.find("phase 'filling the glass' done"), std::string::npos) << logs.out << logs.err;
  const auto down = run_process({runner, "down"}, "", 120);
  EXPECT_EQ(down.exit_code, 0) << down.out << down.err;
  recorder.send_signal(SIGINT);
  EXPECT_EQ(recorder.wait(30), 0) << recorder.output();
  const auto info = run_process({binary_path("tools/duet/duet"), "bag", "info", bag});
  ASSERT_EQ(info.exit_code, 0) << info.err;
  for (const char* topic : {"duet/chapter4/planner/status", "duet/chapter4/arm_left/state", "duet/chapter4/base/command", "duet/chapter4/human/state"})
    EXPECT_NE(info.out.find(topic), std::string::npos) << topic << '\n' << info.out;
  const auto status = run_process({binary_path("tools/duet/duet"), "bag", "export", bag, "--topics", "duet/chapter4/planner/status"});
  EXPECT_NE(status.out.find("\"all phases complete\""), std::string::npos) << status.out.substr(0, 2000) << status.err;
  if (!HasFailure()) std::filesystem::remove_all(root);
}

}  // namespace
