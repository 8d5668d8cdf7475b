// The wrist's study (WristStudy, `forcesync paper --rig wrist`): its runs at the defaults meet
// every acceptance bound — the experiment's claims in the per-tick reading of γ, the continuous
// reading's finding beside them, 10× runs bounded (docs/wrist_experiment.md §5–6) — the runs are
// in the readings they name, and a missing run fails the bounds that need it.

#include "rigs/wrist_study.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "rigs/wrist_rig.h"
#include "study/rig_study.h"
#include "study/usage_error.h"

namespace forcesync::rigs {
namespace {

using study::BoundCheck;
using study::ConfigRequest;

const WristRig kWrist;

study::Study Plan(const ConfigRequest& request) {
  return study::PlanStudy(kWrist, study::ResolveConfig(kWrist, request));
}

TEST(WristStudyTest, EveryAcceptanceBoundHoldsAtTheDefaults) {
  study::Study study = Plan(ConfigRequest{});
  ASSERT_EQ(study.runs.size(), 12u);
  ASSERT_TRUE(study::RunStudy(&study));
  const std::vector<BoundCheck> checks = study::EvaluateBounds(study);
  EXPECT_EQ(checks.size(), 17u);
  for (const BoundCheck& c : checks) {
    EXPECT_TRUE(c.pass) << c.name << ": bound " << c.bound << ", measured " << c.measured;
    std::printf("%-78s %s\n", c.name.c_str(), c.measured.c_str());
  }
}

TEST(WristStudyTest, AMissingRunFailsTheBoundsThatNeedIt) {
  ConfigRequest request;
  request.sets = {"run.duration=1"};
  study::Study study = Plan(request);
  const auto learning = std::find_if(study.runs.begin(), study.runs.end(),
                                     [](const auto& r) { return r.name == "periodic-learning"; });
  ASSERT_NE(learning, study.runs.end());
  study.runs.erase(learning);
  study::RunStudy(&study);
  int missing = 0;
  for (const BoundCheck& c : study::EvaluateBounds(study))
    if (c.measured == "run missing") {
      ++missing;
      EXPECT_FALSE(c.pass) << c.name;
    }
  EXPECT_EQ(missing, 3);  // the per-tick learning law's two bounds and its 10x comparison
}

TEST(WristStudyTest, TheClaimsRunPerTickWithTheNamedVariantsAndTheContinuousReadingBeside) {
  ConfigRequest request;
  request.sets = {"run.duration=1.5"};
  const study::Study study = Plan(request);
  auto config = [&](const std::string& name) -> const diagrams::RigConfig& {
    for (const auto& r : study.runs)
      if (r.name == name) return *r.config;
    ADD_FAILURE() << "no run " << name;
    return *study.runs.front().config;
  };
  for (const char* law : {"point-to-point-adaptive", "periodic-learning", "arbitrary-nn"}) {
    SCOPED_TRACE(law);
    const diagrams::RigConfig& tick = config(law);
    EXPECT_EQ(tick.loop.law_options.gamma_reading, control::GammaReading::kPerTick);
    EXPECT_EQ(tick.loop.law_options.c_h_law, control::CHatLaw::kCorrected);
    EXPECT_EQ(tick.loop.law_options.boundary_layer, 0.05);
    EXPECT_EQ(tick.loop.law_options.c_h_hat_max, 0.1);
    EXPECT_EQ(tick.EffectiveDuration(), 1.5);
    EXPECT_EQ(config(std::string(law) + "-10x").EffectiveDuration(), 15.0);  // 10x the base's
    const diagrams::RigConfig& continuous = config(std::string(law) + "-continuous");
    EXPECT_EQ(continuous.loop.law_options.gamma_reading, control::GammaReading::kContinuous);
    EXPECT_TRUE(continuous.loop.law_options.IsPaper());  // the paper's laws as printed
  }
  EXPECT_EQ(config("periodic-learning").loop.law_options.dead_zone, 0.02);
  EXPECT_EQ(config("point-to-point-adaptive").loop.law_options.dead_zone, 0.0);
}

TEST(WristStudyTest, PlanningRefusesABadValue) {
  ConfigRequest request;
  request.sets = {"human.k_h=-2"};
  EXPECT_THROW(Plan(request), study::UsageError);
}

}  // namespace
}  // namespace forcesync::rigs
