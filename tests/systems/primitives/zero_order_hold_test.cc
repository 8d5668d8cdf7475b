#include "systems/primitives/zero_order_hold.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <vector>

#include "systems/framework/diagram_builder.h"
#include "systems/primitives/gain.h"
#include "systems/primitives/time_function_source.h"
#include "systems/simulation/logger.h"
#include "systems/simulation/simulator.h"
#include "tests/systems/primitives/primitives_test_util.h"

namespace forcesync::primitives {
namespace {

using ::testing::HasSubstr;

// u(t) = t, so a held value is the time at which it was sampled.
TEST(ZeroOrderHoldTest, SamplesAtExactlyOffsetPlusKPeriodsAndHolds) {
  constexpr double kPeriod = 0.1, kOffset = 0.03;
  systems::DiagramBuilder builder("d");
  auto* clock = builder.AddSystem<TimeFunctionSource<double>>("clock", [](double t) { return t; });
  auto* zoh = builder.AddSystem<ZeroOrderHold<double>>("zoh", kPeriod, kOffset, -1.0);
  builder.Connect(clock->get_output(), zoh->get_input());
  auto diagram = builder.Build();
  systems::Simulator sim(*diagram);
  std::vector<double> event_times, held;
  const auto zoh_y = zoh->get_output();
  sim.AddMonitor([&](const systems::Context& c) {
    event_times.push_back(c.time());
    held.push_back(c.GetOutput(zoh_y));
    return systems::MonitorDecision::Continue();
  });
  systems::Logger log(0.01);
  log.AddPort(zoh->get_output(), "y");
  sim.AddLogger(&log);
  ASSERT_TRUE(sim.AdvanceTo(1.0).ok());

  ASSERT_EQ(event_times.size(), 10u);  // 0.03, 0.13, …, 0.93
  EXPECT_EQ(sim.stats().events, 10);
  for (size_t k = 0; k < event_times.size(); ++k) {
    EXPECT_EQ(event_times[k], kOffset + static_cast<double>(k) * kPeriod) << "k = " << k;
    EXPECT_EQ(held[k], event_times[k]) << "k = " << k;
  }
  ASSERT_EQ(log.num_rows(), 101);
  for (int r = 0; r < log.num_rows(); ++r) {
    const double t = log.at(r, 0);
    const double last = test::LastSampleTime(t, kPeriod, kOffset);
    EXPECT_EQ(log.at(r, 1), last < 0 ? -1.0 : last) << "t = " << t;
  }
}

TEST(ZeroOrderHoldTest, HoldsVectors) {
  systems::DiagramBuilder builder("d");
  auto* source = builder.AddSystem<TimeFunctionSource<Eigen::Vector2d>>(
      "source", [](double t) { return Eigen::Vector2d(t, -2.0 * t); });
  auto* zoh = builder.AddSystem<ZeroOrderHold<Eigen::Vector2d>>("zoh", 0.25);
  builder.Connect(source->get_output(), zoh->get_input());
  auto diagram = builder.Build();
  systems::Simulator sim(*diagram);
  systems::Logger log(0.05);
  log.AddPort(zoh->get_output(), "y");
  sim.AddLogger(&log);
  ASSERT_TRUE(sim.AdvanceTo(1.0).ok());
  ASSERT_EQ(log.num_rows(), 21);
  for (int r = 0; r < log.num_rows(); ++r) {
    const double last = test::LastSampleTime(log.at(r, 0), 0.25, 0.0);
    EXPECT_EQ(log.at(r, 1), last);
    EXPECT_EQ(log.at(r, 2), -2.0 * last);
  }
}

TEST(ZeroOrderHoldTest, HasNoFeedthroughSoItBreaksLoops) {
  systems::DiagramBuilder builder("d");
  auto* zoh = builder.AddSystem<ZeroOrderHold<double>>("zoh", 0.1, 0.0, 1.0);
  auto* gain = builder.AddSystem<Gain<double>>("gain", 0.5);
  builder.Connect(zoh->get_output(), gain->get_input());
  builder.Connect(gain->get_output(), zoh->get_input());
  auto diagram = builder.Build();  // not an algebraic loop
  systems::Simulator sim(*diagram);
  ASSERT_TRUE(sim.AdvanceTo(0.35).ok());  // samples at 0, 0.1, 0.2, 0.3: 1 → 0.5 → … → 1/16
  EXPECT_EQ(sim.context().GetOutput(zoh->get_output()), 1.0 / 16.0);
}

TEST(ZeroOrderHoldTest, RefusesBadPeriodOffsetAndInitialValue) {
  std::string e = test::ParameterErrorOf([] { ZeroOrderHold<double>("sampler", 0.0); });
  EXPECT_THAT(e, HasSubstr("ZeroOrderHold 'sampler'"));
  EXPECT_THAT(e, HasSubstr("period [s] = 0"));
  EXPECT_THAT(e, HasSubstr("> 0"));
  e = test::ParameterErrorOf([] { ZeroOrderHold<double>("sampler", 0.001, -0.5); });
  EXPECT_THAT(e, HasSubstr("offset [s] = -0.5"));
  EXPECT_THAT(e, HasSubstr(">= 0"));
  e = test::ParameterErrorOf([] { ZeroOrderHold<double>("sampler", NAN); });
  EXPECT_THAT(e, HasSubstr("period [s] = nan"));
  e = test::ParameterErrorOf(
      [] { ZeroOrderHold<Eigen::Vector2d>("sampler", 0.1, 0.0, Eigen::Vector2d(NAN, 0)); });
  EXPECT_THAT(e, HasSubstr("initial[0] = nan"));
}

}  // namespace
}  // namespace forcesync::primitives
