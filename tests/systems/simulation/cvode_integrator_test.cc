// CvodeIntegrator (CVODE Adams and BDF) against closed forms and SUNDIALS' Robertson example, and
// its error handling. The interface contract (t_stop, restarts, allocation) is tested for every
// kind in integrator_test.cc.

#include "systems/simulation/cvode_integrator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "tests/systems/simulation/ode_test_problems.h"

namespace forcesync::systems {
namespace {

using namespace forcesync::systems::test;  // NOLINT: the shared test problems

class Oscillator final : public OdeRhs {
 public:
  explicit Oscillator(double omega) : omega_(omega) {}
  void operator()(double /*t*/, const double* x, double* xdot) override {
    xdot[0] = x[1];
    xdot[1] = -omega_ * omega_ * x[0];
  }

 private:
  double omega_;
};

// Robertson's chemical kinetics, SUNDIALS' cvRoberts_dns.
class Robertson final : public OdeRhs {
 public:
  void operator()(double /*t*/, const double* y, double* ydot) override {
    ydot[0] = -0.04 * y[0] + 1e4 * y[1] * y[2];
    ydot[2] = 3e7 * y[1] * y[1];
    ydot[1] = -ydot[0] - ydot[2];
  }
};

// x' = 1 until t_bad, then NaN.

// The time in "... at t = <number> ..." of an IntegratorError message.

class CvodeKindTest : public ::testing::TestWithParam<IntegratorKind> {};

INSTANTIATE_TEST_SUITE_P(AdamsAndBdf, CvodeKindTest,
                         ::testing::Values(IntegratorKind::kCvodeAdams, IntegratorKind::kCvodeBdf),
                         [](const ::testing::TestParamInfo<IntegratorKind>& info) {
                           return info.param == IntegratorKind::kCvodeAdams ? "Adams" : "Bdf";
                         });

TEST_P(CvodeKindTest, ExponentialDecayMatchesTheClosedFormToTolerance) {
  IntegratorSettings settings;
  settings.rtol = 1e-8;
  settings.atol = 1e-14;
  CvodeIntegrator integrator(GetParam(), settings);
  const double lambda = 1.7;
  Decay rhs(lambda);
  const double x0 = 2.0;
  integrator.Initialize(1, 0.0, &x0, &rhs);
  for (double t : {0.5, 1.0, 2.0, 5.0, 10.0}) {
    IntegrateTo(integrator, t);
    const double exact = x0 * std::exp(-lambda * t);
    EXPECT_NEAR(integrator.state()[0], exact, 1e-6 * exact) << "t = " << t;
  }
  EXPECT_EQ(integrator.kind(), GetParam());
}

TEST_P(CvodeKindTest, HarmonicOscillatorMatchesTheClosedFormToTolerance) {
  IntegratorSettings settings;
  settings.rtol = 1e-8;
  settings.atol = 1e-10;
  CvodeIntegrator integrator(GetParam(), settings);
  const double omega = 2.0;
  Oscillator rhs(omega);
  const double x0[] = {1.0, 0.0};
  integrator.Initialize(2, 0.0, x0, &rhs);
  for (double t : {1.0, 5.0, 10.0}) {
    IntegrateTo(integrator, t);
    // Error grows with the number of periods; 1e-6 of the amplitude per period at most.
    const double tolerance = 1e-6 * std::max(1.0, omega * t / (2.0 * std::numbers::pi));
    EXPECT_NEAR(integrator.state()[0], std::cos(omega * t), tolerance) << "t = " << t;
    EXPECT_NEAR(integrator.state()[1], -omega * std::sin(omega * t), omega * tolerance);
  }
}

TEST_P(CvodeKindTest, RespectsMaxStepAndInitialStep) {
  IntegratorSettings settings;
  settings.max_step = 0.05;
  settings.initial_step = 1e-4;
  CvodeIntegrator integrator(GetParam(), settings);
  Decay rhs(0.1);  // smooth and slow: CVODE would take long steps if allowed
  const double x0 = 1.0;
  integrator.Initialize(1, 0.0, &x0, &rhs);
  double t_prev = integrator.Step(10.0);
  EXPECT_DOUBLE_EQ(t_prev, 1e-4);
  while (integrator.time() < 10.0) {
    const double t = integrator.Step(10.0);
    EXPECT_LE(t - t_prev, 0.05 * (1.0 + 1e-12));
    t_prev = t;
  }
}

TEST_P(CvodeKindTest, ACvodeFailureBecomesAnIntegratorErrorNamingTheTimeAndFlag) {
  // More accuracy than double precision can give: CVODE fails with CV_TOO_MUCH_ACC.
  IntegratorSettings settings;
  settings.rtol = 1e-20;
  settings.atol = 1e-30;
  CvodeIntegrator integrator(GetParam(), settings);
  Decay rhs(1.0);
  const double x0 = 1.0;
  integrator.Initialize(1, 0.25, &x0, &rhs);
  ::testing::internal::CaptureStderr();
  try {
    IntegrateTo(integrator, 1.0);
    ADD_FAILURE() << "no error";
  } catch (const IntegratorError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find(std::string(IntegratorKindName(GetParam()))), std::string::npos)
        << message;
    EXPECT_NE(message.find("CVode failed at t = 0.25"), std::string::npos) << message;
    EXPECT_NE(message.find("CV_TOO_MUCH_ACC"), std::string::npos) << message;
    EXPECT_NE(message.find("accuracy"), std::string::npos) << message;  // CVODE's own words
  }
  // CVODE's message went into the exception, not to the terminal.
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
}

TEST_P(CvodeKindTest, ANaNDerivativeIsAnIntegratorErrorNamingTheTime) {
  // CVODE alone would accept NaN steps; they are reported as recoverable failures, CVODE
  // shrinks the step towards the bad region, and the run stops there.
  CvodeIntegrator integrator(GetParam(), IntegratorSettings{});
  NanAfter rhs(0.5);
  const double x0 = 0.0;
  integrator.Initialize(1, 0.0, &x0, &rhs);
  ::testing::internal::CaptureStderr();
  try {
    IntegrateTo(integrator, 1.0);
    ADD_FAILURE() << "no error";
  } catch (const IntegratorError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find(std::string(IntegratorKindName(GetParam()))), std::string::npos)
        << message;
    EXPECT_NE(message.find("NaN or Inf at t = 0.5"), std::string::npos) << message;
    const double t_fail = TimeInMessage(message);
    EXPECT_GT(t_fail, 0.49) << message;
    EXPECT_LE(t_fail, 0.5) << message;
    EXPECT_EQ(integrator.time(), t_fail);
    EXPECT_NEAR(integrator.state()[0], t_fail, 1e-9);  // the last accepted state, finite
  }
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
  EXPECT_LT(integrator.stats().steps, 10000);  // stopped promptly
}

TEST_P(CvodeKindTest, TooManyStepsTowardsOneStopIsAnIntegratorError) {
  IntegratorSettings settings;
  settings.max_step = 1e-3;
  settings.max_steps = 100;
  CvodeIntegrator integrator(GetParam(), settings);
  Decay rhs(1.0);
  const double x0 = 1.0;
  integrator.Initialize(1, 0.0, &x0, &rhs);
  // The ~30 steps to 0.02 are fine; 1 s needs ~1000.
  IntegrateTo(integrator, 0.02);
  try {
    IntegrateTo(integrator, 1.0);
    ADD_FAILURE() << "no error";
  } catch (const IntegratorError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("max_steps = 100"), std::string::npos) << message;
    EXPECT_NE(message.find("t_stop = 1"), std::string::npos) << message;
    EXPECT_NEAR(TimeInMessage(message), 0.02 + 100 * 1e-3, 2e-3) << message;
  }
}

TEST_P(CvodeKindTest, AStopTimeWithinRoundOffAfterARestartIsReachedWithoutError) {
  CvodeIntegrator integrator(GetParam(), IntegratorSettings{});
  Decay rhs(1.0);
  const double x0 = 1.0;
  integrator.Initialize(1, 1.0, &x0, &rhs);
  const double t_stop = std::nextafter(1.0, 2.0);  // CVODE alone would refuse: CV_TOO_CLOSE
  EXPECT_EQ(integrator.Step(t_stop), t_stop);
  EXPECT_EQ(integrator.state()[0], 1.0);
  IntegrateTo(integrator, 2.0);
  EXPECT_NEAR(integrator.state()[0], std::exp(-1.0), 1e-5);
}

TEST_P(CvodeKindTest, CountersAccumulateOverRestarts) {
  CvodeIntegrator integrator(GetParam(), IntegratorSettings{});
  Oscillator rhs(1.0);
  const double x0[] = {1.0, 0.0};
  integrator.Initialize(2, 0.0, x0, &rhs);
  IntegrateTo(integrator, 1.0);
  const IntegratorStats first = integrator.stats();
  integrator.Reinitialize(1.0, integrator.state());
  const IntegratorStats right_after = integrator.stats();
  EXPECT_EQ(right_after.steps, first.steps);
  EXPECT_EQ(right_after.rhs_evaluations, first.rhs_evaluations);
  EXPECT_EQ(right_after.jacobian_evaluations, first.jacobian_evaluations);
  IntegrateTo(integrator, 2.0);
  const IntegratorStats second = integrator.stats();
  EXPECT_GT(second.steps, first.steps);
  EXPECT_GT(second.rhs_evaluations, first.rhs_evaluations);
  EXPECT_EQ(second.restarts, 1);
  if (GetParam() == IntegratorKind::kCvodeBdf) {
    EXPECT_GT(second.jacobian_evaluations, first.jacobian_evaluations);
  } else {
    EXPECT_EQ(second.jacobian_evaluations, 0);  // fixed-point iteration: no Jacobian
  }
}

struct RhsFailure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Throws on evaluation number `throw_at`: wherever CVODE calls it from (initial step estimate,
// nonlinear iteration, the difference-quotient Jacobian of BDF).
class ThrowingRobertson final : public OdeRhs {
 public:
  explicit ThrowingRobertson(long throw_at) : throw_at_(throw_at) {}
  void operator()(double t, const double* y, double* ydot) override {
    if (++calls_ == throw_at_) throw RhsFailure("failure at evaluation " + std::to_string(calls_));
    inner_(t, y, ydot);
  }

 private:
  Robertson inner_;
  long throw_at_;
  long calls_ = 0;
};

TEST_P(CvodeKindTest, AnExceptionAtAnyEvaluationPropagatesOutOfStep) {
  IntegratorSettings settings;
  settings.rtol = 1e-4;
  settings.atol_vector = {1e-8, 1e-14, 1e-6};
  for (long throw_at = 1; throw_at <= 60; ++throw_at) {
    CvodeIntegrator integrator(GetParam(), settings);
    ThrowingRobertson rhs(throw_at);
    const double y0[] = {1.0, 0.0, 0.0};
    integrator.Initialize(3, 0.0, y0, &rhs);
    double t_good = 0.0;
    double y_good = 1.0;
    try {
      while (integrator.time() < 1.0) {
        integrator.Step(1.0);
        t_good = integrator.time();
        y_good = integrator.state()[0];
      }
      ADD_FAILURE() << "evaluation " << throw_at << " did not throw";
    } catch (const RhsFailure& failure) {
      EXPECT_EQ(std::string(failure.what()), "failure at evaluation " + std::to_string(throw_at));
    }
    EXPECT_EQ(integrator.time(), t_good) << throw_at;
    EXPECT_EQ(integrator.state()[0], y_good) << throw_at;
  }
}

struct RobertsonPoint {
  double t;
  double y[3];
};

// cvRoberts_dns's published output (SUNDIALS examples, cvRoberts_dns.out), rtol 1e-4, atol
// (1e-8, 1e-14, 1e-6).
constexpr RobertsonPoint kRobertson[] = {
    {4e-1, {9.851641e-01, 3.386242e-05, 1.480205e-02}},
    {4e5, {4.937043e-03, 1.984465e-08, 9.950629e-01}},
    {4e10, {3.630684e-08, 1.452274e-13, 1.0}},
};

TEST(CvodeBdfTest, RobertsonMatchesCvRobertsDns) {
  IntegratorSettings settings;
  settings.rtol = 1e-4;
  settings.atol_vector = {1e-8, 1e-14, 1e-6};
  CvodeIntegrator integrator(IntegratorKind::kCvodeBdf, settings);
  Robertson rhs;
  const double y0[] = {1.0, 0.0, 0.0};
  integrator.Initialize(3, 0.0, y0, &rhs);
  // The example's output times 0.4, 4, 40, ..., 4e10, reached with Step(t_stop).
  double t_out = 0.4;
  for (const RobertsonPoint& point : kRobertson) {
    for (; t_out <= point.t * (1.0 + 1e-12); t_out *= 10.0) IntegrateTo(integrator, t_out);
    ASSERT_EQ(integrator.time(), point.t);
    const double* y = integrator.state();
    SCOPED_TRACE("t = " + std::to_string(point.t));
    EXPECT_NEAR(y[2], point.y[2], 1e-3 * point.y[2]);
    EXPECT_NEAR(y[0] + y[1] + y[2], 1.0, 1e-5);  // mass is conserved
    if (point.t < 1e10) {
      EXPECT_NEAR(y[0], point.y[0], 1e-3 * point.y[0]);
      EXPECT_NEAR(y[1], point.y[1], 1e-3 * point.y[1]);
    } else {
      // At 4e10, y1 ~ 4e-8 is a few times its absolute tolerance 1e-8, so any run at these
      // tolerances gets it to about ±atol only: the published 3.630684e-08 is itself 30 % below
      // the converged value (5.2083e-08, see the next test), and a 1e-3 relative match would only
      // reproduce CVODE's exact step sequence (analytic Jacobian, output by interpolation), not
      // accuracy. Require agreement to 3 atol, and y2/y1, which the fast quasi-equilibrium fixes,
      // to 1e-3.
      EXPECT_NEAR(y[0], point.y[0], 3.0 * settings.atol_vector[0]);
      EXPECT_NEAR(y[1] / y[0], point.y[1] / point.y[0], 1e-3 * point.y[1] / point.y[0]);
    }
  }
  // Stiff: BDF covers 4e10 s in a few hundred steps.
  EXPECT_LT(integrator.stats().steps, 2000);
  EXPECT_GT(integrator.stats().jacobian_evaluations, 0);
}

TEST(CvodeBdfTest, RobertsonAtTightTolerancesMatchesTheIvpTestSetReference) {
  // The reference solution at t = 1e11 of the "Test Set for IVP Solvers" (Mazzia, Magherini;
  // problem ROBER), computed independently of SUNDIALS.
  const double reference[] = {0.2083340149701255e-07, 0.8333360770334713e-13,
                              0.9999999791665050e+00};
  IntegratorSettings settings;
  settings.rtol = 1e-10;
  settings.atol_vector = {1e-16, 1e-22, 1e-14};
  CvodeIntegrator integrator(IntegratorKind::kCvodeBdf, settings);
  Robertson rhs;
  const double y0[] = {1.0, 0.0, 0.0};
  integrator.Initialize(3, 0.0, y0, &rhs);
  IntegrateTo(integrator, 4e10);
  const double y1_at_4e10 = integrator.state()[0];
  IntegrateTo(integrator, 1e11);
  const double* y = integrator.state();
  EXPECT_NEAR(y[0], reference[0], 1e-4 * reference[0]);
  EXPECT_NEAR(y[1], reference[1], 1e-4 * reference[1]);
  EXPECT_NEAR(y[2], reference[2], 1e-9);
  // The converged y1(4e10) quoted in RobertsonMatchesCvRobertsDns.
  EXPECT_NEAR(y1_at_4e10, 5.2083e-08, 1e-4 * 5.2083e-08);
}

}  // namespace
}  // namespace forcesync::systems
