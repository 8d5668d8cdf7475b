#include "live/foxglove_server.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cstring>
#include <nlohmann/json.hpp>
#include <thread>

#include "systems/framework/diagram_builder.h"
#include "systems/framework/parameter_tuner.h"
#include "systems/primitives/constant_source.h"
#include "systems/primitives/first_order_filter.h"
#include "systems/primitives/gain.h"
#include "tests/live/ws_test_client.h"

namespace forcesync::live {
namespace {

using nlohmann::json;
using test::WsTestClient;
using Kind = LiveField::Kind;

uint32_t U32(const std::string& s, size_t at) {
  uint32_t v = 0;
  for (int i = 0; i < 4; ++i)
    v |= static_cast<uint32_t>(static_cast<uint8_t>(s[at + i])) << (8 * i);
  return v;
}
uint64_t U64(const std::string& s, size_t at) {
  uint64_t v = 0;
  for (int i = 0; i < 8; ++i)
    v |= static_cast<uint64_t>(static_cast<uint8_t>(s[at + i])) << (8 * i);
  return v;
}

/// Reads text frames until one with op `op`.
json ReadOp(WsTestClient& client, const std::string& op) {
  const auto text = client.ReadTextContaining("\"op\":\"" + op + "\"");
  if (!text) return json();
  return json::parse(*text);
}

/// Sends an unknown op and waits for its status: the server handles a client's messages in
/// order, so everything sent before is handled when this returns.
void Sync(WsTestClient& client) {
  client.SendText(R"({"op":"sync-marker"})");
  ASSERT_TRUE(client.ReadTextContaining("sync-marker")) << "no status for the marker";
}

/// The next message data frame (skipping time and text frames).
std::optional<std::string> ReadData(WsTestClient& client) {
  for (int i = 0; i < 1000; ++i) {
    auto f = client.Read();
    if (!f) return std::nullopt;
    if (!f->text && !f->data.empty() && f->data[0] == 1) return f->data;
  }
  return std::nullopt;
}

TEST(FoxgloveServerOptions, RefusesNonLoopbackWithoutTheFlagBeforeAnySocket) {
  FoxgloveServerOptions o;
  o.host = "0.0.0.0";
  try {
    ValidateFoxgloveServerOptions(o);
    FAIL() << "0.0.0.0 accepted without allow_non_loopback";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("0.0.0.0"), std::string::npos) << what;
    EXPECT_NE(what.find("--live-allow-non-loopback"), std::string::npos) << what;
  }
  o.host = "192.0.2.7";
  EXPECT_THROW(FoxgloveServer{o}, std::invalid_argument);
  o.allow_non_loopback = true;
  EXPECT_NO_THROW(ValidateFoxgloveServerOptions(o));  // validated only: nothing is bound
  o = {};
  o.host = "robot.local";
  EXPECT_THROW(ValidateFoxgloveServerOptions(o), std::invalid_argument);
  for (const char* ok : {"127.0.0.1", "127.3.4.5", "localhost", "::1"}) {
    o.host = ok;
    EXPECT_NO_THROW(ValidateFoxgloveServerOptions(o)) << ok;
  }
  o = {};
  o.port = 70000;
  EXPECT_THROW(ValidateFoxgloveServerOptions(o), std::invalid_argument);
  o = {};
  o.queue_capacity = 1;
  EXPECT_THROW(ValidateFoxgloveServerOptions(o), std::invalid_argument);
}

TEST(FoxgloveServerOptions, ParsesTheLiveArgument) {
  FoxgloveServerOptions o;
  ParseLiveAddress("8765", &o);
  EXPECT_EQ(o.host, "127.0.0.1");
  EXPECT_EQ(o.port, 8765);
  ParseLiveAddress("localhost:0", &o);
  EXPECT_EQ(o.host, "localhost");
  EXPECT_EQ(o.port, 0);
  ParseLiveAddress("[::1]:9000", &o);
  EXPECT_EQ(o.host, "::1");
  EXPECT_EQ(o.port, 9000);
  for (const char* bad :
       {"", "x", "70000", "-1", ":80", "127.0.0.1:", "::1:80", "[::1]80", "[::1", "127.0.0.1:8o"}) {
    try {
      ParseLiveAddress(bad, &o);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("expected [HOST:]PORT"), std::string::npos) << e.what();
    }
  }
  // Parsed, then refused at validation: the flag is named.
  ParseLiveAddress("0.0.0.0:8765", &o);
  EXPECT_THROW(ValidateFoxgloveServerOptions(o), std::invalid_argument);
}

TEST(FoxgloveServer, ServesThePageAndRefusesAnUpgradeWithoutTheSubprotocol) {
  FoxgloveServer server({});
  server.Start();
  ASSERT_GT(server.port(), 0);
  EXPECT_EQ(server.address(), "127.0.0.1");
  EXPECT_NE(server.StartMessage().find(server.url()), std::string::npos);
  auto [status, body] = test::HttpGet(server.port(), "/");
  EXPECT_EQ(status, 200);
  EXPECT_NE(body.find("forcesync live"), std::string::npos);
  std::tie(status, body) = test::HttpGet(server.port(), "/vendor/uPlot.iife.min.js");
  EXPECT_EQ(status, 200);
  EXPECT_NE(body.find("uPlot"), std::string::npos);
  std::tie(status, body) = test::HttpGet(server.port(), "/../etc/passwd");
  EXPECT_EQ(status, 404);
  std::tie(status, body) = test::HttpGet(server.port(), "/upgrade-without-protocol", "-");
  EXPECT_EQ(status, 400);
  EXPECT_NE(body.find("foxglove.websocket.v1"), std::string::npos) << body;
}

TEST(FoxgloveServer, HandshakeSendsServerInfoAndAdvertisesEveryChannel) {
  FoxgloveServer server({});
  const int force = server.AddChannel(
      LiveChannel("/trajectory/force", "forcesync.Force", {{"f", Kind::kNumber, "N"}}));
  server.Start();
  WsTestClient client(server.port());
  EXPECT_EQ(client.accepted_subprotocol(), "foxglove.websocket.v1");
  const json info = ReadOp(client, "serverInfo");
  ASSERT_FALSE(info.is_null());
  EXPECT_EQ(info["name"], "forcesync");
  EXPECT_EQ(info["capabilities"], json::array({"time"}));  // no tuner: no parameters
  const json adv = ReadOp(client, "advertise");
  ASSERT_EQ(adv["channels"].size(), 1u);
  EXPECT_EQ(adv["channels"][0]["id"], force);
  EXPECT_EQ(adv["channels"][0]["topic"], "/trajectory/force");
  EXPECT_EQ(adv["channels"][0]["encoding"], "json");
  EXPECT_EQ(json::parse(adv["channels"][0]["schema"].get<std::string>())["properties"]["f"]["type"],
            json::array({"number", "null"}));
  // A channel added while the client is connected is advertised to it; removed, unadvertised.
  const int later = server.AddChannel(LiveChannel("/later", "s", {{"x", Kind::kNumber, ""}}));
  EXPECT_EQ(ReadOp(client, "advertise")["channels"][0]["id"], later);
  server.RemoveChannel(later);
  EXPECT_EQ(ReadOp(client, "unadvertise")["channelIds"], json::array({later}));
}

TEST(FoxgloveServer, SubscribedClientGetsMessageDataStampedWithTheRunsTime) {
  FoxgloveServer server({});
  const int ch = server.AddChannel(
      LiveChannel("/a", "s", {{"x", Kind::kNumber, ""}, {"state", Kind::kText, ""}}));
  const int other = server.AddChannel(LiveChannel("/b", "s", {{"y", Kind::kNumber, ""}}));
  server.Start();
  WsTestClient client(server.port());
  client.SendText(R"({"op":"subscribe","subscriptions":[{"id":42,"channelId":)" +
                  std::to_string(ch) + "}]}");
  Sync(client);
  const double x = 0.1 + 0.2;
  const std::string_view state[1] = {"tracking"};
  server.Publish(other, 1.0, std::vector<double>{9.0});  // not subscribed: not sent
  ASSERT_TRUE(server.Publish(ch, 1.25, std::span<const double>(&x, 1), state));
  server.PublishTime(1.25);
  const auto data = ReadData(client);
  ASSERT_TRUE(data);
  EXPECT_EQ(U32(*data, 1), 42u);
  EXPECT_EQ(U64(*data, 5), 1'250'000'000u);
  const json payload = json::parse(data->substr(13));
  EXPECT_EQ(payload["t"].get<double>(), 1.25);
  EXPECT_EQ(payload["x"].get<double>(), x);
  EXPECT_EQ(payload["state"], "tracking");
  // The time message (opcode 2) carries the run's time.
  bool time_seen = false;
  for (int i = 0; i < 20 && !time_seen; ++i) {
    auto f = client.Read();
    if (!f) break;
    if (!f->text && f->data[0] == 2) {
      EXPECT_EQ(U64(f->data, 1), 1'250'000'000u);
      time_seen = true;
    }
  }
  EXPECT_TRUE(time_seen);
  client.SendText(R"({"op":"unsubscribe","subscriptionIds":[42]})");
  Sync(client);
  const LiveCounters c = server.counters();
  EXPECT_EQ(c.published, 2);
  EXPECT_EQ(c.dropped_in_queue, 0);
  EXPECT_EQ(c.sent, 1);
}

TEST(FoxgloveServer, AnswersEveryBadMessageWithAStatusAndKeepsTheConnection) {
  FoxgloveServer server({});
  server.AddChannel(LiveChannel("/a", "s", {{"x", Kind::kNumber, ""}}));
  server.Start();
  WsTestClient client(server.port());
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"not json at all", "not JSON"},
      {R"({"op":"frobnicate"})", "unknown op"},
      {R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":999}]})", "no channel 999"},
      {R"({"op":"getParameters","parameterNames":[]})", "no parameters"},
      {R"({"op":"advertise","channels":[]})", "clientPublish"},
  };
  for (const auto& [message, expected] : cases) {
    client.SendText(message);
    const json status = ReadOp(client, "status");
    ASSERT_FALSE(status.is_null()) << message;
    EXPECT_EQ(status["level"], 2) << message;
    EXPECT_NE(status["message"].get<std::string>().find(expected), std::string::npos)
        << message << " → " << status["message"];
  }
  client.SendBinary(std::string("\x01\x00\x00\x00\x00payload", 12));
  const json status = ReadOp(client, "status");
  EXPECT_NE(status["message"].get<std::string>().find("clientPublish"), std::string::npos);
  // Still connected and served.
  client.SendText(R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":1}]})");
  Sync(client);
  EXPECT_FALSE(client.closed());
  EXPECT_EQ(server.num_clients(), 1);
}

class ParameterServer : public ::testing::Test {
 protected:
  void SetUp() override {
    systems::DiagramBuilder b("loop");
    auto* src = b.AddSystem<primitives::ConstantSource<double>>("source", 1.0);
    auto* gain = b.AddSystem<primitives::Gain<double>>("gain", 2.0);
    auto* filter = b.AddSystem<primitives::FirstOrderFilter<double>>("filter", 0.5);
    b.Connect(src->get_output(), gain->get_input());
    b.Connect(gain->get_output(), filter->get_input());
    diagram_ = b.Build();
    context_ = diagram_->CreateDefaultContext();
    tuner_ = std::make_unique<systems::ParameterTuner>(context_.get(), 1e-3);
  }
  /// Ticks the tuner in a thread of its own, as a run would.
  void StartTicking() {
    ticker_ = std::thread([this] {
      for (long k = 0; !stop_.load(); ++k) {
        tuner_->ApplyDue(k * 1e-3);
        std::this_thread::sleep_for(std::chrono::microseconds(200));
      }
    });
  }
  void TearDown() override {
    stop_.store(true);
    if (ticker_.joinable()) ticker_.join();
  }
  std::unique_ptr<systems::Diagram> diagram_;
  std::unique_ptr<systems::Context> context_;
  std::unique_ptr<systems::ParameterTuner> tuner_;
  std::thread ticker_;
  std::atomic<bool> stop_{false};
};

TEST_F(ParameterServer, ListsSetsAndRefusesParameters) {
  FoxgloveServerOptions o;
  o.tuner = tuner_.get();
  FoxgloveServer server(o);
  server.Start();
  StartTicking();
  WsTestClient client(server.port());
  const json info = ReadOp(client, "serverInfo");
  EXPECT_EQ(info["capabilities"], json::array({"time", "parameters", "parametersSubscribe"}));
  const json listed = json::parse(info["metadata"]["parameters"].get<std::string>());
  ASSERT_EQ(listed.size(), 2u);
  EXPECT_EQ(listed[0]["name"], "gain.k");
  EXPECT_EQ(listed[1]["name"], "filter.tau");
  EXPECT_EQ(listed[1]["unit"], "s");
  EXPECT_EQ(listed[0]["ramp_time"], 0.1);
  EXPECT_EQ(listed[0]["settable"], true);

  client.SendText(R"({"op":"getParameters","parameterNames":[],"id":"g"})");
  json values = ReadOp(client, "parameterValues");
  EXPECT_EQ(values["id"], "g");
  EXPECT_EQ(values["parameters"][0]["name"], "gain.k");
  EXPECT_EQ(values["parameters"][0]["value"], 2.0);

  client.SendText(
      R"({"op":"setParameters","parameters":[{"name":"gain.k","value":3.5}],"id":"s"})");
  values = ReadOp(client, "parameterValues");
  EXPECT_EQ(values["id"], "s");
  EXPECT_EQ(values["parameters"][0]["value"], 3.5);  // the target (k ramps there over 0.1 s)
  // Within the ramp of 100 ticks the context reaches it.
  for (int i = 0; i < 200 && tuner_->Value(0) != 3.5; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  EXPECT_EQ(tuner_->Value(0), 3.5);

  client.SendText(
      R"({"op":"setParameters","parameters":[{"name":"filter.tau","value":-1}],"id":"x"})");
  json status = ReadOp(client, "status");
  EXPECT_EQ(status["level"], 2);
  EXPECT_NE(status["message"].get<std::string>().find("out of range"), std::string::npos) << status;
  EXPECT_EQ(tuner_->Value(1), 0.5);
  client.SendText(R"({"op":"setParameters","parameters":[{"name":"nope","value":1}],"id":"x"})");
  status = ReadOp(client, "status");
  EXPECT_NE(status["message"].get<std::string>().find("no parameter 'nope'"), std::string::npos);
}

TEST_F(ParameterServer, ReadOnlyAndDisabledSettingAreRefusedWithAStatus) {
  systems::ParameterTuner& tuner = *tuner_;
  tuner.SetReadOnly("gain.k", "a safety-relevant gain on this rig");
  FoxgloveServerOptions o;
  o.tuner = &tuner;
  FoxgloveServer server(o);
  server.Start();
  WsTestClient client(server.port());
  client.SendText(R"({"op":"setParameters","parameters":[{"name":"gain.k","value":1}]})");
  const json status = ReadOp(client, "status");
  EXPECT_NE(status["message"].get<std::string>().find("read-only"), std::string::npos) << status;
  tuner.DisableSetting("hardware without --live-tune");
  client.SendText(R"({"op":"setParameters","parameters":[{"name":"gain.k","value":1}]})");
  EXPECT_NE(ReadOp(client, "status")["message"].get<std::string>().find("--live-tune"),
            std::string::npos);
}

TEST_F(ParameterServer, SubscribersGetUpdatesAsTheValueMoves) {
  FoxgloveServerOptions o;
  o.tuner = tuner_.get();
  FoxgloveServer server(o);
  server.Start();
  StartTicking();
  WsTestClient client(server.port());
  client.SendText(R"({"op":"subscribeParameterUpdates","parameterNames":["gain.k"]})");
  EXPECT_EQ(ReadOp(client, "parameterValues")["parameters"][0]["value"], 2.0);
  client.SendText(R"({"op":"setParameters","parameters":[{"name":"gain.k","value":4}]})");
  // Updates follow the ramp until the target.
  double last = 2.0;
  for (int i = 0; i < 200 && last != 4.0; ++i) {
    const json v = ReadOp(client, "parameterValues");
    ASSERT_FALSE(v.is_null());
    const double now = v["parameters"][0]["value"];
    EXPECT_GE(now, last);
    last = now;
  }
  EXPECT_EQ(last, 4.0);
}

TEST(FoxgloveServer, AFullQueueDropsAndCountsWithoutBlockingTheProducer) {
  FoxgloveServerOptions o;
  o.queue_capacity = 16;
  FoxgloveServer server(o);  // not started: nothing drains the queue
  const int ch = server.AddChannel(LiveChannel("/a", "s", {{"x", Kind::kNumber, ""}}));
  int accepted = 0;
  for (int i = 0; i < 26; ++i) accepted += server.Publish(ch, i * 1e-3, std::vector<double>{1.0});
  EXPECT_EQ(accepted, 16);
  const LiveCounters c = server.counters();
  EXPECT_EQ(c.published, 26);
  EXPECT_EQ(c.dropped_in_queue, 10);
}

// A client that stops reading loses message data (counted for it); a client that reads gets every
// message; the server's queue drops nothing.
TEST(FoxgloveServer, AStalledClientLosesMessagesWithoutHoldingBackAnother) {
  FoxgloveServerOptions o;
  o.client_buffer_bytes = 256 << 10;
  FoxgloveServer server(o);
  std::vector<LiveField> fields;
  for (int i = 0; i < 24; ++i)
    fields.push_back({std::string("x").append(std::to_string(i)), Kind::kNumber, ""});
  const int ch = server.AddChannel(LiveChannel("/wide", "s", fields));
  server.Start();
  const std::string subscribe =
      R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":)" + std::to_string(ch) + "}]}";
  WsTestClient stalled(server.port(), "foxglove.websocket.v1", 4096);
  stalled.SendText(subscribe);
  Sync(stalled);  // from now on it reads nothing
  WsTestClient reader(server.port());
  reader.SendText(subscribe);
  Sync(reader);

  constexpr int kMessages = 20000;  // ≈ 12 MB: more than the kernel buffers of the stalled one
  std::atomic<int> received{0};
  std::atomic<bool> done{false};
  std::thread read([&] {
    while (received.load() < kMessages) {
      auto f = reader.Read(std::chrono::milliseconds(5000));
      if (!f) break;
      if (!f->text && f->data[0] == 1) received.fetch_add(1);
    }
    done.store(true);
  });
  std::vector<double> row(24);
  int refused = 0;  // by a full queue, then published again
  for (int i = 0; i < kMessages; ++i) {
    for (int k = 0; k < 24; ++k) row[k] = 1.0 / 3.0 + i + k;
    // Paced in bursts, and published again if the server's queue was full: only the clients'
    // own buffers are under test here.
    while (!server.Publish(ch, i * 1e-3, row)) {
      ++refused;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    // 20 000 messages/s: more than a 1 kHz run with a dozen channels publishes. A reader that a
    // loaded machine has not scheduled for a while is waited for (at most 100 messages, ≈ 60 kB,
    // behind, well within its 256 KiB), so that only the stalled client's buffer overflows; the
    // stalled one is never waited for.
    if (i % 200 == 199) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (i % 50 == 49) {
      const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
      while (received.load() < i + 1 - 100 && !done.load() &&
             std::chrono::steady_clock::now() < deadline)
        std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
  }
  read.join();
  EXPECT_EQ(received.load(), kMessages);
  const LiveCounters c = server.counters();
  ASSERT_EQ(c.clients.size(), 2u);
  EXPECT_GT(c.clients[0].dropped, 0) << "the stalled client lost nothing";
  EXPECT_EQ(c.clients[1].dropped, 0);
  EXPECT_EQ(c.clients[1].sent, kMessages);
  EXPECT_EQ(c.clients[0].sent + c.clients[0].dropped, kMessages);
  EXPECT_EQ(c.dropped_in_queue, refused);
  EXPECT_EQ(c.published, kMessages + refused);
}

}  // namespace
}  // namespace forcesync::live
