#include "diagrams/paper_case.h"

#include <gtest/gtest.h>

#include <cmath>

#include "diagrams/paper_loop.h"

// The acceptance figures of the paper's simulation study (EQUATIONS §6/§8,
// docs/controller_recipe.md §8), on the default path: Simbody arm, CVODE, controller at 1 kHz.

namespace forcesync::diagrams {
namespace {

PaperCaseResult RunCase(Scenario scenario, Controller controller,
                        plants::ArmBackend backend = plants::ArmBackend::kSimbody) {
  PaperLoopConfig config;
  config.scenario = scenario;
  config.controller = controller;
  config.arm.backend = backend;
  PaperCaseResult r = RunPaperCase(config);
  EXPECT_TRUE(r.status.ok()) << r.status.message;
  return r;
}

TEST(PaperCaseTest, PointToPoint) {
  const PaperCaseResult impedance = RunCase(Scenario::kPointToPoint, Controller::kImpedance);
  const PaperCaseResult adaptive = RunCase(Scenario::kPointToPoint, Controller::kAdaptive);
  EXPECT_NEAR(impedance.force.initial_value, -2.58, 0.05);
  EXPECT_NEAR(adaptive.force.initial_value, -2.58, 0.05);
  EXPECT_GE(impedance.force.final_abs, 0.01);
  EXPECT_LE(impedance.force.final_abs, 0.025);
  EXPECT_LT(adaptive.force.final_abs, 0.002);
  ASSERT_TRUE(impedance.force.settles);
  ASSERT_TRUE(adaptive.force.settles);
  EXPECT_LE(adaptive.force.time_below, 0.75 * impedance.force.time_below);
  EXPECT_LT(adaptive.max_joint_error, 5e-3);
  EXPECT_LT(impedance.max_joint_error, 5e-3);
  EXPECT_LT(adaptive.max_abs_estimate, 1.0);
  // Theorem 1 along the adaptive run: V1 decreases (by at least ∫ f²/k_h, up to what sampling
  // and the inner loop's error allow), and f ∈ L2 with ∫ f² dt ≤ k_h V1(0).
  const Theorem1Check& th = adaptive.theorem1;
  ASSERT_TRUE(th.checked);
  EXPECT_FALSE(impedance.theorem1.checked);
  EXPECT_LT(th.v_final, th.v_initial);
  EXPECT_TRUE(th.l2_bound_holds) << th.force_l2_squared << " > " << th.l2_bound;
  EXPECT_GT(th.force_l2_squared, 0.5 * th.l2_bound);  // the bound is not vacuous
  std::printf("Theorem 1: V1 %.4f -> %.4f, int f^2 dt = %.4f <= k_h V1(0) = %.4f, %ld violations "
              "(worst margin %.2e)\n",
              th.v_initial, th.v_final, th.force_l2_squared, th.l2_bound, th.violations,
              th.worst_margin);
  std::printf(
      "impedance: |f(15)| = %.5f N, settles at %.3f s; adaptive: |f(15)| = %.6f N, "
      "settles at %.3f s, max joint error %.2e rad\n",
      impedance.force.final_abs, impedance.force.time_below, adaptive.force.final_abs,
      adaptive.force.time_below, adaptive.max_joint_error);
}

TEST(PaperCaseTest, Periodic) {
  const PaperCaseResult learning = RunCase(Scenario::kPeriodic, Controller::kLearning);
  const PaperCaseResult impedance = RunCase(Scenario::kPeriodic, Controller::kImpedance);
  const auto& rms = learning.force.rms_per_period;
  ASSERT_EQ(rms.size(), 5u);
  for (size_t i = 1; i < rms.size(); ++i) EXPECT_LT(rms[i], rms[i - 1]) << "period " << i + 1;
  EXPECT_LE(rms[4], 0.12 * rms[0]);
  ASSERT_EQ(impedance.force.rms_per_period.size(), 5u);
  for (double v : impedance.force.rms_per_period) EXPECT_GT(v, 3.0);
  EXPECT_LT(learning.max_abs_estimate, 1.0);
  std::printf("learning RMS per period: %.3f %.3f %.3f %.3f %.3f N\n", rms[0], rms[1], rms[2],
              rms[3], rms[4]);
}

TEST(PaperCaseTest, Arbitrary) {
  const PaperCaseResult impedance = RunCase(Scenario::kArbitrary, Controller::kImpedance);
  const PaperCaseResult nn = RunCase(Scenario::kArbitrary, Controller::kNn);
  EXPECT_GE(impedance.force.peak_abs, 4.8);
  EXPECT_LE(impedance.force.peak_abs, 5.8);
  EXPECT_LE(nn.force.rms, 0.40 * impedance.force.rms);
  EXPECT_LT(nn.max_abs_estimate, 1.0);
  std::printf("arbitrary: impedance peak %.3f N, RMS %.3f N; NN RMS %.3f N (%.1f %%)\n",
              impedance.force.peak_abs, impedance.force.rms, nn.force.rms,
              100 * nn.force.rms / impedance.force.rms);
}

TEST(PaperCaseTest, SimbodyAndClosedFormArmAgree) {
  for (Controller controller : {Controller::kAdaptive, Controller::kLearning}) {
    const Scenario scenario =
        controller == Controller::kAdaptive ? Scenario::kPointToPoint : Scenario::kPeriodic;
    const PaperCaseResult simbody = RunCase(scenario, controller, plants::ArmBackend::kSimbody);
    const PaperCaseResult closed = RunCase(scenario, controller, plants::ArmBackend::kClosedForm);
    const auto xs = simbody.trajectory->Column("x");
    const auto xc = closed.trajectory->Column("x");
    ASSERT_EQ(xs.size(), xc.size());
    double worst = 0;
    for (size_t i = 0; i < xs.size(); ++i) worst = std::max(worst, std::abs(xs[i] - xc[i]));
    EXPECT_LE(worst, 1e-6) << ToString(controller);
    std::printf("%s: max |x_simbody - x_closed_form| = %.2e m\n",
                std::string(ToString(controller)).c_str(), worst);
  }
}

}  // namespace
}  // namespace forcesync::diagrams
