#include "study/sweep_spec.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "study/usage_error.h"
#include "tests/study/sweep_test_keys.h"

namespace forcesync::study {
namespace {

using ::testing::HasSubstr;
namespace k = test_keys;

std::string S(const std::string& a) { return a; }

TEST(SweepSpecTest, ParsesEverySection) {
  const std::string text =
      S("name: map\n") +                                                     // line 1
      "base:\n" +                                                            // 2
      "  " + k::kScenario + ": periodic\n" +                                 // 3
      "  human: {k_h: 60}\n" +                                               // 4
      "grid:\n" +                                                            // 5
      "  shaper.omega: {lin: [10, 80], count: 8}\n" +                        // 6
      "  " + k::kControllerPeriod + ": {log: [0.5e-3, 4e-3], count: 4}\n" +  // 7
      "  " + k::kController + ": [adaptive, learning]\n" +                   // 8
      "monte_carlo:\n" +                                                     // 9
      "  runs: 3\n  seed: 42\n  parameters:\n" +                             // 10-12
      "    human.c_h: {uniform: [0.5, 5]}\n" +                               // 13
      "    human.k1: {normal: [0.2, 0.1], bounds: [0, 0.5]}\n" +             // 14
      "    human.k2: {log_uniform: [0.01, 0.5]}\n" +                         // 15
      "criteria: {converged_rms: 0.2, tail: 4}\n" +                          // 16
      "map: {x: shaper.omega, y: " + k::kControllerPeriod + ", stable: [converged]}\n";
  const SweepSpec s = ParseSweepSpec(text, "s.yaml");
  EXPECT_EQ(s.name, "map");
  ASSERT_EQ(s.base.size(), 2u);
  EXPECT_EQ(s.base[1].key, "human.k_h");
  EXPECT_EQ(s.base[1].line, 4);
  ASSERT_EQ(s.grid.size(), 3u);
  EXPECT_EQ(s.grid[0].values,
            (std::vector<std::string>{"10", "20", "30", "40", "50", "60", "70", "80"}));
  EXPECT_TRUE(s.grid[0].numeric);
  EXPECT_FALSE(s.grid[0].log_spaced);
  // A log range, rounded to 12 significant digits: exactly the decimal values.
  EXPECT_EQ(s.grid[1].values, (std::vector<std::string>{"0.0005", "0.001", "0.002", "0.004"}));
  EXPECT_TRUE(s.grid[1].log_spaced);
  EXPECT_EQ(s.grid[1].line, 7);
  EXPECT_FALSE(s.grid[2].numeric);
  EXPECT_EQ(s.grid[2].value_lines, (std::vector<int>{8, 8}));
  EXPECT_EQ(s.monte_carlo.runs, 3);
  EXPECT_EQ(s.monte_carlo.seed, 42u);
  ASSERT_EQ(s.monte_carlo.parameters.size(), 3u);
  EXPECT_EQ(s.monte_carlo.parameters[1].kind, SweepDistribution::Kind::kNormal);
  EXPECT_EQ(*s.monte_carlo.parameters[1].high, 0.5);
  EXPECT_EQ(s.criteria.converged_rms, 0.2);
  EXPECT_EQ(s.criteria.tail, 4.0);
  EXPECT_EQ(s.criteria.force_bound, 1e3);  // default kept
  ASSERT_TRUE(s.map);
  EXPECT_EQ(s.map->y_key, k::kControllerPeriod);
  EXPECT_EQ(s.map->stable, std::vector<Verdict>{Verdict::kConverged});
}

TEST(SweepSpecTest, TheMapDefaultsToTheFirstTwoGridAxes) {
  const SweepSpec s =
      ParseSweepSpec("grid:\n  human.k_h: [20, 50]\n  human.c_h: [1, 2]\n", "s.yaml");
  ASSERT_TRUE(s.map);
  EXPECT_EQ(s.map->x_key, "human.k_h");
  EXPECT_EQ(s.map->y_key, "human.c_h");
  EXPECT_EQ(s.map->stable, (std::vector<Verdict>{Verdict::kConverged, Verdict::kBounded}));
  const SweepSpec mc = ParseSweepSpec(
      "monte_carlo: {runs: 2, parameters: {human.k_h: {uniform: [20, 200]}}}\n", "s.yaml");
  EXPECT_FALSE(mc.map);
}

TEST(SweepSpecTest, AnOldKeySpellingIsStoredUnderItsNewNameWithAWarning) {
  const SweepSpec s = ParseSweepSpec(
      "base:\n  scenario: periodic\n  human.k_h: 60\n"
      "grid:\n  controller_period: [0.001, 0.002]\n  shaper.omega: [20, 30]\n"
      "monte_carlo: {runs: 2, parameters: {human.c_h: {uniform: [0.5, 5]}}}\n"
      "map: {x: controller_period, y: shaper.omega}\n",
      "s.yaml");
  ASSERT_EQ(s.base.size(), 2u);
  EXPECT_EQ(s.base[0].key, "run.scenario");
  EXPECT_EQ(s.grid[0].key, "controller.period");
  ASSERT_TRUE(s.map);
  EXPECT_EQ(s.map->x_key, "controller.period");
  ASSERT_EQ(s.warnings.size(), 2u);
  EXPECT_THAT(s.warnings[0], HasSubstr("s.yaml:2: "));
  EXPECT_THAT(s.warnings[0], HasSubstr("'scenario' is deprecated: use 'run.scenario'"));
  EXPECT_THAT(s.warnings[1], HasSubstr("s.yaml:5: "));
  EXPECT_THAT(s.warnings[1], HasSubstr("'controller_period' is deprecated"));
  EXPECT_TRUE(ParseSweepSpec("grid: {human.k_h: [1, 2]}\n", "s.yaml").warnings.empty());
}

struct BadFile {
  std::string text;
  std::string message;  ///< must appear in the error, after "bad.yaml:LINE: "
  int line;
};

class SweepSpecErrorTest : public ::testing::TestWithParam<BadFile> {};

TEST_P(SweepSpecErrorTest, NamesTheFileTheLineAndTheKey) {
  try {
    ParseSweepSpec(GetParam().text, "bad.yaml");
    FAIL() << "expected UsageError for:\n" << GetParam().text;
  } catch (const UsageError& e) {
    const std::string what = e.what();
    // "FILE:LINE: …", or "FILE:LINE:COLUMN: …" for a YAML syntax error.
    EXPECT_THAT(what, HasSubstr("bad.yaml:" + std::to_string(GetParam().line) + ":")) << what;
    EXPECT_THAT(what, HasSubstr(GetParam().message)) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << "one line: " << what;
  }
}

INSTANTIATE_TEST_SUITE_P(
    BadSweepFiles, SweepSpecErrorTest,
    ::testing::Values(
        BadFile{"grid:\n  human.kh: [1, 2]\n", "unknown config key 'human.kh'", 2},
        BadFile{"base:\n  human.k_h: 1\ngrid:\n  nope.key: [1]\n", "unknown config key 'nope.key'",
                4},
        BadFile{"base: {huma: {k_h: 1}}\ngrid: {human.k_h: [1]}\n", "unknown config key 'huma.k_h'",
                1},
        BadFile{"grid:\n  human.k_h: []\n", "the list of values is empty", 2},
        BadFile{"grid:\n  human.k_h: {lin: [5, 5], count: 3}\n", "an empty range", 2},
        BadFile{"grid:\n  human.k_h: {lin: [1, 5], count: 0}\n", "count = 0 is out of range", 2},
        BadFile{"grid:\n  human.k_h: {lin: [1, x5], count: 3}\n", "lin: 'x5' is not a number", 2},
        BadFile{"grid:\n  human.k_h: {log: [0, 5], count: 3}\n", "log range bounds must be > 0", 2},
        BadFile{"grid:\n  human.k_h: {lin: [1, 5]}\n", "needs count: n", 2},
        BadFile{"grid:\n  human.k_h: [1, 1]\n", "the value 1 is repeated", 2},
        BadFile{"grid:\n  human.k_h: [1]\n  human.k_h: [2]\n", "given twice", 3},
        BadFile{"grid:\n  controller.period: [0.001]\n  controller_period: [0.002]\n",
                "given twice", 3},
        BadFile{"base:\n  run.duration: 2\n  duration: 3\n", "given twice", 3},
        BadFile{"gird:\n  human.k_h: [1]\n", "unknown section 'gird'", 1},
        BadFile{"base:\n  human.k_h: [1, 2]\n", "base values are single values", 2},
        BadFile{"monte_carlo:\n  runs: 10\n  parameters:\n    human.k_h: {uniform: [5, 1]}\n",
                "an empty range (need low < high", 4},
        BadFile{"monte_carlo:\n  runs: 10\n  parameters:\n    human.k_h: {normal: [1, 0]}\n",
                "standard deviation must be > 0", 4},
        BadFile{"monte_carlo:\n  runs: 10\n  parameters:\n    human.k_h: {gauss: [1, 2]}\n",
                "unknown field 'gauss'", 4},
        BadFile{"monte_carlo:\n  runs: 0\n  parameters:\n    human.k_h: {uniform: [1, 2]}\n",
                "runs = 0 is out of range", 2},
        BadFile{
            "monte_carlo:\n  runs: 5\n  seed: -1\n  parameters: {human.k_h: {uniform: [1, 2]}}\n",
            "seed = -1 is out of range; allowed: a whole number from 0", 3},
        BadFile{"grid: {human.k_h: [1, 2]}\nmonte_carlo:\n  runs: 2\n  parameters:\n    human.k_h: "
                "{uniform: [1, 2]}\n",
                "also a grid axis", 5},
        BadFile{"grid: {human.k_h: [1, 2]}\ncriteria:\n  converged_rms: -1\n", "converged_rms = -1",
                3},
        BadFile{"grid: {human.k_h: [1, 2]}\ncriteria:\n  rms: 1\n", "unknown field 'rms'", 3},
        BadFile{"grid: {human.k_h: [1, 2]}\nmap:\n  x: human.c_h\n",
                "'human.c_h' is not a grid key", 3},
        BadFile{"grid: {human.k_h: [1, 2]}\nmap:\n  x: human.k_h\n  stable: [fine]\n",
                "verdict 'fine' is unknown", 4},
        BadFile{"name: nothing\n", "neither grid: nor monte_carlo:", 1},
        BadFile{"grid: {human.k_h: [1, 2]\n", "YAML parse error", 2},
        BadFile{"- a\n- b\n", "a sweep file is a map", 1}));

TEST(SweepSpecTest, AnUnreadableFileIsAUsageError) {
  EXPECT_THROW(ReadSweepSpec("/nonexistent/sweep.yaml"), UsageError);
  EXPECT_THROW(ReadSweepSpec("/tmp"), UsageError);
}

}  // namespace
}  // namespace forcesync::study
