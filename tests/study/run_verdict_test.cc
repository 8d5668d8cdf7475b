// The verdict rules of a sweep's run, applied to real runs of the arm's loop (closed-form arm,
// rk4, 4 s) and of the wrist's: the order of the rules, each threshold on both sides, the tail,
// the rig's force column, and the names.

#include "study/run_verdict.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>

#include "diagrams/arm_config.h"
#include "diagrams/wrist_config.h"
#include "rigs/arm_rig.h"
#include "rigs/wrist_rig.h"
#include "study/loop_run.h"

namespace forcesync::study {
namespace {

using ::testing::HasSubstr;
using Outcome = systems::SimulationStatus::Outcome;

const rigs::ArmRig kArm;

diagrams::ArmConfig Short(double gamma) {
  diagrams::ArmConfig c;
  c.SetValue("arm.backend", "closed-form");
  c.SetValue("integrator.method", "rk4");
  c.SetValue("integrator.fixed_step", "0.001");
  c.SetValue("run.duration", "4");
  c.SetValue("adaptive.gamma", std::to_string(gamma));
  return c;
}

// One settled run, shared: the assessments below differ only in their criteria.
const RunResult& Settled() {
  static const RunResult r = RunLoop(kArm, Short(0.01));
  return r;
}

TEST(RunVerdictTest, EachThresholdDecidesOnItsSideAndTheRulesGoInOrder) {
  const RunResult& r = Settled();
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  const RunAssessment plain = AssessRun(kArm, r, {});
  ASSERT_GT(plain.tail_rms, 0.0);
  ASSERT_GT(plain.max_abs_force, 0.0);
  ASSERT_GT(plain.max_abs_state, 0.0);
  EXPECT_FALSE(plain.max_state_column.empty());
  EXPECT_NE(plain.max_state_column, "t");
  EXPECT_NE(plain.max_state_column, "f");
  // The default tail is the last quarter of the 4 s.
  EXPECT_NEAR(plain.tail_start, 3.0, 0.02);

  VerdictCriteria c;
  c.converged_rms = plain.tail_rms * 1.01;
  EXPECT_EQ(AssessRun(kArm, r, c).verdict, Verdict::kConverged);
  c.converged_rms = plain.tail_rms * 0.99;
  const RunAssessment bounded = AssessRun(kArm, r, c);
  EXPECT_EQ(bounded.verdict, Verdict::kBounded);
  EXPECT_THAT(bounded.reason, HasSubstr("tail RMS f ="));

  // A bound crossed makes the run diverged whatever its tail.
  c.force_bound = plain.max_abs_force * 0.99;
  const RunAssessment force = AssessRun(kArm, r, c);
  EXPECT_EQ(force.verdict, Verdict::kDiverged);
  EXPECT_THAT(force.reason, HasSubstr("> force_bound"));
  c.force_bound = plain.max_abs_force * 1.01;
  c.state_bound = plain.max_abs_state * 0.99;
  const RunAssessment state = AssessRun(kArm, r, c);
  EXPECT_EQ(state.verdict, Verdict::kDiverged);
  EXPECT_THAT(state.reason, HasSubstr("max |" + plain.max_state_column + "|"));
  c.state_bound = plain.max_abs_state * 1.01;
  EXPECT_EQ(AssessRun(kArm, r, c).verdict, Verdict::kBounded);

  // A shorter tail starts later.
  VerdictCriteria tail;
  tail.tail = 0.5;
  EXPECT_NEAR(AssessRun(kArm, r, tail).tail_start, 3.5, 0.02);
}

TEST(RunVerdictTest, HowTheRunEndedComesBeforeItsFigures) {
  RunResult r;
  r.config = Settled().config->Clone();
  r.trajectory = nullptr;  // nothing logged: the outcome alone decides
  r.status.time = 1.5;
  for (const Outcome o : {Outcome::kNonFinite, Outcome::kIntegratorFailure, Outcome::kBlockError}) {
    r.status.outcome = o;
    const RunAssessment a = AssessRun(kArm, r, {});
    EXPECT_EQ(a.verdict, Verdict::kDiverged);
    EXPECT_THAT(a.reason, HasSubstr("at t = 1.5 s"));
  }
  r.status.outcome = Outcome::kStoppedByMonitor;
  r.status.message = "Lemma 2 broken";
  const RunAssessment stopped = AssessRun(kArm, r, {});
  EXPECT_EQ(stopped.verdict, Verdict::kLyapunovBroken);
  EXPECT_THAT(stopped.reason, HasSubstr("Lemma 2 broken"));
  // Not the loop's doing: no verdict on its stability.
  for (const Outcome o : {Outcome::kInterrupted, Outcome::kOutOfMemory}) {
    r.status.outcome = o;
    EXPECT_EQ(AssessRun(kArm, r, {}).verdict, Verdict::kFailed);
  }
}

TEST(RunVerdictTest, TheoremOnesBudgetBrokenIsLyapunovBrokenAndDivergenceWins) {
  // γ = 0.1 runs to the end with ∫ f² above k_h V1(0) (V1(0) = θ̃ᵀθ̃/2γ shrinks with γ).
  const RunResult broken = RunLoop(kArm, Short(0.1));
  ASSERT_TRUE(broken.status.ok());
  ASSERT_TRUE(broken.theorem1.checked);
  const RunAssessment a = AssessRun(kArm, broken, {});
  EXPECT_EQ(a.verdict, Verdict::kLyapunovBroken) << a.reason;
  EXPECT_THAT(a.reason, HasSubstr("Theorem 1: int f^2 dt ="));
  EXPECT_GT(broken.theorem1.force_l2_squared, broken.theorem1.l2_bound);
  // With a force bound below its peak, the divergence rule decides first.
  VerdictCriteria c;
  c.force_bound = a.max_abs_force * 0.5;
  EXPECT_EQ(AssessRun(kArm, broken, c).verdict, Verdict::kDiverged);
  // γ = 5 diverges within the 4 s: a NaN stops the run.
  const RunResult diverging = RunLoop(kArm, Short(5));
  EXPECT_EQ(AssessRun(kArm, diverging, {}).verdict, Verdict::kDiverged);
}

// On the wrist the force is the torque column, and the states are the wrist's.
TEST(RunVerdictTest, TheRigsForceColumnIsTheForce) {
  const rigs::WristRig wrist;
  diagrams::WristConfig c;
  c.loop.duration = 2.0;
  const RunResult r = RunLoop(wrist, c);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  const RunAssessment a = AssessRun(wrist, r, {});
  EXPECT_DOUBLE_EQ(a.max_abs_force, r.force.peak_abs);
  EXPECT_NE(a.max_state_column, "tau");
  EXPECT_NE(a.max_state_column, "t");
}

TEST(RunVerdictTest, NamesAndCriteria) {
  for (const Verdict v : {Verdict::kConverged, Verdict::kBounded, Verdict::kLyapunovBroken,
                          Verdict::kDiverged, Verdict::kFailed})
    EXPECT_EQ(ParseVerdict(VerdictName(v)), v);
  EXPECT_EQ(VerdictName(Verdict::kLyapunovBroken), "lyapunov_broken");
  try {
    ParseVerdict("stable");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("verdict 'stable' is unknown; allowed: converged"));
  }
  VerdictCriteria ok;
  EXPECT_NO_THROW(ok.Validate());
  VerdictCriteria c = ok;
  c.converged_rms = 0;
  EXPECT_THROW(c.Validate(), std::invalid_argument);
  c = ok;
  c.tail = -1;
  EXPECT_THROW(c.Validate(), std::invalid_argument);
  c = ok;
  c.force_bound = std::numeric_limits<double>::infinity();
  EXPECT_THROW(c.Validate(), std::invalid_argument);
  c = ok;
  c.sync_tolerance = -0.001;
  try {
    c.Validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("sync_tolerance = -0.001 is out of range; allowed: > 0"));
  }
}

}  // namespace
}  // namespace forcesync::study
