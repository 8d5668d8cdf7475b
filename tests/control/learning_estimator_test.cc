#include "control/learning_estimator.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "systems/simulation/simulator.h"

namespace forcesync::control {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

constexpr double kDt = 1e-3;

double Force(int k) { return std::sin(0.37 * k) + 0.2 * std::cos(1.3 * k); }
double Filtered(int k) { return 0.01 * std::cos(0.11 * k); }

/// Runs ticks 0..n−1 with f_k = Force(k), f'_k = Filtered(k), and returns x̂_{h,k}.
std::vector<double> RunTicks(LearningEstimator& est, int n,
                             std::unique_ptr<systems::Context> context) {
  systems::Simulator sim(est, std::move(context));
  std::vector<double> xh;
  for (int k = 0; k < n; ++k) {
    auto& c = sim.context();
    c.FixInputPort(est.get_force_input(), Force(k));
    c.FixInputPort(est.get_x_input(), 0.2);
    c.FixInputPort(est.get_xdot_input(), 0.1);
    c.FixInputPort(est.get_filtered_force_input(), Filtered(k));
    EXPECT_TRUE(sim.AdvanceTo(k * kDt).ok());
    c.EvalOutputs();
    xh.push_back(c.GetOutput(est.get_estimate_output()).x_h_hat);
  }
  return xh;
}

// The memory returns the value of exactly one period ago: x̂_h(t_k) = x̂_h(t_k − T) − γ f(t_k).
TEST(LearningEstimatorTest, MemoryReturnsTheValueOfExactlyOnePeriodAgo) {
  const double gamma = 0.36, T = 0.01;  // N = 10 ticks
  LearningEstimator est("learn", gamma, T, {0.2, 0, 0, 0}, LearningSeed::kImpedance, kDt);
  ASSERT_EQ(est.memory_length(), 10);
  const std::vector<double> xh = RunTicks(est, 45, est.CreateDefaultContext());
  for (int k = 20; k < 45; ++k)
    EXPECT_NEAR(xh[k], xh[k - 10] - gamma * Force(k), 1e-15) << "k = " << k;
  // Not a shift by one tick more or less.
  EXPECT_GT(std::abs(xh[30] - (xh[29] - gamma * Force(30))), 1e-3);
  EXPECT_GT(std::abs(xh[30] - (xh[19] - gamma * Force(30))), 1e-3);
}

// The recipe's seed (§4 stage 2): the first period outputs the impedance command x_start − f'_k
// and stores seed_k − γ f_k, so the second period reads x̂_{h,k} = seed_{k−N} − γ f_{k−N} − γ f_k.
TEST(LearningEstimatorTest, FirstPeriodIsSeededWithTheImpedanceCommand) {
  const double gamma = 0.01, x_start = 0.2;
  LearningEstimator est("learn", gamma, 0.01, {x_start, 0, 0, 0}, LearningSeed::kImpedance, kDt);
  const std::vector<double> xh = RunTicks(est, 20, est.CreateDefaultContext());
  for (int k = 0; k < 10; ++k) EXPECT_EQ(xh[k], x_start - Filtered(k)) << "k = " << k;
  for (int k = 10; k < 20; ++k)
    EXPECT_NEAR(xh[k], x_start - Filtered(k - 10) - gamma * Force(k - 10) - gamma * Force(k), 1e-16)
        << "k = " << k;
}

TEST(LearningEstimatorTest, ConstantAndZeroSeedsApplyLaw20FromTheStart) {
  const double gamma = 0.05;
  LearningEstimator constant("c", gamma, 0.005, {0.2, 0, 0, 0}, LearningSeed::kConstant, kDt);
  std::vector<double> xh = RunTicks(constant, 10, constant.CreateDefaultContext());
  for (int k = 0; k < 5; ++k) EXPECT_NEAR(xh[k], 0.2 - gamma * Force(k), 1e-16);
  for (int k = 5; k < 10; ++k) EXPECT_NEAR(xh[k], xh[k - 5] - gamma * Force(k), 1e-16);
  LearningEstimator zero("z", gamma, 0.005, {0.2, 0, 0, 0}, LearningSeed::kZero, kDt);
  xh = RunTicks(zero, 5, zero.CreateDefaultContext());
  for (int k = 0; k < 5; ++k) EXPECT_NEAR(xh[k], -gamma * Force(k), 1e-16);
}

// ĉ_h, k̂1, k̂2 follow (18), output pre-update (one tick: −dt γ ẋ f, …).
TEST(LearningEstimatorTest, AuxiliaryEstimatesFollowLaw18) {
  const double gamma = 0.2;
  LearningEstimator est("learn", gamma, 0.004, {0.2, 0.5, 0.1, -0.1}, LearningSeed::kImpedance,
                        kDt);
  systems::Simulator sim(est, est.CreateDefaultContext());
  auto& c = sim.context();
  c.FixInputPort(est.get_force_input(), -3.0);
  c.FixInputPort(est.get_x_input(), 0.2);
  c.FixInputPort(est.get_xdot_input(), 0.4);
  c.FixInputPort(est.get_filtered_force_input(), 0.0);
  ASSERT_TRUE(sim.AdvanceTo(0.0).ok());
  c.EvalOutputs();
  const IntentionEstimate e0 = c.GetOutput(est.get_estimate_output());
  EXPECT_EQ(e0.c_h_hat, 0.5);
  ASSERT_TRUE(sim.AdvanceTo(kDt).ok());
  c.EvalOutputs();
  const IntentionEstimate e1 = c.GetOutput(est.get_estimate_output());
  const double g = gamma * kDt, f = -3.0;
  EXPECT_NEAR(e1.c_h_hat, 0.5 - g * 0.4 * f, 1e-16);
  EXPECT_NEAR(e1.k1_hat, 0.1 - g * (-1.0) * 0.2 * f, 1e-16);
  EXPECT_NEAR(e1.k2_hat, -0.1 - g * (-1.0) * 0.4 * f, 1e-16);
}

TEST(LearningEstimatorTest, RefusesAPeriodThatIsNotAWholeNumberOfTicks) {
  try {
    LearningEstimator("learn", 0.01, 4.0005, {0.2, 0, 0, 0}, LearningSeed::kImpedance, 1e-3);
    FAIL() << "accepted T = 4.0005 s at dt = 1 ms";
  } catch (const systems::ParameterError& e) {
    EXPECT_THAT(e.what(),
                AllOf(HasSubstr("LearningEstimator 'learn'"), HasSubstr("T"), HasSubstr("4.0005"),
                      HasSubstr("whole multiple"), HasSubstr("0.001")));
  }
  EXPECT_THROW(LearningEstimator("learn", 0.01, 0.0004, {}, LearningSeed::kImpedance, 1e-3),
               systems::ParameterError);
  EXPECT_THROW(LearningEstimator("learn", 0.0, 4.0, {}, LearningSeed::kImpedance, 1e-3),
               systems::ParameterError);
  LearningEstimator ok("learn", 0.01, 4.0, {}, LearningSeed::kImpedance, 1e-3);
  EXPECT_EQ(ok.memory_length(), 4000);
}

}  // namespace
}  // namespace forcesync::control
