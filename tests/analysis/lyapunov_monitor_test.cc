#include "analysis/lyapunov_monitor.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>

#include "analysis/lyapunov_functions.h"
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

/// x' = −x, x(0) = x0, y = x.
class Decay final : public systems::LeafSystem {
 public:
  Decay(std::string name, double x0) : LeafSystem(std::move(name)) {
    DeclareContinuousState(Eigen::VectorXd::Constant(1, x0), {"x"});
    y_ = DeclareOutputPort<double>(
        "y", [this](const Context& c, double* y) { *y = continuous_state(c)[0]; },
        Feedthrough::None());
  }
  void DoCalcTimeDerivatives(const Context& c, std::span<double> d) const override {
    d[0] = -continuous_state(c)[0];
  }
  OutputPort<double> y_;
};

/// The structure of Theorem 1 with perfect tracking: the force is linear in the parameter error,
/// f = k_h φ(t)ᵀ(θ̂ − θ) (cf. (17), φ = [1, −ẋ, …]), and θ̂ follows the adaptive law (18),
/// dθ̂/dt = −γ φ f. Then dV1/dt = −f²/k_h exactly, for V1 = θ̃ᵀθ̃/(2γ).
class RegressionEstimator final : public systems::LeafSystem {
 public:
  RegressionEstimator(std::string name, Eigen::Vector4d truth, double k_h, double gamma)
      : LeafSystem(std::move(name)), truth_(truth), k_h_(k_h), gamma_(gamma) {
    DeclareContinuousState(Eigen::Vector4d(0.2, 0.0, 0.0, 0.0));
    estimate_ = DeclareOutputPort<Eigen::Vector4d>(
        "estimate", [this](const Context& c, Eigen::Vector4d* e) { *e = continuous_state<4>(c); },
        Feedthrough::None());
    force_ = DeclareOutputPort<double>(
        "f", [this](const Context& c, double* f) { *f = Force(c); }, Feedthrough::None());
  }
  static Eigen::Vector4d Phi(double t) {
    return Eigen::Vector4d(1.0, -std::cos(t), 0.5 * std::sin(2 * t), 0.3 * std::cos(3 * t));
  }
  double Force(const Context& c) const {
    return k_h_ * Phi(c.time()).dot(continuous_state<4>(c) - truth_);
  }
  void DoCalcTimeDerivatives(const Context& c, std::span<double> d) const override {
    Eigen::Map<Eigen::Vector4d>(d.data()) = -gamma_ * Phi(c.time()) * Force(c);
  }
  OutputPort<Eigen::Vector4d> estimate_;
  OutputPort<double> force_;

 private:
  Eigen::Vector4d truth_;
  double k_h_, gamma_;
};

SimulatorConfig Rk4(double step = 1e-3) {
  SimulatorConfig config;
  config.integrator = IntegratorKind::kRk4;
  config.settings.fixed_step = step;
  return config;
}

double X(const Context& c) { return c.continuous_state()[0]; }

TEST(LyapunovMonitorTest, DecayWithTheRightSupplyRateHasNoViolation) {
  Decay plant("plant", 1.0);
  Simulator sim(plant, Rk4());
  LyapunovMonitor::Options options;
  options.name = "x²/2";
  options.absolute_tolerance = 1e-6;  // covers the trapezoid error of ∫ w (≈ 1.7e-7 here)
  LyapunovMonitor monitor([](const Context& c) { return 0.5 * X(c) * X(c); },
                          [](const Context& c) { return -X(c) * X(c); }, options);
  monitor.AttachTo(sim);
  const SimulationStatus status = sim.AdvanceTo(5.0);
  ASSERT_TRUE(status.ok()) << status.message;
  EXPECT_TRUE(monitor.ok()) << monitor.Summary();
  EXPECT_EQ(monitor.violations(), 0);
  EXPECT_TRUE(std::isinf(monitor.first_violation_time()));
  EXPECT_NEAR(monitor.worst_margin(), 1e-6, 5e-7);  // dV/dt = w exactly: margin ≈ tolerance
  EXPECT_DOUBLE_EQ(monitor.start_time(), 0.0);
  EXPECT_DOUBLE_EQ(monitor.initial_value(), 0.5);
  EXPECT_NEAR(monitor.last_value(), 0.5 * std::exp(-10.0), 1e-12);
  EXPECT_NEAR(monitor.supply_integral(), -(1 - std::exp(-10.0)) / 2, 1e-6);
  EXPECT_EQ(monitor.num_calls(), 5001);
  ASSERT_EQ(monitor.recorded_times().size(), 5001u);
  EXPECT_THAT(monitor.Summary(), HasSubstr("no violation"));
}

TEST(LyapunovMonitorTest, WrongSupplyRateIsRecorded) {
  Decay plant("plant", 1.0);
  Simulator sim(plant, Rk4());
  LyapunovMonitor::Options options;
  options.absolute_tolerance = 1e-6;
  LyapunovMonitor monitor([](const Context& c) { return 0.5 * X(c) * X(c); },
                          [](const Context& c) { return -3 * X(c) * X(c); }, options);
  monitor.AttachTo(sim);
  ASSERT_TRUE(sim.AdvanceTo(2.0).ok());  // kRecord: the run goes on
  EXPECT_FALSE(monitor.ok());
  // V − V0 = −(1 − e^{−2t})/2 but ∫w = −3(1 − e^{−2t})/2: margin = −(1 − e^{−2t}) + tol.
  EXPECT_EQ(monitor.violations(), 2000);
  EXPECT_NEAR(monitor.first_violation_time(), 1e-3, 1e-12);
  EXPECT_NEAR(monitor.worst_margin(), -(1 - std::exp(-4.0)), 1e-5);
  EXPECT_NEAR(monitor.worst_margin_time(), 2.0, 1e-12);
  EXPECT_THAT(monitor.Summary(), HasSubstr("VIOLATED"));
}

TEST(LyapunovMonitorTest, WrongSupplyRateStopsTheRun) {
  Decay plant("plant", 1.0);
  Simulator sim(plant, Rk4());
  LyapunovMonitor::Options options;
  options.name = "decay";
  options.absolute_tolerance = 0.01;
  options.on_violation = LyapunovMonitor::OnViolation::kStop;
  LyapunovMonitor monitor([](const Context& c) { return 0.5 * X(c) * X(c); },
                          [](const Context& c) { return -3 * X(c) * X(c); }, options);
  monitor.AttachTo(sim);
  const SimulationStatus status = sim.AdvanceTo(2.0);
  ASSERT_EQ(status.outcome, SimulationStatus::Outcome::kStoppedByMonitor);
  // 1 − e^{−2t} > 0.01 from t ≈ 5.025e-3.
  EXPECT_NEAR(status.time, 6e-3, 1e-9);
  EXPECT_THAT(status.message, HasSubstr("Lyapunov monitor 'decay': dissipation violated"));
  EXPECT_THAT(status.message, HasSubstr("V(t) − V(t0)"));
  EXPECT_EQ(monitor.violations(), 1);
}

TEST(LyapunovMonitorTest, RelativeToleranceAlone) {
  Decay plant("plant", 1.0);
  Simulator sim(plant, Rk4());
  LyapunovMonitor::Options options;
  options.absolute_tolerance = 0.0;
  options.relative_tolerance = 1e-5;
  LyapunovMonitor monitor([](const Context& c) { return 0.5 * X(c) * X(c); },
                          [](const Context& c) { return -X(c) * X(c); }, options);
  monitor.AttachTo(sim);
  ASSERT_TRUE(sim.AdvanceTo(3.0).ok());
  EXPECT_TRUE(monitor.ok()) << monitor.Summary();
}

TEST(LyapunovMonitorTest, DecimationAndBoundedRecord) {
  Decay plant("plant", 1.0);
  Simulator sim(plant, Rk4());
  LyapunovMonitor::Options options;
  options.decimation = 10;
  options.max_samples = 20;
  LyapunovMonitor monitor([](const Context& c) { return X(c); }, [](const Context&) { return 0; },
                          options);
  monitor.AttachTo(sim);
  ASSERT_TRUE(sim.AdvanceTo(1.0).ok());
  // Calls 0..1000; the record is halved at calls 200, 400, 800: decimation 80, calls 0, 80, …, 960.
  EXPECT_EQ(monitor.current_decimation(), 80);
  const auto& t = monitor.recorded_times();
  const auto& v = monitor.recorded_values();
  ASSERT_EQ(t.size(), 13u);
  for (size_t i = 0; i < t.size(); ++i) {
    EXPECT_NEAR(t[i], 0.08 * i, 1e-12);
    EXPECT_NEAR(v[i], std::exp(-t[i]), 1e-10);
  }
  EXPECT_LE(t.capacity(), 20u);
}

TEST(LyapunovMonitorTest, RefusesBadOptionsAndStopsOnNonFinite) {
  auto v = [](const Context&) { return 0.0; };
  LyapunovMonitor::Options bad;
  bad.decimation = 0;
  EXPECT_THROW(LyapunovMonitor(v, v, bad), std::invalid_argument);
  bad = {};
  bad.max_samples = 1;
  EXPECT_THROW(LyapunovMonitor(v, v, bad), std::invalid_argument);
  bad = {};
  bad.absolute_tolerance = -1;
  EXPECT_THROW(LyapunovMonitor(v, v, bad), std::invalid_argument);
  EXPECT_THROW(LyapunovMonitor(nullptr, v), std::invalid_argument);

  Decay plant("plant", 1.0);
  Simulator sim(plant, Rk4());
  LyapunovMonitor monitor(v, [](const Context& c) { return c.time() > 0.5 ? std::nan("") : 0.0; });
  monitor.AttachTo(sim);
  const SimulationStatus status = sim.AdvanceTo(1.0);
  ASSERT_EQ(status.outcome, SimulationStatus::Outcome::kStoppedByMonitor);
  EXPECT_THAT(status.message, HasSubstr("w is not finite"));
}

TEST(LyapunovFunctionsTest, Theorem1Parameters) {
  // §6: x_h = 0.25, c_h = 1, k_h = 50, k1 = 0.4, k2 = 0.1.
  const Eigen::Vector4d theta = Theorem1TrueParameters(0.25, 1.0, 50.0, 0.4, 0.1);
  EXPECT_TRUE(theta.isApprox(Eigen::Vector4d(0.25, 0.02, 0.008, 0.002)));
  EXPECT_THROW(Theorem1TrueParameters(0.25, 1.0, 0.0, 0.4, 0.1), std::invalid_argument);
  const Eigen::Vector4d estimate(0.2, 0.0, 0.0, 0.0);
  const double expected = (0.05 * 0.05 + 0.02 * 0.02 + 0.008 * 0.008 + 0.002 * 0.002) / 0.02;
  EXPECT_NEAR(Theorem1Lyapunov(estimate, theta, 0.01), expected, 1e-15);
  EXPECT_NEAR(ParameterErrorLyapunov(estimate, theta, 0.01), expected, 1e-15);
  EXPECT_THROW(ParameterErrorLyapunov(Eigen::Vector3d::Zero(), theta, 0.01), std::invalid_argument);
  EXPECT_THROW(Theorem1Lyapunov(estimate, theta, -1.0), std::invalid_argument);
  EXPECT_DOUBLE_EQ(Theorem1SupplyRate(-2.5, 50.0), -0.125);
  EXPECT_DOUBLE_EQ(Lemma2SupplyRate(-2.5, 50.0, 0.1), -0.125 - 0.25);
}

TEST(LyapunovFunctionsTest, Theorem1MonitorOnTheAdaptiveLaw) {
  const double k_h = 50.0, gamma = 0.5;
  const Eigen::Vector4d truth = Theorem1TrueParameters(0.25, 1.0, k_h, 0.4, 0.1);
  systems::DiagramBuilder builder("loop");
  auto* estimator = builder.AddSystem<RegressionEstimator>("estimator", truth, k_h, gamma);
  auto diagram = builder.Build();
  Simulator sim(*diagram, Rk4(1e-3));
  LyapunovMonitor::Options options;
  options.absolute_tolerance = 2e-6;  // the trapezoid error of ∫ w reaches ≈ 4e-7 here
  LyapunovMonitor v1 =
      MakeTheorem1Monitor(estimator->estimate_, estimator->force_, truth, gamma, k_h, options);
  v1.AttachTo(sim);
  // A wrong supply rate (−2f²/k_h) on the same run must be caught.
  LyapunovMonitor wrong(
      [&](const Context& c) {
        return Theorem1Lyapunov(c.GetOutput(estimator->estimate_), truth, gamma);
      },
      [&](const Context& c) { return 2 * Theorem1SupplyRate(c.GetOutput(estimator->force_), k_h); },
      options);
  wrong.AttachTo(sim);
  ASSERT_TRUE(sim.AdvanceTo(20.0).ok());
  EXPECT_TRUE(v1.ok()) << v1.Summary();
  EXPECT_EQ(v1.options().name, "Theorem 1 V1");
  EXPECT_LT(v1.last_value(), 0.6 * v1.initial_value());  // the estimate converges
  // ∫ f² dt ≤ k_h V1(0) (Theorem 1), and here = k_h (V1(0) − V1(t)).
  EXPECT_NEAR(-k_h * v1.supply_integral(), k_h * (v1.initial_value() - v1.last_value()), 1e-4);
  EXPECT_FALSE(wrong.ok());
  EXPECT_GT(wrong.violations(), 19000);
}

TEST(LyapunovMonitorTest, CallsDoNotAllocate) {
  const double k_h = 50.0, gamma = 0.5;
  const Eigen::Vector4d truth(0.25, 0.02, 0.008, 0.002);
  RegressionEstimator estimator("estimator", truth, k_h, gamma);
  auto context = estimator.CreateDefaultContext();
  LyapunovMonitor::Options options;
  options.max_samples = 16;  // forces compactions while counting
  LyapunovMonitor v1 =
      MakeTheorem1Monitor(estimator.estimate_, estimator.force_, truth, gamma, k_h, options);
  v1.Prime(*context);
  systems::Monitor hook = v1.AsMonitor();
  (void)hook(*context);
  long allocations = 0;
  {
    test::AllocationCounter counter;
    for (int i = 1; i <= 1000; ++i) {
      context->SetTime(i * 1e-3);
      context->EvalOutputs();
      (void)hook(*context);
    }
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0);
}

}  // namespace
}  // namespace forcesync::analysis
