// The wrist's study (WristStudy, `forcesync paper --rig wrist`): its runs at the defaults meet
// every acceptance bound — the bounds derived in docs/wrist_experiment.md §5, which the report uses
// too — and a missing run fails the bounds that need it.

#include "rigs/wrist_study.h"

#include <gtest/gtest.h>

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
  ASSERT_EQ(study.runs.size(), 9u);
  ASSERT_TRUE(study::RunStudy(&study));
  const std::vector<BoundCheck> checks = study::EvaluateBounds(study);
  EXPECT_EQ(checks.size(), 14u);
  for (const BoundCheck& c : checks) {
    EXPECT_TRUE(c.pass) << c.name << ": bound " << c.bound << ", measured " << c.measured;
    std::printf("%-78s %s\n", c.name.c_str(), c.measured.c_str());
  }
}

TEST(WristStudyTest, AMissingRunFailsTheBoundsThatNeedIt) {
  ConfigRequest request;
  request.sets = {"run.duration=1"};
  study::Study study = Plan(request);
  study.runs.erase(study.runs.begin() + 4);  // periodic-learning
  study::RunStudy(&study);
  int missing = 0;
  for (const BoundCheck& c : study::EvaluateBounds(study))
    if (c.measured == "run missing") {
      ++missing;
      EXPECT_FALSE(c.pass) << c.name;
    }
  EXPECT_EQ(missing, 4);  // the four learning bounds
}

TEST(WristStudyTest, PlanningRefusesABadValue) {
  ConfigRequest request;
  request.sets = {"human.k_h=-2"};
  EXPECT_THROW(Plan(request), study::UsageError);
}

}  // namespace
}  // namespace forcesync::rigs
