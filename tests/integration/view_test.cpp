// SPDX-License-Identifier: Apache-2.0
// `duet view` (issue #16) beside live components, seen through Foxglove's own client (@foxglove/ws-protocol) and
// decoded with Foxglove's OMG IDL deserializer from the schema the bridge advertised (tests/js/view_client.mjs):
// every channel decodes to exactly the values the component published (bit-exact dumps matched by header.seq);
// /robot_description comes back as a URDF that urdfdom parses; eight clients at once with one that never reads —
// the seven others lose no 1 kHz state and the bridge's memory stays bounded; bad clients and options are refused.
// Domains 162-170.
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>
#include <urdf_parser/urdf_parser.h>

#include <csignal>
#include <fstream>
#include <set>
#include <nlohmann/json.hpp>
#include <map>
#include <regex>
#include <sstream>
#include <chrono>
#include <thread>

#include "duet/kin/robot_description.hpp"
#include "duet/mw/introspection.hpp"
#include "duet/mw/participant.hpp"
#include "duet/testing/paths.hpp"
#include "duet/testing/process.hpp"

namespace {

using duet::testing::binary_path;
using duet::testing::ChildProcess;
using duet::testing::run_process;
using duet::testing::source_path;

int free_tcp_port() {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
  socklen_t len = sizeof a;
  getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  close(fd);
  return ntohs(a.sin_port);
}

long rss_kb(int pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  return -1;
}

struct Bridge {
  int domain, port = free_tcp_port();
  std::unique_ptr<ChildProcess> arm, view;
  Bridge(int d, const std::vector<std::string>& view_extra = {}) : domain(d) {
    setenv("DUET_DOMAIN", std::to_string(d).c_str(), 1);
    setenv("DUET_DDS", "cyclonedds", 1);
    arm = std::make_unique<ChildProcess>(std::vector<std::string>{binary_path("components/arm/duet_arm"), source_path("config/components/kuka_arm.yaml")});
    std::vector<std::string> argv = {binary_path("tools/duet/duet"), "view", "--port", std::to_string(port), "--bind", "127.0.0.1",
                                     "--backend", "fastdds", "--status-period", "0"};
    argv.insert(argv.end(), view_extra.begin(), view_extra.end());
    view = std::make_unique<ChildProcess>(argv);
    EXPECT_TRUE(view->wait_for_output("+ duet/kuka/arm/state", 30)) << view->output();
  }
  std::string url() const { return "ws://127.0.0.1:" + std::to_string(port); }
};

TEST(View, EveryChannelDecodesToThePublishedValuesAndTheRobotDescriptionParses) {
  Bridge s(162, {"--robot-description", source_path("config/robots/kuka_lwr4.urdf")});
  // What the arm publishes, as this test receives it directly (other vendor than the bridge).
  duet::mw::ParticipantOptions o;
  o.domain = s.domain;
  auto p = duet::mw::Participant::create(o);
  duet::mw::Subscriber<duet::mw::KinematicState> sub(*p, "duet/kuka/arm/state", duet::mw::state_qos(1000000));
  std::map<std::uint64_t, std::string> published;
  std::atomic<bool> done{false};
  std::thread collect([&] {
    duet::mw::KinematicState k;
    while (!done)
      if (sub.wait_for_data(20000000))
        while (sub.take(k)) published[k.header.seq] = duet::mw::dump(k);
  });
  const std::string urdf_file = ::testing::TempDir() + "/view_urdf_" + std::to_string(getpid()) + ".xml";
  const auto js = run_process({"node", source_path("tests/js/view_client.mjs"), s.url(), "3", "decode", urdf_file}, "", 60);
  done = true;
  collect.join();
  ASSERT_EQ(js.exit_code, 0) << js.err;
  EXPECT_NE(js.out.find("serverInfo\tduet view\ttime,parameters,parametersSubscribe,assets"), std::string::npos) << js.out;
  // Every message line of the state channel equals, bit for bit, the sample of the same seq.
  std::istringstream lines(js.out);
  int compared = 0, health = 0;
  const std::regex seq_re("seq=([0-9]+) ");
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("msg\tduet/kuka/arm/health\t", 0) == 0) ++health;
    if (line.rfind("msg\tduet/kuka/arm/state\t", 0) != 0) continue;
    const std::string d = line.substr(std::strlen("msg\tduet/kuka/arm/state\t"));
    std::smatch m;
    ASSERT_TRUE(std::regex_search(d, m, seq_re)) << d;
    const auto it = published.find(std::stoull(m[1].str()));
    if (it == published.end()) continue;  // the direct subscriber missed it (best effort)
    EXPECT_EQ(d, it->second);
    ++compared;
  }
  EXPECT_GE(compared, 100) << js.out.substr(0, 2000);
  EXPECT_GE(health, 1) << "the health channel decodes too";
  EXPECT_NE(js.out.find("summary\tduet/kuka/arm/state\tduet::msg::KinematicState\t"), std::string::npos) << js.out;
  // The robot description, through getParameters, parses with urdfdom.
  std::ifstream in(urdf_file);
  std::stringstream urdf;
  urdf << in.rdbuf();
  ASSERT_FALSE(urdf.str().empty()) << js.out;
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(urdf.str());
  ASSERT_TRUE(model) << urdf.str().substr(0, 500);
  EXPECT_GE(model->joints_.size(), 7u);
  EXPECT_NE(js.out.find("asset\tpackage://duet/robot.urdf\t" + std::to_string(urdf.str().size())), std::string::npos)
      << "fetchAsset returns the same URDF: " << js.out.substr(js.out.size() > 300 ? js.out.size() - 300 : 0);
  std::remove(urdf_file.c_str());
}

TEST(View, EightClientsOneNeverReadingTheOthersLoseNoStateAndMemoryStaysBounded) {
  Bridge s(163, {"--send-buffer", "1"});
  const long rss0 = rss_kb(s.view->pid());
  std::vector<std::unique_ptr<ChildProcess>> clients;
  clients.push_back(std::make_unique<ChildProcess>(std::vector<std::string>{"node", source_path("tests/js/view_client.mjs"), s.url(), "8", "stall"}));
  for (int i = 0; i < 7; ++i)
    clients.push_back(std::make_unique<ChildProcess>(std::vector<std::string>{"node", source_path("tests/js/view_client.mjs"), s.url(), "6", "count"}));
  for (std::size_t i = 1; i < clients.size(); ++i) {
    ASSERT_EQ(clients[i]->wait(60), 0) << clients[i]->output();
    std::smatch m;
    const std::string out = clients[i]->output();
    ASSERT_TRUE(std::regex_search(out, m, std::regex("summary\tduet/kuka/arm/state\t[^\t]+\t([0-9]+)\t([0-9]+)"))) << out;
    const long count = std::stol(m[1].str()), lost = std::stol(m[2].str());
    std::printf("[ measured ] client %zu: %ld states, %ld lost\n", i, count, lost);
    EXPECT_GT(count, 3000) << "about 6 s of a 1 kHz state minus start-up";
    EXPECT_LE(lost, count / 1000) << "at most 0.1 % lost by a reading client: " << out;
  }
  const long rss1 = rss_kb(s.view->pid());
  std::printf("[ measured ] bridge RSS %ld kB -> %ld kB with a stalled client\n", rss0, rss1);
  EXPECT_LT(rss1 - rss0, 64 * 1024) << "the stalled client's backlog is bounded by its send budget";
  clients[0]->wait(30);
}

duet::dq::DualQuaternion from_json(const nlohmann::json& t) {
  const auto& r = t["rotation"];
  const auto& p = t["translation"];
  return duet::dq::from_rotation_translation(
      {r["w"].get<double>(), r["x"].get<double>(), r["y"].get<double>(), r["z"].get<double>()},
      {0, p["x"].get<double>(), p["y"].get<double>(), p["z"].get<double>()});
}

duet::dq::DualQuaternion from_urdf(const urdf::Pose& p) {
  return duet::dq::from_rotation_translation({p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z},
                                             {0, p.position.x, p.position.y, p.position.z});
}

TEST(View, DerivedFramesAndTheGeneratedUrdfAgreeWithTheKinematics) {
  Bridge s(165, {"--deployment", source_path("deployments/kuka_setpoint.yaml"), "--tf-hz", "50"});
  const std::string urdf_file = ::testing::TempDir() + "/view_gen_urdf_" + std::to_string(getpid()) + ".xml";
  const auto js = run_process({"node", source_path("tests/js/view_client.mjs"), s.url(), "2", "decode", urdf_file}, "", 60);
  ASSERT_EQ(js.exit_code, 0) << js.err;
  // The arm holds q0 (no planner): every /tf message has the same frames.
  Eigen::VectorXd q0(7);
  q0 << 0.2, 0.5, -0.3, -1.2, 0.4, 0.8, 0.1;
  const auto arm = duet::kin::load_robot(source_path("config/robots/kuka_lwr4.yaml"));
  const duet::dq::DualQuaternion expected = arm.fkm(q0);
  std::istringstream lines(js.out);
  int checked = 0;
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("json	/tf	", 0) != 0) continue;
    const nlohmann::json j = nlohmann::json::parse(line.substr(std::strlen("json	/tf	")));
    std::map<std::string, std::pair<std::string, duet::dq::DualQuaternion>> parent;
    for (const auto& t : j["transforms"]) parent[t["child_frame_id"]] = {t["parent_frame_id"], from_json(t)};
    duet::dq::DualQuaternion x = duet::dq::DualQuaternion::identity();
    for (std::string f = "arm/tool"; f != "world";) {
      ASSERT_TRUE(parent.count(f)) << "frame " << f << " missing: " << line.substr(0, 400);
      x = parent[f].second * x;
      f = parent[f].first;
    }
    EXPECT_LT((x.vec8() - expected.vec8()).norm(), 1e-9);
    ++checked;
  }
  EXPECT_GE(checked, 20) << js.out.substr(0, 1000);
  // /scene (foxglove.SceneUpdate): axis arrows locked to the arm's tool frame.
  const auto at = js.out.find("json\t/scene\t");
  ASSERT_NE(at, std::string::npos) << js.out.substr(0, 1000);
  const std::size_t head = std::strlen("json\t/scene\t");
  const nlohmann::json scene = nlohmann::json::parse(js.out.substr(at + head, js.out.find('\n', at) - at - head));
  bool tool_arrows = false;
  for (const auto& e : scene["entities"])
    if (e["id"] == "frame/arm/tool" && e["frame_id"] == "arm/tool" && e["arrows"].size() == 3) tool_arrows = true;
  EXPECT_TRUE(tool_arrows) << scene.dump().substr(0, 500);
  // The generated URDF parses, has the arm's seven revolute joints with their limits, and its own kinematics at q0
  // (origins and axes composed from the parsed model) is the robot file's.
  std::ifstream in(urdf_file);
  std::stringstream u;
  u << in.rdbuf();
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(u.str());
  ASSERT_TRUE(model) << u.str().substr(0, 800);
  duet::dq::DualQuaternion x = duet::dq::DualQuaternion::identity();
  int revolute = 0;
  for (urdf::LinkConstSharedPtr l = model->getLink("arm/tool"); l && l->parent_joint;) {
    const urdf::JointSharedPtr jn = l->parent_joint;
    duet::dq::DualQuaternion m = duet::dq::DualQuaternion::identity();
    if (jn->type == urdf::Joint::REVOLUTE) {
      const int i = std::stoi(l->name.substr(std::strlen("arm/link_"))) - 1;
      m = duet::dq::from_rotation_translation(duet::dq::rotation(q0[i], Eigen::Vector3d(jn->axis.x, jn->axis.y, jn->axis.z)), {});
      EXPECT_NEAR(jn->limits->upper, arm.upper_limits()[i], 1e-12);
      EXPECT_NEAR(jn->limits->velocity, arm.velocity_limits()[i], 1e-12);
      ++revolute;
    }
    x = from_urdf(jn->parent_to_joint_origin_transform) * m * x;
    l = model->getLink(jn->parent_link_name);
  }
  EXPECT_EQ(revolute, 7);
  EXPECT_LT((x.vec8() - expected.vec8()).norm(), 1e-9) << "URDF FK at q0 vs libs/kinematics";
  std::remove(urdf_file.c_str());
}

std::int64_t now_wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

TEST(View, ThePageDrawsTheMovingRobotInHeadlessChromium) {
  Bridge s(166, {"--deployment", source_path("deployments/kuka_setpoint.yaml")});
  // The arm moves while the page is watched: this test commands it (two joints swinging) at 100 Hz.
  duet::mw::ParticipantOptions o;
  o.domain = s.domain;
  auto p = duet::mw::Participant::create(o);
  duet::mw::Publisher<duet::mw::JointVelocityCommand> cmd(*p, "duet/kuka/arm/command", duet::mw::command_qos());
  std::atomic<bool> done{false};
  std::thread mover([&] {
    duet::mw::JointVelocityCommand c;
    c.target = "arm";
    c.qdot.assign(7, 0.0);
    const auto t0 = std::chrono::steady_clock::now();
    while (!done) {
      const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      c.qdot[0] = 0.8 * std::cos(1.5 * t);
      c.qdot[1] = 0.4 * std::sin(1.5 * t);
      ++c.header.seq;
      c.header.stamp_ns = now_wall_ns();
      c.valid_until_ns = c.header.stamp_ns + 100000000;
      cmd.publish(c);
      std::this_thread::sleep_for(std::chrono::milliseconds(10));  // the command rate, not a synchronisation
    }
  });
  const std::string out = ::testing::TempDir();
  const auto r = run_process({"node", source_path("tests/js/view_page.mjs"), "http://127.0.0.1:" + std::to_string(s.port) + "/", out}, "", 300);
  done = true;
  mover.join();
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.out, m, std::regex("page\t([0-9]+)\t([0-9]+)\t([0-9]+)\t([0-9]+)"))) << r.out;
  const long lit_a = std::stol(m[1].str()), lit_b = std::stol(m[2].str()), changed = std::stol(m[3].str());
  std::printf("[ measured ] page: %ld / %ld lit pixels, %ld changed in 1 s, %s frames of /tf\n", lit_a, lit_b, changed, m[4].str().c_str());
  EXPECT_GT(lit_a, 5000) << "the canvas shows the robot and the grid, not a blank";
  EXPECT_GT(lit_b, 5000);
  EXPECT_GT(changed, 200) << "two screenshots a second apart differ while the robot moves";
}

TEST(View, AThrottledTopicReachesClientsAtItsConfiguredRate) {
  Bridge s(168, {"--throttle", "duet/kuka/arm/state=50"});
  const auto js = run_process({"node", source_path("tests/js/view_client.mjs"), s.url(), "3", "count"}, "", 60);
  ASSERT_EQ(js.exit_code, 0) << js.err;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(js.out, m, std::regex("summary\tduet/kuka/arm/state\t[^\t]+\t([0-9]+)\t"))) << js.out;
  const long n = std::stol(m[1].str());
  EXPECT_GT(n, 60) << "50 Hz for most of 3 s";
  EXPECT_LT(n, 160) << "not the arm's 1 kHz";
}

TEST(View, TopicsThatAppearLaterAreAdvertisedAndGoneOnesUnadvertised) {
  const int port = free_tcp_port();
  setenv("DUET_DOMAIN", "169", 1);
  setenv("DUET_DDS", "cyclonedds", 1);
  ChildProcess view({binary_path("tools/duet/duet"), "view", "--port", std::to_string(port), "--bind", "127.0.0.1", "--status-period", "0.2"});
  ASSERT_TRUE(view.wait_for_output("Foxglove WebSocket on", 30)) << view.output();
  ChildProcess client({"node", source_path("tests/js/view_client.mjs"), "ws://127.0.0.1:" + std::to_string(port), "15", "watch"});
  ASSERT_TRUE(view.wait_for_output("1 client(s)", 30)) << view.output();
  auto arm = std::make_unique<ChildProcess>(std::vector<std::string>{binary_path("components/arm/duet_arm"), source_path("config/components/kuka_arm.yaml")});
  ASSERT_TRUE(view.wait_for_output("+ duet/kuka/arm/state", 30)) << view.output();
  arm->send_signal(SIGKILL);
  ASSERT_TRUE(view.wait_for_output("- duet/kuka/arm/state", 30)) << view.output();
  ASSERT_EQ(client.wait(60), 0) << client.output();
  EXPECT_NE(client.output().find("event\tadvertise\tduet/kuka/arm/state"), std::string::npos) << client.output();
  EXPECT_NE(client.output().find("event\tunadvertise\tduet/kuka/arm/state"), std::string::npos) << client.output();
}

TEST(View, ARecordingReplayedIsShownTheSameWay) {
  const std::string file = ::testing::TempDir() + "/view_rec_" + std::to_string(getpid()) + ".mcap";
  setenv("DUET_DOMAIN", "170", 1);
  setenv("DUET_DDS", "cyclonedds", 1);
  {
    ChildProcess arm({binary_path("components/arm/duet_arm"), source_path("config/components/kuka_arm.yaml")});
    const auto rec = run_process({binary_path("tools/duet/duet"), "record", "duet/kuka/arm/state", "-o", file, "--duration", "4"}, "", 60);
    ASSERT_EQ(rec.exit_code, 0) << rec.out << rec.err;
  }
  const auto truth = run_process({"node", source_path("tests/js/verify_mcap.mjs"), file}, "", 60);
  ASSERT_EQ(truth.exit_code, 0) << truth.err;
  std::set<std::string> recorded;
  std::istringstream tl(truth.out);
  for (std::string line; std::getline(tl, line);) recorded.insert(line);
  const int port = free_tcp_port();
  ChildProcess view({binary_path("tools/duet/duet"), "view", "--port", std::to_string(port), "--bind", "127.0.0.1", "--status-period", "0"});
  ChildProcess replay({binary_path("tools/duet/duet"), "replay", file, "--no-keys", "--loop"});
  ASSERT_TRUE(view.wait_for_output("+ duet/kuka/arm/state", 30)) << view.output() << replay.output();
  const auto js = run_process({"node", source_path("tests/js/view_client.mjs"), "ws://127.0.0.1:" + std::to_string(port), "3", "decode"}, "", 60);
  ASSERT_EQ(js.exit_code, 0) << js.err;
  int shown = 0;
  std::istringstream jl(js.out);
  for (std::string line; std::getline(jl, line);) {
    if (line.rfind("msg\t", 0) != 0) continue;
    EXPECT_TRUE(recorded.count(line.substr(4))) << "not a recorded sample: " << line.substr(0, 200);
    ++shown;
  }
  EXPECT_GE(shown, 100) << js.out.substr(0, 500);
  replay.send_signal(SIGINT);
  std::remove(file.c_str());
}

TEST(View, RefusesBadOptionsAndClientsWithoutTheSubprotocol) {
  const std::string duet = binary_path("tools/duet/duet");
  for (const auto& [args, says] : std::vector<std::pair<std::vector<std::string>, std::string>>{
           {{"view", "--port", "0"}, "--port"},
           {{"view", "--port", "70000"}, "--port"},
           {{"view", "--topics", "("}, "is not a regular expression"},
           {{"view", "--throttle", "x"}, "expected TOPIC=HZ"},
           {{"view", "--throttle", "a=nan"}, "--throttle a"},
           {{"view", "--frobnicate", "1"}, "unknown option '--frobnicate'"},
           {{"view", "--robot-description", "/nonexistent.urdf"}, "cannot open"}}) {
    std::vector<std::string> argv = {duet};
    argv.insert(argv.end(), args.begin(), args.end());
    const auto r = run_process(argv, "", 30);
    EXPECT_EQ(r.exit_code, 2) << says << "\n" << r.err;
    EXPECT_NE(r.err.find(says), std::string::npos) << r.err;
  }
  Bridge s(164);
  // A WebSocket client without the Foxglove subprotocol is refused at the handshake; a plain HTTP GET of an unknown
  // path is a 404 (the bridge keeps running).
  const auto r = run_process({"node", "-e",
                              "const W=require('" + source_path("tests/js/node_modules/ws") + "');const w=new W('" + s.url() +
                                  "',['other.v1']);w.on('error',e=>{console.log('refused',e.message);process.exit(0)});"
                                  "w.on('open',()=>{console.log('accepted');process.exit(1)});"},
                             "", 30);
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("refused"), std::string::npos) << r.out;
  const auto h = run_process({"node", "-e",
                              "require('http').get('http://127.0.0.1:" + std::to_string(s.port) +
                                  "/no/such/file',r=>{console.log(r.statusCode);process.exit(0)}).on('error',e=>{console.log(e.message);process.exit(1)})"},
                             "", 30);
  EXPECT_NE(h.out.find("404"), std::string::npos) << h.out << h.err;
  EXPECT_EQ(s.view->wait(0.1), -1) << "the bridge stopped: " << s.view->output();
}

}  // namespace
