// SPDX-License-Identifier: Apache-2.0
// DDS-Security end to end (issue #17): the ASSIST deployment, secured by `duet keys`, completes its task on each
// vendor; participants without a valid identity, with another CA's identity, or with permissions that lack the
// topics can neither see nor command anything, while the deployment's own read-only identity sees states (the
// control that makes "nothing seen" mean something); a capture of the traffic (tcpdump, in a network namespace of
// this test's own so no other test's packets mix in) holds none of the topic, type or joint names in clear text,
// and the same scan finds them in a plain participant's packets.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sched.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>
#include <thread>
#include <vector>

#include "duet/mw/participant.hpp"
#include "duet/security/keystore.hpp"
#include "duet/testing/paths.hpp"
#include "duet/testing/process.hpp"

namespace fs = std::filesystem;
using duet::testing::binary_path;
using duet::testing::ChildProcess;
using duet::testing::run_process;
using duet::testing::source_path;

namespace {

const std::string kDeployment = "deployments/assist_reach_secure.yaml";
const std::string kGroup = "assist_reach_secure";
// What must not be readable on the wire: topic names, type names, instance and joint names, the phase name.
const std::vector<std::string> kSecrets = {"duet/assist", "duet::msg", "KinematicState", "JointVelocityCommand",
                                           "ComponentHealth", "arm_left", "waist_yaw", "carry forward"};

int sh(const std::string& c) { return std::system(c.c_str()); }
std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}
std::vector<std::string> found_in(const std::string& bytes) {
  std::vector<std::string> v;
  for (const auto& s : kSecrets)
    if (bytes.find(s) != std::string::npos) v.push_back(s);
  return v;
}
// Whether bytes[at] lies in the text of one `open`…`close` element (no tag between, at most 256 bytes either side).
bool inside_element(const std::string& bytes, std::size_t at, const std::string& open, const std::string& close) {
  const std::size_t o = bytes.rfind(open, at);
  if (o == std::string::npos || at - o > 256) return false;
  const std::size_t text = o + open.size();
  if (text > at || bytes.find('<', text) < at) return false;
  const std::size_t c = bytes.find(close, at);
  return c != std::string::npos && c - at <= 256 && bytes.find('<', at) >= c;
}

// Occurrences outside a permissions document. DDS-Security's authentication handshake (spec 1.1 §9.3.2.5, the
// HandshakeRequest/Reply tokens' "c.perm" property) sends each participant's signed permissions document in clear
// text before any key exists: the topic names and the identity a participant is granted are readable there, by
// design of the standard; so does the identity token (the certificate subject, "CN=<instance>"). Everything else — discovery, data, health, types, joint names — must be encrypted.
std::vector<std::string> outside_permissions(const std::string& bytes) {
  std::vector<std::string> v;
  for (const auto& s : kSecrets)
    for (std::size_t at = bytes.find(s); at != std::string::npos; at = bytes.find(s, at + 1)) {
      const std::size_t open = bytes.rfind("<permissions>", at);
      const std::size_t close_before = bytes.rfind("</permissions>", at);
      const std::size_t close_after = bytes.find("</permissions>", at);
      // The identity token of discovery (spec §9.3.2.1, "dds.cert.sn") carries the certificate's subject in clear.
      if (at >= 3 && bytes.compare(at - 3, 3, "CN=") == 0) continue;
      // A name inside an element of a permissions document is permissions XML, whether or not the capture holds
      // that document's opening tag: the c.perm token is fragmented (DATA_FRAG) and a resent fragment can come
      // without the first one (seen in clean-clone runs: "<topics><topic>duet/assist/base/state" with no
      // "<permissions>" before it, and "arm_left" in the middle of "<topic>duet/assist/arm_left/state</topic>").
      if (inside_element(bytes, at, "<topic>", "</topic>") || inside_element(bytes, at, "<grant name=\"", "\">") ||
          inside_element(bytes, at, "<subject_name>", "</subject_name>"))
        continue;
      const bool inside = open != std::string::npos && (close_before == std::string::npos || close_before < open) &&
                          close_after != std::string::npos && close_after - open < 8192;
      if (!inside) {
        v.push_back(s + " at byte " + std::to_string(at) + ": ..." + bytes.substr(at > 40 ? at - 40 : 0, 100) + "...");
        break;
      }
    }
  return v;
}

class Secure : public ::testing::TestWithParam<std::string> {
 protected:
  // This process (and so every process it starts) moves into a network namespace of its own: its loopback carries
  // only this test's traffic.
  static void SetUpTestSuite() {
    ns_ = "duet_sec_" + std::to_string(::getpid());
    ASSERT_EQ(sh("ip netns add " + ns_), 0);
    ASSERT_EQ(sh("ip -n " + ns_ + " link set lo up"), 0);
    const int fd = ::open(("/run/netns/" + ns_).c_str(), O_RDONLY);
    ASSERT_GE(fd, 0);
    ASSERT_EQ(::setns(fd, CLONE_NEWNET), 0);
    ::close(fd);
    root_ = fs::temp_directory_path() / ("duet_secure_test_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    for (const char* ks : {"ks", "other_ca"}) {
      const auto r = run_process({binary_path("tools/duet/duet"), "keys", "init", (root_ / ks).string(), "--days", "2"});
      ASSERT_EQ(r.exit_code, 0) << r.err;
    }
    ::setenv("DUET_INTERFACE", "lo", 1);  // UDP on loopback for both vendors (Fast DDS would use shared memory)
  }
  static void TearDownTestSuite() {
    sh("ip netns del " + ns_);
    fs::remove_all(root_);
  }
  int domain() const { return GetParam() == "cyclonedds" ? 146 : 147; }
  void issue(const std::string& keystore) {
    const auto r = run_process({binary_path("tools/duet/duet"), "keys", "issue", (root_ / keystore).string(),
                                source_path(kDeployment), "--domain", std::to_string(domain()), "--days", "1"});
    ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  }
  std::vector<std::string> launch_args() const {
    return {binary_path("tools/duet/duet"), "launch", source_path(kDeployment), "--all-hosts", "--until-task-done",
            "--domain", std::to_string(domain()), "--backend", GetParam(), "--keystore", (root_ / "ks").string()};
  }
  duet::mw::ParticipantOptions as(const std::string& enclave) const {
    duet::mw::ParticipantOptions o;
    o.backend = duet::mw::parse_backend(GetParam());
    o.domain = domain();
    o.interface = "lo";
    o.security_enclave = enclave;
    return o;
  }
  std::string enclave(const std::string& keystore, const std::string& identity, const std::string& group = kGroup) const {
    return (root_ / keystore / "enclaves" / group / identity).string();
  }
  static inline std::string ns_;
  static inline fs::path root_;
};

// Every line of `text` that contains `needle`.
std::vector<std::string> lines_with(const std::string& text, const std::string& needle) {
  std::istringstream in(text);
  std::vector<std::string> r;
  for (std::string l; std::getline(in, l);)
    if (l.find(needle) != std::string::npos) r.push_back(l);
  return r;
}

// Polls `done` until it holds or `seconds` pass, waiting on `p`'s output between polls (a bounded wait, no sleep).
template <typename Done>
bool await(Done done, double seconds, ChildProcess& p) {
  for (auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds); !done();)
    if (std::chrono::steady_clock::now() >= until) return false;
    else p.wait_for_output("never printed", 0.05);
  return true;
}

// What one probe (tests/integration/secure_probe.cpp, a process of its own) achieved.
struct ProbeResult {
  long samples{-1};
  int matched{-1};
  long endpoints{-1};
  std::string line;
  std::set<std::string> seen;  // topic/W|R@participant of every remote endpoint it discovered
  std::string rebuilds;         // its "probe rebuilds its participant; handshakes not finished: …" lines
};
ProbeResult result_of(const std::string& output) {
  ProbeResult r;
  const std::size_t at = output.find("probe samples=");
  if (at == std::string::npos) return r;
  r.line = output.substr(at, output.find('\n', at) - at);
  for (const std::string& l : lines_with(output, "probe rebuilds")) r.rebuilds += "\n  " + l;
  std::sscanf(r.line.c_str(), "probe samples=%ld matched=%d endpoints=%ld", &r.samples, &r.matched, &r.endpoints);
  const std::size_t list = output.find("probe seen=");
  if (list != std::string::npos) {
    std::istringstream in(output.substr(list + 11, output.find('\n', list) - list - 11));
    for (std::string e; std::getline(in, e, ',');) r.seen.insert(e);
  }
  return r;
}

// The warnings and errors a vendor logged about security or RTPS (Fast DDS's "[SECURITY Warning]" lines), at most 60.
std::string vendor_lines(const std::string& out) {
  std::istringstream in(out);
  std::string r;
  int n = 0;
  for (std::string l; std::getline(in, l) && n < 60;)
    if ((l.find("SECURITY") != std::string::npos || l.find("RTPS_") != std::string::npos) &&
        (l.find(" Warning]") != std::string::npos || l.find(" Error]") != std::string::npos) &&
        l.find("No key material yet") == std::string::npos &&        // normal while keys are exchanged
        l.find("certificate") == std::string::npos) {                // another CA's probe refused, as it must be
      r += "\n    " + l;
      ++n;
    }
  return r;
}

// The last `n` characters of a process's output without Fast DDS's "No key material yet" lines (a secure run that
// fails prints thousands of them, which hid the launcher's own account of what it waited for).
std::string tail_without_noise(const std::string& out, std::size_t n) {
  std::istringstream in(out);
  std::string kept;
  std::size_t dropped = 0;
  for (std::string l; std::getline(in, l);)
    if (l.find("No key material yet") == std::string::npos) kept += l + '\n';
    else ++dropped;
  return kept.substr(kept.size() > n ? kept.size() - n : 0) + "(" + std::to_string(dropped) + " 'No key material yet' lines left out)\n";
}

// What `a` holds and `b` does not.
std::vector<std::string> missing(const std::set<std::string>& a, const std::set<std::string>& b) {
  std::vector<std::string> v;
  for (const auto& e : a)
    if (!b.count(e)) v.push_back(e);
  return v;
}

}  // namespace

// The scan's own rule, on bytes laid out as the wire carries them: names inside a permissions fragment whose opening
// tag is missing are the handshake's, a name anywhere else is a leak.
TEST(SecureScan, NamesInAPermissionsFragmentAreTheHandshakesAndAnyOtherIsALeak) {
  const std::string fragment = std::string("\x15\x05\x00\x01", 4) + "ics>\r\n            <topic>duet/assist/arm_left/state</topic>\r\n" +
                               "    <grant name=\"arm_left\">\n      <subject_name>CN=arm_left,OU=g,O=duet</subject_name>\n";
  EXPECT_TRUE(outside_permissions(fragment).empty()) << ::testing::PrintToString(outside_permissions(fragment));
  EXPECT_EQ(outside_permissions(fragment + std::string("\x00\x08\x00\x00", 4) + "arm_left" + "\x00").size(), 1u);
  EXPECT_EQ(outside_permissions("<topic>duet/assist/arm_left/state <x></topic>").size(), 2u);  // a tag inside: not a topic's text
  EXPECT_EQ(outside_permissions("KinematicState").size(), 1u);
}

TEST_P(Secure, TheDeploymentCompletesAndTheWireHoldsNoNameInClearText) {
  issue("ks");
  const fs::path pcap = root_ / ("secure_" + GetParam() + ".pcap");
  ChildProcess capture({"tcpdump", "-i", "lo", "-U", "-w", pcap.string()});
  ASSERT_TRUE(capture.wait_for_output("listening on", 20)) << capture.output();
  const auto r = run_process(launch_args(), "", 240);
  capture.send_signal(SIGINT);
  capture.wait(20);
  ASSERT_EQ(r.exit_code, 0) << r.out.substr(r.out.size() > 4000 ? r.out.size() - 4000 : 0) << r.err;
  EXPECT_NE(r.out.find("task done"), std::string::npos);
  // How often the planner had to rebuild its participant for a pair the handshake left unmatched (Fast DDS 2.9.1):
  // said on every run, so that a suite's log shows how often the stall happens, not only when recovery fails.
  for (const std::string& l : lines_with(r.out, "building this planner's participant again")) std::cerr << "[secure] " << l << "\n";
  const std::string bytes = slurp(pcap);
  EXPECT_GT(bytes.size(), 200'000u) << "the capture holds too little to mean anything";
  EXPECT_TRUE(outside_permissions(bytes).empty()) << "in clear text: " << ::testing::PrintToString(outside_permissions(bytes));
  // Types, joint names and the task's phase are in no permissions document: not one byte of them.
  for (const char* never : {"duet::msg", "KinematicState", "JointVelocityCommand", "ComponentHealth", "waist_yaw", "carry forward"})
    EXPECT_EQ(bytes.find(never), std::string::npos) << never << " in clear text";
  // The scan itself works: two plain participants (processes of their own) on the same loopback show the names —
  // over UDP also when the suite runs this test with shared memory (secure_shm_test), which no capture would see.
  const fs::path plain = root_ / ("plain_" + GetParam() + ".pcap");
  ChildProcess capture2({"tcpdump", "-i", "lo", "-U", "-w", plain.string()});
  ASSERT_TRUE(capture2.wait_for_output("listening on", 20));
  std::vector<std::unique_ptr<ChildProcess>> plain_probes;
  for (int i = 0; i < 2; ++i)
    plain_probes.push_back(std::make_unique<ChildProcess>(
        std::vector<std::string>{"/usr/bin/env", "DUET_SHARED_MEMORY=0", binary_path("tests/integration/duet_secure_probe"),
                                 GetParam(), std::to_string(domain()), "-"}));
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (found_in(slurp(plain)).empty() && std::chrono::steady_clock::now() < until)
    plain_probes[0]->wait_for_output("never printed", 0.1);  // waits on the probe's output: a bounded poll of the capture
  plain_probes.clear();
  capture2.send_signal(SIGINT);
  capture2.wait(20);
  EXPECT_FALSE(found_in(slurp(plain)).empty());
}

TEST_P(Secure, IntrudersNeitherSeeNorCommandTheRunningRobot) {
  issue("ks");
  issue("other_ca");
  // Identities of the right CA: one whose permissions hold no topic of this robot (it may join the domain), one whose
  // permissions are for another domain (join access control refuses it).
  duet::security::Keystore ks(root_ / "ks");
  ks.issue("intruders", {domain()}, {{"nosy", "", {"duet/elsewhere/*"}, {"duet/elsewhere/*"}}}, 1);
  ks.issue("intruders_elsewhere", {200}, {{"lost", "", {"duet/*"}, {"duet/*"}}}, 1);
  // A copy of what the arm's own identity is granted (the permissions the deployment gives a component, restated
  // here), issued to a participant of its own: a compromised component. (The arm's enclave itself is not reused:
  // two participants with one certificate get one GUID prefix on Fast DDS, which upsets the deployment's discovery.)
  const std::string arm = "duet/assist/arm_left/";
  ks.issue("compromised", {domain()},
           {{"arm_left", "", {arm + "state", arm + "health", arm + "odometry", arm + "*/wrench"}, {arm + "command", arm + "fes", arm + "state"}}}, 1);
  constexpr std::size_t kAdmitted = 3;        // the first admitted (authenticated, domain granted) probe in `who`
  constexpr std::size_t kAdmittedReader = 4;  // the admitted intruder allowed to read the arm's state
  const std::vector<std::pair<std::string, std::string>> who = {
      {"no identity", "-"},
      {"another CA's identity", enclave("other_ca", "planner")},
      {"permissions for another domain", enclave("ks", "lost", "intruders_elsewhere")},
      {"permissions without these topics", enclave("ks", "nosy", "intruders")},
      {"the arm's own permissions", enclave("ks", "arm_left", "compromised")},  // may not command, even itself
      {"the deployment's view identity", enclave("ks", "view")}};  // the control: reads, must not command
  // The deployment first, the probes once both arms are up: they join a running robot (the planner and the task
  // come after them). Started all together before the deployment, the probes' handshakes — the other CA's is retried
  // forever by both sides — overlapped every component's own, and Fast DDS 2.9.1 then left a pair of components
  // unmatched for good in 2 of ~16 runs of this test, two at a time, here (a component's handshake requests
  // unanswered or its replies ignored for the whole 240 s; docs/security.md).
  // The control (the view identity) first and alone, the intruders once it has heard the arm: three CI runs failed
  // because that probe never heard the arm — Fast DDS lost the pair (the view probe and arm_left) while six probes
  // handshook with every component at once, and the probe's recovery came after the task, which lasts ~3 s, had ended.
  // So the deployment also runs until this test stops it (no --until-task-done): the task completes (the planner exits
  // cleanly), and the robot stays up until the intruder that may read the arm has heard it.
  std::vector<std::string> argv = launch_args();
  argv.erase(std::find(argv.begin(), argv.end(), "--until-task-done"));
  argv.insert(argv.begin(), {"/usr/bin/env", "DUET_FASTDDS_LOG=warning"});  // the vendor's warnings, for a failure's report
  ChildProcess launch(argv);
  ASSERT_TRUE(launch.wait_for_output("arm_right is up", 120)) << tail_without_noise(launch.output(), 6000);
  const auto start_probe = [&](const std::string& e) {
    return std::make_unique<ChildProcess>(std::vector<std::string>{"/usr/bin/env", "DUET_FASTDDS_LOG=warning",
                                                                   binary_path("tests/integration/duet_secure_probe"), GetParam(),
                                                                   std::to_string(domain()), e});
  };
  std::vector<std::unique_ptr<ChildProcess>> probes(who.size());
  probes.back() = start_probe(who.back().second);
  ASSERT_TRUE(probes.back()->wait_for_output("probe heard the arm", 60))
      << "the deployment's own read-only identity must see the arm: " << probes.back()->output()
      << "\n  the vendor's messages in the deployment's output: " << vendor_lines(launch.output());
  for (std::size_t i = 0; i + 1 < who.size(); ++i) probes[i] = start_probe(who[i].second);
  for (std::size_t i = 0; i < probes.size(); ++i)
    ASSERT_TRUE(probes[i]->wait_for_output("probe ready", 30)) << who[i].first << ": " << probes[i]->output();
  const char* kTaskDone = "planner exited with status 0";
  std::cout << "[secure] the intruders joined " << (launch.output().find(kTaskDone) == std::string::npos ? "while the task ran" : "after the task")
            << '\n';
  ASSERT_TRUE(launch.wait_for_output(kTaskDone, 240)) << "the task, without the vendor's key-exchange warnings:\n"
                                                      << tail_without_noise(launch.output(), 6000);
  // The admitted intruder that may read the arm's state hears it: the intruders' handshakes with the arm are done.
  EXPECT_TRUE(probes[kAdmittedReader]->wait_for_output("probe heard the arm", 60)) << probes[kAdmittedReader]->output();
  launch.send_signal(SIGINT);
  const int rc = launch.wait(60);
  ASSERT_EQ(rc, 0) << "the launch, without the vendor's key-exchange warnings:\n" << tail_without_noise(launch.output(), 6000);
  std::vector<ProbeResult> r;
  for (auto& p : probes) {
    p->send_signal(SIGTERM);
    EXPECT_EQ(p->wait(30), 0);
    r.push_back(result_of(p->output()));
  }
  for (std::size_t i = 0; i < kAdmitted + 1; ++i) {
    EXPECT_EQ(r[i].samples, 0) << who[i].first << ": " << r[i].line;
    EXPECT_EQ(r[i].matched, 0) << who[i].first << ": its command writer matched the arm: " << r[i].line;
    // Not authenticated or not admitted to the domain: it does not even learn which endpoints exist. An admitted
    // participant (right CA, domain granted) does learn them — DDS-Security's access control guards data, not the
    // discovery metadata shared among a domain's members — but its endpoints on them are refused (below).
    if (i < kAdmitted) {
      EXPECT_EQ(r[i].endpoints, 0) << who[i].first << " discovered the deployment's endpoints: " << r[i].line;
    }
    std::cout << "[secure] " << who[i].first << ": " << r[i].line << r[i].rebuilds << '\n';
  }
  const ProbeResult& nosy = r[kAdmitted];
  EXPECT_NE(nosy.line.find("reader:"), std::string::npos) << "reading the arm's state was not refused: " << nosy.line;
  EXPECT_NE(nosy.line.find("writer:"), std::string::npos) << "commanding the arm was not refused: " << nosy.line;
  const ProbeResult& own = r[kAdmitted + 1];
  EXPECT_EQ(own.matched, 0) << own.line;
  EXPECT_NE(own.line.find("writer:"), std::string::npos) << "the arm's identity may not publish its command: " << own.line;
  std::cout << "[secure] arm_left's own identity: " << own.line << own.rebuilds << '\n';
  const ProbeResult& view = r.back();
  EXPECT_GT(view.samples, 100) << "the deployment's own read-only identity must see the arm: " << view.line
                               << "\n  what the arm's own permissions' probe discovered and this one did not: "
                               << ::testing::PrintToString(missing(own.seen, view.seen))
                               << "\n  and the other way round: " << ::testing::PrintToString(missing(view.seen, own.seen))
                               << "\n  what it logged: " << vendor_lines(probes.back()->output())
                               << "\n  the vendor's messages in the deployment's output: " << vendor_lines(launch.output());
  if (view.line.find(" rewired=0 ") == std::string::npos)  // the vendor lost a pair and the probe recovered
    std::cout << "[secure] the view probe built its participant again (the secure pair stall, docs/security.md)\n";
  EXPECT_LE(view.matched, 0) << "the view identity commanded the arm: " << view.line;
  std::cout << "[secure] view identity: " << view.line << view.rebuilds << '\n';
}

// The diagnosis the planner and the probe print when they rebuild (Participant::unfinished_handshakes): a peer
// frozen (SIGSTOP) between being discovered and finishing its handshake is listed (by its GUID prefix: names are
// not announced in clear text) once it has been pending long enough; a finished handshake and a participant without
// an identity (no handshake at all) are not.
// The freeze races the handshake (it takes milliseconds): a peer that finished first is replaced, at most 20 times.
// Cyclone DDS reports no handshakes: there the call says nothing (asserted too).
TEST_P(Secure, APeerFrozenMidHandshakeIsListedAndAFinishedOneIsNot) {
  issue("ks");
  auto me = duet::mw::Participant::create(as(enclave("ks", "planner")));
  const auto probe = [&](const std::string& enclave_dir) {
    return std::make_unique<ChildProcess>(std::vector<std::string>{"/usr/bin/env", "DUET_SHARED_MEMORY=0",
        binary_path("tests/integration/duet_secure_probe"), GetParam(), std::to_string(domain()), enclave_dir});
  };
  const auto pending = [&](std::int64_t older_than_ns) { return me->unfinished_handshakes(older_than_ns).size(); };
  // A plain participant and a peer that finishes (the view identity, whose reader of the arm's state it may have).
  auto plain = probe("-");
  auto view = probe(enclave("ks", "view"));
  const auto view_seen = [&] {
    for (const auto& e : me->endpoints())
      if (e.topic == "duet/assist/arm_left/state" && !e.is_writer) return true;
    return false;
  };
  ASSERT_TRUE(await(view_seen, 20, *view)) << "the finished peer's reader was never discovered";
  EXPECT_TRUE(me->unfinished_handshakes(0).empty()) << ::testing::PrintToString(me->unfinished_handshakes(0));
  if (GetParam() == "cyclonedds") return;
  // A peer frozen while its handshake is pending.
  int tries = 0;
  bool frozen = false;
  std::unique_ptr<ChildProcess> arm;
  while (!frozen && tries++ < 20) {
    arm = probe(enclave("ks", "arm_left"));
    for (auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10); std::chrono::steady_clock::now() < until;)
      if (pending(0) > 0) {
        arm->send_signal(SIGSTOP);
        frozen = pending(0) == 1;  // still pending once stopped: the handshake did not finish first
        break;
      }
    if (!frozen) arm.reset();
  }
  ASSERT_TRUE(frozen) << "no handshake with the peer was ever seen pending in " << tries << " tries";
  await([&] { return pending(2'000'000'000) > 0; }, 10, *plain);
  const auto all = me->unfinished_handshakes(0);
  EXPECT_EQ(pending(2'000'000'000), 1u) << "the frozen peer, 2 s on: " << ::testing::PrintToString(all);
  EXPECT_EQ(all.size(), 1u) << "only the frozen peer: " << ::testing::PrintToString(all);
  ASSERT_FALSE(all.empty());
  EXPECT_EQ(all[0].rfind("participant ", 0), 0u) << all[0];
  std::cerr << "[secure] frozen after " << tries << " tries: " << ::testing::PrintToString(all) << "\n";
  arm->send_signal(SIGCONT);
}

TEST_P(Secure, LaunchRefusesMissingExpiredForeignAndMixedSetups) {
  issue("ks");
  // A domain the keystore was not issued for.
  auto args = launch_args();
  args[6] = "201";
  auto r = run_process(args, "", 60);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("does not cover DDS domain 201"), std::string::npos) << r.err;
  // A keystore with no enclaves for it.
  args = launch_args();
  args.back() = (root_ / "empty").string();
  r = run_process(args, "", 60);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("ca.cert.pem: cannot read (run `duet keys init`"), std::string::npos) << r.err;  // not even a CA
  // The original deployment mixes vendors (its planner runs Fast DDS): a secure launch of it is refused with the reason.
  r = run_process({binary_path("tools/duet/duet"), "launch", source_path("deployments/assist_reach.yaml"), "--all-hosts",
                   "--keystore", (root_ / "ks").string()}, "", 60);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("a secure deployment uses one DDS vendor"), std::string::npos) << r.err;
  // An identity from another CA planted in the enclave is named before anything starts.
  issue("other_ca");
  const fs::path arm = root_ / "ks" / "enclaves" / kGroup / "arm_left";
  fs::copy_file(enclave("other_ca", "arm_left") + "/cert.pem", arm / "cert.pem", fs::copy_options::overwrite_existing);
  r = run_process(launch_args(), "", 60);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("arm_left"), std::string::npos) << r.err;
  // The hostile pass: a whole enclave of another keystore (consistent with its own copies of its CA), and a key.pem
  // copied from another enclave, passed `keys check` and the launch's own check.
  issue("ks");
  for (const char* f : {"cert.pem", "key.pem", "identity_ca.cert.pem", "permissions_ca.cert.pem", "governance.p7s", "permissions.p7s"})
    fs::copy_file(enclave("other_ca", "arm_left") + "/" + f, arm / f, fs::copy_options::overwrite_existing);
  const std::vector<std::string> check = {binary_path("tools/duet/duet"), "keys", "check", (root_ / "ks").string(), source_path(kDeployment),
                                          "--domain", std::to_string(domain())};
  r = run_process(check, "", 60);
  EXPECT_NE(r.exit_code, 0) << r.out;
  EXPECT_NE(r.err.find("not the keystore's CA"), std::string::npos) << r.err;
  r = run_process(launch_args(), "", 60);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("not the keystore's CA"), std::string::npos) << r.err;
  issue("ks");
  fs::copy_file(enclave("ks", "arm_right") + "/key.pem", arm / "key.pem", fs::copy_options::overwrite_existing);
  r = run_process(check, "", 60);
  EXPECT_NE(r.exit_code, 0) << r.out;
  EXPECT_NE(r.err.find("key.pem: not the private key of cert.pem"), std::string::npos) << r.err;
  issue("ks");
  EXPECT_EQ(run_process(check, "", 60).exit_code, 0);
}

INSTANTIATE_TEST_SUITE_P(Vendors, Secure, ::testing::Values("cyclonedds", "fastdds"),
                         [](const auto& i) { return i.param; });
