// SPDX-License-Identifier: Apache-2.0
// The Foxglove WebSocket protocol pieces of `duet view`: binary frames at the documented offsets, JSON messages
// with the documented fields, every malformed client message answered with a reason (never a throw), and the
// per-channel fair queue (round-robin, oldest dropped per channel only).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "duet/view/fair_queue.hpp"
#include "duet/view/protocol.hpp"

namespace {

using namespace duet::view;
using nlohmann::json;

TEST(FoxgloveProtocol, MessageDataAndTimeAreLittleEndianAtTheDocumentedOffsets) {
  const std::uint8_t payload[] = {0x00, 0x01, 0x00, 0x00, 0xAB};
  std::string f;
  message_data(0x04030201u, 0x0807060504030201ull, payload, sizeof payload, f);
  ASSERT_EQ(f.size(), 1u + 4 + 8 + 5);
  EXPECT_EQ(static_cast<std::uint8_t>(f[0]), 0x01);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(static_cast<std::uint8_t>(f[1 + i]), i + 1);
  for (int i = 0; i < 8; ++i) EXPECT_EQ(static_cast<std::uint8_t>(f[5 + i]), i + 1);
  EXPECT_EQ(static_cast<std::uint8_t>(f[13 + 4]), 0xAB);
  const std::string t = time_message(0x0102030405060708ull);
  ASSERT_EQ(t.size(), 9u);
  EXPECT_EQ(t[0], 0x02);
  EXPECT_EQ(static_cast<std::uint8_t>(t[1]), 0x08);
  EXPECT_EQ(static_cast<std::uint8_t>(t[8]), 0x01);
}

TEST(FoxgloveProtocol, FetchAssetResponseHasTheDocumentedLayout) {
  const std::string ok = fetch_asset_response(0x01020304u, true, "", "<robot/>");
  ASSERT_EQ(ok.size(), 1u + 4 + 1 + 4 + 8);
  EXPECT_EQ(ok[0], 0x04);
  EXPECT_EQ(static_cast<std::uint8_t>(ok[1]), 0x04);
  EXPECT_EQ(ok[5], 0);
  EXPECT_EQ(ok.substr(10), "<robot/>");
  const std::string bad = fetch_asset_response(7, false, "nope", "");
  EXPECT_EQ(bad[5], 1);
  EXPECT_EQ(static_cast<std::uint8_t>(bad[6]), 4);
  EXPECT_EQ(bad.substr(10), "nope");
  const ClientOp f = parse_client(R"({"op":"fetchAsset","uri":"package://duet/robot.urdf","requestId":9})");
  EXPECT_EQ(f.kind, ClientOp::Kind::kFetchAsset);
  EXPECT_EQ(f.asset_request, 9u);
  EXPECT_EQ(parse_client(R"({"op":"fetchAsset","uri":3,"requestId":9})").kind, ClientOp::Kind::kInvalid);
}

TEST(FoxgloveProtocol, ServerMessagesCarryTheDocumentedFields) {
  const json info = json::parse(server_info("duet view", {"time", "parameters"}, "42"));
  EXPECT_EQ(info["op"], "serverInfo");
  EXPECT_EQ(info["capabilities"], (json{"time", "parameters"}));
  EXPECT_EQ(info["sessionId"], "42");
  const json adv = json::parse(advertise({{7, "duet/kuka/arm/state", "cdr", "duet::msg::KinematicState", "module duet {};", "omgidl"}}));
  EXPECT_EQ(adv["op"], "advertise");
  EXPECT_EQ(adv["channels"][0]["id"], 7);
  EXPECT_EQ(adv["channels"][0]["schemaEncoding"], "omgidl");
  EXPECT_EQ(json::parse(unadvertise({7, 8}))["channelIds"], (json{7, 8}));
  const json pv = json::parse(parameter_values({{"/robot_description", "\"<robot/>\""}}, "r1"));
  EXPECT_EQ(pv["parameters"][0]["value"], "<robot/>");
  EXPECT_EQ(pv["id"], "r1");
}

TEST(FoxgloveProtocol, ClientMessagesAreParsedAndEveryMalformedOneIsRefusedWithAReason) {
  ClientOp s = parse_client(R"({"op":"subscribe","subscriptions":[{"id":0,"channelId":3},{"id":1,"channelId":5}]})");
  ASSERT_EQ(s.kind, ClientOp::Kind::kSubscribe);
  EXPECT_EQ(s.subscriptions, (std::vector<std::pair<std::uint32_t, std::uint32_t>>{{0, 3}, {1, 5}}));
  EXPECT_EQ(parse_client(R"({"op":"unsubscribe","subscriptionIds":[0,1]})").subscription_ids, (std::vector<std::uint32_t>{0, 1}));
  const ClientOp g = parse_client(R"({"op":"getParameters","parameterNames":["/robot_description"],"id":"x"})");
  EXPECT_EQ(g.kind, ClientOp::Kind::kGetParameters);
  EXPECT_EQ(g.request_id, "x");
  EXPECT_EQ(parse_client(R"({"op":"setParameters"})").kind, ClientOp::Kind::kUnknown);
  for (const char* bad : {"", "[]", "{", "{\"op\":3}", R"({"op":"subscribe"})", R"({"op":"subscribe","subscriptions":[{"id":-1,"channelId":1}]})",
                          R"({"op":"subscribe","subscriptions":[{"id":4294967296,"channelId":1}]})",
                          R"({"op":"subscribe","subscriptions":[{"id":1.5,"channelId":1}]})", R"({"op":"unsubscribe","subscriptionIds":["a"]})",
                          R"({"op":"getParameters","parameterNames":[1]})", R"({"op":"getParameters","id":5})"}) {
    const ClientOp op = parse_client(bad);
    EXPECT_EQ(op.kind, ClientOp::Kind::kInvalid) << bad;
    EXPECT_FALSE(op.error.empty()) << bad;
  }
}

std::shared_ptr<const Message> msg(std::uint32_t channel, int n) {
  auto m = std::make_shared<Message>();
  m->channel = channel;
  m->bytes = std::to_string(n);
  return m;
}

TEST(FairQueue, ABusyChannelNeverStarvesTheOthersAndDropsOnlyItsOwnOldest) {
  FairQueue q(4);
  for (int i = 0; i < 100; ++i) q.push(msg(1, i));  // a flood on channel 1
  q.push(msg(2, 1000));
  q.push(msg(3, 2000));
  EXPECT_EQ(q.dropped(), 96u);
  EXPECT_EQ(q.size(), 6u);
  std::vector<std::uint32_t> order;
  while (!q.empty()) order.push_back(q.pop()->channel);
  // Round-robin: each channel gets its turn before channel 1's backlog continues.
  EXPECT_EQ(order, (std::vector<std::uint32_t>{1, 2, 3, 1, 1, 1}));
  q.push(msg(5, 1));
  q.erase(5);
  EXPECT_TRUE(q.empty());
  EXPECT_EQ(q.pop(), nullptr);
}

}  // namespace

// The hostile pass: one sample with a non-UTF-8 frame_id stopped `duet view` (nlohmann's type_error 316).
TEST(Protocol, TextFromTheWireThatIsNotUtf8IsReplacedNotThrown) {
  nlohmann::json j{{"frame_id", std::string("arm\xff\xfe", 5)}};
  std::string text;
  ASSERT_NO_THROW(text = duet::view::json_text(j));
  EXPECT_EQ(text, "{\"frame_id\":\"arm\xef\xbf\xbd\xef\xbf\xbd\"}");
}
