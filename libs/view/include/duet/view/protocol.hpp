// SPDX-License-Identifier: Apache-2.0
#pragma once
// The Foxglove WebSocket protocol v1 (subprotocol `foxglove.websocket.v1`, also accepted as `foxglove.sdk.v1`), the
// parts `duet view` speaks, from the published specification: JSON text messages with an `op`, binary messages with
// a 1-byte opcode and little-endian integers.
//   server → client  serverInfo, status, advertise, unadvertise, parameterValues (JSON); Message Data 0x01
//                    (u32 subscription id, u64 receive time ns, payload), Time 0x02 (u64 ns) (binary)
//   client → server  subscribe, unsubscribe, getParameters, subscribeParameterUpdates, unsubscribeParameterUpdates,
//                    fetchAsset (answered by Fetch Asset Response 0x04)
// parse_client() never throws: a malformed message is a ClientOp of kind kInvalid with the reason, answered with a
// status message by the server.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace duet::view {

inline constexpr const char* kSubprotocol = "foxglove.websocket.v1";
inline constexpr const char* kSubprotocolSdk = "foxglove.sdk.v1";

struct Channel {
  std::uint32_t id{0};
  std::string topic, encoding, schema_name, schema, schema_encoding;
};

/// JSON text of `j`. Strings from the wire may hold any bytes (a frame_id of a foreign publisher): what is not
/// UTF-8 becomes U+FFFD instead of throwing, so no sample can stop the view.
std::string json_text(const nlohmann::json& j);

std::string server_info(const std::string& name, const std::vector<std::string>& capabilities, const std::string& session_id);
std::string advertise(const std::vector<Channel>& channels);
std::string unadvertise(const std::vector<std::uint32_t>& ids);
/// level 0 info, 1 warning, 2 error.
std::string status(int level, const std::string& message);
/// Parameters as (name, JSON-encoded value); `id` empty = none.
std::string parameter_values(const std::vector<std::pair<std::string, std::string>>& params, const std::string& id);

/// Message Data: 0x01 | u32 subscription | u64 receive time ns | payload.
void message_data(std::uint32_t subscription, std::uint64_t receive_ns, const std::uint8_t* payload, std::size_t n,
                  std::string& out);
/// Time: 0x02 | u64 ns.
std::string time_message(std::uint64_t ns);
/// Fetch Asset Response: 0x04 | u32 request id | u8 status (0 ok, 1 error) | u32 error length | error | data.
std::string fetch_asset_response(std::uint32_t request_id, bool ok, const std::string& error, const std::string& data);

struct ClientOp {
  enum class Kind { kSubscribe, kUnsubscribe, kGetParameters, kSubscribeParameters, kUnsubscribeParameters, kFetchAsset, kUnknown, kInvalid };
  Kind kind{Kind::kInvalid};
  std::vector<std::pair<std::uint32_t, std::uint32_t>> subscriptions;  ///< (subscription id, channel id)
  std::vector<std::uint32_t> subscription_ids;
  std::vector<std::string> parameter_names;
  std::string request_id;  ///< getParameters' id
  std::string uri;         ///< fetchAsset
  std::uint32_t asset_request{0};
  std::string op;          ///< as sent (for kUnknown)
  std::string error;       ///< for kInvalid
};
/// A text message from a client. Sizes and types of every field are checked; ids must be 32-bit unsigned.
ClientOp parse_client(const std::string& text);

}  // namespace duet::view
