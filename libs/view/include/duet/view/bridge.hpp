// SPDX-License-Identifier: Apache-2.0
#pragma once
// `duet view`: a Foxglove WebSocket server (protocol.hpp) beside a DDS domain. Every Duet topic discovered on the
// domain is advertised (`encoding: cdr`, `schemaEncoding: omgidl`, schema = the Duet IDL, schemaName
// `duet::msg::<Type>`) when it appears and unadvertised when its writers are gone; its samples are forwarded as
// received — the serialized bytes, never re-encoded — in Message Data frames stamped with the receive time.
// Each client has a send budget and one bounded queue per channel drained round-robin (FairQueue): a slow or dead
// client loses its own oldest messages and never slows DDS or the other clients. The same port serves the
// built-in page over HTTP. With a deployment, a derived channel `/tf` (foxglove.FrameTransforms, JSON) carries every
// frame of its robot (robot_model.hpp) from the latest states, the person's hand, wrist and elbow, and the task's
// x_a and x_r; and /robot_description is its URDF.
#include <atomic>
#include <cstdint>
#include <iosfwd>
#include <map>
#include <vector>
#include <string>

#include "duet/mw/participant.hpp"

namespace duet::view {

struct ViewOptions {
  /// Loopback unless told otherwise: what the view serves is what the DDS domain carries (decrypted, for a secure
  /// one), and anyone who reaches the port reads it.
  std::string bind{"127.0.0.1"};
  /// Browsers' Origin values admitted besides the view's own page (http://localhost:PORT, http://127.0.0.1:PORT,
  /// http://BIND:PORT). A request without Origin (a program, not a web page) is not a cross-site read.
  std::vector<std::string> allowed_origins;
  /// Non-empty: every request must carry ?token=TOKEN (the page passes its own on). Required to serve a secure
  /// domain beyond loopback.
  std::string token;
  std::size_t max_clients{32};                ///< TCP connections at once
  std::size_t max_message_bytes{65536};       ///< a client's WebSocket message (subscribe, ...) at most this long
  std::uint16_t port{8765};
  mw::ParticipantOptions dds;
  std::string topics_regex;                   ///< ECMAScript regex on topic names; empty = every Duet topic
  std::map<std::string, double> throttle_hz;  ///< topic → at most this rate to clients
  std::size_t send_buffer_bytes{4u << 20};    ///< per client: beyond this much unsent, its queues wait
  std::size_t queue_per_channel{64};          ///< per client and channel: beyond this, the oldest is dropped
  std::string robot_description;              ///< URDF served as the /robot_description parameter (empty: none)
  std::string deployment;                     ///< a deployment file: its robot as URDF (robot_model.hpp) and the
                                              ///< derived channel /tf (foxglove.FrameTransforms) from the live states
  double tf_hz{50};                           ///< rate of /tf
  std::string www_dir;                        ///< the built-in page's files (empty: no HTTP)
  double duration_s{-1};                      ///< stop after this long (< 0: until stopped)
  double status_period_s{1.0};
};

struct ViewSummary {
  std::uint64_t received{0}, sent{0}, dropped{0};
  double latency_p50_us{0}, latency_p99_us{0}, latency_max_us{0};  ///< DDS receive → WebSocket send
  std::size_t clients_max{0}, channels{0};
};

/// Serves until `stop` or the duration. Throws ConfigError (bad options) or Error (the port is taken).
ViewSummary run_view(const ViewOptions& o, const std::atomic<bool>& stop, std::ostream& log);

}  // namespace duet::view
