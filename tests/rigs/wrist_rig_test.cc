#include "rigs/wrist_rig.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <utility>

#include "diagrams/wrist_config.h"
#include "study/loop_run.h"

// What a run of the wrist's loop (study::RunLoop on WristRig) promises. The acceptance bounds of
// the wrist experiment (derived in docs/wrist_experiment.md §5) are defined once, in
// rigs/wrist_study.cc, and checked on the study's runs by tests/rigs/wrist_study_test.cc.

namespace forcesync::rigs {
namespace {

using diagrams::Scenario;
using diagrams::WristConfig;

const WristRig kWrist;

study::RunResult RunChecked(WristConfig config) {
  study::RunResult r = study::RunLoop(kWrist, config);
  EXPECT_TRUE(r.status.ok()) << r.status.message;
  return r;
}
// The default run of (scenario, controller), made once per test process (ctest runs each test in
// a process of its own, so each runs only the cases it reads).
const study::RunResult& Default(Scenario s, const std::string& k) {
  static std::map<std::pair<Scenario, std::string>, study::RunResult> runs;
  auto it = runs.find({s, k});
  if (it == runs.end()) {
    WristConfig config;
    config.loop.scenario = s;
    config.loop.law = k;
    it = runs.emplace(std::make_pair(s, k), RunChecked(config)).first;
  }
  return it->second;
}

constexpr Scenario kScenarios[] = {Scenario::kPointToPoint, Scenario::kPeriodic,
                                   Scenario::kArbitrary};
constexpr const char* kControllers[] = {"impedance", "adaptive", "learning", "nn"};

TEST(WristRigTest, TheTwelveCasesRunToTheirEnd) {
  std::printf("%-15s %-10s %8s %8s %9s %9s %9s %7s\n", "scenario", "controller", "rms", "peak",
              "final", "t_below", "track", "i_max");
  for (Scenario scenario : kScenarios)
    for (const char* controller : kControllers) {
      const study::RunResult& r = Default(scenario, controller);
      ASSERT_TRUE(r.status.ok()) << r.status.message;
      EXPECT_NEAR(r.trajectory->at(r.trajectory->num_rows() - 1, 0), r.config->EffectiveDuration(),
                  1e-9);
      std::printf("%-15s %-10s %8.4f %8.4f %9.2e %9.2f %9.2e %7.3f\n",
                  std::string(ToString(scenario)).c_str(), controller, r.force.rms,
                  r.force.peak_abs, r.force.final_abs, r.force.time_below,
                  r.Metric("max_tracking_error"), r.Metric("max_abs_current"));
      EXPECT_TRUE(std::isfinite(r.Metric("max_tracking_error")));
      EXPECT_TRUE(std::isfinite(r.max_abs_estimate));
    }
}

TEST(WristRigTest, ResultCarriesConfigStatisticsAndTrajectory) {
  const study::RunResult& r = Default(Scenario::kArbitrary, "adaptive");
  EXPECT_EQ(r.config->loop.law, "adaptive");
  EXPECT_EQ(r.config->rig_name(), "wrist");
  EXPECT_GT(r.stats.steps, 0);
  EXPECT_GT(r.stats.events, 0);
  const int rows = static_cast<int>(std::lround(r.config->EffectiveDuration() / 1e-3)) + 1;
  EXPECT_EQ(r.trajectory->num_rows(), rows);
  EXPECT_GT(r.max_abs_estimate, 0.0);
  // Outside the periodic scenario the one window is the run (as on every rig).
  ASSERT_EQ(r.force.rms_per_period.size(), 1u);
  EXPECT_NEAR(r.force.rms_per_period[0], r.force.rms, 1e-3 * r.force.rms);
  EXPECT_TRUE(r.peak_per_period.empty());
}

TEST(WristRigTest, ABadConfigThrowsNamingTheKey) {
  WristConfig config;
  config.loop.human.k_h = -1.0;
  try {
    study::RunLoop(kWrist, config);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("human.k_h = -1"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace forcesync::rigs
