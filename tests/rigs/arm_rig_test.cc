#include "rigs/arm_rig.h"

#include <gtest/gtest.h>

#include <cmath>
#include <utility>

#include "diagrams/arm_config.h"
#include "study/loop_run.h"

// The acceptance figures of the paper's simulation study (docs/equations.md §6/§8,
// docs/controller_recipe.md §8), on the default path: Simbody arm, CVODE, controller at 1 kHz.

namespace forcesync::rigs {
namespace {

using diagrams::ArmConfig;
using diagrams::Scenario;

const ArmRig kArm;

study::RunResult RunCase(Scenario scenario, const std::string& controller,
                         plants::ArmBackend backend = plants::ArmBackend::kSimbody) {
  ArmConfig config;
  config.loop.scenario = scenario;
  config.loop.law = controller;
  config.arm.backend = backend;
  study::RunResult r = study::RunLoop(kArm, config);
  EXPECT_TRUE(r.status.ok()) << r.status.message;
  return r;
}

// The acceptance bounds of the study are defined once, in rigs/arm_study.cc, and checked on the
// study's runs by tests/rigs/arm_study_test.cc. Here: what a run of the arm's loop itself
// promises.

TEST(ArmRigTest, Theorem1IsWatchedAlongTheAdaptivePointToPointRun) {
  const study::RunResult impedance = RunCase(Scenario::kPointToPoint, "impedance");
  const study::RunResult adaptive = RunCase(Scenario::kPointToPoint, "adaptive");
  // V1 decreases (by at least ∫ f²/k_h, up to what sampling and the inner loop's error allow),
  // and f ∈ L2 with ∫ f² dt ≤ k_h V1(0).
  const study::Theorem1Check& th = adaptive.theorem1;
  ASSERT_TRUE(th.checked);
  EXPECT_FALSE(impedance.theorem1.checked);
  EXPECT_LT(th.v_final, th.v_initial);
  EXPECT_TRUE(th.l2_bound_holds) << th.force_l2_squared << " > " << th.l2_bound;
  EXPECT_GT(th.force_l2_squared, 0.5 * th.l2_bound);  // the bound is not vacuous
  std::printf(
      "Theorem 1: V1 %.4f -> %.4f, int f^2 dt = %.4f <= k_h V1(0) = %.4f, %ld violations "
      "(worst margin %.2e)\n",
      th.v_initial, th.v_final, th.force_l2_squared, th.l2_bound, th.violations, th.worst_margin);
}

TEST(ArmRigTest, MetricsAreComputedOverWhatWasLogged) {
  ArmConfig config;
  config.loop.scenario = Scenario::kPeriodic;
  config.loop.law = "learning";
  config.arm.backend = plants::ArmBackend::kClosedForm;
  config.loop.duration = 6.0;  // one whole learning period of 4 s and a half
  const study::RunResult r = study::RunLoop(kArm, config);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  EXPECT_EQ(r.trajectory->num_rows(), 6001);
  EXPECT_EQ(r.force.rms_per_period.size(), 1u);
  EXPECT_EQ(r.force.initial_value, r.trajectory->at(0, r.trajectory->ColumnIndex("f")));
  EXPECT_DOUBLE_EQ(r.final_position, r.trajectory->Column("x").back());
  EXPECT_GT(r.stats.events, 6000);
  EXPECT_GT(r.max_abs_estimate, 0.0);
}

TEST(ArmRigTest, SimbodyAndClosedFormArmAgree) {
  for (std::string controller : {"adaptive", "learning"}) {
    const Scenario scenario =
        controller == "adaptive" ? Scenario::kPointToPoint : Scenario::kPeriodic;
    const study::RunResult simbody = RunCase(scenario, controller, plants::ArmBackend::kSimbody);
    const study::RunResult closed = RunCase(scenario, controller, plants::ArmBackend::kClosedForm);
    const auto xs = simbody.trajectory->Column("x");
    const auto xc = closed.trajectory->Column("x");
    ASSERT_EQ(xs.size(), xc.size());
    double worst = 0;
    for (size_t i = 0; i < xs.size(); ++i) worst = std::max(worst, std::abs(xs[i] - xc[i]));
    EXPECT_LE(worst, 1e-6) << controller;
    std::printf("%s: max |x_simbody - x_closed_form| = %.2e m\n", controller.c_str(), worst);
  }
}

// Issue 9's robust combination (docs/stability_analysis.md, "Robust variants of the laws"): the
// learning case, which at the paper's laws fails at t ≈ 45 s, stays bounded for 600 s with the
// boundary layer in (16)/(18) and σ-modification of the inner loop's (7), and from the sixth
// period on its RMS force per period stays below the fifth period's figure of the paper's laws.
TEST(ArmRigTest, TheRobustLearningLoopStaysBoundedFor600Seconds) {
  ArmConfig plain;
  plain.loop.scenario = Scenario::kPeriodic;
  plain.loop.law = "learning";
  plain.arm.backend = plants::ArmBackend::kClosedForm;
  const study::RunResult paper = study::RunLoop(kArm, plain);  // 20 s: the paper's window
  ASSERT_TRUE(paper.status.ok()) << paper.status.message;
  ASSERT_EQ(paper.force.rms_per_period.size(), 5u);
  const double fifth = paper.force.rms_per_period[4];

  ArmConfig robust = plain;
  robust.loop.duration = 600.0;
  robust.loop.law_options.boundary_layer = 0.05;
  robust.inner_sigma = 0.1;
  const study::RunResult r = study::RunLoop(kArm, robust);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  ASSERT_EQ(r.force.rms_per_period.size(), 150u);
  for (size_t i = 0; i < 5; ++i)  // the paper's window costs next to nothing
    EXPECT_NEAR(r.force.rms_per_period[i], paper.force.rms_per_period[i],
                0.01 * paper.force.rms_per_period[i])
        << "period " << i + 1;
  for (size_t i = 5; i < r.force.rms_per_period.size(); ++i)
    EXPECT_LT(r.force.rms_per_period[i], fifth) << "period " << i + 1;
  EXPECT_LT(r.force.rms_per_period.back(), 0.1 * fifth);
}

// docs/stability_analysis.md and the README: the corrected c_h law (dc_h/dt = +gamma xdot f)
// moves the figures of the paper's three cases by < 3 %, and not for the worse.
TEST(ArmRigTest, TheCorrectedCHatLawMovesTheFiguresByLessThanThreePercent) {
  for (auto [scenario, controller] :
       {std::pair{Scenario::kPointToPoint, "adaptive"}, std::pair{Scenario::kPeriodic, "learning"},
        std::pair{Scenario::kArbitrary, "nn"}}) {
    ArmConfig c;
    c.loop.scenario = scenario;
    c.loop.law = controller;
    c.arm.backend = plants::ArmBackend::kClosedForm;
    const study::RunResult paper = study::RunLoop(kArm, c);
    c.loop.law_options.c_h_law = control::CHatLaw::kCorrected;
    const study::RunResult corrected = study::RunLoop(kArm, c);
    ASSERT_TRUE(paper.status.ok() && corrected.status.ok());
    const auto& p = paper.force.rms_per_period;
    const auto& q = corrected.force.rms_per_period;
    ASSERT_EQ(p.size(), q.size());
    for (size_t i = 0; i < p.size(); ++i) {
      EXPECT_NEAR(q[i], p[i], 0.03 * p[i]) << controller << " period " << i + 1;
      EXPECT_LE(q[i], p[i] * (1.0 + 1e-3)) << controller << " period " << i + 1;
    }
  }
}

}  // namespace
}  // namespace forcesync::rigs
