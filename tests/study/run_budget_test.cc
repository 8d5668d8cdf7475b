// A run's cost estimated before it starts, and the refusals that name the key, its value, the
// limit and what raises it, for durations given or derived (from omega, from the period).

#include "study/run_budget.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "diagrams/arm_config.h"
#include "diagrams/wrist_config.h"
#include "rigs/arm_rig.h"
#include "rigs/wrist_rig.h"
#include "study/usage_error.h"

namespace forcesync::study {
namespace {

using ::testing::HasSubstr;

const rigs::ArmRig kArm;
const rigs::WristRig kWrist;

RunBudget BudgetOf(const diagrams::ArmConfig& c) { return kArm.BudgetOf(c); }
RunBudget BudgetOf(const diagrams::WristConfig& c) { return kWrist.BudgetOf(c); }

std::string Refusal(const RunBudget& b, const ResourceLimits& limits = {},
                    const std::map<std::string, std::string>& origin = {}) {
  try {
    b.Check(limits, origin);
  } catch (const UsageError& e) {
    return e.what();
  }
  return "";
}

TEST(RunBudgetTest, EstimatesRowsMemoryCsvAndStepsOfTheDefaultRun) {
  const diagrams::ArmConfig c;
  const RunBudget b = BudgetOf(c);
  EXPECT_EQ(b.duration, 15.0);
  EXPECT_EQ(b.duration_source, "run.duration = 0: the scenario's default");
  EXPECT_EQ(b.rows, 15001.0);
  EXPECT_EQ(b.memory_bytes, 15001.0 * 24 * 8);
  EXPECT_EQ(b.csv_bytes, 15001.0 * 24 * 25);
  EXPECT_NEAR(b.ticks, 15000.0, 1e-6);
  EXPECT_NEAR(b.integrator_steps, 15000.0, 1e-6);  // CVODE: at least one step per tick
  EXPECT_EQ(b.max_steps_between_events, 10000);    // 1e7 per simulated second × 1 ms
  EXPECT_EQ(Refusal(b), "");
  diagrams::ArmConfig rk4 = c;
  rk4.loop.integrator = systems::IntegratorKind::kRk4;
  EXPECT_NEAR(BudgetOf(rk4).integrator_steps, 15.0 / 1e-4, 1e-6);
}

TEST(RunBudgetTest, RefusesTooManyRowsNamingLogPeriodTheLimitAndTheFlag) {
  diagrams::ArmConfig c;
  c.loop.duration = 0.05;
  c.loop.log_period = 1e-9;
  const std::string e = Refusal(BudgetOf(c), {}, {{"log.period", "--set log.period=1e-9"}});
  EXPECT_THAT(e, HasSubstr("log.period = 1e-09 s (set by --set log.period=1e-9) logs 5e+07 rows "
                           "over run.duration = 0.05 s"));
  EXPECT_THAT(e, HasSubstr("the limit is 1e+06 rows: raise it with --max-rows"));
  ResourceLimits raised;
  raised.max_rows = 1e8;
  EXPECT_EQ(Refusal(BudgetOf(c), raised), "");
}

TEST(RunBudgetTest, RefusesADerivedDurationNamingWhatItIsDerivedFrom) {
  diagrams::ArmConfig c;
  c.loop.scenario = diagrams::Scenario::kArbitrary;
  c.omega = 1e-9;
  const std::string e =
      Refusal(BudgetOf(c), {}, {{"intention.omega", "--set intention.omega=1e-9"}});
  EXPECT_THAT(e, HasSubstr("run.duration = 6283185307.18 s (run.duration = 0: the arbitrary "
                           "scenario's one period 2 pi/intention.omega, intention.omega = 1e-09 "
                           "rad/s (set by --set intention.omega=1e-9)) exceeds the limit of "
                           "1000000 s"));
  diagrams::WristConfig w;
  w.loop.scenario = diagrams::Scenario::kPeriodic;
  w.period = 1e9;
  EXPECT_THAT(Refusal(BudgetOf(w)), HasSubstr("6 intention.period, intention.period = "
                                              "1000000000 s (default)"));
}

TEST(RunBudgetTest, RefusesTooManyStepsNamingTheClockOrTheIntegrator) {
  diagrams::ArmConfig c;
  c.loop.duration = 1e6;
  c.loop.log_period = 100;
  EXPECT_THAT(Refusal(BudgetOf(c)), HasSubstr("≈ 1e+09 simulator steps (ticks of "
                                              "controller.period (default)"));
  c.loop.duration = 1e4;
  c.loop.integrator = systems::IntegratorKind::kRk4;
  c.loop.settings.fixed_step = 1e-7;
  EXPECT_THAT(Refusal(BudgetOf(c)), HasSubstr("integrator steps of at most "
                                              "integrator.fixed_step"));
  ResourceLimits raised;
  raised.max_steps = 1e12;
  EXPECT_EQ(Refusal(BudgetOf(c), raised), "");
  // The wrist's fastest clock is the drive's 10 kHz current regulator.
  diagrams::WristConfig w;
  const RunBudget wb = BudgetOf(w);
  EXPECT_EQ(wb.fastest_clock, "drive.current_period");
  EXPECT_NEAR(wb.ticks, 12.0 / 1e-4, 1e-3);
  EXPECT_NEAR(wb.integrator_steps, 12.0 / 5e-5, 1e-3);
  EXPECT_EQ(wb.max_steps_between_events, 1000);
}

}  // namespace
}  // namespace forcesync::study
