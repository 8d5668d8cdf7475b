#include "analysis/l2_norm_monitor.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>

#include "systems/framework/diagram_builder.h"
#include "systems/framework/leaf_system.h"
#include "systems/simulation/simulator.h"
#include "tests/support/counting_allocator.h"

namespace forcesync::analysis {
namespace {

using systems::Context;
using systems::Feedthrough;
using systems::IntegratorKind;
using systems::OutputPort;
using systems::SimulationStatus;
using systems::Simulator;
using systems::SimulatorConfig;
using ::testing::HasSubstr;

/// x' = −a x, x(0) = x0; outputs y = x (double) and v = (x, 2x) (Vector2d).
class Decay final : public systems::LeafSystem {
 public:
  Decay(std::string name, double a, double x0) : LeafSystem(std::move(name)), a_(a) {
    DeclareContinuousState(Eigen::VectorXd::Constant(1, x0), {"x"});
    y_ = DeclareOutputPort<double>(
        "y", [this](const Context& c, double* y) { *y = continuous_state(c)[0]; },
        Feedthrough::None());
    v_ = DeclareOutputPort<Eigen::Vector2d>(
        "v",
        [this](const Context& c, Eigen::Vector2d* v) {
          *v = Eigen::Vector2d(1.0, 2.0) * continuous_state(c)[0];
        },
        Feedthrough::None());
  }
  void DoCalcTimeDerivatives(const Context& c, std::span<double> d) const override {
    d[0] = -a_ * continuous_state(c)[0];
  }
  OutputPort<double> y_;
  OutputPort<Eigen::Vector2d> v_;

 private:
  double a_;
};

SimulatorConfig Config(IntegratorKind kind) {
  SimulatorConfig config;
  config.integrator = kind;
  config.settings.rtol = 1e-10;
  config.settings.atol = 1e-12;
  config.settings.max_step = 1e-3;
  config.settings.fixed_step = 1e-3;
  return config;
}

class L2NormMonitorAllIntegratorsTest : public ::testing::TestWithParam<IntegratorKind> {};

// x' = −x, x(0) = 1: ∫₀ᵀ x² dt = (1 − e^{−2T}) / 2.
TEST_P(L2NormMonitorAllIntegratorsTest, MatchesClosedFormOfDecay) {
  systems::DiagramBuilder builder("loop");
  auto* plant = builder.AddSystem<Decay>("plant", 1.0, 1.0);
  auto diagram = builder.Build();
  Simulator sim(*diagram, Config(GetParam()));
  L2NormMonitor monitor(plant->y_);
  monitor.AttachTo(sim);
  const double T = 3.0;
  const SimulationStatus status = sim.AdvanceTo(T);
  ASSERT_TRUE(status.ok()) << status.message;
  EXPECT_NEAR(monitor.integral(), (1 - std::exp(-2 * T)) / 2, 1e-6);
  EXPECT_NEAR(monitor.norm(), std::sqrt((1 - std::exp(-2 * T)) / 2), 1e-6);
  EXPECT_DOUBLE_EQ(monitor.start_time(), 0.0);
  EXPECT_DOUBLE_EQ(monitor.last_time(), T);
  EXPECT_GE(monitor.num_samples(), 3000);
  EXPECT_FALSE(monitor.exceeded());
  EXPECT_EQ(monitor.name(), plant->y_.base().FullName());
}

INSTANTIATE_TEST_SUITE_P(Integrators, L2NormMonitorAllIntegratorsTest,
                         ::testing::Values(IntegratorKind::kCvodeAdams, IntegratorKind::kCvodeBdf,
                                           IntegratorKind::kDopri5, IntegratorKind::kRk4));

TEST(L2NormMonitorTest, VectorPortIntegratesSquaredNorm) {
  Decay plant("plant", 1.0, 1.0);
  Simulator sim(plant, Config(IntegratorKind::kRk4));
  L2NormMonitor monitor(plant.v_);  // ‖(x, 2x)‖² = 5x²
  monitor.AttachTo(sim);
  ASSERT_TRUE(sim.AdvanceTo(2.0).ok());
  EXPECT_NEAR(monitor.integral(), 5 * (1 - std::exp(-4.0)) / 2, 1e-6);
}

TEST(L2NormMonitorTest, FunctionSignal) {
  Decay plant("plant", 2.0, 1.0);
  Simulator sim(plant, Config(IntegratorKind::kRk4));
  L2NormMonitor monitor("3x", [](const Context& c) { return 3 * c.continuous_state()[0]; });
  monitor.AttachTo(sim);
  ASSERT_TRUE(sim.AdvanceTo(1.0).ok());
  // Trapezoid error (h²/12)·[g'(1) − g'(0)] for g = 9e^{−4t}, h = 1e-3: ≈ 2.9e-6.
  EXPECT_NEAR(monitor.integral(), 9 * (1 - std::exp(-4.0)) / 4, 5e-6);
}

TEST(L2NormMonitorTest, WithoutPrimingTheFirstStepIsMissed) {
  Decay plant("plant", 1.0, 1.0);
  SimulatorConfig config = Config(IntegratorKind::kRk4);
  config.settings.fixed_step = 0.1;
  Simulator sim(plant, config);
  L2NormMonitor monitor(plant.y_);
  sim.AddMonitor(monitor.AsMonitor());
  ASSERT_TRUE(sim.AdvanceTo(1.0).ok());
  EXPECT_NEAR(monitor.start_time(), 0.1, 1e-12);
  EXPECT_LT(monitor.integral(), (1 - std::exp(-2.0)) / 2 - 0.05);
}

TEST(L2NormMonitorTest, StopsWhenTheBoundIsExceeded) {
  Decay plant("plant", 1.0, 1.0);
  Simulator sim(plant, Config(IntegratorKind::kRk4));
  L2NormMonitor monitor(plant.y_, 0.25);  // (1 − e^{−2t})/2 = 0.25 at t = ln(2)/2
  monitor.AttachTo(sim);
  const SimulationStatus status = sim.AdvanceTo(5.0);
  ASSERT_EQ(status.outcome, SimulationStatus::Outcome::kStoppedByMonitor);
  EXPECT_NEAR(status.time, std::log(2.0) / 2, 2e-3);
  EXPECT_TRUE(monitor.exceeded());
  EXPECT_DOUBLE_EQ(monitor.exceeded_time(), status.time);
  EXPECT_THAT(status.message, HasSubstr("plant.y"));
  EXPECT_THAT(status.message, HasSubstr("exceeds the bound 0.25"));
  EXPECT_THAT(monitor.stop_reason(), HasSubstr("∫ s² dt = 0.25"));
  // Latched: a further run stops at once.
  EXPECT_EQ(sim.AdvanceTo(6.0).outcome, SimulationStatus::Outcome::kStoppedByMonitor);
}

TEST(L2NormMonitorTest, RefusesABadBound) {
  Decay plant("plant", 1.0, 1.0);
  EXPECT_THROW(L2NormMonitor(plant.y_, 0.0), std::invalid_argument);
  EXPECT_THROW(L2NormMonitor(plant.y_, std::nan("")), std::invalid_argument);
  EXPECT_THROW(L2NormMonitor("s", nullptr), std::invalid_argument);
}

TEST(L2NormMonitorTest, CallsDoNotAllocate) {
  Decay plant("plant", 1.0, 1.0);
  auto context = plant.CreateDefaultContext();
  L2NormMonitor monitor(plant.y_);
  monitor.Prime(*context);
  systems::Monitor hook = monitor.AsMonitor();
  (void)hook(*context);
  long allocations = 0;
  {
    test::AllocationCounter counter;
    for (int i = 1; i <= 1000; ++i) {
      context->SetTime(i * 1e-3);
      (void)hook(*context);
    }
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_NEAR(monitor.integral(), 1.0, 1e-12);
}

}  // namespace
}  // namespace forcesync::analysis
