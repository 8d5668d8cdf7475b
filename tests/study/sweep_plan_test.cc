#include "study/sweep_plan.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

#include "diagrams/arm_config.h"
#include "study/sweep_spec.h"
#include "study/usage_error.h"
#include "tests/study/sweep_test_keys.h"

namespace forcesync::study {
namespace {

using ::testing::HasSubstr;
namespace k = test_keys;

SweepPlan Plan(const std::string& text, const std::vector<std::string>& sets = {}) {
  return SweepPlan::Make(ParseSweepSpec(text, "p.yaml"), sets);
}

const std::string kMc =
    "monte_carlo:\n  runs: 4\n  seed: 9\n  parameters:\n"
    "    human.k_h: {uniform: [20, 200]}\n    human.c_h: {uniform: [0.5, 5]}\n";

TEST(SweepPlanTest, NumbersRunsWithTheFirstAxisSlowestAndSamplesFastest) {
  const SweepPlan p = Plan("grid:\n  shaper.omega: [20, 30]\n  inner.K1: [4, 5, 6]\n" + kMc);
  EXPECT_EQ(p.size(), 2 * 3 * 4);
  EXPECT_EQ(p.varied_keys(),
            (std::vector<std::string>{"shaper.omega", "inner.K1", "human.k_h", "human.c_h"}));
  EXPECT_EQ(p.GridCoordinates(0), (std::vector<long>{0, 0}));
  EXPECT_EQ(p.GridCoordinates(4), (std::vector<long>{0, 1}));
  EXPECT_EQ(p.GridCoordinates(12), (std::vector<long>{1, 0}));
  const std::vector<std::string> v = p.Values(13);
  EXPECT_EQ(v[0], "30");
  EXPECT_EQ(v[1], "4");
  // Every grid point sees the same Monte Carlo samples (common random numbers).
  EXPECT_EQ(p.Values(1)[2], p.Values(13)[2]);
  EXPECT_NE(p.Values(1)[2], p.Values(2)[2]);
  const std::unique_ptr<diagrams::RigConfig> config = p.Config(13);
  const diagrams::ArmConfig& c = diagrams::AsArm(*config);
  EXPECT_EQ(c.loop.shaper_omega, 30.0);
  EXPECT_EQ(c.K[0], 4.0);
  EXPECT_GE(c.loop.human.k_h, 20.0);
  EXPECT_LE(c.loop.human.k_h, 200.0);
}

TEST(SweepPlanTest, TheSameSeedGivesTheSameValuesAndAddingAParameterKeepsTheOthers) {
  const SweepPlan a = Plan(kMc), b = Plan(kMc);
  const SweepPlan more = Plan(kMc + "    human.k1: {uniform: [0, 0.5]}\n");
  std::string other_seed = kMc;
  other_seed.replace(other_seed.find("seed: 9"), 7, "seed: 10");
  const SweepPlan c = Plan(other_seed);
  for (long i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a.Values(i), b.Values(i));
    EXPECT_EQ(a.Values(i)[0], more.Values(i)[0]);
    EXPECT_EQ(a.Values(i)[1], more.Values(i)[1]);
    EXPECT_NE(a.Values(i)[0], c.Values(i)[0]);
  }
  EXPECT_EQ(a.fingerprint(), b.fingerprint());
  EXPECT_NE(a.fingerprint(), c.fingerprint());
  EXPECT_NE(a.fingerprint(), more.fingerprint());
  // The values are the shortest text of the drawn double: SetValue reads back exactly it.
  EXPECT_EQ(std::stod(a.Values(0)[0]), a.Config(0)->loop.human.k_h);
}

TEST(SweepPlanTest, SetsApplyOverTheBaseAndEnterTheFingerprint) {
  const std::string text = "base: {human.k_h: 60}\ngrid: {shaper.omega: [20, 30]}\n";
  const SweepPlan plain = Plan(text), set = Plan(text, {"human.k_h=70"});
  EXPECT_EQ(plain.base().loop.human.k_h, 60.0);
  EXPECT_EQ(set.base().loop.human.k_h, 70.0);
  EXPECT_NE(plain.fingerprint(), set.fingerprint());
  EXPECT_THROW(Plan(text, {"human.k_h"}), UsageError);
  EXPECT_THROW(Plan(text, {"human.k_h=abc"}), UsageError);
}

TEST(SweepPlanTest, OldAndNewKeySpellingsMakeTheSamePlan) {
  const SweepPlan old_names =
      Plan("base: {duration: 2}\ngrid: {controller_period: [0.001, 0.002]}\n" + kMc,
           {"log_period=0.01"});
  const SweepPlan new_names =
      Plan("base: {run.duration: 2}\ngrid: {controller.period: [0.001, 0.002]}\n" + kMc,
           {"log.period=0.01"});
  EXPECT_EQ(old_names.fingerprint(), new_names.fingerprint());
  EXPECT_EQ(old_names.varied_keys(), new_names.varied_keys());
  EXPECT_EQ(old_names.Config(5)->loop.controller_period, 0.002);
  EXPECT_EQ(old_names.base().loop.log_period, 0.01);
  ASSERT_EQ(old_names.spec().warnings.size(), 3u);
  EXPECT_THAT(old_names.spec().warnings[2], HasSubstr("--set log_period=0.01: "));
  EXPECT_THAT(old_names.spec().warnings[2], HasSubstr("use 'log.period'"));
  EXPECT_TRUE(new_names.spec().warnings.empty());
}

TEST(SweepPlanTest, ANonNumericValueIsNamedWithItsLine) {
  try {
    Plan("grid:\n  human.k_h:\n    - 20\n    - fifty\n");
    FAIL();
  } catch (const UsageError& e) {
    EXPECT_THAT(e.what(), HasSubstr("p.yaml:4: grid: human.k_h: 'fifty' is not a number"));
  }
}

TEST(SweepPlanTest, AValueValidAloneButNotInItsRunIsNamedWithTheRun) {
  // Learning: T = 4 s must be a whole number of controller periods; 3 ms is not.
  const std::string text = std::string("base:\n  ") + k::kScenario + ": periodic\n  " +
                           k::kController + ": learning\ngrid:\n  " + k::kControllerPeriod +
                           ": [0.001, 0.003]\n";
  try {
    Plan(text);
    FAIL();
  } catch (const UsageError& e) {
    EXPECT_THAT(e.what(), HasSubstr("run 1 (" + std::string(k::kControllerPeriod) + "=0.003)"));
    EXPECT_THAT(e.what(), HasSubstr("learning.period"));
  }
  // Out of range: named by the key's line.
  try {
    Plan("grid:\n  human.c_h: [1, 2]\n  human.k_h: [50, -1]\n");
    FAIL();
  } catch (const UsageError& e) {
    EXPECT_THAT(e.what(), HasSubstr("p.yaml:3: run 1 (human.c_h=1, human.k_h=-1): human.k_h"));
  }
}

}  // namespace
}  // namespace forcesync::study

namespace forcesync::study {
namespace {

// The sweep files shipped in examples/sweeps/ (docs/stability_analysis.md cites their results)
// parse and plan as documented.
TEST(SweepPlanTest, TheExampleSweepFilesPlanTheirRuns) {
  const char* source = std::getenv("FORCESYNC_SOURCE_DIR");
  ASSERT_NE(source, nullptr) << "run through ctest (it sets FORCESYNC_SOURCE_DIR)";
  const std::string dir = std::string(source) + "/examples/sweeps/";
  const std::vector<std::pair<std::string, long>> files = {
      {"adapting_human.yaml", 15},
      {"adaptive_k2_boundary.yaml", 16},
      {"human_monte_carlo.yaml", 200},
      {"learning_stability_map.yaml", 32},
      {"learning_stability_map_robust.yaml", 32},
      {"wrist_gamma_period_continuous.yaml", 55 * 3 * 2},
      {"wrist_gamma_period_per-tick.yaml", 49 * 3 * 2}};
  for (const auto& [file, runs] : files) {
    SCOPED_TRACE(file);
    const SweepPlan plan = SweepPlan::Make(ReadSweepSpec(dir + file));
    EXPECT_EQ(plan.size(), runs);
    EXPECT_TRUE(plan.spec().warnings.empty());  // the examples use today's key names
  }
}

}  // namespace
}  // namespace forcesync::study
