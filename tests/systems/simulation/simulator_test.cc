#include "systems/simulation/simulator.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>

#include "systems/framework/diagram_builder.h"
#include "tests/support/counting_allocator.h"
#include "tests/systems/simulation/simulator_test_blocks.h"

namespace forcesync::systems {
namespace {

using test::Clock;
using test::LinearOde;
using test::PoisonAfter;
using test::Recorder;
using test::SampledGain;
using test::ScalarIntegrator;
using ::testing::HasSubstr;

const IntegratorKind kAllKinds[] = {IntegratorKind::kCvodeAdams, IntegratorKind::kCvodeBdf,
                                    IntegratorKind::kDopri5, IntegratorKind::kRk4};

SimulatorConfig ConfigFor(IntegratorKind kind) {
  SimulatorConfig config;
  config.integrator = kind;
  config.settings.rtol = 1e-10;
  config.settings.atol = 1e-12;
  config.settings.fixed_step = 1e-3;
  return config;
}

class SimulatorAllIntegratorsTest : public ::testing::TestWithParam<IntegratorKind> {};

TEST_P(SimulatorAllIntegratorsTest, HarmonicOscillatorMatchesClosedForm) {
  Eigen::MatrixXd a(2, 2);
  a << 0, 1, -4, 0;  // ω = 2 rad/s
  LinearOde osc("osc", a, Eigen::Vector2d(1, 0));
  Simulator sim(osc, ConfigFor(GetParam()));
  Logger log(0.05);
  log.AddPort(osc.y_, "x");
  sim.AddLogger(&log);
  const SimulationStatus status = sim.AdvanceTo(3.0);
  ASSERT_TRUE(status.ok()) << status.message;
  ASSERT_EQ(log.num_rows(), 61);
  const double tol = GetParam() == IntegratorKind::kRk4 ? 1e-9 : 1e-6;
  for (int r = 0; r < log.num_rows(); ++r) {
    const double t = log.at(r, 0);
    EXPECT_DOUBLE_EQ(t, 0.05 * r);
    EXPECT_NEAR(log.at(r, 1), std::cos(2 * t), tol) << "t = " << t;
    EXPECT_NEAR(log.at(r, 2), -2 * std::sin(2 * t), 2 * tol) << "t = " << t;
  }
  EXPECT_GT(sim.stats().steps, 0);
  EXPECT_GT(sim.stats().rhs_evaluations, 0);
}

// x' = u, u_k = −K x(t_k) held: x_{k+1} = (1 − K dt) x_k exactly (for exact integration of u).
TEST_P(SimulatorAllIntegratorsTest, SampledDataLoopMatchesDiscreteSolution) {
  const test::SampledLoop loop(2.0, 0.1);
  const auto& d = loop.diagram;
  auto* plant = loop.plant;
  Simulator sim(*d, ConfigFor(GetParam()));
  Logger log(0.1);
  log.AddPort(plant->y_, "x");
  sim.AddLogger(&log);
  ASSERT_TRUE(sim.AdvanceTo(2.0).ok());
  ASSERT_EQ(log.num_rows(), 21);
  for (int k = 0; k < log.num_rows(); ++k)
    EXPECT_NEAR(log.at(k, 1), std::pow(1 - 2.0 * 0.1, k), 1e-9) << "k = " << k;
  EXPECT_EQ(sim.stats().events, 21);
}

TEST_P(SimulatorAllIntegratorsTest, NoHeapAllocationPerStep) {
  DiagramBuilder b("loop");
  auto* plant = b.AddSystem<ScalarIntegrator>("plant", 1.0);
  auto* ctrl = b.AddSystem<SampledGain>("ctrl", 0.5, 0.001);
  Eigen::MatrixXd a(2, 2);
  a << 0, 1, -4, -0.1;
  b.AddSystem<LinearOde>("osc", a, Eigen::Vector2d(1, 0));
  b.Connect(plant->y_, ctrl->y_in_);
  b.Connect(ctrl->u_, plant->u_);
  auto d = b.Build();
  Simulator sim(*d, ConfigFor(GetParam()));
  Logger log(0.01);
  log.AddPort(plant->y_, "x");
  sim.AddLogger(&log);
  int monitor_calls = 0;
  sim.AddMonitor([&](const Context&) {
    ++monitor_calls;
    return MonitorDecision::Continue();
  });
  ASSERT_TRUE(sim.AdvanceTo(0.05).ok());  // initialised and warmed up
  log.Reserve(200);
  long allocations = 0;
  SimulationStatus status;
  {
    forcesync::test::AllocationCounter counter;
    status = sim.AdvanceTo(1.0);
    allocations = counter.count();
  }
  ASSERT_TRUE(status.ok());
  EXPECT_EQ(allocations, 0) << "heap allocations while stepping";
  EXPECT_GT(sim.stats().steps, 900);
  EXPECT_GT(monitor_calls, 900);
}

TEST_P(SimulatorAllIntegratorsTest, TwoRunsGiveBitIdenticalLogs) {
  auto run = [&] {
    const test::SampledLoop loop(3.0, 0.01);
    const auto& d = loop.diagram;
    auto* plant = loop.plant;
    auto* ctrl = loop.controller;
    Simulator sim(*d, ConfigFor(GetParam()));
    Logger log(0.005);
    log.AddPort(plant->y_, "x");
    log.AddPort(ctrl->u_, "u");
    sim.AddLogger(&log);
    EXPECT_TRUE(sim.AdvanceTo(1.0).ok());
    std::vector<double> data;
    for (int r = 0; r < log.num_rows(); ++r)
      for (int c = 0; c < log.num_columns(); ++c) data.push_back(log.at(r, c));
    return data;
  };
  const auto first = run();
  const auto second = run();
  ASSERT_EQ(first.size(), second.size());
  for (size_t i = 0; i < first.size(); ++i)
    ASSERT_EQ(std::memcmp(&first[i], &second[i], sizeof(double)), 0) << "entry " << i;
}

TEST_P(SimulatorAllIntegratorsTest, NanStopsTheRunNamingTimeBlockAndPortAndKeepsTheLog) {
  DiagramBuilder b("loop");
  auto* plant = b.AddSystem<ScalarIntegrator>("plant", 1.0);
  auto* poison = b.AddSystem<PoisonAfter>("poison", 0.5);
  auto* ctrl = b.AddSystem<SampledGain>("ctrl", 1.0, 0.01);
  b.Connect(plant->y_, poison->u_);
  b.Connect(poison->y_, ctrl->y_in_);
  b.Connect(ctrl->u_, plant->u_);
  auto d = b.Build();
  Simulator sim(*d, ConfigFor(GetParam()));
  Logger log(0.1);
  log.AddPort(plant->y_, "x");
  sim.AddLogger(&log);
  const SimulationStatus status = sim.AdvanceTo(2.0);
  EXPECT_EQ(status.outcome, SimulationStatus::Outcome::kNonFinite);
  EXPECT_NEAR(status.time, 0.5, 1e-12);
  EXPECT_EQ(status.block, "poison");
  EXPECT_THAT(status.message, HasSubstr("poison"));
  EXPECT_THAT(status.message, HasSubstr("t = 0.5"));
  EXPECT_EQ(log.num_rows(), 5);  // rows at 0, 0.1, …, 0.4 are kept
  for (int r = 0; r < log.num_rows(); ++r) EXPECT_TRUE(std::isfinite(log.at(r, 1)));
}

TEST_P(SimulatorAllIntegratorsTest, NanInContinuousPathNamesTheBlock) {
  // The poisoned value feeds a derivative directly (no discrete block in between).
  DiagramBuilder b("loop");
  auto* clock = b.AddSystem<Clock>("clock");
  auto* poison = b.AddSystem<PoisonAfter>("poison", 0.25);
  auto* plant = b.AddSystem<ScalarIntegrator>("plant", 0.0);
  b.Connect(clock->y_, poison->u_);
  b.Connect(poison->y_, plant->u_);
  auto d = b.Build();
  SimulatorConfig config = ConfigFor(GetParam());
  config.settings.max_step = 1e-3;
  Simulator sim(*d, config);
  const SimulationStatus status = sim.AdvanceTo(1.0);
  EXPECT_EQ(status.outcome, SimulationStatus::Outcome::kNonFinite);
  EXPECT_EQ(status.block, "poison");
  EXPECT_THAT(status.port, HasSubstr("y"));
  EXPECT_GE(status.time, 0.25);
  EXPECT_LE(status.time, 0.25 + 2e-3);
  EXPECT_LT(sim.context().time(), 0.25 + 1e-12);  // context holds the last good instant
}

INSTANTIATE_TEST_SUITE_P(AllIntegrators, SimulatorAllIntegratorsTest,
                         ::testing::ValuesIn(kAllKinds), [](const auto& info) {
                           std::string n(IntegratorKindName(info.param));
                           for (char& c : n)
                             if (c == '-') c = '_';
                           return n;
                         });

TEST(SimulatorTest, UpdatesHappenAtExactlyKPeriodPlusOffset) {
  std::vector<Recorder::Entry> journal;
  const test::ClockedRecorder loop(0.003, 0.0015, &journal);
  Simulator sim(*loop.diagram);
  ASSERT_TRUE(sim.AdvanceTo(1.0).ok());
  ASSERT_EQ(journal.size(), 333u);  // 0.0015 + k·0.003 ≤ 1 for k = 0..332
  for (size_t k = 0; k < journal.size(); ++k) {
    EXPECT_EQ(journal[k].time, 0.0015 + static_cast<double>(k) * 0.003) << "k = " << k;
    EXPECT_EQ(journal[k].input, journal[k].time);  // inputs are evaluated at the event time
  }
}

TEST(SimulatorTest, MultiRateUpdatesRunInDataFlowOrderWhateverTheInsertionOrder) {
  // fast (0.1 s) reads slow (0.2 s): at t = 0.2k both are due and fast must see slow's new count.
  for (bool slow_first : {true, false}) {
    std::vector<Recorder::Entry> journal;
    DiagramBuilder b("d");
    auto* clock = b.AddSystem<Clock>("clock");
    Recorder* slow = nullptr;
    Recorder* fast = nullptr;
    if (slow_first) {
      slow = b.AddSystem<Recorder>("slow", 0, 0.2, 0.0, &journal);
      fast = b.AddSystem<Recorder>("fast", 1, 0.1, 0.0, &journal);
    } else {
      fast = b.AddSystem<Recorder>("fast", 1, 0.1, 0.0, &journal);
      slow = b.AddSystem<Recorder>("slow", 0, 0.2, 0.0, &journal);
    }
    b.Connect(clock->y_, slow->u_);
    b.Connect(slow->y_, fast->u_);
    auto d = b.Build();
    Simulator sim(*d);
    ASSERT_TRUE(sim.AdvanceTo(0.4).ok());
    // Expected journal: t=0: slow, fast(sees 1); t=0.1: fast(1); t=0.2: slow, fast(2); 0.3:
    // fast(2); t=0.4: slow, fast(3).
    std::vector<std::pair<int, double>> got;
    for (const auto& e : journal) got.push_back({e.id, e.id == 1 ? e.input : -1.0});
    const std::vector<std::pair<int, double>> want = {{0, -1}, {1, 1}, {1, 1},  {0, -1},
                                                      {1, 2},  {1, 2}, {0, -1}, {1, 3}};
    EXPECT_EQ(got, want) << (slow_first ? "slow added first" : "fast added first");
  }
}

TEST(SimulatorTest, IndependentUpdatesAtTheSameInstantRunInInsertionOrder) {
  std::vector<Recorder::Entry> journal;
  DiagramBuilder b("d");
  auto* clock = b.AddSystem<Clock>("clock");
  auto* second = b.AddSystem<Recorder>("b", 2, 0.5, 0.0, &journal);
  auto* first = b.AddSystem<Recorder>("a", 1, 0.25, 0.0, &journal);
  b.Connect(clock->y_, first->u_);
  b.Connect(clock->y_, second->u_);
  auto d = b.Build();
  Simulator sim(*d);
  ASSERT_TRUE(sim.AdvanceTo(0.5).ok());
  std::vector<int> ids;
  for (const auto& e : journal) ids.push_back(e.id);
  EXPECT_EQ(ids, (std::vector<int>{2, 1, 1, 2, 1}));
}

TEST(SimulatorTest, PureDiscreteDiagramRunsWithoutIntegrator) {
  std::vector<Recorder::Entry> journal;
  const test::ClockedRecorder loop(0.1, 0.0, &journal);
  const auto& d = loop.diagram;
  auto* clock = loop.clock;
  Simulator sim(*d);
  Logger log(0.05);
  log.AddPort(clock->y_, "clock");
  sim.AddLogger(&log);
  ASSERT_TRUE(sim.AdvanceTo(1.0).ok());
  EXPECT_EQ(journal.size(), 11u);
  ASSERT_EQ(log.num_rows(), 21);
  EXPECT_DOUBLE_EQ(log.at(7, 1), 0.35);
  EXPECT_EQ(sim.stats().steps, 0);
}

TEST(SimulatorTest, MonitorStopsTheRunWithItsReason) {
  Eigen::MatrixXd a(1, 1);
  a << 1.0;  // growth
  LinearOde growth("growth", a, Eigen::VectorXd::Ones(1));
  Simulator sim(growth, ConfigFor(IntegratorKind::kCvodeAdams));
  sim.AddMonitor([](const Context& c) {
    return c.continuous_state()[0] > 2.0 ? MonitorDecision::Stop("x above 2")
                                         : MonitorDecision::Continue();
  });
  const SimulationStatus status = sim.AdvanceTo(5.0);
  EXPECT_EQ(status.outcome, SimulationStatus::Outcome::kStoppedByMonitor);
  EXPECT_THAT(status.message, HasSubstr("x above 2"));
  EXPECT_GT(status.time, std::log(2.0));
  EXPECT_LT(status.time, 5.0);
}

TEST(SimulatorTest, AdvanceToContinuesWhereItStopped) {
  const test::SampledLoop loop(2.0, 0.1);
  Simulator sim(*loop.diagram, ConfigFor(IntegratorKind::kRk4));
  ASSERT_TRUE(sim.AdvanceTo(0.35).ok());
  ASSERT_TRUE(sim.AdvanceTo(1.0).ok());
  EXPECT_EQ(sim.stats().events, 11);
  EXPECT_NEAR(sim.context().continuous_state()[0], std::pow(0.8, 10), 1e-12);
}

TEST(SimulatorTest, BadSettingsAndTimesAreRefused) {
  Eigen::MatrixXd a(1, 1);
  a << -1.0;
  LinearOde decay("decay", a, Eigen::VectorXd::Ones(1));
  SimulatorConfig config;
  config.settings.rtol = -1;
  EXPECT_THROW(Simulator(decay, config), std::invalid_argument);
  Simulator sim(decay);
  ASSERT_TRUE(sim.AdvanceTo(1.0).ok());
  EXPECT_THROW(sim.AdvanceTo(0.5), std::invalid_argument);
}

}  // namespace
}  // namespace forcesync::systems

namespace forcesync::systems {
namespace {

using test::Clock;
using test::PoisonAfter;
using test::Recorder;
using test::SampledGain;
using test::ScalarIntegrator;
using ::testing::HasSubstr;

TEST(SimulatorRegressionTest, InitializeAgainMidRunDoesNotRepeatTheCurrentInstant) {
  std::vector<Recorder::Entry> journal;
  const test::ClockedRecorder loop(0.1, 0.0, &journal);
  const auto& d = loop.diagram;
  auto* clock = loop.clock;
  Simulator sim(*d);
  Logger log(0.5);
  log.AddPort(clock->y_, "clock");
  sim.AddLogger(&log);
  ASSERT_TRUE(sim.AdvanceTo(1.0).ok());
  EXPECT_EQ(journal.size(), 11u);
  sim.Initialize();  // e.g. after changing the state
  ASSERT_TRUE(sim.AdvanceTo(2.0).ok());
  EXPECT_EQ(journal.size(), 21u);
  EXPECT_EQ(log.num_rows(), 5);  // 0, 0.5, 1, 1.5, 2
}

TEST(SimulatorRegressionTest, RatesThatMeetInOneInstantAreOneEvent) {
  // 3 × 0.1 ≠ 0.3 in floating point; the 0.3 s sampler must still see the 0.1 s counter's update.
  std::vector<Recorder::Entry> journal;
  DiagramBuilder b("d");
  auto* clock = b.AddSystem<Clock>("clock");
  auto* fast = b.AddSystem<Recorder>("fast", 0, 0.1, 0.0, &journal);
  auto* slow = b.AddSystem<Recorder>("slow", 1, 0.3, 0.0, &journal);
  b.Connect(clock->y_, fast->u_);
  b.Connect(fast->y_, slow->u_);
  auto d = b.Build();
  Simulator sim(*d);
  ASSERT_TRUE(sim.AdvanceTo(0.65).ok());
  std::vector<double> seen;
  for (const auto& e : journal)
    if (e.id == 1) seen.push_back(e.input);
  EXPECT_EQ(seen, (std::vector<double>{1, 4, 7}));
  EXPECT_EQ(sim.stats().events, 7);  // 0, 0.1, …, 0.6
}

TEST(SimulatorRegressionTest, RowsAtAnEventInstantShowTheValuesAfterTheEvent) {
  std::vector<Recorder::Entry> journal;
  DiagramBuilder b("d");
  auto* clock = b.AddSystem<Clock>("clock");
  auto* ticks = b.AddSystem<Recorder>("ticks", 0, 1e-3, 0.0, &journal);
  auto* plant = b.AddSystem<ScalarIntegrator>("plant", 0.0);  // continuous, so steps happen
  b.Connect(clock->y_, ticks->u_);
  b.Connect(clock->y_, plant->u_);
  auto d = b.Build();
  SimulatorConfig config;
  config.integrator = IntegratorKind::kRk4;
  config.settings.fixed_step = 1e-3;
  Simulator sim(*d, config);
  Logger log(0.03);
  log.AddPort(ticks->y_, "count");
  sim.AddLogger(&log);
  ASSERT_TRUE(sim.AdvanceTo(1.0).ok());
  ASSERT_EQ(log.num_rows(), 34);
  for (int r = 0; r < log.num_rows(); ++r)
    EXPECT_EQ(log.at(r, 1), 30 * r + 1) << "row at t = " << log.at(r, 0);
}

/// Throws from its output once t ≥ 0.5.
class ThrowsAfter final : public LeafSystem {
 public:
  ThrowsAfter() : LeafSystem("fragile") {
    y_ = DeclareOutputPort<double>(
        "y",
        [](const Context& c, double* y) {
          if (c.time() >= 0.5) throw std::domain_error("out of its range");
          *y = 0;
        },
        Feedthrough::None());
  }
  OutputPort<double> y_;
};

TEST(SimulatorRegressionTest, BlockErrorsBecomeAStatusAlsoAtTheStart) {
  ThrowsAfter fragile;
  auto context = fragile.CreateDefaultContext();
  context->SetTime(0.6);
  Simulator sim(fragile, std::move(context));
  const SimulationStatus status = sim.AdvanceTo(1.0);
  EXPECT_EQ(status.outcome, SimulationStatus::Outcome::kBlockError);
  EXPECT_THAT(status.message, HasSubstr("out of its range"));
}

TEST(SimulatorRegressionTest, RunUntilAMonitorStopsIt) {
  ScalarIntegrator plant("plant", 0.0);
  SimulatorConfig config;
  config.settings.max_step = 0.01;  // the monitor looks after every step
  Simulator sim(plant, config);
  sim.context().FixInputPort(plant.u_, 1.0);
  Logger log(0.1);
  log.AddPort(plant.y_, "x");
  sim.AddLogger(&log);
  sim.AddMonitor([](const Context& c) {
    return c.continuous_state()[0] >= 1.0 ? MonitorDecision::Stop("x reached 1")
                                          : MonitorDecision::Continue();
  });
  EXPECT_THROW(sim.AdvanceTo(std::numeric_limits<double>::infinity()), std::invalid_argument);
  const SimulationStatus status = sim.AdvanceTo(1e6);
  EXPECT_EQ(status.outcome, SimulationStatus::Outcome::kStoppedByMonitor);
  EXPECT_NEAR(status.time, 1.0, 0.05);
}

TEST(SimulatorRegressionTest, FixedInputChangedBetweenCallsIsUsed) {
  ScalarIntegrator plant("plant", 0.0);
  Simulator sim(plant);
  sim.context().FixInputPort(plant.u_, 1.0);
  ASSERT_TRUE(sim.AdvanceTo(1.0).ok());
  sim.context().FixInputPort(plant.u_, 2.0);
  ASSERT_TRUE(sim.AdvanceTo(2.0).ok());
  EXPECT_NEAR(sim.context().continuous_state()[0], 3.0, 1e-9);
}

TEST(SimulatorRegressionTest, PortAddedToABoundLoggerIsRefused) {
  ScalarIntegrator plant("plant", 0.0);
  Simulator sim(plant);
  sim.context().FixInputPort(plant.u_, 1.0);
  Logger log(0.1);
  sim.AddLogger(&log);
  EXPECT_THROW(log.AddPort(plant.y_, "x"), DiagramError);
}

TEST(SimulatorRegressionTest, NanSeenOnlyInALoggedDownstreamPortNamesItsOrigin) {
  DiagramBuilder b("d");
  auto* clock = b.AddSystem<Clock>("clock");
  auto* origin = b.AddSystem<PoisonAfter>("origin", 0.25);
  auto* downstream = b.AddSystem<PoisonAfter>("downstream", 1e9);
  b.Connect(clock->y_, origin->u_);
  b.Connect(origin->y_, downstream->u_);
  auto d = b.Build();
  Simulator sim(*d);
  Logger log(0.05);
  log.AddPort(downstream->y_, "g");
  sim.AddLogger(&log);
  const SimulationStatus status = sim.AdvanceTo(1.0);
  EXPECT_EQ(status.outcome, SimulationStatus::Outcome::kNonFinite);
  EXPECT_EQ(status.block, "origin");
  EXPECT_EQ(status.port, "y");
  EXPECT_EQ(log.num_rows(), 5);  // the NaN row is not kept
}

}  // namespace
}  // namespace forcesync::systems
