// A rig's study through the library (PlanStudy, RunStudy, EvaluateBounds, WriteStudy), on the
// arm's: planning refuses a bad value naming the run, --cases selects runs and skips the others'
// bounds, a missing run fails its bounds, parallel runs are the sequential ones bit for bit, a stop
// request interrupts, unused keys warn. That the arm's and the wrist's bounds hold at the defaults:
// tests/rigs/{arm,wrist}_study_test.cc.

#include "study/rig_study.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "rigs/arm_rig.h"
#include "study/usage_error.h"
#include "tests/support/test_directory.h"

namespace forcesync::study {
namespace {

using ::testing::HasSubstr;

const rigs::ArmRig kArm;

Study Plan(const ConfigRequest& request, const StudyOptions& options = {}) {
  return PlanStudy(kArm, ResolveConfig(kArm, request), options);
}

TEST(RigStudyTest, ARunThatDidNotCompleteFailsItsBounds) {
  ConfigRequest request;
  request.sets = {"run.duration=0.5", "arm.backend=analytic"};
  Study study = Plan(request);
  study.runs.erase(study.runs.begin() + 3);  // periodic-learning missing
  ASSERT_TRUE(RunStudy(&study));
  const std::vector<BoundCheck> checks = EvaluateBounds(study);
  bool saw_missing = false;
  for (const BoundCheck& c : checks)
    if (c.name.find("learning") != std::string::npos && c.measured == "run missing") {
      saw_missing = true;
      EXPECT_FALSE(c.pass);
    }
  EXPECT_TRUE(saw_missing);

  // The report says so, and is written whatever the bounds.
  const forcesync::test::TestDirectory scratch("rig_study_test");
  const StudyOutputs out = WriteStudy(study, scratch.path(), ReportContext{}, /*plots=*/false);
  EXPECT_GT(out.failed_checks, 0);
  std::ifstream in(scratch.path() / "report.md");
  const std::string report((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_THAT(report, HasSubstr("run missing"));
  EXPECT_TRUE(std::filesystem::exists(scratch.path() / "summary.json"));
}

TEST(RigStudyTest, PlanningRefusesABadValueNamingTheRunAndWhereItWasSet) {
  ConfigRequest request;
  request.sets = {"human.k_h=-1"};
  try {
    Plan(request);
    FAIL() << "accepted k_h = -1";
  } catch (const UsageError& e) {
    EXPECT_THAT(e.what(), HasSubstr("human.k_h"));
    EXPECT_THAT(e.what(), HasSubstr("--set human.k_h=-1"));
  }
}

TEST(RigStudyTest, CasesSelectRunsAndTheOthersBoundsAreSkippedNotFailed) {
  ConfigRequest request;
  request.sets = {"run.duration=0.3", "arm.backend=analytic"};
  StudyOptions options;
  options.cases = {"point-to-point", "arbitrary-nn"};
  Study study = Plan(request, options);
  ASSERT_EQ(study.runs.size(), 3u);
  EXPECT_EQ(study.omitted, (std::vector<std::string>{"periodic-impedance", "periodic-learning",
                                                     "arbitrary-impedance"}));
  ASSERT_TRUE(RunStudy(&study));
  int skipped = 0;
  for (const BoundCheck& c : EvaluateBounds(study)) {
    if (!c.skipped) continue;
    ++skipped;
    EXPECT_FALSE(c.pass) << c.name;
    EXPECT_THAT(c.measured, HasSubstr("not in --cases"));
  }
  EXPECT_EQ(skipped, 5);  // the periodic and arbitrary bounds
  options.cases = {"circle"};
  try {
    Plan(request, options);
    FAIL();
  } catch (const UsageError& e) {
    EXPECT_THAT(e.what(), HasSubstr("--cases: 'circle' is unknown; allowed: point-to-point"));
  }
}

TEST(RigStudyTest, ParallelRunsGiveTheSequentialResults) {
  ConfigRequest request;
  request.sets = {"run.duration=0.5", "arm.backend=analytic"};
  Study one = Plan(request);
  Study four = Plan(request);
  int finished = 0;
  StudyCallbacks callbacks;
  callbacks.finished = [&](int, int, const StudyRun&) { ++finished; };  // under the study's lock
  ASSERT_TRUE(RunStudy(&one));
  ASSERT_TRUE(RunStudy(&four, callbacks, 4));
  EXPECT_EQ(finished, 6);
  for (size_t i = 0; i < one.runs.size(); ++i) {
    const systems::Logger& a = *one.runs[i].result.trajectory;
    const systems::Logger& b = *four.runs[i].result.trajectory;
    ASSERT_EQ(a.num_rows(), b.num_rows());
    for (int r = 0; r < a.num_rows(); ++r)
      for (int c = 0; c < a.num_columns(); ++c)
        ASSERT_EQ(a.at(r, c), b.at(r, c)) << one.runs[i].name;  // bit for bit
  }
}

TEST(RigStudyTest, AStopRequestInterruptsTheRunningRunAndSkipsTheRest) {
  ConfigRequest request;
  request.sets = {"arm.backend=analytic"};
  Study study = Plan(request);
  std::atomic<bool> stop{false};
  StudyCallbacks callbacks;
  callbacks.progress = [&](int index, int, const StudyRun&) -> diagrams::ProgressCallback {
    if (index != 1) return {};
    return [&](double t, double) {
      if (t >= 2.0) stop.store(true);
    };
  };
  EXPECT_FALSE(RunStudy(&study, callbacks, 1, &stop));
  EXPECT_TRUE(study.runs[0].ok());
  ASSERT_TRUE(study.runs[1].ran);
  EXPECT_EQ(study.runs[1].result.status.outcome, systems::SimulationStatus::Outcome::kInterrupted);
  EXPECT_LT(study.runs[1].result.status.time, 3.1);
  for (size_t i = 2; i < study.runs.size(); ++i) {
    EXPECT_FALSE(study.runs[i].ran);
    EXPECT_EQ(study.runs[i].error, "not run: interrupted");
  }
}

TEST(RigStudyTest, KeysNoRunReadsAreWarnedOrRefusedWithStrict) {
  ConfigRequest request;
  request.sets = {"integrator.fixed_step=1e-5", "estimator.gamma=0.02"};
  const ResolvedConfig base = ResolveConfig(kArm, request);
  const Study study = PlanStudy(kArm, base);
  // estimator.gamma (deprecated: it sets the three laws' gammas) is read by three of the runs.
  ASSERT_EQ(study.warnings.size(), 2u);
  EXPECT_THAT(study.warnings[0], HasSubstr("'estimator.gamma' is deprecated"));
  EXPECT_THAT(study.warnings[1], HasSubstr("'integrator.fixed_step' is not used by any run"));
  StudyOptions strict;
  strict.strict = true;
  EXPECT_THROW(PlanStudy(kArm, base, strict), UsageError);
}

}  // namespace
}  // namespace forcesync::study
