#include "systems/primitives/command_latency.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "systems/framework/diagram_builder.h"
#include "systems/framework/framework_error.h"
#include "systems/primitives/time_function_source.h"
#include "systems/primitives/zero_order_hold.h"
#include "systems/simulation/simulator.h"

namespace forcesync::primitives {
namespace {

using ::testing::HasSubstr;

constexpr double kT = 1e-3, kH = 1e-4;

/// The controller's command u_k = t_k (held from t_k), through `make`'s latency block; returns the
/// applied command sampled just before each clock step up to `until` (index: clock step).
template <typename Make>
std::vector<double> Applied(Make make, double until) {
  systems::DiagramBuilder b("d");
  auto* clock = b.AddSystem<TimeFunctionSource<double>>("clock", [](double t) { return t; });
  auto* hold = b.AddSystem<ZeroOrderHold<double>>("controller", kT, 0.0, -1.0);
  CommandLatency* latency = make(b);
  b.Connect(clock->get_output(), hold->get_input());
  b.Connect(hold->get_output(), latency->get_input());
  auto d = b.Build();
  systems::Simulator sim(*d);
  std::vector<double> out;
  const int steps = static_cast<int>(std::lround(until / kH));
  for (int m = 1; m <= steps; ++m) {
    EXPECT_TRUE(sim.AdvanceTo(m * kH - 0.5 * kH).ok());
    out.push_back(sim.context().GetOutput(latency->get_output()));
  }
  return out;
}

// A constant 0.25 ms is taken at the next clock step, 0.3 ms after each tick: from then until
// 0.3 ms after the next tick the output is that tick's command.
TEST(CommandLatencyTest, AConstantLatencyAppliesEachCommandAtTheClockStepAfterIt) {
  const std::vector<double> y = Applied(
      [](systems::DiagramBuilder& b) {
        return b.AddSystem<CommandLatency>("latency", kT, kH, 2.5e-4, 0.0, 1, 7.0);
      },
      3e-3);
  for (size_t i = 0; i < y.size(); ++i) {
    const double t = (static_cast<double>(i) + 0.5) * kH;  // the sample's instant
    const double applied_tick = std::floor((t - 3e-4) / kT + 1e-9);
    if (applied_tick < 0)
      EXPECT_EQ(y[i], 7.0) << t;  // the initial command before t_0 + L_0
    else
      EXPECT_NEAR(y[i], applied_tick * kT, 1e-12) << t;
  }
}

// Jittered latencies are a function of (seed, k): the same seed gives the same latencies, another
// seed others; every latency stays inside the tick and around the nominal value.
TEST(CommandLatencyTest, JitterIsAFunctionOfTheSeedAndTheTickAndStaysInsideTheTick) {
  const CommandLatency a("a", kT, kH, 4e-4, 3e-4, 11);
  const CommandLatency b("b", kT, kH, 4e-4, 3e-4, 11);
  const CommandLatency c("c", kT, kH, 4e-4, 3e-4, 12);
  int differ = 0, low = 0, high = 0;
  for (long k = 0; k < 2000; ++k) {
    EXPECT_EQ(a.StepsOfTick(k), b.StepsOfTick(k));
    differ += a.StepsOfTick(k) != c.StepsOfTick(k);
    EXPECT_GE(a.LatencyOfTick(k), 1e-4 - 1e-12);  // 0.4 − 0.3 ms, up to the clock
    EXPECT_LE(a.LatencyOfTick(k), 7e-4 + 1e-12);
    low += a.StepsOfTick(k) <= 2;
    high += a.StepsOfTick(k) >= 6;
  }
  EXPECT_GT(differ, 1000);
  EXPECT_GT(low, 200);  // both tails are drawn
  EXPECT_GT(high, 200);
  const CommandLatency wide("w", kT, kH, 9e-4, 9e-4, 3);  // clamped to [0, T − h]
  for (long k = 0; k < 500; ++k) {
    EXPECT_GE(wide.StepsOfTick(k), 0);
    EXPECT_LE(wide.StepsOfTick(k), 9);
  }
}

// A recorded sequence is applied tick by tick and repeats past its end.
TEST(CommandLatencyTest, ARecordedSequenceIsAppliedTickByTickAndRepeats) {
  const std::vector<double> y = Applied(
      [](systems::DiagramBuilder& b) {
        return b.AddSystem<CommandLatency>("latency", kT, kH, std::vector<double>{1e-4, 6e-4},
                                           -1.0);
      },
      4e-3);
  const CommandLatency block("latency", kT, kH, std::vector<double>{1e-4, 6e-4});
  EXPECT_EQ(block.StepsOfTick(0), 1);
  EXPECT_EQ(block.StepsOfTick(1), 6);
  EXPECT_EQ(block.StepsOfTick(2), 1);
  // Tick 1's command (1 ms) first shows 0.6 ms after it: at 1.65 ms, not at 1.55 ms.
  EXPECT_NEAR(y[15], 0.0, 1e-12);
  EXPECT_NEAR(y[16], 1e-3, 1e-12);
  // Tick 2's (2 ms) 0.1 ms after it.
  EXPECT_NEAR(y[20], 1e-3, 1e-12);
  EXPECT_NEAR(y[21], 2e-3, 1e-12);
}

TEST(CommandLatencyTest, RefusesBadSettingsNamingThem) {
  EXPECT_THAT([] { CommandLatency("l", kT, 3e-4, 0.0, 0.0, 1); },
              testing::ThrowsMessage<systems::ParameterError>(HasSubstr("whole multiple")));
  EXPECT_THAT([] { CommandLatency("l", kT, kH, -1e-4, 0.0, 1); },
              testing::ThrowsMessage<systems::ParameterError>(HasSubstr("latency [s]")));
  EXPECT_THAT([] { CommandLatency("l", kT, kH, 0.0, -1.0, 1); },
              testing::ThrowsMessage<systems::ParameterError>(HasSubstr("jitter [s]")));
  EXPECT_THAT([] { CommandLatency("l", kT, kH, std::vector<double>{}); },
              testing::ThrowsMessage<systems::ParameterError>(HasSubstr("empty")));
  EXPECT_THAT(
      [] {
        CommandLatency("l", kT, kH, std::vector<double>{1e-4, -2e-4});
      },
      testing::ThrowsMessage<systems::ParameterError>(HasSubstr("sequence[1]")));
}

}  // namespace
}  // namespace forcesync::primitives
