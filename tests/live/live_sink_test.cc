#include "live/live_sink.h"

#include <gtest/gtest.h>

#include <map>
#include <nlohmann/json.hpp>

#include "systems/framework/diagram_builder.h"
#include "systems/primitives/first_order_filter.h"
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
