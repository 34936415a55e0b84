// SPDX-License-Identifier: Apache-2.0
// `duet record` / `duet replay` / `duet bag` end to end, with real processes over DDS on loopback:
//  - every sample a publisher sent is in the recording, bit-exact (publishers in their own processes, the
//    recorder on the same or the other vendor);
//  - the official MCAP reader (@mcap/core) reads the file and Foxglove's omgidl deserializer decodes every
//    message to the values that were sent;
//  - record → replay → record gives identical payloads, with inter-arrival times within a stated tolerance;
//  - a recorder killed with kill -9 leaves a file readable up to its last chunk (≤ 1 s lost), `duet bag recover`
//    completes it, and the official reader then reads it;
//  - a running deployment (every component at 1 kHz) is recorded with 0 samples lost after discovery;
//  - a replayed topic stands in for a live component: a recorded person drives the mobile_pouring planner.
// Domains 67-75, 86-87.
#include <gtest/gtest.h>

#include <poll.h>
#include <pty.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "../../libs/middleware/test/canonical_samples.hpp"
#include "duet/bag/mcap_reader.hpp"
#include "duet/bag/mcap_writer.hpp"
#include "duet/mw/cdr.hpp"
#include "duet/mw/cdr_size.hpp"
#include "duet/mw/introspection.hpp"
#include "duet/mw/participant.hpp"
#include "duet/testing/paths.hpp"
#include "duet/testing/process.hpp"

namespace {

using duet::testing::binary_path;
using duet::testing::ChildProcess;
using duet::testing::run_process;
using duet::testing::source_path;

std::string temp_dir(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / ("duet_rr_" + name + "_" + std::to_string(getpid()));
  std::filesystem::create_directories(d);
  return d.string();
}

std::vector<std::string> peer_pub(const std::string& backend, int domain, const std::string& topic, const std::string& type,
                                  int count, int period_us) {
  return {binary_path("libs/middleware/duet_mw_peer"), "pub", "--backend", backend, "--domain", std::to_string(domain),
          "--topic", topic, "--type", type, "--count", std::to_string(count), "--period-us", std::to_string(period_us),
          "--qos", "reliable", "--start-on-signal", "1", "--interface", "lo", "--timeout-s", "60"};
}

std::vector<std::string> record_cmd(const std::string& backend, int domain, const std::string& file,
                                    std::vector<std::string> extra = {}, bool loopback = true) {
  std::vector<std::string> v = {binary_path("tools/duet/duet"), "record", "-a", "-o", file, "--backend", backend,
                                "--domain", std::to_string(domain), "--status-period", "0.5"};
  if (loopback) v.insert(v.end(), {"--interface", "lo"});
  v.insert(v.end(), extra.begin(), extra.end());
  return v;
}

// Waits until the recorder's status line shows at least `n` messages on `topic`.
bool wait_for_count(ChildProcess& rec, const std::string& topic, std::uint64_t n, double timeout_s) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  const std::string key = " | " + topic + " ";
  while (std::chrono::steady_clock::now() < end) {
    rec.wait_for_output("\x01never\x01", 0.2);  // reads what the recorder printed meanwhile
    const std::string& out = rec.output();
    const auto at = out.rfind(key);
    if (at != std::string::npos && std::stoull(out.substr(at + key.size())) >= n) return true;
  }
  return false;
}

struct Recorded {
  std::string topic;
  std::uint64_t log_time;
  std::uint64_t publish_time;  // the writer's source timestamp
  std::vector<std::uint8_t> bytes;
};

std::vector<Recorded> read_all(const std::string& file, duet::bag::ScanResult* result = nullptr) {
  std::map<std::uint16_t, std::string> topics;
  std::vector<Recorded> v;
  const auto r = duet::bag::scan_mcap(file, {nullptr, [&](const duet::bag::Channel& c) { topics[c.id] = c.topic; },
                                             [&](const duet::bag::Message& m) {
                                               v.push_back({topics[m.channel_id], m.log_time, m.publish_time,
                                                            std::vector<std::uint8_t>(m.data, m.data + m.size)});
                                               return true;
                                             }});
  if (result) *result = r;
  return v;
}

// Dump of the canonical sample of `topic`'s type for the sample's own Header.seq, and of the recorded bytes.
template <typename T>
void expect_canonical(const std::vector<Recorded>& all, const std::string& topic, T (*make)(std::uint64_t), int count) {
  std::map<std::uint64_t, int> seen;
  for (const Recorded& r : all) {
    if (r.topic != topic) continue;
    T v;
    ASSERT_EQ(duet::mw::cdr_decode(r.bytes.data(), r.bytes.size(), v), "") << topic;
    // Values, bit for bit. (Not the raw bytes: Fast DDS 2.9 leaves CDR padding bytes uninitialised — they carry
    // leftovers of earlier samples — so only Cyclone's bytes equal cdr_encode's zero-padded ones.)
    ASSERT_EQ(duet::mw::dump(v), duet::mw::dump(make(v.header.seq))) << topic << " seq " << v.header.seq;
    ++seen[v.header.seq];
  }
  EXPECT_EQ(seen.size(), static_cast<std::size_t>(count)) << topic;
  for (int s = 1; s <= count; ++s) EXPECT_EQ(seen[static_cast<std::uint64_t>(s)], 1) << topic << " seq " << s;
}

// The bytes re-encoded by Duet's codec: the same values with zero padding.
std::vector<std::uint8_t> canonical(const std::vector<std::uint8_t>& bytes, const std::string& topic) {
  std::vector<std::uint8_t> out;
  duet::mw::with_type(topic == "duet/test/rr_state" ? duet::mw::TypeId::kKinematicState : duet::mw::TypeId::kTaskStatus,
                      [&]<typename T>() {
                        T v;
                        if (duet::mw::cdr_decode(bytes.data(), bytes.size(), v).empty()) duet::mw::cdr_encode(v, out);
                      });
  return out;
}

struct Case {
  const char* name;
  const char* publisher;  // vendor of the publishers
  const char* recorder;   // vendor of the recorder (and of the replay)
  int domain;
};

class RecordReplay : public ::testing::TestWithParam<Case> {};

// Records two publishers (2 kHz states, 200 Hz task status) and returns the file.
std::string record_canonical(const Case& c, const std::string& dir, const std::string& name) {
  const std::string file = dir + "/" + name + ".mcap";
  ChildProcess rec(record_cmd(c.recorder, c.domain, file));
  ChildProcess a(peer_pub(c.publisher, c.domain, "duet/test/rr_state", "KinematicState", 4000, 500));
  ChildProcess b(peer_pub(c.publisher, c.domain, "duet/test/rr_status", "TaskStatus", 400, 5000));
  EXPECT_TRUE(a.wait_for_output("MATCHED", 30)) << a.output();
  EXPECT_TRUE(b.wait_for_output("MATCHED", 30)) << b.output();
  EXPECT_TRUE(rec.wait_for_output("record: matched duet/test/rr_state", 30)) << rec.output();
  EXPECT_TRUE(rec.wait_for_output("record: matched duet/test/rr_status", 30)) << rec.output();
  a.send_signal(SIGUSR1);
  b.send_signal(SIGUSR1);
  EXPECT_TRUE(a.wait_for_output("SENT", 60)) << a.output();
  EXPECT_TRUE(b.wait_for_output("SENT", 60)) << b.output();
  // Everything sent is acknowledged (reliable) once the recorder's status shows it: wait for the count.
  EXPECT_TRUE(rec.wait_for_output("duet/test/rr_state 4000 msgs", 30)) << rec.output().substr(rec.output().size() > 3000 ? rec.output().size() - 3000 : 0);
  EXPECT_TRUE(rec.wait_for_output("duet/test/rr_status 400 msgs", 30)) << rec.output();
  rec.send_signal(SIGINT);
  EXPECT_EQ(rec.wait(30), 0) << rec.output();
  EXPECT_NE(rec.output().find("lost 0"), std::string::npos) << rec.output();
  return file;
}

TEST_P(RecordReplay, EverySampleIsRecordedBitExactlyAndFoxgloveDecodesThem) {
  const Case c = GetParam();
  const std::string dir = temp_dir(c.name);
  const std::string file = record_canonical(c, dir, "first");
  duet::bag::ScanResult scan;
  const auto all = read_all(file, &scan);
  EXPECT_TRUE(scan.complete) << scan.stopped;
  expect_canonical(all, "duet/test/rr_state", duet::mw::test::kinematic_state, 4000);
  expect_canonical(all, "duet/test/rr_status", duet::mw::test::task_status, 400);

  // The official reader and decoder: same values, message by message.
  const auto js = run_process({"node", source_path("tests/js/verify_mcap.mjs"), file}, "", 120);
  ASSERT_EQ(js.exit_code, 0) << js.err.substr(0, 2000);
  std::istringstream lines(js.out);
  std::string line;
  std::size_t i = 0, checked = 0;
  while (std::getline(lines, line)) {
    ASSERT_LT(i, all.size());
    const auto tab = line.find('\t');
    ASSERT_NE(tab, std::string::npos);
    EXPECT_EQ(line.substr(0, tab), all[i].topic);
    duet::mw::TypeId id = all[i].topic == "duet/test/rr_state" ? duet::mw::TypeId::kKinematicState : duet::mw::TypeId::kTaskStatus;
    duet::mw::with_type(id, [&]<typename T>() {
      T v;
      ASSERT_EQ(duet::mw::cdr_decode(all[i].bytes.data(), all[i].bytes.size(), v), "");
      ASSERT_EQ(line.substr(tab + 1), duet::mw::dump(v)) << "message " << i;
    });
    ++i, ++checked;
  }
  EXPECT_EQ(checked, all.size());

  // `duet bag info` and `export` agree with the file.
  const auto info = run_process({binary_path("tools/duet/duet"), "bag", "info", file});
  ASSERT_EQ(info.exit_code, 0) << info.err;
  EXPECT_NE(info.out.find("complete, indexed"), std::string::npos) << info.out;
  EXPECT_NE(info.out.find("duet/test/rr_state"), std::string::npos) << info.out;
  const auto exp = run_process({binary_path("tools/duet/duet"), "bag", "export", file, "--topics", "duet/test/rr_status"});
  ASSERT_EQ(exp.exit_code, 0) << exp.err;
  EXPECT_EQ(std::count(exp.out.begin(), exp.out.end(), '\n'), 400);
  EXPECT_NE(exp.out.find("\"phase\":"), std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST_P(RecordReplay, ReplayOfARecordingRecordsToIdenticalPayloadsOnTime) {
  const Case c = GetParam();
  const std::string dir = temp_dir(std::string(c.name) + "_replay");
  const std::string first = record_canonical(c, dir, "first");
  const std::string second = dir + "/second.mcap";
  // Replay on the recorder's vendor into a recorder on the publishers' vendor, on another domain.
  ChildProcess rec(record_cmd(c.publisher, c.domain + 4, second));
  const auto rep = run_process({binary_path("tools/duet/duet"), "replay", first, "--backend", c.recorder, "--domain",
                                std::to_string(c.domain + 4), "--interface", "lo", "--wait-for-readers", "20", "--no-keys"},
                               "", 120);
  ASSERT_EQ(rep.exit_code, 0) << rep.out << rep.err;
  EXPECT_NE(rep.out.find("replayed 4400 messages"), std::string::npos) << rep.out;
  EXPECT_TRUE(rec.wait_for_output("duet/test/rr_state 4000 msgs", 30)) << rec.output();
  EXPECT_TRUE(rec.wait_for_output("duet/test/rr_status 400 msgs", 30)) << rec.output();
  rec.send_signal(SIGINT);
  ASSERT_EQ(rec.wait(30), 0) << rec.output();
  const auto a = read_all(first), b = read_all(second);
  // Payloads: the same messages, topic by topic, in the same order.
  std::map<std::string, std::vector<const Recorded*>> x, y;
  for (const auto& r : a) x[r.topic].push_back(&r);
  for (const auto& r : b) y[r.topic].push_back(&r);
  ASSERT_EQ(x.size(), 2u);
  std::vector<double> sent_ms, arrived_ms;  // against the recording's log time, offset by an unknown constant
  for (const auto& [topic, xs] : x) {
    const auto& ys = y[topic];
    ASSERT_EQ(xs.size(), ys.size()) << topic;
    for (std::size_t i = 0; i < xs.size(); ++i) {
      // Fast DDS replays the recorded bytes as they are; Cyclone DDS 0.10 (no public raw write) re-encodes them,
      // which zeroes padding that Fast DDS had left uninitialised: compare exactly, or modulo padding.
      if (std::string(c.recorder) == "fastdds") ASSERT_EQ(xs[i]->bytes, ys[i]->bytes) << topic << " message " << i;
      else ASSERT_EQ(canonical(xs[i]->bytes, topic), ys[i]->bytes) << topic << " message " << i;
      sent_ms.push_back(static_cast<double>(static_cast<std::int64_t>(ys[i]->publish_time - xs[i]->log_time)) * 1e-6);
      arrived_ms.push_back(static_cast<double>(static_cast<std::int64_t>(ys[i]->log_time - xs[i]->log_time)) * 1e-6);
    }
  }
  // Timing, message by message: how late the player wrote each (the re-recording's source timestamps) and how
  // late it arrived (its receive time), both against the schedule — the recording's log times — taking the
  // earliest message as on time (the player never writes early: it waits for the due time). Median within
  // 0.25 ms written, 1 ms arrived; 99th percentile within 20 ms: this 2-core VM loses 6-9 % of its CPU time to the
  // host (steal, /proc/stat) in bursts of milliseconds, which no user-space player can make up.
  // (Comparing inter-arrival times instead counts each such burst twice and, for the 200 Hz topic, 5 ms apart,
  // nearly every burst: its median error went past 0.5 ms on a player that was late 0.1 ms at the median.)
  for (auto* v : {&sent_ms, &arrived_ms}) {
    const double on_time = *std::min_element(v->begin(), v->end());
    for (double& d : *v) d -= on_time;
    std::sort(v->begin(), v->end());
  }
  const auto pct = [](const std::vector<double>& v, double p) { return v[std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size())))]; };
  std::printf("%s: written late p50 %.3f ms, p99 %.3f ms, max %.3f ms; arrived late p50 %.3f ms, p99 %.3f ms, max %.3f ms\n", c.name,
              pct(sent_ms, 0.5), pct(sent_ms, 0.99), sent_ms.back(), pct(arrived_ms, 0.5), pct(arrived_ms, 0.99), arrived_ms.back());
  EXPECT_LT(pct(sent_ms, 0.5), 0.25);
  EXPECT_LT(pct(sent_ms, 0.99), 20.0);
  EXPECT_LT(pct(arrived_ms, 0.5), 1.0);
  EXPECT_LT(pct(arrived_ms, 0.99), 20.0);
  std::filesystem::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Vendors, RecordReplay,
                         ::testing::Values(Case{"fastdds_to_cyclonedds", "fastdds", "cyclonedds", 67},
                                           Case{"cyclonedds_to_fastdds", "cyclonedds", "fastdds", 68}),
                         [](const auto& i) { return std::string(i.param.name); });

TEST(RecordCrash, KillDashNineLosesAtMostTheLastSecondAndRecoverCompletesTheFile) {
  const std::string dir = temp_dir("crash");
  const std::string file = dir + "/crash.mcap";
  ChildProcess rec(record_cmd("cyclonedds", 73, file, {"--flush-period", "0.5"}));
  ChildProcess pub({binary_path("libs/middleware/duet_mw_peer"), "pub", "--backend", "fastdds", "--domain", "73", "--topic",
                    "duet/test/crash", "--type", "KinematicState", "--count", "1000000", "--period-us", "1000", "--qos",
                    "reliable", "--interface", "lo", "--timeout-s", "60"});
  ASSERT_TRUE(rec.wait_for_output("record: matched duet/test/crash", 30)) << rec.output();
  ASSERT_TRUE(wait_for_count(rec, "duet/test/crash", 2000, 30)) << rec.output();
  rec.send_signal(SIGKILL);
  const auto killed_at = std::chrono::system_clock::now();
  rec.wait(10);
  duet::bag::ScanResult scan;
  const auto got = read_all(file, &scan);
  EXPECT_FALSE(scan.complete);
  ASSERT_GT(got.size(), 500u) << scan.stopped;
  const auto killed_ns = static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(killed_at.time_since_epoch()).count());
  EXPECT_LT(static_cast<double>(killed_ns - got.back().log_time) * 1e-9, 1.0) << "more than the last second was lost";
  // Messages are consecutive from the first: nothing inside the readable part is missing.
  for (std::size_t i = 1; i < got.size(); ++i) {
    std::uint64_t s0, s1;
    duet::mw::KinematicState a, b;
    ASSERT_EQ(duet::mw::cdr_decode(got[i - 1].bytes.data(), got[i - 1].bytes.size(), a), "");
    ASSERT_EQ(duet::mw::cdr_decode(got[i].bytes.data(), got[i].bytes.size(), b), "");
    s0 = a.header.seq, s1 = b.header.seq;
    ASSERT_EQ(s1, s0 + 1) << "message " << i;
  }
  const auto info = run_process({binary_path("tools/duet/duet"), "bag", "info", file});
  EXPECT_NE(info.out.find("INCOMPLETE"), std::string::npos) << info.out;
  const std::string fixed = dir + "/fixed.mcap";
  const auto r = run_process({binary_path("tools/duet/duet"), "bag", "recover", file, "-o", fixed});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("recovered " + std::to_string(got.size()) + " messages"), std::string::npos) << r.out;
  duet::bag::ScanResult scan2;
  EXPECT_EQ(read_all(fixed, &scan2).size(), got.size());
  EXPECT_TRUE(scan2.complete);
  const auto js = run_process({"node", source_path("tests/js/verify_mcap.mjs"), fixed}, "", 120);
  EXPECT_EQ(js.exit_code, 0) << js.err.substr(0, 2000);
  EXPECT_EQ(static_cast<std::size_t>(std::count(js.out.begin(), js.out.end(), '\n')), got.size());
  // The unfinished file is refused by the indexed reader — what recover is for.
  EXPECT_NE(run_process({"node", source_path("tests/js/verify_mcap.mjs"), file}, "", 60).exit_code, 0);
  std::filesystem::remove_all(dir);
}

TEST(RecordDeployment, EveryComponentAtFullRateIsRecordedWithoutLoss) {
  const std::string dir = temp_dir("deployment");
  const std::string file = dir + "/assist.mcap";
  ChildProcess rec(record_cmd("fastdds", 74, file, {"--compression", "lz4"}, false));  // components use the default interface
  std::ifstream in(source_path("deployments/assist_components.yaml"));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto d = text.find("domain: ");
  ASSERT_NE(d, std::string::npos);
  text.replace(d, text.find_first_of(",}", d) - d, "domain: 74");
  std::size_t at;
  while ((at = text.find("../config/")) != std::string::npos) text.replace(at, 10, source_path("config/"));
  std::ofstream(dir + "/deployment.yaml") << text;
  const auto launch = run_process({binary_path("tools/duet/duet"), "launch", dir + "/deployment.yaml", "--all-hosts",
                                   "--duration", "6"}, "", 120);
  ASSERT_EQ(launch.exit_code, 0) << launch.out << launch.err;
  rec.send_signal(SIGINT);
  ASSERT_EQ(rec.wait(30), 0) << rec.output();
  const auto info = run_process({binary_path("tools/duet/duet"), "bag", "info", file});
  ASSERT_EQ(info.exit_code, 0) << info.err;
  // Per topic: Header.seq has no gap from the first recorded sample on (samples published before the recorder
  // had discovered a new writer are not "sent to" it; the first recorded seq shows how many).
  std::map<std::string, std::vector<std::uint64_t>> seqs;
  for (const Recorded& r : read_all(file)) {
    if (r.topic.find("/state") == std::string::npos || r.topic.find("/human/") != std::string::npos) continue;  // KinematicState
    duet::mw::KinematicState s;
    ASSERT_EQ(duet::mw::cdr_decode(r.bytes.data(), r.bytes.size(), s), "") << r.topic;
    seqs[r.topic].push_back(s.header.seq);
  }
  EXPECT_EQ(seqs.size(), 4u) << info.out;  // base, torso, two arms
  for (const auto& [topic, v] : seqs) {
    // At least a second of each 1 kHz component (start-up under load eats into the 6 s), and no gap.
    ASSERT_GT(v.size(), 1000u) << topic << "\n" << info.out;
    for (std::size_t i = 1; i < v.size(); ++i) ASSERT_EQ(v[i], v[i - 1] + 1) << topic << " at " << i;
    std::printf("%s: %zu samples, seq %llu..%llu, 0 lost\n", topic.c_str(), v.size(), static_cast<unsigned long long>(v.front()),
                static_cast<unsigned long long>(v.back()));
  }
  std::filesystem::remove_all(dir);
}

// Issue #11, class 1: recording never disturbs what it records. With a Cyclone DDS recorder on the domain, the
// Fast DDS planner of kuka_setpoint used to abort in Fast DDS's statistics module (OutputTrafficManager.hpp:87)
// as soon as the recorder's reader of the command topic matched; see cyclone_backend.cpp (AllowMulticast). Here a
// Cyclone recorder and a Fast DDS recorder record every topic of the mixed-vendor deployment (arm on Cyclone,
// planner on Fast DDS) while its task completes; every topic is in both recordings and the planner's status,
// numbered per published sample (class 10), has no gap. Domain 86.
TEST(RecordDoesNotDisturb, BothVendorsRecordersRecordAMixedDeploymentWhileItsTaskCompletes) {
  const std::string dir = temp_dir("no_disturb");
  // kuka_setpoint with a 5 s hold after the set-point: a Fast DDS participant that missed the initial
  // announcements of another is found at the next periodic one (3 s in Fast DDS 2.9) — the plain task (~2.5 s) could
  // end before the Fast DDS recorder ever saw the planner (1 clean-clone CI run in 3).
  std::ifstream task_in(source_path("config/tasks/kuka_setpoint.yaml"));
  const std::string task((std::istreambuf_iterator<char>(task_in)), std::istreambuf_iterator<char>());
  std::ofstream(dir + "/task.yaml") << task << "  - name: hold\n    levels:\n      - primitives:\n"
                                    << "          - {variable: arm, hold: true, gain: 3.0}\n    duration_s: 5\n";
  std::ofstream(dir + "/planner.yaml") << "robot_name: kuka\nsubsystems:\n  - {instance: arm}\nrate_hz: 500\ntask: task.yaml\n";
  std::ofstream(dir + "/deployment.yaml")
      << "name: kuka_setpoint_hold\ndds: {domain: 86, backend: cyclonedds}\nhosts:\n  - name: robot\n    components:\n"
      << "      - {kind: arm, config: " << source_path("config/components/kuka_arm.yaml") << "}\n"
      << "      - {kind: planner, config: " << dir << "/planner.yaml, backend: fastdds, after: [arm], restart: \"no\"}\n";
  ChildProcess cyc(record_cmd("cyclonedds", 86, dir + "/cyclone.mcap", {}, false));
  ChildProcess fast(record_cmd("fastdds", 86, dir + "/fast.mcap", {}, false));
  ASSERT_TRUE(cyc.wait_for_output("record: 0.5 s", 30)) << cyc.output();  // both are on the domain, discovering
  ASSERT_TRUE(fast.wait_for_output("record: 0.5 s", 30)) << fast.output();
  const auto launch = run_process({binary_path("tools/duet/duet"), "launch", dir + "/deployment.yaml",
                                   "--all-hosts", "--until-task-done", "--domain", "86"},
                                  "", 120);
  EXPECT_EQ(launch.exit_code, 0) << launch.out << launch.err;
  EXPECT_NE(launch.out.find("task done"), std::string::npos) << launch.out;
  for (ChildProcess* rec : {&cyc, &fast}) {
    rec->send_signal(SIGINT);
    ASSERT_EQ(rec->wait(30), 0) << rec->output();
  }
  for (const char* name : {"cyclone.mcap", "fast.mcap"}) {
    SCOPED_TRACE(name);
    std::map<std::string, std::size_t> count;
    std::vector<std::uint64_t> status_seq;
    for (const Recorded& r : read_all(dir + "/" + name)) {
      ++count[r.topic];
      if (r.topic == "duet/kuka/planner/status") {
        duet::mw::TaskStatus st;
        ASSERT_EQ(duet::mw::cdr_decode(r.bytes.data(), r.bytes.size(), st), "");
        status_seq.push_back(st.header.seq);
      }
    }
    for (const char* topic : {"duet/kuka/arm/state", "duet/kuka/arm/command", "duet/kuka/arm/health",
                              "duet/kuka/planner/status", "duet/kuka/planner/health"})
      EXPECT_GT(count[topic], 0u) << topic;
    EXPECT_GT(count["duet/kuka/arm/command"], 100u);  // the planner commanded for a while, not just once
    ASSERT_GT(status_seq.size(), 2u);
    for (std::size_t i = 1; i < status_seq.size(); ++i) EXPECT_EQ(status_seq[i], status_seq[i - 1] + 1) << "at " << i;
  }
  std::filesystem::remove_all(dir);
}

}  // namespace

namespace {

// A recorded topic stands in for a live component: the person of a recorded session (the human component's
// state, 20 s) drives the mobile_pouring planner, whose deployment here has no human component at all.
TEST(ReplayStandsIn, RecordedPersonDrivesThePlannerOfTheMobilePouringTask) {
  const std::string dir = temp_dir("standin");
  const std::string file = dir + "/person.mcap";
  {
    ChildProcess rec({binary_path("tools/duet/duet"), "record", "-o", file, "duet/chapter4/human/state", "--backend",
                      "cyclonedds", "--domain", "69", "--status-period", "0.5", "--duration", "21"});
    setenv("DUET_DOMAIN", "69", 1);
    setenv("DUET_DDS", "fastdds", 1);
    ChildProcess human({binary_path("components/human_perception/duet_human_perception"),
                        source_path("config/components/mobile_pouring/human.yaml")});
    unsetenv("DUET_DOMAIN");
    unsetenv("DUET_DDS");
    ASSERT_TRUE(rec.wait_for_output("record: matched duet/chapter4/human/state", 30)) << rec.output();
    // ~20 s of the person: standing, stepping back 0.85 m from 6 s on, standing again (10 Hz tracker).
    ASSERT_EQ(rec.wait(60), 0) << rec.output();
  }
  // The deployment without its human component.
  std::ifstream in(source_path("deployments/mobile_pouring.yaml"));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>()), kept;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    if (line.find("kind: human_perception") != std::string::npos) continue;
    const auto h = line.find(", human]");
    if (h != std::string::npos) line.replace(h, 8, "]");
    kept += line + "\n";
  }
  std::size_t at;
  while ((at = kept.find("../config/")) != std::string::npos) kept.replace(at, 10, source_path("config/"));
  std::ofstream(dir + "/no_human.yaml") << kept;
  ChildProcess launch({binary_path("tools/duet/duet"), "launch", dir + "/no_human.yaml", "--all-hosts", "--until-task-done",
                       "--domain", "70"});
  ASSERT_TRUE(launch.wait_for_output("frame of 'human' is missing", 60)) << launch.output();  // waiting for the person
  ChildProcess replay({binary_path("tools/duet/duet"), "replay", file, "--backend", "fastdds", "--domain", "70", "--no-keys"});
  EXPECT_EQ(launch.wait(120), 0) << launch.output();
  EXPECT_NE(launch.output().find("phase 'reaching' done"), std::string::npos) << launch.output();
  EXPECT_NE(launch.output().find("task done"), std::string::npos) << launch.output();
  EXPECT_EQ(replay.wait(60), 0) << replay.output();
  std::filesystem::remove_all(dir);
}

}  // namespace

namespace {

TEST(RecordSplit, SplitByDurationGivesCompleteFilesWithEveryMessage) {
  const std::string dir = temp_dir("split");
  ChildProcess pub({binary_path("libs/middleware/duet_mw_peer"), "pub", "--backend", "cyclonedds", "--domain", "75", "--topic",
                    "duet/test/split", "--type", "KinematicState", "--count", "3000", "--period-us", "1000", "--qos",
                    "reliable", "--interface", "lo", "--start-on-signal", "1", "--timeout-s", "60"});
  ChildProcess rec(record_cmd("cyclonedds", 75, dir + "/run.mcap", {"--split-duration", "1"}));
  ASSERT_TRUE(pub.wait_for_output("MATCHED", 30)) << pub.output();
  ASSERT_TRUE(rec.wait_for_output("record: matched duet/test/split", 30)) << rec.output();
  pub.send_signal(SIGUSR1);
  ASSERT_TRUE(pub.wait_for_output("SENT", 60)) << pub.output();
  ASSERT_TRUE(rec.wait_for_output("duet/test/split 3000 msgs", 30)) << rec.output();
  rec.send_signal(SIGINT);
  ASSERT_EQ(rec.wait(30), 0) << rec.output();
  std::size_t files = 0, messages = 0;
  std::set<std::uint64_t> seqs;
  for (int i = 0; std::filesystem::exists(dir + "/run_" + std::to_string(i) + ".mcap"); ++i) {
    duet::bag::ScanResult scan;
    for (const Recorded& r : read_all(dir + "/run_" + std::to_string(i) + ".mcap", &scan)) {
      duet::mw::KinematicState s;
      ASSERT_EQ(duet::mw::cdr_decode(r.bytes.data(), r.bytes.size(), s), "");
      seqs.insert(s.header.seq);
      ++messages;
    }
    EXPECT_TRUE(scan.complete) << "file " << i << ": " << scan.stopped;
    ++files;
  }
  EXPECT_GE(files, 3u);  // 3 s of data, a new file every second
  EXPECT_EQ(messages, 3000u);
  EXPECT_EQ(seqs.size(), 3000u);
  std::filesystem::remove_all(dir);
}

// Issue #11, class 5: a replay waiting through an hour-long gap of its recording stops at once on SIGINT.
// Domain 87.
TEST(ReplayStops, ASignalDuringALongGapEndsItAtOnce) {
  const std::string dir = temp_dir("gap");
  {
    duet::bag::McapWriter w(dir + "/gap.mcap", {});
    w.add_schema({1, "duet::msg::TaskStatus", "omgidl", "module duet { };"});
    w.add_channel({1, 1, "duet/x/status", "cdr", {{"duet.type", "duet::msg::TaskStatus"}, {"duet.reliability", "reliable"}}});
    std::vector<std::uint8_t> bytes;
    duet::mw::cdr_encode(duet::mw::TaskStatus{}, bytes);
    w.write({1, 1, 1000000000ULL, 1000000000ULL, bytes.data(), bytes.size()});
    w.write({1, 2, 3601000000000ULL, 3601000000000ULL, bytes.data(), bytes.size()});  // one hour later
  }
  duet::mw::ParticipantOptions po;
  po.domain = 87;
  po.interface = "lo";
  auto p = duet::mw::Participant::create(po);
  duet::mw::Subscriber<duet::mw::TaskStatus> sub(*p, "duet/x/status", duet::mw::command_qos());
  ChildProcess replay({binary_path("tools/duet/duet"), "replay", dir + "/gap.mcap", "--backend", "cyclonedds", "--domain", "87",
                       "--interface", "lo", "--no-keys"});
  // The first message has been played: the replay now waits an hour for the second.
  duet::mw::TaskStatus st;
  bool first = false;
  for (int i = 0; i < 300 && !first; ++i) first = sub.wait_for_data(100000000) && sub.take(st);
  ASSERT_TRUE(first) << replay.output();
  replay.send_signal(SIGINT);
  EXPECT_GE(replay.wait(2), 0) << "still waiting for the next message an hour away: " << replay.output();
  std::filesystem::remove_all(dir);
}

TEST(BagCli, BadInputIsRefusedWithTheReason) {
  const std::string duet = binary_path("tools/duet/duet");
  const std::string dir = temp_dir("cli");
  std::ofstream(dir + "/not.mcap") << "this is not a recording";
  {
    duet::bag::McapWriter w(dir + "/good.mcap", {});
    w.add_schema({1, "duet::msg::TaskStatus", "omgidl", "module duet { };"});
    w.add_channel({1, 1, "duet/x/status", "cdr", {}});
    std::vector<std::uint8_t> bytes;
    duet::mw::cdr_encode(duet::mw::TaskStatus{}, bytes);
    for (std::uint32_t i = 0; i < 2000; ++i) w.write({1, i, 1000 + i, 1000 + i, bytes.data(), bytes.size()});
  }
  struct Bad {
    std::vector<std::string> args;
    int code;
    const char* says;
  };
  const std::vector<Bad> cases = {
      {{"record", "-a"}, 2, "-o FILE.mcap is required"},
      {{"record", "-o", dir + "/x.mcap"}, 2, "give -a (all topics), topic names, or --regex"},
      {{"record", "-a", "-o", dir + "/x.mcap", "--compression", "gzip"}, 2, "compression: 'gzip', expected zstd, lz4 or none"},
      {{"record", "-a", "-o", dir + "/x.mcap", "--regex", "(("}, 2, "--regex '(('"},
      {{"record", "-a", "-o", dir + "/x.mcap", "--flush-period", "5"}, 2, "expected (0, 1]"},
      {{"replay"}, 2, "missing FILE.mcap"},
      {{"replay", dir + "/missing.mcap"}, 1, "cannot open"},
      {{"replay", dir + "/not.mcap"}, 1, "not an MCAP file"},
      {{"replay", dir + "/not.mcap", "--rate", "0"}, 2, "--rate 0, expected (0, 1000]"},
      {{"replay", dir + "/not.mcap", "--remap", "nothing"}, 2, "expected FROM:=TO"},
      {{"bag", "info", dir + "/not.mcap"}, 1, "not an MCAP file"},
      {{"bag", "frobnicate", dir + "/not.mcap"}, 2, "unknown bag verb 'frobnicate'"},
      {{"bag", "recover", dir + "/not.mcap", "-o", dir + "/not.mcap"}, 2, "the output must be another file"},
      // Issue #11, classes 9 and 10: a directory is named as such; a write that fails is an error.
      {{"bag", "info", dir}, 1, "is a directory, expected an MCAP file"},
      {{"replay", dir}, 1, "is a directory, expected an MCAP file"},
      {{"bag", "export", dir + "/good.mcap", "-o", "/dev/full"}, 1, "/dev/full: write failed after 2000 messages"},
  };
  for (const Bad& b : cases) {
    std::vector<std::string> argv = {duet};
    argv.insert(argv.end(), b.args.begin(), b.args.end());
    const auto r = run_process(argv, "", 30);
    EXPECT_EQ(r.exit_code, b.code) << b.args[0] << " " << (b.args.size() > 1 ? b.args[1] : "") << "\n" << r.err;
    EXPECT_NE(r.err.find(b.says), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one line: " << r.err;
  }
  std::filesystem::remove_all(dir);
}

}  // namespace

namespace {

// Reads from the pty until `text` appears (or the timeout); returns everything read.
bool pty_wait(int fd, std::string& seen, const std::string& text, double timeout_s) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (seen.find(text) == std::string::npos) {
    if (std::chrono::steady_clock::now() > end) return false;
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 50) <= 0) continue;
    char buf[512];
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n <= 0) return seen.find(text) != std::string::npos;
    seen.append(buf, static_cast<std::size_t>(n));
  }
  return true;
}

// On a terminal, replay takes keys: space pauses and resumes, s steps one message while paused, q quits.
TEST(ReplayKeys, SpacePausesAndResumesQQuitsOnATerminal) {
  const std::string dir = temp_dir("keys");
  const std::string file = dir + "/slow.mcap";
  {  // 3 s of 1 kHz states.
    ChildProcess rec(record_cmd("cyclonedds", 75, file, {"--duration", "4"}));
    ChildProcess pub({binary_path("libs/middleware/duet_mw_peer"), "pub", "--backend", "cyclonedds", "--domain", "75", "--topic",
                      "duet/test/keys", "--type", "KinematicState", "--count", "3000", "--period-us", "1000", "--qos",
                      "reliable", "--interface", "lo", "--timeout-s", "60"});
    ASSERT_EQ(rec.wait(60), 0) << rec.output();
  }
  int fd = -1;
  const pid_t pid = ::forkpty(&fd, nullptr, nullptr, nullptr);
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const std::string duet = binary_path("tools/duet/duet");
    ::execl(duet.c_str(), duet.c_str(), "replay", file.c_str(), "--backend", "cyclonedds", "--domain", "75", "--interface", "lo",
            "--wait-for-readers", "0", "--rate", "0.5", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  std::string seen;
  EXPECT_TRUE(pty_wait(fd, seen, "keys", 20)) << seen;
  ASSERT_EQ(::write(fd, " ", 1), 1);
  EXPECT_TRUE(pty_wait(fd, seen, "replay: paused", 10)) << seen;
  ASSERT_EQ(::write(fd, "s", 1), 1);
  ASSERT_EQ(::write(fd, " ", 1), 1);
  EXPECT_TRUE(pty_wait(fd, seen, "replay: resumed", 10)) << seen;
  ASSERT_EQ(::write(fd, "q", 1), 1);
  EXPECT_TRUE(pty_wait(fd, seen, "replayed", 20)) << seen;
  int status = 0;
  ::waitpid(pid, &status, 0);
  ::close(fd);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << seen;
  // Quit early: fewer messages than the recording holds (6 s at rate 0.5).
  const auto at = seen.find("replayed ");
  ASSERT_NE(at, std::string::npos);
  EXPECT_LT(std::stoul(seen.substr(at + 9)), read_all(file).size()) << seen;
  std::filesystem::remove_all(dir);
}

}  // namespace
