// SPDX-License-Identifier: Apache-2.0
// `duet launch` and `duet deploy` on real component processes (domains 210-214, 203).
#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <regex>
#include <thread>

#include "duet/testing/paths.hpp"
#include "duet/testing/process.hpp"

namespace {

using duet::testing::binary_path;
using duet::testing::ChildProcess;
using duet::testing::run_process;
using duet::testing::source_path;

std::string duet() { return binary_path("tools/duet/duet"); }

struct TempDir {
  std::string path;
  explicit TempDir(const std::string& name)
      : path((std::filesystem::temp_directory_path() / ("duet_launch_" + std::to_string(getpid()) + "_" + name)).string()) {
    std::filesystem::create_directories(path + "/deployments");
  }
  ~TempDir() { std::filesystem::remove_all(path); }
  std::string write(const std::string& rel, const std::string& text) const {
    const std::string p = path + "/" + rel;
    std::filesystem::create_directories(std::filesystem::path(p).parent_path());
    std::ofstream(p) << text;
    return p;
  }
};

std::string assist_deployment(int domain, const std::string& extra_arm = "") {
  const std::string c = source_path("config/components/assist/");
  return "name: assist_test\ndds: {domain: " + std::to_string(domain) + ", backend: cyclonedds}\nhosts:\n"
         "  - name: trunk\n    components:\n"
         "      - {kind: base_odometry, config: " + c + "base.yaml}\n"
         "      - {kind: torso, config: " + c + "torso.yaml, after: [base]}\n"
         "  - name: arms\n    components:\n"
         "      - {kind: arm, config: " + c + "arm_left.yaml, backend: fastdds, after: [torso]" + extra_arm + "}\n"
         "      - {kind: arm, config: " + c + "arm_right.yaml, backend: fastdds, after: [torso]}\n"
         "  - name: perception\n    components:\n"
         "      - {kind: human_perception, config: " + c + "human.yaml}\n";
}

int count(const std::string& s, const std::string& what) {
  int n = 0;
  for (std::size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

TEST(Launch, StartsInDependencyOrderRestartsACrashedComponentAndStopsInReverse) {
  TempDir t("restart");
  const std::string file = t.write("deployments/assist.yaml", assist_deployment(210));
  ChildProcess launch({duet(), "launch", file, "--all-hosts"});
  ASSERT_TRUE(launch.wait_for_output("arm_left is up", 60)) << launch.output();
  const std::string out = launch.output();
  // Dependency order: base before torso before the arms.
  EXPECT_LT(out.find("started base"), out.find("started torso"));
  EXPECT_LT(out.find("torso is up"), out.find("started arm_left"));
  // Every line of a component is prefixed with its instance.
  EXPECT_NE(out.find("[arm_left] "), std::string::npos);
  // Kill the left arm: it is restarted per its policy (on-failure) and comes back up.
  std::smatch m;
  ASSERT_TRUE(std::regex_search(out, m, std::regex("started arm_left \\([^)]*\\) pid ([0-9]+)")));
  kill(std::stoi(m[1]), SIGKILL);
  ASSERT_TRUE(launch.wait_for_output("restarted arm_left", 30)) << launch.output();
  ASSERT_TRUE(launch.wait_for_output("killed by signal 9; restart 1/5", 1)) << launch.output();
  for (int i = 0; i < 600 && count(launch.output(), "arm_left is up") < 2; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));  // polling the condition
  EXPECT_EQ(count(launch.output(), "arm_left is up"), 2) << launch.output();
  // deploy status sees every component, from another process, over DDS.
  const auto st = run_process({duet(), "deploy", "status", file, "--wait", "5"});
  EXPECT_EQ(st.exit_code, 0) << st.out << st.err;
  EXPECT_EQ(count(st.out, " active "), 5) << st.out;
  launch.send_signal(SIGTERM);
  EXPECT_EQ(launch.wait(30), 0) << launch.output();
  const std::string end = launch.output();
  EXPECT_LT(end.find("stopped human"), end.find("stopped torso"));
  EXPECT_LT(end.find("stopped torso"), end.find("stopped base"));
}

TEST(Launch, ARequiredComponentThatKeepsFailingStopsTheDeploymentWithTheReason) {
  TempDir t("fail");
  const std::string bad_arm = t.write("config/bad_arm.yaml",
                                      "instance: arm_bad\nrobot_name: assist\nrobot: " + source_path("config/robots/kuka_lwr4.yaml") +
                                          "\ninitial_q: [0, 0, 0, 0, 0, 0, 0]\ndds: {backend: cyclonedds, domain: 211, interface: nolink}\n");
  const std::string file = t.write("deployments/fail.yaml",
                                   "name: fail\ndds: {domain: 211}\nhosts:\n  - name: h\n    components:\n"
                                   "      - {kind: arm, config: ../config/bad_arm.yaml}\n");
  const auto r = run_process({duet(), "launch", file, "--all-hosts", "--max-restarts", "1"}, "", 60);
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("restart 1/1"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("has failed for good"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("FAILED: arm_bad exited with status"), std::string::npos) << r.out;
}

// A dependency that exits while the launch waits for it to come up: said at once, with how it ended (it was reported
// as running, unheard, until --up-timeout ran out — "arm_left runs but has not been heard from" after it could not
// even be executed). The one after it never starts.
TEST(Launch, ADependencyThatExitsBeforeItIsUpFailsTheLaunchAtOnceSayingHow) {
  TempDir t("dep_exits");
  t.write("config/bad_arm.yaml", "instance: arm_bad\nrobot_name: assist\nrobot: " + source_path("config/robots/kuka_lwr4.yaml") +
                                     "\ninitial_q: [0, 0, 0, 0, 0, 0, 0]\ndds: {backend: cyclonedds, domain: 203, interface: nolink}\n");
  t.write("config/next_arm.yaml", "instance: arm_next\nrobot_name: assist\nrobot: " + source_path("config/robots/kuka_lwr4.yaml") +
                                      "\ninitial_q: [0, 0, 0, 0, 0, 0, 0]\ndds: {backend: cyclonedds, domain: 203}\n");
  const std::string file = t.write("deployments/dep.yaml",
                                   "name: dep\ndds: {domain: 203}\nhosts:\n  - name: h\n    components:\n"
                                   "      - {kind: arm, config: ../config/bad_arm.yaml}\n"
                                   "      - {kind: arm, config: ../config/next_arm.yaml, after: [arm_bad]}\n");
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = run_process({duet(), "launch", file, "--all-hosts", "--up-timeout", "60"}, "", 120);
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("FAILED: arm_bad exited with status"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("before it was up"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("started arm_next"), std::string::npos) << r.out;
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(30)) << "not the 60 s up-timeout";
}

// The hostile pass: a component failing at every start under `--duration` (no --until-task-done, nothing after it)
// let launch exit 0 when the time was up. A required component that never came up fails the launch.
TEST(Launch, ARequiredComponentThatNeverCameUpFailsALaunchEndedByItsDuration) {
  TempDir t("never_up");
  t.write("config/bad_arm.yaml", "instance: arm_bad\nrobot_name: assist\nrobot: " + source_path("config/robots/kuka_lwr4.yaml") +
                                     "\ninitial_q: [0, 0, 0, 0, 0, 0, 0]\ndds: {backend: cyclonedds, domain: 212, interface: nolink}\n");
  const std::string file = t.write("deployments/never.yaml",
                                   "name: never\ndds: {domain: 212}\nhosts:\n  - name: h\n    components:\n"
                                   "      - {kind: arm, config: ../config/bad_arm.yaml}\n");
  const auto r = run_process({duet(), "launch", file, "--all-hosts", "--max-restarts", "100", "--duration", "2"}, "", 60);
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("FAILED: arm_bad never came up"), std::string::npos) << r.out;
}

// A component instance named like a tool's keystore identity (`operator`, the identity of `duet task event`) was
// issued twice and silently given the tool's permissions. Refused by `keys issue` and by a secure launch.
TEST(Launch, AComponentNamedLikeAToolsIdentityIsRefused) {
  TempDir t("operator");
  t.write("config/operator.yaml", "instance: operator\nrobot_name: r\nrobot: " + source_path("config/robots/kuka_lwr4.yaml") +
                                      "\ninitial_q: [0, 0, 0, 0, 0, 0, 0]\n");
  const std::string file = t.write("deployments/op.yaml", "name: op\ndds: {domain: 213}\nhosts:\n  - name: h\n    components:\n"
                                                          "      - {kind: arm, config: ../config/operator.yaml}\n");
  const std::string ks = t.path + "/ks";
  ASSERT_EQ(run_process({duet(), "keys", "init", ks}).exit_code, 0);
  const auto issue = run_process({duet(), "keys", "issue", ks, file});
  EXPECT_EQ(issue.exit_code, 2) << issue.out << issue.err;
  EXPECT_NE(issue.err.find("instance 'operator' is the name of a tool's identity"), std::string::npos) << issue.err;
  const auto launch = run_process({duet(), "launch", file, "--all-hosts", "--keystore", ks}, "", 60);
  EXPECT_EQ(launch.exit_code, 2) << launch.out << launch.err;
  EXPECT_NE(launch.err.find("instance 'operator'"), std::string::npos) << launch.err;
  EXPECT_EQ(launch.out.find("started"), std::string::npos) << "nothing may start";
}

// A flag's number is all of the word, finite and in range: `--duration nan` used to mean "no limit" (NaN fails every
// comparison), `--max-restarts 1e300` overflowed an int. Nothing starts.
TEST(Launch, BadNumbersInFlagsAreRejectedBeforeAnythingStarts) {
  const std::string file = source_path("deployments/kuka_setpoint.yaml");
  const struct {
    std::vector<std::string> args;
    std::string says;
  } cases[] = {
      {{"--duration", "nan"}, "--duration: expected a finite number, got 'nan'"},
      {{"--duration", "inf"}, "--duration: expected a finite number, got 'inf'"},
      {{"--duration", "-1"}, "--duration: -1, expected 0.."},
      {{"--duration", "5s"}, "--duration: expected a finite number, got '5s'"},
      {{"--max-restarts", "1e300"}, "--max-restarts: 1e300, expected an integer 0..1000"},
      {{"--max-restarts", "1.5"}, "--max-restarts: 1.5, expected an integer 0..1000"},
      {{"--up-timeout", "0"}, "--up-timeout: 0, expected 0.001..3600"},
      {{"--domain", "231"}, "--domain: 231, expected an integer 0..230"},
  };
  for (const auto& c : cases) {
    std::vector<std::string> argv = {duet(), "launch", file, "--all-hosts"};
    argv.insert(argv.end(), c.args.begin(), c.args.end());
    const auto r = run_process(argv, "", 30);
    EXPECT_EQ(r.exit_code, 2) << c.says << '\n' << r.out << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << r.err;
    EXPECT_EQ(r.out.find("started"), std::string::npos) << r.out;
  }
  const auto status = run_process({duet(), "deploy", "status", file, "--wait", "nan"}, "", 30);
  EXPECT_EQ(status.exit_code, 2) << status.err;
  EXPECT_NE(status.err.find("--wait: expected a finite number, got 'nan'"), std::string::npos) << status.err;
}

TEST(Launch, BadDeploymentsAreRejectedBeforeAnythingStarts) {
  TempDir t("bad");
  const std::string c = source_path("config/components/assist/");
  struct Case {
    std::string yaml, expected;
  };
  const std::vector<Case> cases = {
      {"hosts:\n  - name: h\n    components:\n      - {kind: gripper, config: x.yaml}\n",
       "hosts[0].components[0].kind: 'gripper', expected one of"},
      {"hosts:\n  - name: h\n    components:\n      - {kind: arm, config: " + c + "arm_left.yaml, after: [nobody]}\n",
       "arm_left.after: unknown instance 'nobody'"},
      {"hosts:\n  - name: h\n    components:\n      - {kind: arm, config: " + c + "arm_left.yaml, restart: sometimes}\n",
       "hosts[0].components[0].restart: 'sometimes'"},
      {"dds: {discovery: peers}\nhosts:\n  - name: h\n    components:\n      - {kind: arm, config: " + c + "arm_left.yaml}\n",
       "hosts: 'h' has no address, but dds.discovery is peers"},
      {"hosts:\n  - name: h\n    components:\n      - {kind: arm, config: " + c + "arm_left.yaml, after: [arm_right]}\n"
       "      - {kind: arm, config: " + c + "arm_right.yaml, after: [arm_left]}\n",
       "dependency cycle"},
      {"hots: []\n", "fail.yaml:1:1: hots: unknown key"},
      {"hosts:\n  - name: h\n    components:\n      - {kind: arm, config: " + c + "arm_left.yaml, instance: arm_x}\n",
       "instance: 'arm_x' but"},
      // Issue #11, class 9: a component config that is a directory, and names that cannot be topic names.
      {"hosts:\n  - name: h\n    components:\n      - {kind: arm, config: " + t.path + "}\n",
       t.path + ": is a directory, expected a YAML file"},
      {"hosts:\n  - name: h\n    components:\n      - {kind: arm, config: " +
           t.write("slash.yaml", "instance: arm/left\nrobot_name: r\nrobot: x.yaml\n") + "}\n",
       "slash.yaml: instance: 'arm/left', expected a name for topics"},
      {"hosts:\n  - name: h\n    components:\n      - {kind: planner, config: " +
           t.write("space.yaml", "robot_name: my robot\nsubsystems: [{instance: a}]\ntask: t.yaml\n") + "}\n",
       "space.yaml: robot_name: 'my robot', expected a name for topics"},
      {"hosts:\n  - name: h\n    components:\n      - {kind: arm, config: " +
           t.write("bell.yaml", "instance: \"arm\\x07\"\nrobot_name: r\nrobot: x.yaml\n") + "}\n",
       "bell.yaml: instance: 'arm\\x07', expected a name"},
      // Issue #14: a `mujoco` arm without its world, and with its world on another host.
      {"hosts:\n  - name: h\n    components:\n      - {kind: arm, config: " + source_path("config/components/kuka_mujoco/arm.yaml") + "}\n",
       "arm has driver: mujoco (" + source_path("config/components/kuka_mujoco/arm.yaml") + "), but the deployment has no mujoco_world component 'world'"},
      {"hosts:\n  - name: h\n    components:\n      - {kind: arm, config: " + source_path("config/components/kuka_mujoco/arm.yaml") +
           "}\n  - name: g\n    components:\n      - {kind: mujoco_world, config: " + source_path("config/worlds/kuka_setpoint.yaml") + "}\n",
       "arm (host h, domain 0) drives world 'world' on host g, domain 0: a MuJoCo world and its drivers share a host"},
  };
  for (const Case& k : cases) {
    const std::string file = t.write("deployments/fail.yaml", k.yaml);
    const auto r = run_process({duet(), "launch", file, "--all-hosts"});
    EXPECT_EQ(r.exit_code, 2) << k.expected << "\n" << r.out << r.err;
    EXPECT_NE(r.err.find(k.expected), std::string::npos) << r.err;
    EXPECT_EQ(r.out.find("started"), std::string::npos) << "nothing may start";
  }
}

// A component file's `realtime:` section reaches the rendered units (policy, priority, the limits the process needs
// to apply it itself) and the compose file (the capabilities), and the units still verify.
TEST(Deploy, RealtimeSettingsReachTheUnitsAndComposeFiles) {
  TempDir t("render_rt");
  const std::string bin = t.path + "/bin";
  std::filesystem::create_directories(bin);
  for (const auto& [exe, dir] : std::vector<std::pair<std::string, std::string>>{{"duet_arm", "components/arm"}, {"duet_planner", "components/planner"}})
    std::filesystem::create_symlink(binary_path(dir + "/" + exe), bin + "/" + exe);
  const std::string out = t.path + "/rendered";
  const auto r = run_process({duet(), "deploy", "render", duet::testing::source_path("deployments/broom_prioritized.yaml"), "--out", out,
                              "--bin-dir", bin});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto read = [](const std::string& f) {
    std::ifstream in(f);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  const std::string arm = read(out + "/robot/duet-broom_prioritized-arm_left.service");
  EXPECT_NE(arm.find("CPUSchedulingPolicy=fifo\nCPUSchedulingPriority=50\nLimitRTPRIO=50\nLimitMEMLOCK=infinity\n"), std::string::npos) << arm;
  const std::string planner = read(out + "/robot/duet-broom_prioritized-planner.service");
  EXPECT_NE(planner.find("CPUSchedulingPriority=49"), std::string::npos) << planner;
  EXPECT_NE(read(out + "/robot/compose.yaml").find("cap_add: [SYS_NICE, IPC_LOCK]"), std::string::npos);
  if (std::system("command -v systemd-analyze >/dev/null 2>&1") == 0) {
    const auto v = run_process({"sh", "-c", "systemd-analyze verify " + out + "/robot/*.service " + out + "/robot/*.target 2>&1"});
    EXPECT_EQ(v.exit_code, 0) << v.out;
  }
}

// dds.shared_memory: a host with Cyclone DDS components gets a RouDi unit its components are bound to, a compose
// service they depend on with /tmp shared, and DUET_SHARED_MEMORY=1 in their environment; the units verify.
TEST(Deploy, SharedMemoryGivesTheHostARoudiUnitItsCycloneComponentsAreBoundTo) {
  TempDir t("render_shm");
  const std::string bin = t.path + "/bin";
  std::filesystem::create_directories(bin);
  for (const auto& [exe, dir] : std::vector<std::pair<std::string, std::string>>{
           {"duet_arm", "components/arm"}, {"duet_base_odometry", "components/base_odometry"}, {"duet_planner", "components/planner"}})
    std::filesystem::create_symlink(binary_path(dir + "/" + exe), bin + "/" + exe);
  std::ifstream in(duet::testing::source_path("deployments/assist_reach.yaml"));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  text.replace(text.find("backend: cyclonedds}"), 20, "backend: cyclonedds, shared_memory: true}");
  const std::string file = t.write("deployments/assist_reach.yaml", text);
  std::filesystem::create_directory_symlink(duet::testing::source_path("config"), t.path + "/config");
  const std::string out = t.path + "/rendered";
  const auto r = run_process({duet(), "deploy", "render", file, "--out", out, "--bin-dir", bin});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto read = [](const std::string& f) {
    std::ifstream i(f);
    return std::string((std::istreambuf_iterator<char>(i)), std::istreambuf_iterator<char>());
  };
  const std::string roudi = read(out + "/robot/duet-assist_reach-iox-roudi.service");
  EXPECT_NE(roudi.find("ExecStart=/usr/bin/iox-roudi --log-level warning"), std::string::npos) << roudi;
  const std::string arm = read(out + "/robot/duet-assist_reach-arm_left.service");
  EXPECT_NE(arm.find("BindsTo=duet-assist_reach-iox-roudi.service"), std::string::npos) << arm;
  EXPECT_NE(arm.find("duet-assist_reach-iox-roudi.service\nWants"), std::string::npos) << "After= names it: " << arm;
  // The planner of this deployment runs on Fast DDS: no RouDi for it.
  EXPECT_EQ(read(out + "/robot/duet-assist_reach-planner.service").find("iox-roudi"), std::string::npos);
  EXPECT_NE(read(out + "/robot/env/arm_left.env").find("DUET_SHARED_MEMORY=1"), std::string::npos);
  const std::string compose = read(out + "/robot/compose.yaml");
  EXPECT_NE(compose.find("  iox-roudi:\n"), std::string::npos) << compose;
  EXPECT_NE(compose.find("depends_on: [iox-roudi, torso]"), std::string::npos) << compose;
  EXPECT_NE(compose.find("\"/tmp:/tmp\""), std::string::npos) << compose;
  if (std::system("command -v systemd-analyze >/dev/null 2>&1") == 0 && std::filesystem::exists("/usr/bin/iox-roudi")) {
    const auto v = run_process({"sh", "-c", "systemd-analyze verify " + out + "/robot/*.service " + out + "/robot/*.target 2>&1"});
    EXPECT_EQ(v.exit_code, 0) << v.out;
  }
}

TEST(Deploy, RenderedSystemdUnitsVerifyAndComposeFilesUseHostNetworking) {
  if (std::system("command -v systemd-analyze >/dev/null 2>&1") != 0) GTEST_SKIP() << "systemd-analyze not installed";
  TempDir t("render");
  const std::string file = t.write("deployments/assist.yaml", assist_deployment(212));
  // systemd-analyze verify checks that ExecStart's binary exists: point --bin-dir at the built executables.
  const std::string bin = t.path + "/bin";
  std::filesystem::create_directories(bin);
  for (const auto& [exe, dir] : std::vector<std::pair<std::string, std::string>>{
           {"duet_arm", "components/arm"}, {"duet_base_odometry", "components/base_odometry"},
           {"duet_human_perception", "components/human_perception"}})
    std::filesystem::create_symlink(binary_path(dir + "/" + exe), bin + "/" + exe);
  const std::string out = t.path + "/rendered";
  const auto r = run_process({duet(), "deploy", "render", file, "--out", out, "--bin-dir", bin, "--root", t.path});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const std::string host : {"trunk", "arms", "perception"}) {
    std::string units;
    for (const auto& e : std::filesystem::directory_iterator(out + "/" + host))
      if (e.path().extension() == ".service" || e.path().extension() == ".target") units += " " + e.path().string();
    ASSERT_FALSE(units.empty()) << host;
    const auto v = run_process({"sh", "-c", "systemd-analyze verify" + units + " 2>&1"});
    EXPECT_EQ(v.exit_code, 0) << host << "\n" << v.out;
    std::ifstream compose(out + "/" + host + "/compose.yaml");
    const std::string text((std::istreambuf_iterator<char>(compose)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find("network_mode: host"), std::string::npos) << text;
    // containers.sh: valid sh, and each run's arguments arrive as words (a fake engine records them).
    const std::string runner = out + "/" + host + "/containers.sh";
    EXPECT_EQ(run_process({"sh", "-n", runner}).exit_code, 0) << runner;
    const std::string engine = t.path + "/engine.sh", calls = t.path + "/calls_" + host;
    std::ofstream(engine) << "#!/bin/sh\nfor a in \"$@\"; do printf '%s\\n' \"$a\"; done >> \"$CALLS\"\necho ---- >> \"$CALLS\"\n";
    std::filesystem::permissions(engine, std::filesystem::perms::owner_all);
    const auto up = run_process({"env", "DUET_ENGINE=" + engine, "CALLS=" + calls, runner, "up"});
    EXPECT_EQ(up.exit_code, 0) << up.err;
    std::ifstream c(calls);
    const std::string words((std::istreambuf_iterator<char>(c)), std::istreambuf_iterator<char>());
    EXPECT_NE(words.find("run\n-d\n--name\nduet-assist_test-" + host + "-"), std::string::npos) << words;
    EXPECT_NE(words.find("--network\nhost\n--ipc\nhost\n"), std::string::npos) << words;
    EXPECT_NE(words.find("\nduet:latest\n" + t.path + "/"), std::string::npos) << words;  // the config, under --root
    if (host == "trunk") {
      EXPECT_LT(words.find("trunk-base"), words.find("trunk-torso")) << "dependency order: " << words;
    }
  }
  std::ifstream unit(out + "/arms/duet-assist_test-arm_left.service");
  const std::string u((std::istreambuf_iterator<char>(unit)), std::istreambuf_iterator<char>());
  EXPECT_NE(u.find("Restart=on-failure"), std::string::npos) << u;
  // torso runs on another host: noted, not a unit dependency; torso after base (same host) is one.
  EXPECT_NE(u.find("not enforced here): torso"), std::string::npos) << u;
  std::ifstream torso(out + "/trunk/duet-assist_test-torso.service");
  const std::string tu((std::istreambuf_iterator<char>(torso)), std::istreambuf_iterator<char>());
  EXPECT_NE(tu.find("After=network-online.target duet-assist_test-base.service"), std::string::npos) << tu;
  EXPECT_NE(tu.find("Requires=duet-assist_test-base.service"), std::string::npos) << tu;
  EXPECT_NE(u.find("PartOf=duet-assist_test.target"), std::string::npos) << u;
  std::ifstream env(out + "/arms/env/arm_left.env");
  const std::string e((std::istreambuf_iterator<char>(env)), std::istreambuf_iterator<char>());
  EXPECT_NE(e.find("DUET_DDS=fastdds"), std::string::npos) << e;
  EXPECT_NE(e.find("DUET_DOMAIN=212"), std::string::npos) << e;
}

TEST(Deploy, ASecureDeploymentHandsEachComponentItsEnclaveUnderTheRoot) {
  TempDir t("render_secure");
  const std::string out = t.path + "/rendered";
  const auto r = run_process({duet(), "deploy", "render", source_path("deployments/assist_reach_secure.yaml"), "--out", out,
                              "--root", "/opt/duet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream env(out + "/robot/env/arm_left.env");
  const std::string e((std::istreambuf_iterator<char>(env)), std::istreambuf_iterator<char>());
  EXPECT_NE(e.find("DUET_SECURITY=/opt/duet/out/keystore/enclaves/assist_reach_secure/arm_left\n"), std::string::npos) << e;
  // A secure deployment mixing vendors is refused when it is read, with the reason.
  const std::string mixed = t.write("deployments/mixed.yaml",
                                    "name: mixed\ndds: {domain: 60}\nsecurity: {keystore: ks}\nhosts:\n  - name: h\n    components:\n"
                                    "      - {kind: arm, config: " + source_path("config/components/kuka_arm.yaml") + "}\n"
                                    "      - {kind: planner, config: " + source_path("config/planner/kuka_setpoint.yaml") +
                                    ", backend: fastdds}\n");
  const auto m = run_process({duet(), "deploy", "render", mixed, "--out", out});
  EXPECT_EQ(m.exit_code, 2);
  EXPECT_NE(m.err.find("a secure deployment uses one DDS vendor"), std::string::npos) << m.err;
}

}  // namespace
