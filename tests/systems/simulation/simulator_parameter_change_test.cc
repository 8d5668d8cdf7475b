// Parameters changed during a Simulator run (systems::ParameterTuner): a change requested from
// another thread while the run goes on is reproduced bit for bit by the same change scheduled in
// advance at the recorded time (what `simulate --set-at T:NAME=VALUE` does), and a change of a
// continuous block's parameter takes effect from its tick.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <functional>
#include <thread>

#include "systems/framework/diagram_builder.h"
#include "systems/framework/parameter_tuner.h"
#include "systems/primitives/adder.h"
#include "systems/primitives/first_order_filter.h"
#include "systems/primitives/gain.h"
#include "systems/primitives/sine_source.h"
#include "systems/primitives/zero_order_hold.h"
#include "systems/simulation/logger.h"
#include "systems/simulation/simulator.h"

namespace forcesync::systems {
namespace {

struct Loop {
  std::unique_ptr<Diagram> diagram;
  std::unique_ptr<Simulator> sim;
  std::unique_ptr<ParameterTuner> tuner;
  std::unique_ptr<Logger> logger;
};

/// r = sin(2t) → (+−) → hold (1 ms) → gain k → first-order plant τ → back.
Loop MakeLoop(IntegratorKind kind) {
  Loop l;
  DiagramBuilder b("loop");
  auto* r = b.AddSystem<primitives::SineSource<double>>("reference", 0.5, 2.0);
  auto* e = b.AddSystem<primitives::Adder<double>>("error", "+-");
  auto* hold = b.AddSystem<primitives::ZeroOrderHold<double>>("hold", 1e-3);
  auto* k = b.AddSystem<primitives::Gain<double>>("gain", 4.0);
  auto* plant = b.AddSystem<primitives::FirstOrderFilter<double>>("plant", 0.2);
  b.Connect(r->get_output(), e->get_input(0));
  b.Connect(plant->get_output(), e->get_input(1));
  b.Connect(e->get_output(), hold->get_input());
  b.Connect(hold->get_output(), k->get_input());
  b.Connect(k->get_output(), plant->get_input());
  l.diagram = b.Build();
  SimulatorConfig config;
  config.integrator = kind;
  config.settings.fixed_step = 2.5e-4;
  l.sim = std::make_unique<Simulator>(*l.diagram, config);
  l.tuner = std::make_unique<ParameterTuner>(&l.sim->context(), 1e-3);
  l.sim->SetParameterTuner(l.tuner.get());
  l.logger = std::make_unique<Logger>(1e-3);
  l.logger->AddPort(k->get_output(), "u");
  l.logger->AddPort(plant->get_output(), "y");
  l.sim->AddLogger(l.logger.get());
  return l;
}

/// Runs to 2 s in steps of 10 ms, as a paced (real-time) run does; both runs of a comparison run
/// the same way, so that only the parameter changes can make them differ.
void RunInChunks(Loop& l, const std::function<void(double)>& after_chunk) {
  for (double t = 0.0; t < 2.0;) {
    t = std::min(2.0, t + 0.01);
    ASSERT_TRUE(l.sim->AdvanceTo(t).ok());
    after_chunk(t);
  }
}

void ExpectSameRun(const Logger& a, const Logger& b) {
  ASSERT_EQ(a.num_rows(), b.num_rows());
  for (int r = 0; r < a.num_rows(); ++r)
    for (int c = 0; c < a.num_columns(); ++c)
      ASSERT_EQ(a.at(r, c), b.at(r, c)) << "row " << r << ", column " << a.column_names()[c];
}

class LiveChangeReproduced : public ::testing::TestWithParam<IntegratorKind> {};

TEST_P(LiveChangeReproduced, BitForBitByTheSameChangesScheduledInAdvance) {
  // The live run: changes requested from another thread while the simulator runs in chunks.
  Loop live = MakeLoop(GetParam());
  std::atomic<double> progress{0.0};
  std::thread client([&] {
    const char* names[] = {"gain.k", "plant.tau", "gain.k"};
    const double values[] = {6.0, 0.35, 2.5};
    for (int i = 0; i < 3; ++i) {
      while (progress.load() < 0.4 * (i + 1)) std::this_thread::yield();
      ASSERT_TRUE(live.tuner->Request(names[i], values[i]).accepted);
    }
  });
  RunInChunks(live, [&](double t) {
    progress.store(t);
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  });
  client.join();
  const std::vector<ParameterChange> changes = live.tuner->changes();
  ASSERT_EQ(changes.size(), 3u);

  // The replay: the recorded changes scheduled before the run.
  Loop replay = MakeLoop(GetParam());
  for (const ParameterChange& c : changes) replay.tuner->Schedule(c.time, c.name, c.new_value);
  RunInChunks(replay, [](double) {});
  ExpectSameRun(*live.logger, *replay.logger);
  const std::vector<ParameterChange> again = replay.tuner->changes();
  ASSERT_EQ(again.size(), changes.size());
  for (size_t i = 0; i < changes.size(); ++i) {
    EXPECT_EQ(again[i].time, changes[i].time);
    EXPECT_EQ(again[i].name, changes[i].name);
    EXPECT_EQ(again[i].old_value, changes[i].old_value);
    EXPECT_EQ(again[i].new_value, changes[i].new_value);
  }
}

INSTANTIATE_TEST_SUITE_P(Integrators, LiveChangeReproduced,
                         ::testing::Values(IntegratorKind::kRk4, IntegratorKind::kCvodeBdf,
                                           IntegratorKind::kDopri5));

// A changed time constant of the continuous plant acts from its tick: the run up to the tick is
// the unchanged one, after it the two differ.
TEST(SimulatorParameterChange, AContinuousBlocksParameterActsFromItsTick) {
  Loop a = MakeLoop(IntegratorKind::kRk4);
  Loop b = MakeLoop(IntegratorKind::kRk4);
  b.tuner->Schedule(0.5, "plant.tau", 0.05);
  ASSERT_TRUE(a.sim->AdvanceTo(1.0).ok());
  ASSERT_TRUE(b.sim->AdvanceTo(1.0).ok());
  const int y = a.logger->ColumnIndex("y");
  for (int r = 0; r <= 500; ++r) ASSERT_EQ(a.logger->at(r, y), b.logger->at(r, y)) << r;
  EXPECT_NE(a.logger->at(502, y), b.logger->at(502, y));
  EXPECT_EQ(b.sim->context().parameters()[b.tuner->IndexOf("plant.tau")], 0.05);
}

}  // namespace
}  // namespace forcesync::systems
