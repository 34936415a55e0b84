// SPDX-License-Identifier: Apache-2.0
// duet_natnet_emulator CONFIG.yaml — an OptiTrack Motive server: a scripted person (the sim human's walk and hand
// circle, in the tracker frame) streamed as NatNet 3.x/4.x NAT_FRAMEOFDATA at 100–240 Hz, rigid bodies hand /
// wrist / elbow; multicast to 239.255.42.99, or unicast to the client that sent NAT_CONNECT to the command port
// (answered with NAT_SERVERINFO); knobs for a dropout (no frames) and occlusion (the hand's tracking-valid bit
// cleared). Health on DDS like a component.
#include <netinet/in.h>
#include <sys/socket.h>

#include <cmath>
#include <iostream>
#include <optional>

#include "duet/cfg/yaml_proto.hpp"
#include "duet/config/emulators.pb.h"
#include "duet/dev/natnet.hpp"
#include "duet/dev/udp_socket.hpp"
#include "duet/dq/dual_quaternion.hpp"
#include "duet/error.hpp"
#include "emulator_main.hpp"
#include "duet/mw/participant.hpp"
#include "duet/rt/clock.hpp"
#include "duet/rt/dds_settings.hpp"
#include "duet/rt/health_reporter.hpp"
#include "duet/rt/log.hpp"
#include "duet/rt/periodic_loop.hpp"
#include "duet/mw/topics.hpp"
#include "human_core.hpp"

namespace duet::emulators {
namespace {

namespace nn = dev::natnet;

config::NatNetEmulatorConfig load(const std::string& path) {
  config::NatNetEmulatorConfig c;
  cfg::load_yaml_file(path, c);
  if (c.instance().empty()) c.set_instance("motive");
  DUET_THROW_UNLESS(ConfigError, !c.robot_name().empty(), path, ": robot_name: missing");
  if (c.version_size() == 0) c.add_version(4), c.add_version(1);
  DUET_THROW_UNLESS(ConfigError, c.version_size() == 2 && (c.version(0) == 3 || c.version(0) == 4) && c.version(1) >= 0 &&
                                     c.version(1) <= 9,
                    path, ": version: expected [3|4, minor]");
  if (c.rate_hz() == 0) c.set_rate_hz(120);
  DUET_THROW_UNLESS(ConfigError, c.rate_hz() >= 100 && c.rate_hz() <= 240, path, ": rate_hz: ", c.rate_hz(), ", expected 100..240");
  if (c.bind().empty()) c.set_bind("127.0.0.1");
  if (c.command_port() == 0) c.set_command_port(nn::kDefaultCommandPort);
  if (c.data_port() == 0) c.set_data_port(nn::kDefaultDataPort);
  DUET_THROW_UNLESS(ConfigError, c.command_port() <= 65535 && c.data_port() <= 65535, path, ": ports: expected 1..65535");
  if (c.multicast_group().empty()) c.set_multicast_group(nn::kDefaultMulticastGroup);
  if (c.hand_id() == 0) c.set_hand_id(1);
  if (c.wrist_id() == 0) c.set_wrist_id(2);
  if (c.elbow_id() == 0) c.set_elbow_id(3);
  for (const double v : {c.dropout_at_s(), c.dropout_for_s(), c.occlusion_at_s(), c.occlusion_for_s()})
    DUET_THROW_UNLESS(ConfigError, std::isfinite(v) && v >= 0, path, ": dropout_*/occlusion_* times: expected >= 0 s");
  return c;
}

bool within(double t, double at, double length) { return at > 0 && t >= at && (length == 0 || t < at + length); }

nn::RigidBody body(std::int32_t id, const mw::DualQuaternion& x, bool valid) {
  const dq::DualQuaternion d = x.to_dq();
  const dq::Quaternion p = dq::translation(d);
  nn::RigidBody b;
  b.id = id;
  b.x = static_cast<float>(p.x), b.y = static_cast<float>(p.y), b.z = static_cast<float>(p.z);
  b.qw = static_cast<float>(d.p.w), b.qx = static_cast<float>(d.p.x), b.qy = static_cast<float>(d.p.y), b.qz = static_cast<float>(d.p.z);
  b.mean_error = 0.0003f;
  b.tracking_valid = valid;
  return b;
}

int run(const std::string& path) {
  auto& stop = rt::install_stop_signals();
  const config::NatNetEmulatorConfig c = load(path);
  const nn::Version version{static_cast<std::uint8_t>(c.version(0)), static_cast<std::uint8_t>(c.version(1))};
  // The person: the sim human driver's script (same walk and hand circle), in the tracker frame.
  config::HumanComponentConfig person;
  person.set_instance("person");
  person.set_robot_name(c.robot_name());
  person.set_driver("sim");
  *person.mutable_sim() = c.person();
  components::HumanCore script(person, path, ".");

  dev::UdpSocket command(dev::Endpoint::parse(c.bind(), static_cast<std::uint16_t>(c.command_port()), path + ": bind"));
  dev::UdpSocket data(dev::Endpoint::parse(c.bind(), 0, path + ": bind"));
  std::optional<dev::Endpoint> client;  // unicast: where NAT_CONNECT came from, at its data port
  const dev::Endpoint group = dev::Endpoint::parse(c.multicast_group(), static_cast<std::uint16_t>(c.data_port()), path + ": multicast_group");
  if (!c.unicast()) {
    in_addr iface{};
    iface.s_addr = dev::Endpoint::parse(c.bind(), 0, "bind").addr.sin_addr.s_addr;
    setsockopt(data.fd(), IPPROTO_IP, IP_MULTICAST_IF, &iface, sizeof iface);
    const unsigned char loop_on = 1;
    setsockopt(data.fd(), IPPROTO_IP, IP_MULTICAST_LOOP, &loop_on, sizeof loop_on);
  }
  auto participant = mw::Participant::create(rt::participant_options(c.dds(), path));
  rt::PeriodicLoop loop(c.rate_hz(), &stop);
  rt::HealthReporter health(*participant, mw::topic(c.robot_name(), c.instance(), "health"), c.instance(), "emulator",
                            c.rate_hz());
  rt::log_info(c.instance(), "NatNet " + std::to_string(c.version(0)) + "." + std::to_string(c.version(1)) + " server at " +
                                 std::to_string(c.rate_hz()) + " Hz, command port " + command.local().to_string() + ", " +
                                 (c.unicast() ? "unicast to the connected client" : "multicast " + group.to_string()));
  nn::Frame frame;
  std::uint8_t buf[nn::kMaxPacket];
  const std::int64_t t0 = rt::mono_ns();
  script.activate(rt::MonoTime(t0));
  std::uint64_t sent = 0, requests = 0;
  bool dropped_was = false;
  while (!stop) {
    const std::int64_t wake = loop.wait_next();
    const double t = static_cast<double>(wake - t0) * 1e-9;
    dev::Endpoint from;
    for (long n; (n = command.receive(buf, sizeof buf, 0, &from)) > 0;) {
      const std::uint16_t id = nn::message_id(buf, static_cast<std::size_t>(n));
      ++requests;
      if (id == nn::kConnect && c.unicast()) {
        std::uint8_t out[512];
        command.send(out, nn::build_server_info(version, static_cast<std::uint16_t>(c.data_port()), false, out, sizeof out), from);
        dev::Endpoint to = from;
        to.addr.sin_port = htons(static_cast<std::uint16_t>(c.data_port()));
        if (!client || !(*client == to)) rt::log_info(c.instance(), "client " + from.to_string() + " connected; frames to " + to.to_string());
        client = to;
      }
    }
    script.step(rt::MonoTime(wake), rt::wall_now());
    const mw::HumanState& s = script.state();
    const bool dropout = within(t, c.dropout_at_s(), c.dropout_for_s());
    if (dropout != dropped_was) rt::log_warn(c.instance(), dropout ? "dropout: no frames" : "frames again");
    dropped_was = dropout;
    const bool occluded = within(t, c.occlusion_at_s(), c.occlusion_for_s());
    ++frame.frame_number;
    frame.rigid_body_count = 3;
    frame.rigid_bodies[0] = body(c.hand_id(), s.hand, !occluded);
    frame.rigid_bodies[1] = body(c.wrist_id(), s.wrist, true);
    frame.rigid_bodies[2] = body(c.elbow_id(), s.elbow, true);
    if (!dropout) {
      const std::size_t n = nn::build_frame(frame, version, t, buf, sizeof buf);
      if (c.unicast() ? (client && data.send(buf, n, *client)) : data.send(buf, n, group)) ++sent;
    }
    if (health.due(wake)) {
      char line[160];
      std::snprintf(line, sizeof line, "frame %d, %s%s", frame.frame_number, client || !c.unicast() ? "streaming" : "waiting for a client",
                    dropout ? ", dropout" : occluded ? ", hand occluded" : "");
      health.maybe_publish(wake, loop, sent, requests, "active", line);
    }
    loop.end_cycle(rt::mono_ns());
  }
  return 0;
}

}  // namespace
}  // namespace duet::emulators

int main(int argc, char** argv) {
  return duet::emulators::emulator_main(argc, argv, "duet_natnet_emulator", "an OptiTrack Motive NatNet server", duet::emulators::run);
}
