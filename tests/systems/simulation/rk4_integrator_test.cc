// Rk4Integrator against closed forms (with the h^4 convergence check), its exact landing on stop
// times, and its Hermite interpolation. The interface contract (t_stop, restarts, allocation) is
// tested for every kind in integrator_test.cc.

#include "systems/simulation/rk4_integrator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "tests/systems/simulation/ode_test_problems.h"

namespace forcesync::systems {
namespace {

using namespace forcesync::systems::test;  // NOLINT: the shared test problems

IntegratorSettings WithStep(double h) {
  IntegratorSettings settings;
  settings.fixed_step = h;
  return settings;
}

// Error at t = 1 of the oscillator with ω = 2π (one period) for step h.
double OscillatorError(double h) {
  Rk4Integrator integrator(WithStep(h));
  Oscillator rhs(2.0 * std::numbers::pi);
  const double x0[] = {1.0, 0.0};
  integrator.Initialize(2, 0.0, x0, &rhs);
  IntegrateTo(integrator, 1.0);
  return std::hypot(integrator.state()[0] - rhs.q(1.0),
                    (integrator.state()[1] - rhs.v(1.0)) / (2.0 * std::numbers::pi));
}

TEST(Rk4IntegratorTest, ExponentialDecayMatchesTheClosedForm) {
  Rk4Integrator integrator(WithStep(1e-3));
  EXPECT_EQ(integrator.kind(), IntegratorKind::kRk4);
  const double lambda = 1.7;
  Decay rhs(lambda);
  const double x0 = 2.0;
  integrator.Initialize(1, 0.0, &x0, &rhs);
  for (double t : {0.5, 1.0, 2.0, 5.0}) {
    IntegrateTo(integrator, t);
    const double exact = x0 * std::exp(-lambda * t);
    // Global error ≈ t λ^5 h^4 / 120 relative: ~1e-13 here.
    EXPECT_NEAR(integrator.state()[0], exact, 1e-10 * exact) << "t = " << t;
  }
}

TEST(Rk4IntegratorTest, HarmonicOscillatorErrorScalesAsHToTheFourth) {
  const double e1 = OscillatorError(1e-2);
  const double e2 = OscillatorError(5e-3);
  const double e3 = OscillatorError(2.5e-3);
  const double e4 = OscillatorError(1e-3);
  // Leading term t ω^5 h^4 / 120 ≈ 8e-7 at h = 1e-2 (ω = 2π, t = 1).
  EXPECT_LT(e1, 2e-6);
  EXPECT_GT(e1, 1e-7);
  EXPECT_NEAR(e1 / e2, 16.0, 1.5);
  EXPECT_NEAR(e2 / e3, 16.0, 1.5);
  EXPECT_LT(e4, 1e-9);
}

TEST(Rk4IntegratorTest, TakesFixedStepsAtExactMultiplesAndLandsOnStopTimes) {
  const double h = 1e-4;
  Rk4Integrator integrator(WithStep(h));
  Decay rhs(1.0);
  const double x0 = 1.0;
  integrator.Initialize(1, 0.0, &x0, &rhs);
  // Ten steps to 1e-3 (the 1 kHz controller period), no sliver at the end.
  for (int k = 1; k <= 10; ++k) {
    const double t = integrator.Step(1e-3);
    if (k < 10) {
      EXPECT_EQ(t, k * h) << "step " << k;  // computed as start + k h, not by addition
    } else {
      EXPECT_EQ(t, 1e-3);
    }
  }
  EXPECT_EQ(integrator.time(), 1e-3);
  EXPECT_EQ(integrator.stats().steps, 10);
  // From a stop time, the next run counts from it.
  integrator.Step(2e-3);
  EXPECT_EQ(integrator.time(), 1e-3 + h);
}

TEST(Rk4IntegratorTest, ShortensTheLastStepToLandOnTStop) {
  Rk4Integrator integrator(WithStep(0.3));
  Decay rhs(1.0);
  const double x0 = 1.0;
  integrator.Initialize(1, 0.0, &x0, &rhs);
  std::vector<double> times;
  while (integrator.time() < 1.0) times.push_back(integrator.Step(1.0));
  ASSERT_EQ(times.size(), 4u);
  EXPECT_DOUBLE_EQ(times[0], 0.3);
  EXPECT_DOUBLE_EQ(times[1], 0.6);
  EXPECT_DOUBLE_EQ(times[2], 0.9);
  EXPECT_EQ(times[3], 1.0);
  // The shortened step is a proper RK4 step: error like that of a 0.3 step.
  EXPECT_NEAR(integrator.state()[0], std::exp(-1.0), 1e-4);
}

TEST(Rk4IntegratorTest, CountsFourEvaluationsPerStepPlusOnePerStart) {
  Rk4Integrator integrator(WithStep(0.01));
  Oscillator rhs(1.0);
  const double x0[] = {1.0, 0.0};
  integrator.Initialize(2, 0.0, x0, &rhs);
  EXPECT_EQ(integrator.stats().rhs_evaluations, 0);
  IntegrateTo(integrator, 1.0);
  EXPECT_EQ(integrator.stats().steps, 100);
  EXPECT_EQ(integrator.stats().rhs_evaluations, 1 + 4 * 100);
  integrator.Reinitialize(1.0, x0);
  EXPECT_EQ(integrator.stats().rhs_evaluations, 1 + 4 * 100);
  integrator.Step(2.0);
  EXPECT_EQ(integrator.stats().rhs_evaluations, 2 + 4 * 101);
  EXPECT_EQ(integrator.stats().error_test_failures, 0);
}

// x' = t^3: RK4 (Simpson's rule here) integrates it exactly, so the end points and derivatives are
// exact and what remains is the interpolant's own error, at the midpoint exactly
// x''''/4! (h/2)^4 = 6/24 h^4/16 = h^4/64.
class Cubic final : public OdeRhs {
 public:
  void operator()(double t, const double* /*x*/, double* xdot) override { xdot[0] = t * t * t; }
};

TEST(Rk4IntegratorTest, HermiteInterpolationIsExactAtTheEndsWithTheKnownErrorInside) {
  for (double h : {0.1, 0.05}) {
    Rk4Integrator integrator(WithStep(h));
    Cubic rhs;
    const double x0 = 0.0;
    integrator.Initialize(1, 0.0, &x0, &rhs);
    while (integrator.time() < 1.0) {
      const double t_prev = integrator.time();
      const double x_prev = integrator.state()[0];
      const double t = integrator.Step(1.0);
      ASSERT_NEAR(integrator.state()[0], t * t * t * t / 4.0, 1e-14);  // exact steps
      double x;
      integrator.InterpolateState(t_prev, &x);
      EXPECT_EQ(x, x_prev);
      integrator.InterpolateState(t, &x);
      EXPECT_EQ(x, integrator.state()[0]);
      const double tm = 0.5 * (t_prev + t);
      integrator.InterpolateState(tm, &x);
      const double step = t - t_prev;
      EXPECT_NEAR(tm * tm * tm * tm / 4.0 - x, std::pow(step, 4) / 64.0, 1e-14) << "h = " << h;
    }
  }
}

TEST(Rk4IntegratorTest, HermiteInterpolationIsFourthOrderOnTheOscillator) {
  // Midpoint error of the interpolant for step h over one period, with the step's global error
  // (interpolated linearly from its end points) subtracted.
  auto midpoint_error = [](double h) {
    Rk4Integrator integrator(WithStep(h));
    Oscillator rhs(2.0 * std::numbers::pi);
    const double x0[] = {1.0, 0.0};
    integrator.Initialize(2, 0.0, x0, &rhs);
    double worst = 0.0;
    while (integrator.time() < 1.0) {
      const double t_prev = integrator.time();
      const double error_prev = integrator.state()[0] - rhs.q(t_prev);
      const double t = integrator.Step(1.0);
      const double error_end = integrator.state()[0] - rhs.q(t);
      const double tm = 0.5 * (t_prev + t);
      double x[2];
      integrator.InterpolateState(tm, x);
      worst = std::max(worst, std::abs(x[0] - rhs.q(tm) - 0.5 * (error_prev + error_end)));
    }
    return worst;
  };
  const double e1 = midpoint_error(0.02);
  const double e2 = midpoint_error(0.01);
  // h^4 max|q''''| / 384 = (0.02)^4 (2π)^4 / 384 ≈ 6.5e-7.
  EXPECT_LT(e1, 7e-7);
  EXPECT_GT(e1, 5e-7);
  EXPECT_NEAR(e1 / e2, 16.0, 1.0);
}

}  // namespace
}  // namespace forcesync::systems
