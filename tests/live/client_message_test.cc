#include "live/client_message.h"

#include <gtest/gtest.h>

namespace forcesync::live {
namespace {

TEST(ClientMessage, ParsesSubscribeAndUnsubscribe) {
  auto p = ParseClientMessage(R"({"op":"subscribe","subscriptions":[{"id":7,"channelId":2}]})");
  ASSERT_TRUE(p.message) << p.error;
  EXPECT_EQ(p.message->op, ClientMessage::Op::kSubscribe);
  ASSERT_EQ(p.message->subscriptions.size(), 1u);
  EXPECT_EQ(p.message->subscriptions[0].id, 7u);
  EXPECT_EQ(p.message->subscriptions[0].channel_id, 2u);
  p = ParseClientMessage(R"({"op":"unsubscribe","subscriptionIds":[7,8]})");
  ASSERT_TRUE(p.message) << p.error;
  EXPECT_EQ(p.message->subscription_ids, (std::vector<uint32_t>{7, 8}));
}

TEST(ClientMessage, ParsesParameterMessages) {
  auto p = ParseClientMessage(R"({"op":"getParameters","parameterNames":["a"],"id":"q"})");
  ASSERT_TRUE(p.message) << p.error;
  EXPECT_EQ(p.message->parameter_names, (std::vector<std::string>{"a"}));
  EXPECT_EQ(p.message->id, "q");
  p = ParseClientMessage(
      R"({"op":"setParameters","parameters":[{"name":"a","value":2,"type":"float64"}],"id":"s"})");
  ASSERT_TRUE(p.message) << p.error;
  ASSERT_EQ(p.message->assignments.size(), 1u);
  EXPECT_EQ(p.message->assignments[0].value, 2.0);
  p = ParseClientMessage(R"({"op":"subscribeParameterUpdates","parameterNames":[]})");
  ASSERT_TRUE(p.message) << p.error;
  EXPECT_EQ(p.message->op, ClientMessage::Op::kSubscribeParameterUpdates);
}

// Every malformed, unknown or unsupported message gives a reason (the server's status text).
TEST(ClientMessage, RefusesWithAReason) {
  const char* cases[][2] = {
      {"not json", "not JSON"},
      {"[1]", "JSON object"},
      {R"({"x":1})", "\"op\""},
      {R"({"op":"frobnicate"})", "unknown op 'frobnicate'"},
      {R"({"op":"advertise","channels":[]})", "clientPublish"},
      {R"({"op":"fetchAsset","uri":"x","requestId":1})", "assets"},
      {R"({"op":"subscribe","subscriptions":[{"id":-1,"channelId":1}]})", "whole numbers"},
      {R"({"op":"subscribe","subscriptions":[{"id":4294967296,"channelId":1}]})", "2^32"},
      {R"({"op":"subscribe"})", "\"subscriptions\""},
      {R"({"op":"setParameters","parameters":[{"name":"a","value":"2"}]})", "must be a number"},
      {R"({"op":"setParameters","parameters":[{"name":"a"}]})", "cannot be unset"},
      {R"({"op":"setParameters","parameters":[{"name":"a","value":1,"type":"byte_array"}]})",
       "float64"},
      {R"({"op":"getParameters","parameterNames":[1]})", "must be a string"},
      {R"({"op":"getParameters","parameterNames":[],"id":3})", "\"id\" must be a string"},
  };
  for (const auto& c : cases) {
    const auto p = ParseClientMessage(c[0]);
    EXPECT_FALSE(p.message) << c[0];
    EXPECT_NE(p.error.find(c[1]), std::string::npos) << c[0] << " → " << p.error;
  }
}

TEST(ClientMessage, DescribesBinaryMessages) {
  const uint8_t publish[] = {1, 0, 0, 0, 0};
  EXPECT_NE(DescribeBinaryClientMessage(publish).find("clientPublish"), std::string::npos);
  const uint8_t other[] = {9};
  EXPECT_NE(DescribeBinaryClientMessage(other).find("unknown binary op 9"), std::string::npos);
  EXPECT_NE(DescribeBinaryClientMessage({}).find("empty"), std::string::npos);
}

}  // namespace
}  // namespace forcesync::live
