// The linearised loop of a rig (the arm: closed-form, rk4): the adaptive point-to-point
// equilibrium, the monodromy of the impedance loop's periodic orbit, the refusals, and the
// acceptance check of issue 9: the predicted boundary along inner.K2 agrees with the one a sweep
// measures within 10 %.

#include "study/loop_linearization.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "diagrams/arm_config.h"
#include "rigs/arm_rig.h"
#include "study/stability_boundary_search.h"
#include "study/stability_map.h"
#include "study/sweep_directory.h"
#include "study/sweep_study.h"
#include "study/usage_error.h"
#include "tests/study/sweep_test_keys.h"
#include "tests/support/test_directory.h"

namespace forcesync::study {
namespace {

namespace k = test_keys;
using ::testing::HasSubstr;

const rigs::ArmRig kArm;

diagrams::ArmConfig ClosedForm() {
  diagrams::ArmConfig c;
  c.SetValue("arm.backend", "closed-form");
  return c;
}

TEST(LoopLinearizationTest, TheAdaptivePointToPointEquilibriumIsStableWithNeutralEstimates) {
  const LoopLinearization l = LinearizeLoop(kArm, ClosedForm());
  EXPECT_EQ(l.kind, OperatingPointKind::kEquilibrium);
  EXPECT_DOUBLE_EQ(l.t0, 15.0);
  EXPECT_EQ(l.ticks, 1);
  EXPECT_TRUE(l.at_fixed_point) << l.fixed_point_distance;
  EXPECT_TRUE(l.stable());
  // The slowest transversal mode is the x̂_h adaptation, 1 − γ k_h dt ≈ 1 − 5e-4 (with the arm
  // and shaper lags and the δ term it is 1 − 5.5e-4).
  EXPECT_NEAR(l.modes.transversal_radius, 1 - 5e-4, 1e-4);
  // ĉ_h, k̂2 (multiplying ẋ = 0), one combination of x̂_h and k̂1, and Υ̂ (Y = 0 at rest) excite
  // nothing at an equilibrium.
  EXPECT_GE(l.modes.neutral_count, 5);
  EXPECT_LT(l.map.column_disagreement.maxCoeff(), 1e-4);
  EXPECT_EQ(l.config->loop.integrator, systems::IntegratorKind::kRk4);
  EXPECT_THAT(l.notes.front(), HasSubstr("rk4"));
  const nlohmann::json j = LinearizationJson(l, 3, true);
  EXPECT_EQ(j["modes"].size(), 3u);
  EXPECT_EQ(j["state_names"].size(), l.map.x0.size());
  EXPECT_EQ(j["operating_point"]["kind"], "equilibrium");
}

TEST(LoopLinearizationTest, TheImpedanceLoopOnThePeriodicIntentionHasAStableMonodromy) {
  diagrams::ArmConfig c = ClosedForm();
  c.SetValue(k::kScenario, "periodic");
  c.SetValue(k::kController, "impedance");
  LinearizationOptions options;
  options.jacobian.check_with_larger_step = false;
  const LoopLinearization l = LinearizeLoop(kArm, c, options);
  EXPECT_EQ(l.kind, OperatingPointKind::kPeriodicOrbit);
  EXPECT_EQ(l.ticks, 4000);
  EXPECT_DOUBLE_EQ(l.t0, 20.0);
  EXPECT_TRUE(l.stable());
  EXPECT_LT(l.modes.transversal_radius, 1.0);
}

TEST(LoopLinearizationTest, RefusesWhatItCannotLinearise) {
  diagrams::ArmConfig learning = ClosedForm();
  learning.SetValue(k::kScenario, "periodic");
  learning.SetValue(k::kController, "learning");
  try {
    LinearizeLoop(kArm, learning);
    FAIL();
  } catch (const UsageError& e) {
    EXPECT_THAT(e.what(), HasSubstr("dynamic states, over the limit of 400"));
  }
  diagrams::ArmConfig noisy = ClosedForm();
  noisy.SetValue("sensor.noise", "0.01");
  EXPECT_THROW(LinearizeLoop(kArm, noisy), UsageError);
  BoundarySearchOptions bad;
  bad.key = "no.such.key";
  bad.low = 1;
  bad.high = 2;
  EXPECT_THROW(FindStabilityBoundary(kArm, ClosedForm(), {}, bad), UsageError);
  bad.key = "inner.K2";
  bad.low = 3;
  EXPECT_THROW(FindStabilityBoundary(kArm, ClosedForm(), {}, bad), UsageError);
}

// Issue 9's acceptance: for the adaptive point-to-point loop the linearisation's boundary on an
// axis where one exists agrees with the sweep's within 10 %. The inner loop's velocity gain K2
// has one (the sampled inner loop: measured between 73 and 76 N m s/rad at 1 kHz).
TEST(LoopLinearizationTest, ThePredictedK2BoundaryAgreesWithTheSweepWithinTenPercent) {
  BoundarySearchOptions search;
  search.key = "inner.K2";
  search.low = 10;
  search.high = 200;
  const BoundarySearchResult predicted = FindStabilityBoundary(kArm, ClosedForm(), {}, search);
  ASSERT_TRUE(predicted.found) << predicted.note;
  EXPECT_TRUE(predicted.stable_below);

  const forcesync::test::TestDirectory scratch("linearization_sweep");
  const std::filesystem::path& dir = scratch.path();
  const std::string file = (dir / "k2.yaml").string();
  std::ofstream(file) << "base:\n  arm.backend: closed-form\n  " << k::kIntegrator << ": rk4\n  "
                      << k::kLogPeriod << ": 0.01\ngrid:\n  inner.K2: {lin: [60, 90], count: 16}\n";
  SweepRequest request;
  request.sweep_file = file;
  request.out = dir / "out";
  request.plots = false;
  const MpiSession mpi;
  ASSERT_TRUE(ExecuteSweep(request, mpi).complete);
  const SweepPlan plan = SweepPlan::Make(ReadSweepSpec(file));
  const SweepTable table(plan, SweepDirectory::Open(request.out, plan, {}, true, true).ReadRows());
  const AxisBoundary measured = MeasureAxisBoundary(table, "inner.K2");
  ASSERT_TRUE(measured.estimate) << table.CsvText();
  EXPECT_LT(std::abs(predicted.boundary - *measured.estimate) / *measured.estimate, 0.10)
      << "predicted " << predicted.boundary << ", measured between " << *measured.last_stable
      << " and " << *measured.first_unstable;
  // And it falls inside the measured bracket (2 N m s/rad wide).
  EXPECT_GE(predicted.boundary, *measured.last_stable);
  EXPECT_LE(predicted.boundary, *measured.first_unstable);
}

}  // namespace
}  // namespace forcesync::study
