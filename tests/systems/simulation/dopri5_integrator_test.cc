// Dopri5Integrator against closed forms, and its step control. The interface contract (t_stop,
// restarts, allocation) is tested for every kind in integrator_test.cc.

#include "systems/simulation/dopri5_integrator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <string>

#include "tests/systems/simulation/ode_test_problems.h"

namespace forcesync::systems {
namespace {

using namespace forcesync::systems::test;  // NOLINT: the shared test problems

TEST(Dopri5IntegratorTest, ExponentialDecayMatchesTheClosedFormToTolerance) {
  IntegratorSettings settings;
  settings.rtol = 1e-8;
  settings.atol = 1e-14;
  Dopri5Integrator integrator(settings);
  EXPECT_EQ(integrator.kind(), IntegratorKind::kDopri5);
  const double lambda = 1.7;
  Decay rhs(lambda);
  const double x0 = 2.0;
  integrator.Initialize(1, 0.0, &x0, &rhs);
  for (double t : {0.5, 1.0, 2.0, 5.0, 10.0}) {
    IntegrateTo(integrator, t);
    const double exact = x0 * std::exp(-lambda * t);
    EXPECT_NEAR(integrator.state()[0], exact, 1e-6 * exact) << "t = " << t;
  }
}

TEST(Dopri5IntegratorTest, HarmonicOscillatorMatchesTheClosedFormToTolerance) {
  IntegratorSettings settings;
  settings.rtol = 1e-8;
  settings.atol = 1e-10;
  Dopri5Integrator integrator(settings);
  const double omega = 2.0;
  Oscillator rhs(omega);
  const double x0[] = {1.0, 0.0};
  integrator.Initialize(2, 0.0, x0, &rhs);
  for (double t : {1.0, 5.0, 10.0}) {
    IntegrateTo(integrator, t);
    const double tolerance = 1e-6 * std::max(1.0, omega * t / (2.0 * std::numbers::pi));
    EXPECT_NEAR(integrator.state()[0], rhs.q(t), tolerance) << "t = " << t;
    EXPECT_NEAR(integrator.state()[1], rhs.v(t), omega * tolerance) << "t = " << t;
  }
}

TEST(Dopri5IntegratorTest, DenseOutputIsAccurateAcrossLongSteps) {
  // Loose-ish tolerance: long steps, so the interpolant is really exercised.
  IntegratorSettings settings;
  settings.rtol = 1e-7;
  settings.atol = 1e-9;
  Dopri5Integrator integrator(settings);
  Oscillator rhs(1.0);
  const double x0[] = {1.0, 0.0};
  integrator.Initialize(2, 0.0, x0, &rhs);
  double longest = 0.0;
  double worst_inside = 0.0;
  double worst_end = 0.0;
  while (integrator.time() < 6.0) {
    const double t_prev = integrator.time();
    const double t = integrator.Step(6.0);
    longest = std::max(longest, t - t_prev);
    worst_end = std::max(worst_end, std::abs(integrator.state()[0] - rhs.q(t)));
    for (int k = 1; k < 10; ++k) {
      const double ti = t_prev + 0.1 * k * (t - t_prev);
      double x[2];
      integrator.InterpolateState(ti, x);
      worst_inside =
          std::max({worst_inside, std::abs(x[0] - rhs.q(ti)), std::abs(x[1] - rhs.v(ti))});
    }
  }
  EXPECT_GT(longest, 0.05);
  // The 4th-order interpolant is about as good as the 5th-order end points at these steps.
  EXPECT_LT(worst_inside, 1e-5);
  EXPECT_LT(worst_inside, 50.0 * std::max(worst_end, 1e-9));
}

TEST(Dopri5IntegratorTest, RespectsMaxStepAndInitialStep) {
  IntegratorSettings settings;
  settings.max_step = 0.05;
  settings.initial_step = 1e-4;
  Dopri5Integrator integrator(settings);
  Decay rhs(0.1);
  const double x0 = 1.0;
  integrator.Initialize(1, 0.0, &x0, &rhs);
  double t_prev = integrator.Step(10.0);
  EXPECT_DOUBLE_EQ(t_prev, 1e-4);
  int at_max = 0;
  while (integrator.time() < 10.0) {
    const double t = integrator.Step(10.0);
    // Landing may stretch the last step by at most 1 %.
    EXPECT_LE(t - t_prev, 0.05 * 1.01 + 1e-15);
    if (t - t_prev > 0.05 * (1.0 - 1e-12)) ++at_max;
    t_prev = t;
  }
  EXPECT_GT(at_max, 100);  // the limit is what bounds the steps here
}

TEST(Dopri5IntegratorTest, CountsSixEvaluationsPerAttemptPlusTheStart) {
  IntegratorSettings settings;
  settings.rtol = 1e-10;
  settings.atol = 1e-12;
  Dopri5Integrator integrator(settings);
  Oscillator rhs(5.0);
  const double x0[] = {1.0, 0.0};
  integrator.Initialize(2, 0.0, x0, &rhs);
  EXPECT_EQ(integrator.stats().rhs_evaluations, 0);
  IntegrateTo(integrator, 3.0);
  const IntegratorStats stats = integrator.stats();
  // The start: f(t0, x0) and one more for the automatic initial step.
  EXPECT_EQ(stats.rhs_evaluations, 2 + 6 * (stats.steps + stats.error_test_failures));
  EXPECT_EQ(stats.jacobian_evaluations, 0);

  // With initial_step given, a restart costs exactly one evaluation.
  settings.initial_step = 1e-3;
  Dopri5Integrator fixed_start(settings);
  fixed_start.Initialize(2, 0.0, x0, &rhs);
  fixed_start.Step(1.0);
  const long one_step = fixed_start.stats().rhs_evaluations;
  EXPECT_EQ(one_step, 1 + 6 * (1 + fixed_start.stats().error_test_failures));
  fixed_start.Reinitialize(0.0, x0);
  EXPECT_EQ(fixed_start.stats().rhs_evaluations, one_step);
  fixed_start.Step(1.0);
  EXPECT_EQ(fixed_start.stats().rhs_evaluations, 2 * one_step);
}

TEST(Dopri5IntegratorTest, RejectsStepsThatMissTheTolerance) {
  // A large initial step on a fast problem must be rejected and retried smaller.
  IntegratorSettings settings;
  settings.rtol = 1e-8;
  settings.atol = 1e-10;
  settings.initial_step = 0.5;
  Dopri5Integrator integrator(settings);
  Oscillator rhs(20.0);
  const double x0[] = {1.0, 0.0};
  integrator.Initialize(2, 0.0, x0, &rhs);
  const double t = integrator.Step(1.0);
  EXPECT_LT(t, 0.5);
  EXPECT_GT(integrator.stats().error_test_failures, 0);
  IntegrateTo(integrator, 1.0);
  EXPECT_NEAR(integrator.state()[0], rhs.q(1.0), 1e-6);
}

TEST(Dopri5IntegratorTest, PerComponentAbsoluteTolerances) {
  // A component decaying to 1e-12: with atol 1e-6 it is not resolved, with 1e-16 it is.
  Decay rhs(30.0);
  const double x0 = 1.0;
  const double exact = std::exp(-30.0);  // 9.4e-14
  double errors[2];
  int i = 0;
  for (double atol : {1e-6, 1e-18}) {
    IntegratorSettings settings;
    settings.rtol = 1e-8;
    settings.atol_vector = {atol};
    Dopri5Integrator integrator(settings);
    integrator.Initialize(1, 0.0, &x0, &rhs);
    IntegrateTo(integrator, 1.0);
    errors[i++] = std::abs(integrator.state()[0] - exact) / exact;
  }
  // Resolved: the global relative error is a small multiple of rtol per unit of λ t.
  EXPECT_LT(errors[1], 1e-5);
  // Not resolved: x fell far below atol, so its relative error is not controlled.
  EXPECT_GT(errors[0], 100.0 * errors[1]);
}

TEST(Dopri5IntegratorTest, ANaNRhsIsAnIntegratorErrorNamingTheTime) {
  Dopri5Integrator integrator(IntegratorSettings{});
  NanAfter rhs(0.5);
  const double x0 = 0.0;
  integrator.Initialize(1, 0.0, &x0, &rhs);
  try {
    IntegrateTo(integrator, 1.0);
    ADD_FAILURE() << "no error";
  } catch (const IntegratorError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("dopri5"), std::string::npos) << message;
    EXPECT_NE(message.find("NaN"), std::string::npos) << message;
    const double t_fail = TimeInMessage(message);
    EXPECT_GT(t_fail, 0.4) << message;
    EXPECT_LE(t_fail, 0.5) << message;
    EXPECT_EQ(integrator.time(), t_fail);
    EXPECT_NEAR(integrator.state()[0], t_fail, 1e-12);  // the last accepted state is kept
  }
}

TEST(Dopri5IntegratorTest, TooManyStepsTowardsOneStopIsAnIntegratorError) {
  IntegratorSettings settings;
  settings.max_step = 1e-3;
  settings.max_steps = 100;
  Dopri5Integrator integrator(settings);
  Decay rhs(1.0);
  const double x0 = 1.0;
  integrator.Initialize(1, 0.0, &x0, &rhs);
  IntegrateTo(integrator, 0.05);
  try {
    IntegrateTo(integrator, 1.0);
    ADD_FAILURE() << "no error";
  } catch (const IntegratorError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("max_steps = 100"), std::string::npos) << message;
    EXPECT_NEAR(TimeInMessage(message), 0.05 + 100 * 1e-3, 1e-9) << message;
  }
}

TEST(Dopri5IntegratorTest, AShortenedLandingStepDoesNotShrinkTheNextStep) {
  IntegratorSettings settings;
  settings.rtol = 1e-6;
  Dopri5Integrator integrator(settings);
  Decay rhs(0.01);  // slow: steps grow large
  const double x0 = 1.0;
  integrator.Initialize(1, 0.0, &x0, &rhs);
  IntegrateTo(integrator, 50.0);
  const double t0 = integrator.time();
  // A stop just 1e-6 ahead: a tiny landing step...
  EXPECT_EQ(integrator.Step(t0 + 1e-6), t0 + 1e-6);
  // ...after which the step is as long as before, not 1e-6.
  const double t1 = integrator.Step(1000.0);
  EXPECT_GT(t1 - (t0 + 1e-6), 1.0);
}

}  // namespace
}  // namespace forcesync::systems
