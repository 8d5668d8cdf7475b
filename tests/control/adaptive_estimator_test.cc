#include "control/adaptive_estimator.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "systems/simulation/simulator.h"

namespace forcesync::control {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

constexpr double kDt = 1e-3;

struct Sample {
  double f, x, xdot;
};

void Fix(systems::Context& c, const AdaptiveEstimator& e, const Sample& s) {
  c.FixInputPort(e.get_force_input(), s.f);
  c.FixInputPort(e.get_x_input(), s.x);
  c.FixInputPort(e.get_xdot_input(), s.xdot);
}

IntentionEstimate Output(systems::Simulator& sim, const AdaptiveEstimator& e) {
  sim.context().EvalOutputs();
  return sim.context().GetOutput(e.get_estimate_output());
}

// One tick of (18): the output of tick k is θ̂_k, and θ̂_{k+1} − θ̂_k = −dt γ (f, ẋ f, sgn(x f) x f,
// sgn(ẋ f) ẋ f).
TEST(AdaptiveEstimatorTest, OneTickUpdateIsForwardEulerOfLaw18) {
  const double gamma = 0.01;
  const IntentionEstimate initial{0.2, 0.1, -0.02, 0.03};
  AdaptiveEstimator est("est", gamma, initial, kDt);
  systems::Simulator sim(est, est.CreateDefaultContext());
  const Sample s0{-2.5, 0.21, -0.3};  // x f < 0, ẋ f > 0
  Fix(sim.context(), est, s0);
  ASSERT_TRUE(sim.AdvanceTo(0.0).ok());
  IntentionEstimate e0 = Output(sim, est);
  EXPECT_EQ(e0.x_h_hat, 0.2);  // pre-update: the initial estimate
  EXPECT_EQ(e0.c_h_hat, 0.1);
  EXPECT_EQ(e0.k1_hat, -0.02);
  EXPECT_EQ(e0.k2_hat, 0.03);
  const Sample s1{1.0, 0.3, 0.2};
  Fix(sim.context(), est, s1);
  ASSERT_TRUE(sim.AdvanceTo(kDt).ok());
  const IntentionEstimate e1 = Output(sim, est);
  const double g = gamma * kDt;
  EXPECT_NEAR(e1.x_h_hat - e0.x_h_hat, -g * s0.f, 1e-17);
  EXPECT_NEAR(e1.c_h_hat - e0.c_h_hat, -g * s0.xdot * s0.f, 1e-17);
  EXPECT_NEAR(e1.k1_hat - e0.k1_hat, -g * (-1.0) * s0.x * s0.f, 1e-17);
  EXPECT_NEAR(e1.k2_hat - e0.k2_hat, -g * (+1.0) * s0.xdot * s0.f, 1e-17);
  // |x f| is always learned downwards: dk̂1/dt = −γ |x f|.
  EXPECT_LT(e1.k1_hat, e0.k1_hat);
}

// The per-tick reading (θ̂ ← θ̂ − γ Y f) is the continuous reading at γ/dt: over 200 ticks of a
// varying force the two estimators agree to rounding.
TEST(AdaptiveEstimatorTest, PerTickReadingIsTheContinuousLawAtGammaOverDt) {
  IntentionLawOptions tick;
  tick.gamma_reading = GammaReading::kPerTick;
  const IntentionEstimate initial{0.2, 0.0, 0.0, 0.0};
  AdaptiveEstimator per_tick("tick", 0.06, initial, kDt, tick);
  AdaptiveEstimator continuous("continuous", 0.06 / kDt, initial, kDt);
  systems::Simulator a(per_tick, per_tick.CreateDefaultContext());
  systems::Simulator b(continuous, continuous.CreateDefaultContext());
  for (int k = 0; k <= 200; ++k) {
    const Sample s{0.3 * std::sin(0.05 * k), 0.2 + 0.001 * k, 0.1 * std::cos(0.03 * k)};
    Fix(a.context(), per_tick, s);
    Fix(b.context(), continuous, s);
    ASSERT_TRUE(a.AdvanceTo(k * kDt).ok());
    ASSERT_TRUE(b.AdvanceTo(k * kDt).ok());
  }
  const IntentionEstimate ea = Output(a, per_tick), eb = Output(b, continuous);
  EXPECT_NEAR(ea.x_h_hat, eb.x_h_hat, 1e-12);
  EXPECT_NEAR(ea.c_h_hat, eb.c_h_hat, 1e-12);
  EXPECT_NEAR(ea.k1_hat, eb.k1_hat, 1e-12);
  EXPECT_NEAR(ea.k2_hat, eb.k2_hat, 1e-12);
  EXPECT_GT(std::abs(ea.x_h_hat - 0.2), 1e-3);  // it did adapt, at 60/s
}

TEST(AdaptiveEstimatorTest, ZeroForceOrZeroStateLeavesEstimatesUnchanged) {
  AdaptiveEstimator est("est", 0.5, {0.25, 0.0, 0.0, 0.0}, kDt);
  systems::Simulator sim(est, est.CreateDefaultContext());
  Fix(sim.context(), est, {0.0, 0.2, 0.1});
  ASSERT_TRUE(sim.AdvanceTo(10 * kDt).ok());
  IntentionEstimate e = Output(sim, est);
  EXPECT_EQ(e.x_h_hat, 0.25);
  EXPECT_EQ(e.c_h_hat, 0.0);
  // sgn(0) = 0: with ẋ = 0 the k̂2 law does nothing, with f ≠ 0 x̂_h moves.
  Fix(sim.context(), est, {2.0, 0.2, 0.0});
  ASSERT_TRUE(sim.AdvanceTo(20 * kDt).ok());
  e = Output(sim, est);
  EXPECT_EQ(e.k2_hat, 0.0);
  EXPECT_EQ(e.c_h_hat, 0.0);
  EXPECT_NEAR(e.x_h_hat, 0.25 - 0.5 * kDt * 2.0 * 9, 1e-15);  // ticks 0.011 .. 0.019 applied
}

// With a constant force the estimate ramps: x̂_h(t_k) = x̂_h(0) − k dt γ f (the gain from the
// Context, so sweeps can vary it).
TEST(AdaptiveEstimatorTest, RampUnderConstantForceUsesContextGain) {
  AdaptiveEstimator est("est", 0.01, {0.2, 0.0, 0.0, 0.0}, kDt);
  auto context = est.CreateDefaultContext();
  context->SetParameter(est, "gamma", 0.05);
  Fix(*context, est, {-2.0, 0.0, 0.0});
  systems::Simulator sim(est, std::move(context));
  systems::Logger log(kDt);
  log.AddPort(est.get_estimate_output(), "e");
  sim.AddLogger(&log);
  ASSERT_TRUE(sim.AdvanceTo(0.5).ok());
  const int col = log.ColumnIndex("e.x_h_hat");
  for (int k = 0; k < log.num_rows(); ++k)
    EXPECT_NEAR(log.at(k, col), 0.2 + k * kDt * 0.05 * 2.0, 1e-13) << "k = " << k;
}

TEST(AdaptiveEstimatorTest, RefusesBadParameters) {
  try {
    AdaptiveEstimator("est", -0.01, {}, kDt);
    FAIL() << "accepted gamma < 0";
  } catch (const systems::ParameterError& e) {
    EXPECT_THAT(e.what(), AllOf(HasSubstr("AdaptiveEstimator 'est'"), HasSubstr("gamma"),
                                HasSubstr("-0.01"), HasSubstr("> 0")));
  }
  EXPECT_THROW(AdaptiveEstimator("est", 0.01, {NAN, 0, 0, 0}, kDt), systems::ParameterError);
  EXPECT_THROW(AdaptiveEstimator("est", 0.01, {}, -1e-3), systems::ParameterError);
}

}  // namespace
}  // namespace forcesync::control
