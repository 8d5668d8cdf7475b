// Tests of the Integrator interface shared by every method: parsing and settings validation, and
// the contract the Simulator relies on (Step never passes t_stop and lands on it exactly,
// Reinitialize, InterpolateState, exceptions from the right-hand side, and no heap allocation
// while stepping), run for each IntegratorKind.
//
// Allocations are counted by tests/support/counting_allocator (operator new/delete and malloc,
// because SUNDIALS is C).

#include "systems/simulation/integrator.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <limits>
#include <new>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "systems/simulation/cvode_integrator.h"
#include "tests/support/counting_allocator.h"

namespace forcesync::systems {
namespace {

using forcesync::test::AllocationCounter;

// ---- the allocation counter itself --------------------------------------------------------------

// Opaque to the optimiser, so that the allocations below are not elided.
void* volatile g_sink = nullptr;

TEST(AllocationCounterTest, SeesOperatorNewAndCMalloc) {
  long count = 0;
  {
    AllocationCounter counter;
    auto* boxed = new double(1.0);
    g_sink = boxed;
    delete boxed;
    void* raw = std::malloc(64);  // what SUNDIALS uses
    g_sink = raw;
    std::free(raw);
    void* zeroed = std::calloc(4, 8);
    g_sink = zeroed;
    std::free(zeroed);
    std::vector<double> v(100);
    g_sink = v.data();
    count = counter.count();
  }
  EXPECT_EQ(count, 4);
}

// ---- parsing and settings -----------------------------------------------------------------------

TEST(IntegratorKindTest, ParseAndNameRoundTrip) {
  for (IntegratorKind kind : {IntegratorKind::kCvodeAdams, IntegratorKind::kCvodeBdf,
                              IntegratorKind::kDopri5, IntegratorKind::kRk4}) {
    EXPECT_EQ(ParseIntegratorKind(IntegratorKindName(kind)), kind);
  }
  EXPECT_EQ(IntegratorKindName(IntegratorKind::kCvodeAdams), "cvode-adams");
  EXPECT_EQ(IntegratorKindName(IntegratorKind::kCvodeBdf), "cvode-bdf");
  EXPECT_EQ(IntegratorKindName(IntegratorKind::kDopri5), "dopri5");
  EXPECT_EQ(IntegratorKindName(IntegratorKind::kRk4), "rk4");
}

TEST(IntegratorKindTest, ParseRefusesUnknownNameListingTheAllowedValues) {
  for (const char* bad : {"euler", "", "CVODE-BDF", "rk4 ", "dopri"}) {
    try {
      ParseIntegratorKind(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const std::invalid_argument& error) {
      const std::string message = error.what();
      EXPECT_NE(message.find("'" + std::string(bad) + "'"), std::string::npos) << message;
      for (const char* allowed : {"cvode-adams", "cvode-bdf", "dopri5", "rk4"}) {
        EXPECT_NE(message.find(allowed), std::string::npos) << message;
      }
    }
  }
}

TEST(IntegratorSettingsTest, DefaultsAreValid) { EXPECT_NO_THROW(IntegratorSettings{}.Validate()); }

struct BadSetting {
  const char* label;
  void (*spoil)(IntegratorSettings&);
  const char* expected;  // the setting's name and value as the message must show them
};

TEST(IntegratorSettingsTest, RefusesEachBadSettingNamingItAndItsValue) {
  constexpr double s_nan = std::numeric_limits<double>::quiet_NaN();
  constexpr double s_inf = std::numeric_limits<double>::infinity();
  const BadSetting cases[] = {
      {"rtol zero", [](IntegratorSettings& s) { s.rtol = 0.0; }, "rtol = 0"},
      {"rtol one", [](IntegratorSettings& s) { s.rtol = 1.0; }, "rtol = 1"},
      {"rtol negative", [](IntegratorSettings& s) { s.rtol = -1e-6; }, "rtol = -1e-06"},
      {"rtol nan", [](IntegratorSettings& s) { s.rtol = s_nan; }, "rtol = nan"},
      {"atol zero", [](IntegratorSettings& s) { s.atol = 0.0; }, "atol = 0"},
      {"atol negative", [](IntegratorSettings& s) { s.atol = -0.5; }, "atol = -0.5"},
      {"atol inf", [](IntegratorSettings& s) { s.atol = s_inf; }, "atol = inf"},
      {"atol_vector entry",
       [](IntegratorSettings& s) {
         s.atol_vector = {1e-8, 0.0, 1e-6};
       },
       "atol_vector[1] = 0"},
      {"atol_vector nan", [](IntegratorSettings& s) { s.atol_vector = {s_nan}; },
       "atol_vector[0] = nan"},
      {"max_step zero", [](IntegratorSettings& s) { s.max_step = 0.0; }, "max_step = 0"},
      {"max_step negative", [](IntegratorSettings& s) { s.max_step = -2.0; }, "max_step = -2"},
      {"max_step nan", [](IntegratorSettings& s) { s.max_step = s_nan; }, "max_step = nan"},
      {"initial_step negative", [](IntegratorSettings& s) { s.initial_step = -1e-3; },
       "initial_step = -0.001"},
      {"initial_step inf", [](IntegratorSettings& s) { s.initial_step = s_inf; },
       "initial_step = inf"},
      {"initial_step above max_step",
       [](IntegratorSettings& s) {
         s.max_step = 0.01;
         s.initial_step = 0.1;
       },
       "initial_step = 0.1"},
      {"fixed_step zero", [](IntegratorSettings& s) { s.fixed_step = 0.0; }, "fixed_step = 0"},
      {"fixed_step negative", [](IntegratorSettings& s) { s.fixed_step = -1e-4; },
       "fixed_step = -0.0001"},
      {"fixed_step inf", [](IntegratorSettings& s) { s.fixed_step = s_inf; }, "fixed_step = inf"},
      {"max_steps zero", [](IntegratorSettings& s) { s.max_steps = 0; }, "max_steps = 0"},
      {"max_steps negative", [](IntegratorSettings& s) { s.max_steps = -3; }, "max_steps = -3"},
  };
  for (const BadSetting& c : cases) {
    IntegratorSettings settings;
    c.spoil(settings);
    try {
      settings.Validate();
      ADD_FAILURE() << c.label << ": accepted";
    } catch (const std::invalid_argument& error) {
      const std::string message = error.what();
      EXPECT_NE(message.find(c.expected), std::string::npos)
          << c.label << ": message '" << message << "' lacks '" << c.expected << "'";
      EXPECT_NE(message.find("allowed"), std::string::npos) << c.label << ": " << message;
    }
    // The integrators refuse them too, when made.
    EXPECT_THROW(MakeIntegrator(IntegratorKind::kDopri5, settings), std::invalid_argument)
        << c.label;
  }
}

TEST(IntegratorSettingsTest, InitialStepUpToMaxStepIsAccepted) {
  IntegratorSettings settings;
  settings.max_step = 0.01;
  settings.initial_step = 0.01;
  EXPECT_NO_THROW(settings.Validate());
}

TEST(MakeIntegratorTest, MakesEachKind) {
  for (IntegratorKind kind : {IntegratorKind::kCvodeAdams, IntegratorKind::kCvodeBdf,
                              IntegratorKind::kDopri5, IntegratorKind::kRk4}) {
    const std::unique_ptr<Integrator> integrator = MakeIntegrator(kind, IntegratorSettings{});
    ASSERT_NE(integrator, nullptr);
    EXPECT_EQ(integrator->kind(), kind);
  }
}

TEST(MakeIntegratorTest, CvodeIntegratorRefusesANonCvodeKind) {
  try {
    CvodeIntegrator integrator(IntegratorKind::kRk4, IntegratorSettings{});
    ADD_FAILURE() << "accepted rk4";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("rk4"), std::string::npos) << error.what();
  }
}

// ---- the contract, for every kind ---------------------------------------------------------------

// q'' = -ω² q as (q, v); q(0) = 1, v(0) = 0.
class Oscillator final : public OdeRhs {
 public:
  explicit Oscillator(double omega) : omega_(omega) {}
  void operator()(double /*t*/, const double* x, double* xdot) override {
    xdot[0] = x[1];
    xdot[1] = -omega_ * omega_ * x[0];
  }
  double q(double t) const { return std::cos(omega_ * t); }
  double v(double t) const { return -omega_ * std::sin(omega_ * t); }

 private:
  double omega_;
};

// x' = -λ x, componentwise, with different rates.
class Decay final : public OdeRhs {
 public:
  explicit Decay(std::vector<double> rates) : rates_(std::move(rates)) {}
  void operator()(double /*t*/, const double* x, double* xdot) override {
    for (std::size_t i = 0; i < rates_.size(); ++i) xdot[i] = -rates_[i] * x[i];
  }
  int size() const { return static_cast<int>(rates_.size()); }
  double rate(int i) const { return rates_[i]; }

 private:
  std::vector<double> rates_;
};

struct RhsFailure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Wraps another right-hand side and throws RhsFailure on evaluation number `throw_at` (1-based).
class ThrowingRhs final : public OdeRhs {
 public:
  ThrowingRhs(OdeRhs* inner, long throw_at) : inner_(inner), throw_at_(throw_at) {}
  void operator()(double t, const double* x, double* xdot) override {
    if (++calls_ == throw_at_) throw RhsFailure("rhs failure at t = " + std::to_string(t));
    (*inner_)(t, x, xdot);
  }
  void disarm() { throw_at_ = -1; }

 private:
  OdeRhs* inner_;
  long throw_at_;
  long calls_ = 0;
};

IntegratorSettings AccurateSettings() {
  IntegratorSettings settings;
  settings.rtol = 1e-9;
  settings.atol = 1e-12;
  settings.fixed_step = 1e-3;
  return settings;
}

// Tolerance on the state for AccurateSettings() over a few time units.
constexpr double kContractTolerance = 1e-6;

class IntegratorContractTest : public ::testing::TestWithParam<IntegratorKind> {
 protected:
  std::unique_ptr<Integrator> Make(const IntegratorSettings& settings = AccurateSettings()) {
    return MakeIntegrator(GetParam(), settings);
  }
};

std::string KindTestName(const ::testing::TestParamInfo<IntegratorKind>& info) {
  std::string name(IntegratorKindName(info.param));
  for (char& c : name) {
    if (c == '-') c = '_';
  }
  return name;
}

INSTANTIATE_TEST_SUITE_P(AllKinds, IntegratorContractTest,
                         ::testing::Values(IntegratorKind::kCvodeAdams, IntegratorKind::kCvodeBdf,
                                           IntegratorKind::kDopri5, IntegratorKind::kRk4),
                         KindTestName);

TEST_P(IntegratorContractTest, StepNeverPassesTStopAndLandsOnItExactly) {
  Oscillator rhs(2.0);
  const double x0[] = {1.0, 0.0};
  auto integrator = Make();
  integrator->Initialize(2, 0.0, x0, &rhs);
  const double* state = integrator->state();
  // Stop times that are not multiples of anything the methods would pick.
  const double stops[] = {0.1, 1.0 / 3.0,  0.3333333333333334,
                          0.7, 1.0 + 1e-9, 2.0 * std::numbers::pi / 3.0};
  double previous = 0.0;
  for (double t_stop : stops) {
    long steps = 0;
    while (integrator->time() < t_stop) {
      const double t = integrator->Step(t_stop);
      ASSERT_LE(t, t_stop);
      ASSERT_GT(t, previous) << "no progress";
      ASSERT_EQ(t, integrator->time());
      previous = t;
      ASSERT_LT(++steps, 100000);
    }
    EXPECT_EQ(integrator->time(), t_stop);  // exactly
    EXPECT_EQ(integrator->state(), state);  // the state buffer does not move
    EXPECT_NEAR(state[0], rhs.q(t_stop), kContractTolerance);
    EXPECT_NEAR(state[1], rhs.v(t_stop), 2.0 * kContractTolerance);
    // At t_stop, Step(t_stop) returns at once.
    EXPECT_EQ(integrator->Step(t_stop), t_stop);
  }
  EXPECT_THROW(integrator->Step(1.0), std::invalid_argument);
  EXPECT_THROW(integrator->Step(std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
}

TEST_P(IntegratorContractTest, ReinitializeCountsRestartsAndContinuesAfterAStateJump) {
  Decay rhs({0.5, 2.0});
  const double x0[] = {1.0, -3.0};
  auto integrator = Make();
  integrator->Initialize(2, 0.0, x0, &rhs);
  while (integrator->time() < 1.0) integrator->Step(1.0);
  ASSERT_EQ(integrator->time(), 1.0);
  const long steps_before = integrator->stats().steps;
  EXPECT_GT(steps_before, 0);
  EXPECT_EQ(integrator->stats().restarts, 0);

  // A discrete event: the state jumps (x1 scaled by 4, x2 replaced).
  const double jumped[] = {4.0 * integrator->state()[0], 10.0};
  integrator->Reinitialize(1.0, jumped);
  EXPECT_EQ(integrator->time(), 1.0);
  EXPECT_EQ(integrator->state()[0], jumped[0]);
  EXPECT_EQ(integrator->state()[1], jumped[1]);
  EXPECT_EQ(integrator->stats().restarts, 1);
  EXPECT_EQ(integrator->stats().steps, steps_before);  // counters survive the restart

  while (integrator->time() < 3.0) integrator->Step(3.0);
  const double x1 = 4.0 * std::exp(-0.5 * 1.0) * std::exp(-0.5 * 2.0);
  const double x2 = 10.0 * std::exp(-2.0 * 2.0);
  EXPECT_NEAR(integrator->state()[0], x1, kContractTolerance * std::abs(x1));
  EXPECT_NEAR(integrator->state()[1], x2, kContractTolerance);
  EXPECT_GT(integrator->stats().steps, steps_before);

  // A restart at a later time (the clock may jump too) and a second one.
  integrator->Reinitialize(5.0, x0);
  integrator->Reinitialize(5.0, x0);
  EXPECT_EQ(integrator->stats().restarts, 3);
  while (integrator->time() < 6.0) integrator->Step(6.0);
  EXPECT_NEAR(integrator->state()[0], std::exp(-0.5), kContractTolerance);
  EXPECT_NEAR(integrator->state()[1], -3.0 * std::exp(-2.0), kContractTolerance);
}

TEST_P(IntegratorContractTest, InterpolateStateMatchesTheClosedFormInsideEachStep) {
  Oscillator rhs(1.0);
  const double x0[] = {1.0, 0.0};
  IntegratorSettings settings = AccurateSettings();
  settings.fixed_step = 0.01;
  auto integrator = Make(settings);
  integrator->Initialize(2, 0.0, x0, &rhs);
  double x[2];
  // Before any step only the current time is allowed.
  integrator->InterpolateState(0.0, x);
  EXPECT_EQ(x[0], 1.0);
  EXPECT_THROW(integrator->InterpolateState(0.1, x), std::out_of_range);

  double max_error = 0.0;
  int checked = 0;
  while (integrator->time() < 3.0) {
    const double t_prev = integrator->time();
    const double t = integrator->Step(3.0);
    // End point: equals the state.
    integrator->InterpolateState(t, x);
    EXPECT_EQ(x[0], integrator->state()[0]);
    EXPECT_EQ(x[1], integrator->state()[1]);
    for (double fraction : {0.25, 0.5, 0.9}) {
      const double ti = t_prev + fraction * (t - t_prev);
      integrator->InterpolateState(ti, x);
      max_error = std::max({max_error, std::abs(x[0] - rhs.q(ti)), std::abs(x[1] - rhs.v(ti))});
      ++checked;
    }
  }
  EXPECT_GT(checked, 3);
  EXPECT_LT(max_error, 1e-5);
  // Outside the last step: refused.
  EXPECT_THROW(integrator->InterpolateState(3.5, x), std::out_of_range);
  EXPECT_THROW(integrator->InterpolateState(-1.0, x), std::out_of_range);
}

TEST_P(IntegratorContractTest, NoHeapAllocationWhileSteppingAndReinitializing) {
  // As the Simulator uses it: a 1 kHz discrete update restarts the integrator every millisecond,
  // with logging by interpolation inside the steps. Counting starts right after Initialize(),
  // except for cvode-bdf, whose first step allocates CVODE's saved Jacobian (once).
  Oscillator oscillator(3.0);
  Decay decay({1.0, 10.0, 100.0});
  struct Coupled final : OdeRhs {
    Oscillator* a;
    Decay* b;
    void operator()(double t, const double* x, double* xdot) override {
      (*a)(t, x, xdot);
      (*b)(t, x + 2, xdot + 2);
      xdot[2] += 0.1 * x[0];
    }
  } rhs;
  rhs.a = &oscillator;
  rhs.b = &decay;
  const double x0[] = {1.0, 0.0, 1.0, 1.0, 1.0};
  IntegratorSettings settings;
  settings.atol_vector = {1e-8, 1e-8, 1e-9, 1e-9, 1e-9};
  settings.fixed_step = 2.5e-4;
  auto integrator = Make(settings);
  integrator->Initialize(5, 0.0, x0, &rhs);
  if (GetParam() == IntegratorKind::kCvodeBdf) integrator->Step(1e-3);  // the warm-up step

  double logged[5];
  double event_state[5];
  long allocations = 0;
  {
    AllocationCounter counter;
    for (int k = 1; k <= 200; ++k) {
      const double t_event = 1e-3 * k;
      while (integrator->time() < t_event) {
        const double t_prev = integrator->time();
        const double t = integrator->Step(t_event);
        integrator->InterpolateState(0.5 * (t_prev + t), logged);
      }
      for (int i = 0; i < 5; ++i) event_state[i] = integrator->state()[i];
      event_state[1] += 1e-3;  // the event nudges the velocity
      integrator->Reinitialize(t_event, event_state);
      (void)integrator->stats();
    }
    // And a long stretch without events, where the adaptive methods grow their steps.
    while (integrator->time() < 2.0) integrator->Step(2.0);
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_EQ(integrator->stats().restarts, 200);
  EXPECT_TRUE(std::isfinite(logged[0]));
}

TEST_P(IntegratorContractTest, AnExceptionFromTheRhsPropagatesOutOfStepAndLeavesTheLastState) {
  Oscillator oscillator(1.0);
  // Evaluation 40 throws: well after Initialize, in the middle of some step.
  ThrowingRhs rhs(&oscillator, 40);
  const double x0[] = {1.0, 0.0};
  auto integrator = Make();
  integrator->Initialize(2, 0.0, x0, &rhs);
  double t_good = 0.0;
  double x_good[2] = {1.0, 0.0};
  bool thrown = false;
  for (int i = 0; i < 1000 && !thrown; ++i) {
    try {
      integrator->Step(10.0);
      t_good = integrator->time();
      x_good[0] = integrator->state()[0];
      x_good[1] = integrator->state()[1];
    } catch (const RhsFailure&) {
      thrown = true;
    }
  }
  ASSERT_TRUE(thrown);
  EXPECT_EQ(integrator->time(), t_good);
  EXPECT_EQ(integrator->state()[0], x_good[0]);
  EXPECT_EQ(integrator->state()[1], x_good[1]);

  // After a restart the run goes on normally.
  rhs.disarm();
  integrator->Reinitialize(t_good, x_good);
  while (integrator->time() < 2.0) integrator->Step(2.0);
  EXPECT_NEAR(integrator->state()[0], oscillator.q(2.0), kContractTolerance);
}

TEST_P(IntegratorContractTest, AnExceptionOnTheVeryFirstEvaluationPropagatesFromStep) {
  Oscillator oscillator(1.0);
  ThrowingRhs rhs(&oscillator, 1);
  const double x0[] = {1.0, 0.0};
  auto integrator = Make();
  ASSERT_NO_THROW(integrator->Initialize(2, 0.0, x0, &rhs));
  EXPECT_THROW(integrator->Step(1.0), RhsFailure);
  EXPECT_EQ(integrator->time(), 0.0);
  EXPECT_EQ(integrator->state()[0], 1.0);
  // The integrator is still usable: the next Step() starts over.
  rhs.disarm();
  while (integrator->time() < 1.0) integrator->Step(1.0);
  EXPECT_NEAR(integrator->state()[0], oscillator.q(1.0), kContractTolerance);
}

// Counts evaluations and remembers the last point, like the Simulator's right-hand side, which
// writes (t, x) into the shared context.
class RecordingRhs final : public OdeRhs {
 public:
  void operator()(double t, const double* x, double* xdot) override {
    ++calls;
    last_t = t;
    xdot[0] = -x[0];
  }
  long calls = 0;
  double last_t = std::numeric_limits<double>::quiet_NaN();
};

TEST_P(IntegratorContractTest, OnlyStepCallsTheRhsNotInitializeOrReinitialize) {
  RecordingRhs rhs;
  const double x0 = 1.0;
  auto integrator = Make();
  integrator->Initialize(1, 0.0, &x0, &rhs);
  EXPECT_EQ(rhs.calls, 0);
  while (integrator->time() < 0.5) integrator->Step(0.5);
  const long calls = rhs.calls;
  EXPECT_GT(calls, 0);
  const double x1 = 0.25;
  integrator->Reinitialize(0.5, &x1);
  double x;
  integrator->InterpolateState(0.5, &x);
  (void)integrator->stats();
  EXPECT_EQ(rhs.calls, calls);
  EXPECT_EQ(x, x1);
  integrator->Step(1.0);
  EXPECT_GT(rhs.calls, calls);
}

TEST_P(IntegratorContractTest, RefusesMisuse) {
  Oscillator rhs(1.0);
  const double x0[] = {1.0, 0.0};
  auto integrator = Make();
  EXPECT_THROW(integrator->Step(1.0), std::logic_error);
  EXPECT_THROW(integrator->Reinitialize(0.0, x0), std::logic_error);
  EXPECT_THROW(integrator->Initialize(0, 0.0, x0, &rhs), std::invalid_argument);
  EXPECT_THROW(integrator->Initialize(2, 0.0, nullptr, &rhs), std::invalid_argument);
  EXPECT_THROW(integrator->Initialize(2, 0.0, x0, nullptr), std::invalid_argument);
  IntegratorSettings settings;
  settings.atol_vector = {1e-8, 1e-8, 1e-8};
  if (GetParam() != IntegratorKind::kRk4) {  // rk4 has no tolerances
    auto mismatched = Make(settings);
    try {
      mismatched->Initialize(2, 0.0, x0, &rhs);
      ADD_FAILURE() << "accepted 3 tolerances for 2 states";
    } catch (const std::invalid_argument& error) {
      EXPECT_NE(std::string(error.what()).find("atol_vector has 3 entries"), std::string::npos)
          << error.what();
    }
  }
}

TEST_P(IntegratorContractTest, StatsCountStepsAndEvaluations) {
  Oscillator rhs(1.0);
  const double x0[] = {1.0, 0.0};
  auto integrator = Make();
  EXPECT_EQ(integrator->stats().steps, 0);
  integrator->Initialize(2, 0.0, x0, &rhs);
  long steps = 0;
  while (integrator->time() < 1.0) {
    integrator->Step(1.0);
    ++steps;
  }
  const IntegratorStats& stats = integrator->stats();
  EXPECT_EQ(stats.steps, steps);
  EXPECT_GE(stats.rhs_evaluations, steps);
  EXPECT_EQ(stats.restarts, 0);
  // Initialize again: the counters start over.
  integrator->Initialize(2, 0.0, x0, &rhs);
  EXPECT_EQ(integrator->stats().steps, 0);
}

}  // namespace
}  // namespace forcesync::systems
