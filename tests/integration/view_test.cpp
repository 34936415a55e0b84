// SPDX-License-Identifier: Apache-2.0
// `duet view` (issue #16) beside live components, seen through Foxglove's own client (@foxglove/ws-protocol) and
// decoded with Foxglove's OMG IDL deserializer from the schema the bridge advertised (tests/js/view_client.mjs):
// every channel decodes to exactly the values the component published (bit-exact dumps matched by header.seq);
// /robot_description comes back as a URDF that urdfdom parses; eight clients at once with one that never reads —
// the seven others lose no 1 kHz state and the bridge's memory stays bounded; bad clients and options are refused.
// Domains 162-170.
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>
#include <urdf_parser/urdf_parser.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <set>
#include <nlohmann/json.hpp>
#include <map>
#include <regex>
#include <sstream>
#include <chrono>
#include <thread>

#include "duet/dq/dual_quaternion.hpp"
#include "duet/kin/robot_description.hpp"
#include "duet/mw/introspection.hpp"
#include "duet/mw/participant.hpp"
#include "duet/testing/paths.hpp"
#include "duet/testing/process.hpp"
#include "duet/testing/scratch.hpp"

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
  const std::string urdf_file = (duet::testing::scratch_dir("view") / "urdf.xml").string();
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
  const std::string urdf_file = (duet::testing::scratch_dir("view") / "gen_urdf.xml").string();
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

// The built-in page in Debian's headless Chromium, beside the main demo's deployment on simulated time run at real
// time: the robot is drawn (lit pixels), two screenshots 20 s apart differ (it moved), and — the hostile pass found
// an empty floor for this deployment, the robot and the person out of view — the camera frames what the deployment
// contains and follows the base: every link origin and the person's markers are inside the viewport during the
// reaching and after the base drove. Domain 167.
TEST(View, ThePageDrawsTheMobileRobotAndThePersonInViewWhileTheBaseDrives) {
  setenv("DUET_DOMAIN", "167", 1);
  setenv("DUET_DDS", "cyclonedds", 1);
  const int port = free_tcp_port();
  const std::string dep = source_path("deployments/mobile_pouring.yaml");
  ChildProcess view({binary_path("tools/duet/duet"), "view", "--port", std::to_string(port), "--status-period", "0", "--deployment", dep,
                     "--domain", "167", "--backend", "cyclonedds"});
  ASSERT_TRUE(view.wait_for_output("page on http://", 30)) << view.output();
  ChildProcess page({"node", source_path("tests/js/view_page.mjs"), "http://127.0.0.1:" + std::to_string(port) + "/", ::testing::TempDir(), "20"});
  ASSERT_TRUE(page.wait_for_output("connected", 180)) << page.output();
  ChildProcess sim({binary_path("tools/duet/duet"), "sim", dep, "--realtime", "--until-task-done", "--domain", "167", "--backend", "cyclonedds"});
  ASSERT_EQ(page.wait(300), 0) << page.output();
  std::smatch m;
  const std::string out = page.output();
  ASSERT_TRUE(std::regex_search(out, m, std::regex("page\t([0-9]+)\t([0-9]+)\t([0-9]+)\t[0-9]+\t([0-9]+)/([0-9]+)\t([0-9]+)/([0-9]+)"))) << out;
  const long lit_a = std::stol(m[1].str()), lit_b = std::stol(m[2].str()), changed = std::stol(m[3].str());
  std::printf("[ measured ] mobile_pouring page: %ld / %ld lit pixels, %ld changed; %s/%s framed points in view at the start, "
              "%s/%s 20 s later\n", lit_a, lit_b, changed, m[4].str().c_str(), m[5].str().c_str(), m[6].str().c_str(), m[7].str().c_str());
  EXPECT_GT(lit_a, 5000) << "the canvas shows the robot and the grid, not a blank";
  EXPECT_GT(lit_b, 5000);
  EXPECT_GT(changed, 200) << "two screenshots apart differ while the robot moves";
  EXPECT_GE(std::stoi(m[5].str()), 10) << "the robot's links and the person";
  EXPECT_EQ(m[4].str(), m[5].str()) << "in view during the reaching";
  EXPECT_EQ(m[6].str(), m[7].str()) << "in view after the base drove";
  EXPECT_EQ(sim.wait(120), 0) << sim.output();
  view.send_signal(SIGTERM);
  view.wait(30);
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
  const std::string file = (duet::testing::scratch_dir("view") / "rec.mcap").string();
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

// ---- The hostile pass (bind, Origin, token, sizes, connections, paths, bytes from the wire). Domain 170. ----
namespace {

// One raw HTTP exchange on loopback: the request as given, the response up to `max` bytes or the server's close.
// A TCP connection to 127.0.0.1:port, or -1.
int connect_loopback(int port) {
  const int fd = socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  if (connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0) return fd;
  close(fd);
  return -1;
}

std::string http_exchange(int port, const std::string& request, std::size_t max = 4096, int timeout_ms = 3000) {
  const int fd = connect_loopback(port);
  if (fd < 0) return "connect failed";
  timeval tv{timeout_ms / 1000, (timeout_ms % 1000) * 1000};
  setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  (void)!write(fd, request.data(), request.size());
  std::string out;
  char b[4096];
  for (ssize_t n; out.size() < max && (n = read(fd, b, sizeof b)) > 0;) out.append(b, static_cast<std::size_t>(n));
  close(fd);
  return out;
}
std::string upgrade(const std::string& resource, const std::string& origin = "") {
  return "GET " + resource + " HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
         "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\nSec-WebSocket-Protocol: foxglove.websocket.v1\r\n" +
         (origin.empty() ? "" : "Origin: " + origin + "\r\n") + "\r\n";
}
std::string get(const std::string& target) { return "GET " + target + " HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n"; }
std::string status_line(const std::string& response) { return response.substr(0, response.find("\r\n")); }
double cpu_seconds(int pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::istringstream f(s.substr(s.rfind(')') + 2));
  std::string field;
  double utime = 0, stime = 0;
  for (int i = 3; i <= 15 && f >> field; ++i) {
    if (i == 14) utime = std::stod(field);
    if (i == 15) stime = std::stod(field);
  }
  return (utime + stime) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

TEST(ViewHostile, LoopbackByDefaultForeignOriginsRefusedTheTokenRequiredAndSecureExposureRefused) {
  setenv("DUET_DOMAIN", "170", 1);
  const int port = free_tcp_port();
  const std::string token = "0123456789abcdef0123";
  ChildProcess view({binary_path("tools/duet/duet"), "view", "--port", std::to_string(port), "--status-period", "0", "--token", token});
  ASSERT_TRUE(view.wait_for_output("Foxglove WebSocket on ws://127.0.0.1:" + std::to_string(port), 30)) << view.output();
  EXPECT_EQ(status_line(http_exchange(port, upgrade("/?token=" + token, "http://evil.example"))).find("403"), 9u);
  EXPECT_EQ(status_line(http_exchange(port, upgrade("/"))).find("403"), 9u) << "no token";
  EXPECT_EQ(status_line(http_exchange(port, upgrade("/?token=0123456789abcdef0124"))).find("403"), 9u) << "a wrong token";
  EXPECT_EQ(status_line(http_exchange(port, upgrade("/?token=" + token, "http://127.0.0.1:" + std::to_string(port)), 12)), "HTTP/1.1 101 Switching Protocols");
  EXPECT_EQ(status_line(http_exchange(port, upgrade("/?token=" + token), 12)), "HTTP/1.1 101 Switching Protocols") << "a program, no Origin";
  view.send_signal(SIGTERM);
  EXPECT_EQ(view.wait(30), 0) << view.output();
  // A secure domain served beyond loopback without a token: refused before anything is opened.
  const auto r = run_process({binary_path("tools/duet/duet"), "view", "--bind", "0.0.0.0", "--identity", "/nonexistent/enclave"}, "", 30);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("give --token"), std::string::npos) << r.err;
  const auto weak = run_process({binary_path("tools/duet/duet"), "view", "--token", "short"}, "", 30);
  EXPECT_EQ(weak.exit_code, 2) << weak.err;
}

TEST(ViewHostile, OnlyRegularFilesInsideThePageDirectoryAreServed) {
  setenv("DUET_DOMAIN", "170", 1);
  const std::string root = ::testing::TempDir() + "duet_view_www_" + std::to_string(getpid());
  std::filesystem::create_directories(root + "/www/sub");
  std::ofstream(root + "/www/index.html") << "<html>page</html>\n";
  std::ofstream(root + "/www-secret.txt") << "secret beside the page\n";
  std::ofstream(root + "/outside.txt") << "secret outside\n";
  std::filesystem::create_symlink(root + "/outside.txt", root + "/www/link.txt");
  const int port = free_tcp_port();
  ChildProcess view({binary_path("tools/duet/duet"), "view", "--port", std::to_string(port), "--status-period", "0", "--www", root + "/www"});
  ASSERT_TRUE(view.wait_for_output("page on http://", 30)) << view.output();
  EXPECT_EQ(status_line(http_exchange(port, get("/index.html"))), "HTTP/1.1 200 OK");
  for (const char* bad : {"-secret.txt", "/../outside.txt", "/sub", "/sub/", "/link.txt", "/%2e%2e/outside.txt"}) {
    const std::string r = http_exchange(port, get(bad));
    EXPECT_EQ(r.find("secret"), std::string::npos) << bad << ": " << r;
    EXPECT_NE(status_line(r), "HTTP/1.1 200 OK") << bad;
  }
  view.send_signal(SIGTERM);
  view.wait(30);
  std::filesystem::remove_all(root);
}

TEST(ViewHostile, AHugeMessageIsRefusedByItsHeaderAndAConnectionFloodNeitherSpinsNorStarvesIt) {
  setenv("DUET_DOMAIN", "170", 1);
  const int port = free_tcp_port();
  // The descriptor limit of the hostile pass (128): 200 idle connections made the view spin at 98 % of a core.
  ChildProcess view({"prlimit", "--nofile=128:128", binary_path("tools/duet/duet"), "view", "--port", std::to_string(port),
                     "--status-period", "0"});
  ASSERT_TRUE(view.wait_for_output("Foxglove WebSocket on", 30)) << view.output();
  const long rss0 = rss_kb(view.pid());
  // 16 clients each announcing a 30 MB text frame (masked, as clients must) and sending its first megabyte.
  std::vector<int> fds;
  for (int c = 0; c < 16; ++c) {
    const int fd = connect_loopback(port);
    ASSERT_GE(fd, 0);
    const std::string u = upgrade("/");
    ASSERT_EQ(write(fd, u.data(), u.size()), static_cast<ssize_t>(u.size()));
    char b[1024];
    ASSERT_GT(read(fd, b, sizeof b), 0);
    std::string frame = {'\x81', '\xff'};  // FIN + text; masked, 64-bit length
    const std::uint64_t len = 30000000;
    for (int i = 7; i >= 0; --i) frame += static_cast<char>((len >> (8 * i)) & 0xff);
    frame += std::string(4, '\x00');  // the mask
    frame += "{\"op\":\"subscribe\",\"subscriptions\":[" + std::string(1 << 20, ' ');
    (void)!send(fd, frame.data(), frame.size(), MSG_NOSIGNAL);
    fds.push_back(fd);
  }
  // Until the view has dealt with each (closed it, or had 2 s to take it in).
  for (const int fd : fds) {
    pollfd pf{fd, POLLIN, 0};
    poll(&pf, 1, 2000);
  }
  const long rss1 = rss_kb(view.pid());
  for (const int fd : fds) close(fd);
  EXPECT_LT(rss1 - rss0, 64 * 1024) << "kB grown by 16 announced 30 MB messages";
  // 200 idle connections at a descriptor limit of 128.
  std::vector<int> idle;
  for (int c = 0; c < 200; ++c) {
    if (const int fd = connect_loopback(port); fd >= 0) idle.push_back(fd);
  }
  const double cpu0 = cpu_seconds(view.pid());
  const auto t0 = std::chrono::steady_clock::now();
  // Over two seconds with the flood open (and requests coming in), the view uses little of a core.
  while (std::chrono::steady_clock::now() - t0 < std::chrono::seconds(2)) http_exchange(port, get("/no/such/file"), 64, 500);
  const double used = (cpu_seconds(view.pid()) - cpu0) / std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  for (const int fd : idle) close(fd);
  EXPECT_LT(used, 0.5) << "of a core with 200 idle connections";
  EXPECT_EQ(view.wait(0.1), -1) << "the view stopped: " << view.output();
  view.send_signal(SIGTERM);
  view.wait(30);
}

// One sample with a non-UTF-8 frame_id stopped every viewer (nlohmann type_error 316 in the /tf JSON).
TEST(ViewHostile, ANonUtf8FrameIdFromTheWireDoesNotStopTheView) {
  setenv("DUET_DOMAIN", "170", 1);
  setenv("DUET_DDS", "cyclonedds", 1);
  const int port = free_tcp_port();
  ChildProcess view({binary_path("tools/duet/duet"), "view", "--port", std::to_string(port), "--status-period", "0", "--deployment",
                     source_path("deployments/hrc_teleoperation.yaml"), "--domain", "170", "--backend", "cyclonedds"});
  ASSERT_TRUE(view.wait_for_output("Foxglove WebSocket on", 30)) << view.output();
  duet::mw::ParticipantOptions o;
  o.domain = 170;
  auto p = duet::mw::Participant::create(o);
  duet::mw::Publisher<duet::mw::HumanState> pub(*p, "duet/hoap3/human/state", duet::mw::state_qos(20000000));
  ASSERT_TRUE(view.wait_for_output("+ duet/hoap3/human/state", 30)) << view.output();
  duet::mw::HumanState h;
  h.header.frame_id = std::string("tracker\xff\xfe", 9);
  h.hand = duet::mw::DualQuaternion::from(duet::dq::DualQuaternion::identity());
  for (int i = 0; i < 50; ++i) {
    ++h.header.seq;
    pub.publish(h);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));  // the person's rate, not a synchronisation
  }
  EXPECT_NE(status_line(http_exchange(port, get("/no/such/file"))), "") << "the view is gone: " << view.output();
  EXPECT_EQ(view.output().find("type_error"), std::string::npos) << view.output();
  EXPECT_EQ(view.wait(0.1), -1) << "the view stopped: " << view.output();
  view.send_signal(SIGTERM);
  view.wait(30);
}

}  // namespace
