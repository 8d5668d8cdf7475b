#include "control/rbf_estimator.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "systems/simulation/simulator.h"

namespace forcesync::control {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

constexpr double kDt = 1e-3;

/// s_i of (21) written out for the recipe's network: z = [f/5, (x − 0.2)/0.1, ẋ/0.5],
/// μ = (a−1, b−1, c−1), i = 9a + 3b + c, η = 2.
double RecipeBasis(int i, double f, double x, double xdot) {
  const double z[3] = {f / 5.0, (x - 0.2) / 0.1, xdot / 0.5};
  const double mu[3] = {i / 9 - 1.0, (i / 3) % 3 - 1.0, i % 3 - 1.0};
  double d2 = 0.0;
  for (int k = 0; k < 3; ++k) d2 += (z[k] - mu[k]) * (z[k] - mu[k]);
  return std::exp(-d2 / 4.0);
}

TEST(RbfEstimatorTest, RecipeGridBasisMatchesTheGaussianFormula) {
  RbfEstimator est("nn", 0.01, RbfNetwork::Recipe(), {0.2, 0, 0, 0}, kDt);
  ASSERT_EQ(est.num_weights(), 28);
  double s[27];
  for (double f : {-4.0, 0.0, 2.5}) {
    for (double x : {0.12, 0.2, 0.29}) {
      for (double v : {-0.2, 0.05}) {
        est.EvaluateBasis(f, x, v, s);
        for (int i = 0; i < 27; ++i)
          EXPECT_NEAR(s[i], RecipeBasis(i, f, x, v), 1e-15) << "i = " << i << " f = " << f;
      }
    }
  }
}

TEST(RbfEstimatorTest, ListedCentresGiveTheSameBasisAsTheGrid) {
  RbfNetwork list = RbfNetwork::Recipe();
  list.grid_levels = {};
  for (int a = -1; a <= 1; ++a)
    for (int b = -1; b <= 1; ++b)
      for (int c = -1; c <= 1; ++c) list.centres.emplace_back(a, b, c);
  RbfEstimator grid("grid", 0.01, RbfNetwork::Recipe(), {}, kDt);
  RbfEstimator listed("list", 0.01, list, {}, kDt);
  double s1[27], s2[27];
  grid.EvaluateBasis(-1.3, 0.23, 0.11, s1);
  listed.EvaluateBasis(-1.3, 0.23, 0.11, s2);
  for (int i = 0; i < 27; ++i) EXPECT_NEAR(s1[i], s2[i], 1e-15);
}

// Tick k: x̂_h = ŵ_0 + Σ ŵ_i s_i(z_k) − sgn(f_k) ε with the pre-update weights, then
// ŵ_i ← ŵ_i − dt γ s_i f_k (s_0 = 1).
TEST(RbfEstimatorTest, OutputAndOneTickWeightUpdateFollowLaw21) {
  const double gamma = 0.01, x_start = 0.2, eps = 1e-4;
  RbfEstimator est("nn", gamma, RbfNetwork::Recipe(), {x_start, 0, 0, 0}, kDt);
  systems::Simulator sim(est, est.CreateDefaultContext());
  auto& c = sim.context();
  auto fix = [&](double f, double x, double v) {
    c.FixInputPort(est.get_force_input(), f);
    c.FixInputPort(est.get_x_input(), x);
    c.FixInputPort(est.get_xdot_input(), v);
  };
  // Tick 0 of the recipe's periodic case: f = −0.076923 N, x = 0.2, ẋ = 0: x̂_h = 0.2 + ε.
  const double f0 = -0.08 / 1.04;
  fix(f0, 0.2, 0.0);
  ASSERT_TRUE(sim.AdvanceTo(0.0).ok());
  c.EvalOutputs();
  EXPECT_DOUBLE_EQ(c.GetOutput(est.get_estimate_output()).x_h_hat, x_start + eps);
  Eigen::VectorXd w0 = c.GetOutput(est.get_weights_output());
  EXPECT_EQ(w0[0], x_start);
  EXPECT_EQ(w0.tail(27).norm(), 0.0);
  // Tick 1: the weights shown are ŵ_1 = ŵ_0 − dt γ s(z_0) f_0.
  const double f1 = 3.0, x1 = 0.25, v1 = 0.1;
  fix(f1, x1, v1);
  ASSERT_TRUE(sim.AdvanceTo(kDt).ok());
  c.EvalOutputs();
  const Eigen::VectorXd w1 = c.GetOutput(est.get_weights_output());
  EXPECT_NEAR(w1[0], x_start - kDt * gamma * f0, 1e-17);
  double expected = w1[0];
  for (int i = 0; i < 27; ++i) {
    EXPECT_NEAR(w1[1 + i], -kDt * gamma * RecipeBasis(i, f0, 0.2, 0.0) * f0, 1e-18) << i;
    expected += w1[1 + i] * RecipeBasis(i, f1, x1, v1);
  }
  EXPECT_NEAR(c.GetOutput(est.get_estimate_output()).x_h_hat, expected - eps, 1e-16);
}

TEST(RbfEstimatorTest, GeneralCentresWithPerCentreWidthsAndNoConstantBasis) {
  RbfNetwork n;
  n.centres = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, -1, 0.5)};
  n.widths = {1.0, 0.5};
  n.initial_weights = {0.3, -0.1};
  n.epsilon = 0.0;
  RbfEstimator est("nn", 0.1, n, {}, kDt);
  ASSERT_EQ(est.num_weights(), 2);
  auto context = est.CreateDefaultContext();
  context->FixInputPort(est.get_force_input(), 0.5);
  context->FixInputPort(est.get_x_input(), -0.2);
  context->FixInputPort(est.get_xdot_input(), 0.1);
  systems::Simulator sim(est, std::move(context));
  ASSERT_TRUE(sim.AdvanceTo(0.0).ok());
  sim.context().EvalOutputs();
  const double s0 = std::exp(-(0.25 + 0.04 + 0.01) / 1.0);
  const double s1 = std::exp(-((0.5 - 1) * (0.5 - 1) + 0.8 * 0.8 + 0.4 * 0.4) / 0.25);
  EXPECT_NEAR(sim.context().GetOutput(est.get_estimate_output()).x_h_hat, 0.3 * s0 - 0.1 * s1,
              1e-16);
}

TEST(RbfEstimatorTest, RefusesBadNetworks) {
  auto message = [](RbfNetwork n) {
    try {
      RbfEstimator("nn", 0.01, std::move(n), {}, kDt);
    } catch (const systems::ParameterError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  RbfNetwork n = RbfNetwork::Recipe();
  n.widths = {0.0};
  EXPECT_THAT(message(n),
              AllOf(HasSubstr("RbfEstimator 'nn'"), HasSubstr("widths[0]"), HasSubstr("> 0")));
  n = RbfNetwork::Recipe();
  n.scaling.f_scale = -5;
  EXPECT_THAT(message(n), AllOf(HasSubstr("f_scale"), HasSubstr("-5")));
  n = RbfNetwork::Recipe();
  n.centres = {Eigen::Vector3d::Zero()};
  EXPECT_THAT(message(n), HasSubstr("both"));
  n = RbfNetwork{};
  EXPECT_THAT(message(n), HasSubstr("neither"));
  n = RbfNetwork::Recipe();
  n.epsilon = -1e-3;
  EXPECT_THAT(message(n), AllOf(HasSubstr("epsilon"), HasSubstr(">= 0")));
  n = RbfNetwork::Recipe();
  n.initial_weights = {1.0};
  EXPECT_THAT(message(n), HasSubstr("initial_weights"));
}

}  // namespace
}  // namespace forcesync::control
