// The paper's study through the library: the six runs at the defaults (Simbody arm, CVODE, 1 kHz
// controller) meet every acceptance bound — the bounds of study::EvaluateBounds, the one
// definition the report uses too — and a run that did not complete fails its bounds, naming why.

#include "study/paper_study.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "study/usage_error.h"
#include "tests/support/test_directory.h"

namespace forcesync::study {
namespace {

using ::testing::HasSubstr;

TEST(PaperStudyTest, EveryAcceptanceBoundHoldsAtTheDefaults) {
  Study study = PlanPaperStudy(ResolveConfig(ConfigRequest{}));
  ASSERT_EQ(study.runs.size(), 6u);
  int started = 0, finished = 0;
  StudyCallbacks callbacks;
  callbacks.started = [&](int, int n, const StudyRun&) {
    EXPECT_EQ(n, 6);
    ++started;
  };
  callbacks.finished = [&](int, int, const StudyRun& run) {
    EXPECT_TRUE(run.ok()) << run.name << ": " << run.error << run.result.status.message;
    ++finished;
  };
  EXPECT_TRUE(RunPaperStudy(&study, callbacks));
  EXPECT_EQ(started, 6);
  EXPECT_EQ(finished, 6);
  const std::vector<BoundCheck> checks = EvaluateBounds(study);
  EXPECT_GE(checks.size(), 12u);
  for (const BoundCheck& c : checks) {
    EXPECT_TRUE(c.pass) << c.name << ": bound " << c.bound << ", measured " << c.measured;
    std::printf("%-55s %-28s %s\n", c.name.c_str(), c.bound.c_str(), c.measured.c_str());
  }
  // The study watches every Lyapunov statement by default: each run with an estimator reports its
  // theorem's four inequalities, and the report has them in a table.
  for (const StudyRun& run : study.runs) {
    const bool estimator = run.config.controller != diagrams::Controller::kImpedance;
    EXPECT_TRUE(run.result.stability.checked) << run.name;
    EXPECT_EQ(run.result.stability.inequalities.size(), estimator ? 4u : 0u) << run.name;
  }
  const forcesync::test::TestDirectory scratch("paper_study_test");
  const std::filesystem::path& dir = scratch.path();
  WriteStudyReport(study, checks, {}, ReportContext{}, dir);
  std::ifstream in(dir / "report.md");
  const std::string report((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_THAT(report, HasSubstr("## Stability statements"));
  EXPECT_THAT(report, HasSubstr("| point-to-point / adaptive | Theorem 1 (28), corrected reading, "
                                "Lemma 2 form | 0 / 15000 |"));
}

TEST(PaperStudyTest, ARunThatDidNotCompleteFailsItsBounds) {
  ConfigRequest request;
  request.sets = {"run.duration=0.5", "arm.backend=analytic"};
  Study study = PlanPaperStudy(ResolveConfig(request));
  study.runs.erase(study.runs.begin() + 3);  // periodic-learning missing
  ASSERT_TRUE(RunPaperStudy(&study));
  const std::vector<BoundCheck> checks = EvaluateBounds(study);
  bool saw_missing = false;
  for (const BoundCheck& c : checks)
    if (c.name.find("learning") != std::string::npos && c.measured == "run missing") {
      saw_missing = true;
      EXPECT_FALSE(c.pass);
    }
  EXPECT_TRUE(saw_missing);
}

TEST(PaperStudyTest, PlanningRefusesABadValueNamingTheRunAndWhereItWasSet) {
  ConfigRequest request;
  request.sets = {"human.k_h=-1"};
  try {
    PlanPaperStudy(ResolveConfig(request));
    FAIL() << "accepted k_h = -1";
  } catch (const UsageError& e) {
    EXPECT_THAT(e.what(), HasSubstr("human.k_h"));
    EXPECT_THAT(e.what(), HasSubstr("--set human.k_h=-1"));
  }
}

TEST(PaperStudyTest, CasesSelectRunsAndTheOthersBoundsAreSkippedNotFailed) {
  ConfigRequest request;
  request.sets = {"run.duration=0.3", "arm.backend=analytic"};
  StudyOptions options;
  options.cases = {"point-to-point", "arbitrary-nn"};
  Study study = PlanPaperStudy(ResolveConfig(request), options);
  ASSERT_EQ(study.runs.size(), 3u);
  EXPECT_EQ(study.omitted, (std::vector<std::string>{"periodic-impedance", "periodic-learning",
                                                     "arbitrary-impedance"}));
  ASSERT_TRUE(RunPaperStudy(&study));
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
    PlanPaperStudy(ResolveConfig(request), options);
    FAIL();
  } catch (const UsageError& e) {
    EXPECT_THAT(e.what(), HasSubstr("--cases: 'circle' is unknown; allowed: point-to-point"));
  }
}

TEST(PaperStudyTest, ParallelRunsGiveTheSequentialResults) {
  ConfigRequest request;
  request.sets = {"run.duration=0.5", "arm.backend=analytic"};
  Study one = PlanPaperStudy(ResolveConfig(request));
  Study four = PlanPaperStudy(ResolveConfig(request));
  int finished = 0;
  StudyCallbacks callbacks;
  callbacks.finished = [&](int, int, const StudyRun&) { ++finished; };  // under the study's lock
  ASSERT_TRUE(RunPaperStudy(&one));
  ASSERT_TRUE(RunPaperStudy(&four, callbacks, 4));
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

TEST(PaperStudyTest, AStopRequestInterruptsTheRunningRunAndSkipsTheRest) {
  ConfigRequest request;
  request.sets = {"arm.backend=analytic"};
  Study study = PlanPaperStudy(ResolveConfig(request));
  std::atomic<bool> stop{false};
  StudyCallbacks callbacks;
  callbacks.progress = [&](int index, int, const StudyRun&) -> diagrams::ProgressCallback {
    if (index != 1) return {};
    return [&](double t, double) {
      if (t >= 2.0) stop.store(true);
    };
  };
  EXPECT_FALSE(RunPaperStudy(&study, callbacks, 1, &stop));
  EXPECT_TRUE(study.runs[0].ok());
  ASSERT_TRUE(study.runs[1].ran);
  EXPECT_EQ(study.runs[1].result.status.outcome, systems::SimulationStatus::Outcome::kInterrupted);
  EXPECT_LT(study.runs[1].result.status.time, 3.1);
  for (size_t i = 2; i < study.runs.size(); ++i) {
    EXPECT_FALSE(study.runs[i].ran);
    EXPECT_EQ(study.runs[i].error, "not run: interrupted");
  }
}

TEST(PaperStudyTest, KeysNoRunReadsAreWarnedOrRefusedWithStrict) {
  ConfigRequest request;
  request.sets = {"integrator.fixed_step=1e-5", "estimator.gamma=0.02"};
  const ResolvedConfig base = ResolveConfig(request);
  const Study study = PlanPaperStudy(base);
  ASSERT_EQ(study.warnings.size(), 1u);  // estimator.gamma is read by three of the runs
  EXPECT_THAT(study.warnings[0], HasSubstr("'integrator.fixed_step' is not used by any run"));
  StudyOptions strict;
  strict.strict = true;
  EXPECT_THROW(PlanPaperStudy(base, strict), UsageError);
}

}  // namespace
}  // namespace forcesync::study
