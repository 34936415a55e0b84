// SPDX-License-Identifier: Apache-2.0
#include "duet/view/protocol.hpp"

#include <cstring>
#include <nlohmann/json.hpp>

namespace duet::view {
namespace {
using nlohmann::json;

void put_u32(std::string& s, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
void put_u64(std::string& s, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
bool u32_of(const json& j, std::uint32_t& out) {
  if (!j.is_number_integer() && !j.is_number_unsigned()) return false;
  if (j.is_number_unsigned()) {
    const auto v = j.get<std::uint64_t>();
    if (v > 0xffffffffULL) return false;
    out = static_cast<std::uint32_t>(v);
    return true;
  }
  const auto v = j.get<std::int64_t>();
  if (v < 0 || v > 0xffffffffLL) return false;
  out = static_cast<std::uint32_t>(v);
  return true;
}
bool names_of(const json& j, const char* field, std::vector<std::string>& out, std::string& error) {
  if (!j.contains(field)) return true;  // absent = all
  const json& a = j.at(field);
  if (!a.is_array() || a.size() > 10000) return error = std::string(field) + ": expected an array of strings", false;
  for (const json& n : a) {
    if (!n.is_string()) return error = std::string(field) + ": expected an array of strings", false;
    out.push_back(n.get<std::string>());
  }
  return true;
}
}  // namespace

std::string json_text(const json& j) { return j.dump(-1, ' ', false, json::error_handler_t::replace); }

std::string server_info(const std::string& name, const std::vector<std::string>& capabilities, const std::string& session_id) {
  return json_text(json{{"op", "serverInfo"}, {"name", name}, {"capabilities", capabilities}, {"metadata", json::object()},
                         {"sessionId", session_id}});
}

std::string advertise(const std::vector<Channel>& channels) {
  json a = json::array();
  for (const Channel& c : channels)
    a.push_back({{"id", c.id}, {"topic", c.topic}, {"encoding", c.encoding}, {"schemaName", c.schema_name}, {"schema", c.schema},
                 {"schemaEncoding", c.schema_encoding}});
  return json_text(json{{"op", "advertise"}, {"channels", a}});
}

std::string unadvertise(const std::vector<std::uint32_t>& ids) { return json_text(json{{"op", "unadvertise"}, {"channelIds", ids}}); }

std::string status(int level, const std::string& message) {
  return json_text(json{{"op", "status"}, {"level", level}, {"message", message}});
}

std::string parameter_values(const std::vector<std::pair<std::string, std::string>>& params, const std::string& id) {
  json a = json::array();
  for (const auto& [name, value] : params) a.push_back({{"name", name}, {"value", json::parse(value)}});
  json j{{"op", "parameterValues"}, {"parameters", a}};
  if (!id.empty()) j["id"] = id;
  return json_text(j);
}

void message_data(std::uint32_t subscription, std::uint64_t receive_ns, const std::uint8_t* payload, std::size_t n, std::string& out) {
  out.clear();
  out.reserve(13 + n);
  out.push_back(0x01);
  put_u32(out, subscription);
  put_u64(out, receive_ns);
  out.append(reinterpret_cast<const char*>(payload), n);
}

std::string time_message(std::uint64_t ns) {
  std::string s(1, '\x02');
  put_u64(s, ns);
  return s;
}

std::string fetch_asset_response(std::uint32_t request_id, bool ok, const std::string& error, const std::string& data) {
  std::string s(1, '\x04');
  put_u32(s, request_id);
  s.push_back(ok ? 0 : 1);
  put_u32(s, static_cast<std::uint32_t>(ok ? 0 : error.size()));
  if (!ok) s += error;
  else s += data;
  return s;
}

ClientOp parse_client(const std::string& text) {
  ClientOp op;
  const json j = json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return op.error = "not a JSON object", op;
  if (!j.contains("op") || !j.at("op").is_string()) return op.error = "no string field 'op'", op;
  op.op = j.at("op").get<std::string>();
  if (op.op == "subscribe") {
    if (!j.contains("subscriptions") || !j.at("subscriptions").is_array() || j.at("subscriptions").size() > 100000)
      return op.error = "subscribe: 'subscriptions' must be an array", op;
    for (const json& s : j.at("subscriptions")) {
      std::uint32_t id, channel;
      if (!s.is_object() || !s.contains("id") || !s.contains("channelId") || !u32_of(s.at("id"), id) ||
          !u32_of(s.at("channelId"), channel))
        return op.error = "subscribe: each subscription needs 32-bit unsigned 'id' and 'channelId'", op;
      op.subscriptions.emplace_back(id, channel);
    }
    op.kind = ClientOp::Kind::kSubscribe;
  } else if (op.op == "unsubscribe") {
    if (!j.contains("subscriptionIds") || !j.at("subscriptionIds").is_array() || j.at("subscriptionIds").size() > 100000)
      return op.error = "unsubscribe: 'subscriptionIds' must be an array", op;
    for (const json& s : j.at("subscriptionIds")) {
      std::uint32_t id;
      if (!u32_of(s, id)) return op.error = "unsubscribe: subscription ids must be 32-bit unsigned", op;
      op.subscription_ids.push_back(id);
    }
    op.kind = ClientOp::Kind::kUnsubscribe;
  } else if (op.op == "getParameters" || op.op == "subscribeParameterUpdates" || op.op == "unsubscribeParameterUpdates") {
    if (!names_of(j, "parameterNames", op.parameter_names, op.error)) return op;
    if (j.contains("id")) {
      if (!j.at("id").is_string()) return op.error = "getParameters: 'id' must be a string", op;
      op.request_id = j.at("id").get<std::string>();
    }
    op.kind = op.op == "getParameters" ? ClientOp::Kind::kGetParameters
              : op.op == "subscribeParameterUpdates" ? ClientOp::Kind::kSubscribeParameters
                                                     : ClientOp::Kind::kUnsubscribeParameters;
  } else if (op.op == "fetchAsset") {
    if (!j.contains("uri") || !j.at("uri").is_string() || !j.contains("requestId") || !u32_of(j.at("requestId"), op.asset_request))
      return op.error = "fetchAsset: needs a string 'uri' and a 32-bit unsigned 'requestId'", op;
    op.uri = j.at("uri").get<std::string>();
    op.kind = ClientOp::Kind::kFetchAsset;
  } else {
    op.kind = ClientOp::Kind::kUnknown;
  }
  return op;
}

}  // namespace duet::view
