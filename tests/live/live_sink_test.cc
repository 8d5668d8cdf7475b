#include "live/live_sink.h"

#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <map>
#include <nlohmann/json.hpp>
#include <thread>

#include "systems/framework/diagram_builder.h"
#include "systems/framework/event_executor.h"
#include "systems/framework/parameter_tuner.h"
#include "systems/primitives/first_order_filter.h"
#include "systems/primitives/gain.h"
#include "systems/primitives/sine_source.h"
#include "systems/primitives/zero_order_hold.h"
#include "systems/simulation/logger.h"
#include "systems/simulation/simulator.h"
#include "tests/live/ws_test_client.h"
#include "tests/support/counting_allocator.h"

namespace forcesync::live {
namespace {

using nlohmann::json;

TEST(LiveSink, RefusesUnknownColumnsNamingTheKnownOnes) {
  FoxgloveServer server({});
  LiveSink sink(&server);
  EXPECT_THROW(sink.SetColumns({"x"}), std::invalid_argument);
  EXPECT_THROW(sink.AddRowChannel("/a", {"x"}), std::invalid_argument);  // no columns yet
  sink.SetColumns({"t", "x", "y"});
  try {
    sink.AddRowChannel("/a", {"x", "z"});
    FAIL() << "unknown column accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no column 'z'; the columns are: x, y"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(sink.AddRowChannel("/b", {"x"}, {"m", "s"}), std::invalid_argument);
  EXPECT_THROW(sink.SetFinalTime(0.0), std::invalid_argument);
}

// Every row a Simulator logs reaches a subscribed client, equal to the logged values.
TEST(LiveSink, PublishesTheLoggersRowsAsTheSimulatorLogsThem) {
  systems::DiagramBuilder b("loop");
  auto* sine = b.AddSystem<primitives::SineSource<double>>("sine", 1.0, 3.0);
  auto* hold = b.AddSystem<primitives::ZeroOrderHold<double>>("hold", 1e-3);
  auto* filter = b.AddSystem<primitives::FirstOrderFilter<double>>("filter", 0.05);
  b.Connect(sine->get_output(), hold->get_input());
  b.Connect(hold->get_output(), filter->get_input());
  auto diagram = b.Build();
  systems::SimulatorConfig config;
  config.integrator = systems::IntegratorKind::kRk4;
  config.settings.fixed_step = 1e-4;
  systems::Simulator sim(*diagram, config);
  systems::Logger logger(5e-3);
  logger.AddPort(hold->get_output(), "u");
  logger.AddPort(filter->get_output(), "y");
  sim.AddLogger(&logger);

  FoxgloveServer server({});
  LiveSink sink(&server);
  sink.AttachTo(&logger);
  const int ch = sink.AddRowChannel("/trajectory", {"y", "u"}, {"1", "1"});
  sink.SetFinalTime(0.5);
  server.Start();
  test::WsTestClient client(server.port());
  client.SendText(R"({"op":"subscribe","subscriptions":[{"id":3,"channelId":)" +
                  std::to_string(ch) + "}]}");
  client.SendText(R"({"op":"sync"})");
  ASSERT_TRUE(client.ReadTextContaining("unknown op 'sync'"));

  ASSERT_TRUE(sim.AdvanceTo(0.5).ok());
  std::map<double, json> received;
  while (static_cast<int>(received.size()) < logger.num_rows()) {
    auto f = client.Read();
    if (!f) break;
    if (f->text || f->data[0] != 1) continue;
    const json m = json::parse(f->data.substr(13));
    received[m["t"].get<double>()] = m;
  }
  ASSERT_EQ(static_cast<int>(received.size()), logger.num_rows());
  for (int r = 0; r < logger.num_rows(); ++r) {
    const json& m = received.at(logger.at(r, 0));
    EXPECT_EQ(m["u"].get<double>(), logger.at(r, 1)) << "row " << r;
    EXPECT_EQ(m["y"].get<double>(), logger.at(r, 2)) << "row " << r;
  }
  EXPECT_EQ(server.counters().dropped_in_queue, 0);
}

// A loop that ticks against a clock of its own (EventExecutor::Tick, as the real-time runner
// does), its rows published with SetColumns/PublishRow and its parameters tuned from a client: the
// change arrives at a tick, applies before that tick's updates, and shows in the next rows.
TEST(LiveSink, ATickLoopIsServedAndTunedLive) {
  systems::DiagramBuilder b("controller");
  auto* sine = b.AddSystem<primitives::SineSource<double>>("error_source", 1.0, 5.0, 0.5);
  auto* hold = b.AddSystem<primitives::ZeroOrderHold<double>>("sample", 1e-3);
  auto* gain = b.AddSystem<primitives::Gain<double>>("gain", 2.0);
  b.Connect(sine->get_output(), hold->get_input());
  b.Connect(hold->get_output(), gain->get_input());
  auto diagram = b.Build();
  auto context = diagram->CreateDefaultContext();
  systems::EventExecutor executor(context.get());
  systems::ParameterTuner tuner(context.get(), 1e-3);
  executor.SetParameterTuner(&tuner);

  FoxgloveServerOptions o;
  o.tuner = &tuner;
  FoxgloveServer server(o);
  LiveSink sink(&server);
  sink.SetColumns({"t", "e", "u"});
  const int ch = sink.AddRowChannel("/command", {"e", "u"});
  server.Start();
  test::WsTestClient client(server.port());
  client.SendText(R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":)" +
                  std::to_string(ch) + "}]}");
  client.SendText(R"({"op":"sync"})");
  ASSERT_TRUE(client.ReadTextContaining("unknown op 'sync'"));

  std::vector<std::array<double, 3>> rows;
  bool requested = false;
  for (int k = 0; k < 400; ++k) {
    const double t = k * 1e-3;
    ASSERT_TRUE(executor.Tick(t).ok);
    const std::array<double, 3> row = {t, context->GetOutput(hold->get_output()),
                                       context->GetOutput(gain->get_output())};
    rows.push_back(row);
    sink.PublishRow(row);
    if (k == 100) {
      client.SendText(
          R"({"op":"setParameters","parameters":[{"name":"gain.k","value":3}],"id":"k"})");
      requested = true;
    }
    if (requested && tuner.changes().empty())
      std::this_thread::sleep_for(std::chrono::milliseconds(1));  // let the request arrive
  }
  const auto changes = tuner.changes();
  ASSERT_EQ(changes.size(), 1u);
  const double tc = changes[0].time;
  EXPECT_GT(tc, 0.1);
  // Before the change u = 2 e; at its tick k has moved one ramp step (of 100) towards 3.
  for (const auto& r : rows) {
    if (r[0] < tc) {
      EXPECT_DOUBLE_EQ(r[2], 2.0 * r[1]) << "t = " << r[0];
    } else if (r[0] == tc) {
      EXPECT_DOUBLE_EQ(r[2], 2.01 * r[1]) << "t = " << r[0];
    }
  }
  // Every row reached the client, equal.
  std::map<double, json> received;
  while (received.size() < rows.size()) {
    auto f = client.Read();
    if (!f) break;
    if (!f->text && f->data[0] == 1) {
      const json m = json::parse(f->data.substr(13));
      received[m["t"].get<double>()] = m;
    }
  }
  ASSERT_EQ(received.size(), rows.size());
  for (const auto& r : rows) EXPECT_EQ(received.at(r[0])["u"].get<double>(), r[2]);
}

// The run's side allocates nothing: rows, free-form messages with texts, the time, the progress.
TEST(LiveSink, PublishingAllocatesNothing) {
  FoxgloveServerOptions o;
  o.queue_capacity = 64;  // fills: dropping allocates nothing either
  FoxgloveServer server(o);
  LiveSink sink(&server);
  sink.SetColumns({"t", "x", "y"});
  sink.AddRowChannel("/xy", {"x", "y"});
  const int state =
      sink.AddChannel("/supervisor/state", "s", {{"state", LiveField::Kind::kText, ""}}, 0.01);
  sink.SetFinalTime(1.0);
  long allocations = -1;
  {
    forcesync::test::AllocationCounter counter;
    for (int k = 0; k < 200; ++k) {
      const double row[3] = {k * 1e-3, 1.0, 2.0};
      sink.PublishRow(row);
      const std::string_view text[1] = {"a state name longer than the small-string buffer"};
      sink.Publish(state, k * 1e-3, {}, text);
    }
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0) << "heap allocations while publishing";
  EXPECT_GT(server.counters().dropped_in_queue, 0);
}

}  // namespace
}  // namespace forcesync::live
