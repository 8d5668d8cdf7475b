// The arm's study (ArmStudy, `forcesync paper`): the six runs at the defaults (Simbody arm, CVODE,
// 1 kHz controller) meet every acceptance bound of docs/equations.md §6/§8 — the one definition
// the report uses too — and each run with an estimator has its theorem's four inequalities, which
// the report tabulates.

#include "rigs/arm_study.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "rigs/arm_rig.h"
#include "study/rig_study.h"
#include "tests/support/test_directory.h"

namespace forcesync::rigs {
namespace {

using study::BoundCheck;
using ::testing::HasSubstr;

const ArmRig kArm;

TEST(ArmStudyTest, EveryAcceptanceBoundHoldsAtTheDefaults) {
  study::Study study = study::PlanStudy(kArm, study::ResolveConfig(kArm, study::ConfigRequest{}));
  ASSERT_EQ(study.runs.size(), 6u);
  int started = 0, finished = 0;
  study::StudyCallbacks callbacks;
  callbacks.started = [&](int, int n, const study::StudyRun&) {
    EXPECT_EQ(n, 6);
    ++started;
  };
  callbacks.finished = [&](int, int, const study::StudyRun& run) {
    EXPECT_TRUE(run.ok()) << run.name << ": " << run.error << run.result.status.message;
    ++finished;
  };
  EXPECT_TRUE(study::RunStudy(&study, callbacks));
  EXPECT_EQ(started, 6);
  EXPECT_EQ(finished, 6);
  const std::vector<BoundCheck> checks = study::EvaluateBounds(study);
  EXPECT_GE(checks.size(), 12u);
  for (const BoundCheck& c : checks) {
    EXPECT_TRUE(c.pass) << c.name << ": bound " << c.bound << ", measured " << c.measured;
    std::printf("%-55s %-28s %s\n", c.name.c_str(), c.bound.c_str(), c.measured.c_str());
  }
  // The study watches every Lyapunov statement by default: each run with an estimator reports its
  // theorem's four inequalities, and the report has them in a table.
  for (const study::StudyRun& run : study.runs) {
    const bool estimator = run.config->loop.law != "impedance";
    EXPECT_TRUE(run.result.stability.checked) << run.name;
    EXPECT_EQ(run.result.stability.inequalities.size(), estimator ? 4u : 0u) << run.name;
  }
  const forcesync::test::TestDirectory scratch("arm_study_test");
  const study::StudyOutputs out =
      study::WriteStudy(study, scratch.path(), study::ReportContext{}, /*plots=*/false);
  EXPECT_EQ(out.failed_checks, 0);
  std::ifstream in(scratch.path() / "report.md");
  const std::string report((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_THAT(report, HasSubstr("## Stability statements"));
  EXPECT_THAT(report, HasSubstr("| point-to-point / adaptive | Theorem 1 (28), corrected reading, "
                                "Lemma 2 form | 0 / 15000 |"));
}

}  // namespace
}  // namespace forcesync::rigs
