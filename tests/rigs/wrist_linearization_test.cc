// The wrist's loop linearised (LinearizeLoop on WristRig, joint space): at rest after its
// point-to-point run the damping controller's tick map is stable, and the boundary the
// linearisation predicts along the impedance damping C_d — below it the filter's gain 1/C_d is too
// large for the shaper and the drive, and the loop oscillates — agrees with the one a sweep of
// 60 s runs measures within 10 % (issue 9's acceptance, as the arm's along inner.K2).

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "diagrams/wrist_config.h"
#include "rigs/wrist_rig.h"
#include "study/loop_linearization.h"
#include "study/mpi_session.h"
#include "study/stability_boundary_search.h"
#include "study/stability_map.h"
#include "study/sweep_directory.h"
#include "study/loop_run.h"
#include "study/sweep_study.h"
#include "study/usage_error.h"
#include "tests/support/test_directory.h"

namespace forcesync::rigs {
namespace {

const WristRig kWrist;

diagrams::WristConfig Impedance() {
  diagrams::WristConfig c;
  c.loop.law = "impedance";
  return c;
}

TEST(WristLinearizationTest, TheDampingControlEquilibriumIsStable) {
  const study::LoopLinearization l = study::LinearizeLoop(kWrist, Impedance());
  EXPECT_EQ(l.kind, study::OperatingPointKind::kEquilibrium);
  EXPECT_TRUE(l.stable()) << l.modes.transversal_radius;
  EXPECT_TRUE(l.at_fixed_point) << l.fixed_point_distance;
  EXPECT_LT(l.modes.transversal_radius, 1.0);
}

// The timing model's delays are state of the tick map: a one-tick-old angle adds the two delayed
// samples (angle and velocity); a latency that varies per tick is no single map, and refused.
TEST(WristLinearizationTest, TheTimingModelsDelaysAreStateAndAVaryingLatencyIsRefused) {
  diagrams::WristConfig delayed = Impedance();
  delayed.timing.angle_delay = 1;
  const study::LoopLinearization a = study::LinearizeLoop(kWrist, Impedance());
  const study::LoopLinearization b = study::LinearizeLoop(kWrist, delayed);
  EXPECT_EQ(b.map.x0.size(), a.map.x0.size() + 2);
  EXPECT_TRUE(b.stable()) << b.modes.transversal_radius;
  diagrams::WristConfig jittered = Impedance();
  jittered.timing.jitter = 1e-4;
  try {
    study::LinearizeLoop(kWrist, jittered);
    ADD_FAILURE() << "a jittered latency was linearised";
  } catch (const study::UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("timing.jitter = 0.0001 s varies the command's latency"),
              std::string::npos)
        << e.what();
  }
}

// With a boundary layer the equilibria form a set along which the stability varies (the rest
// position's gain on τ at rest is (k̂1 |θ| + k̂2 |θ̇|)/φ, and where k̂ ends depends on γ): about the
// base run's point the per-tick adaptive law has a γ boundary (0.239), about each γ's own point
// none in [0.05, 2] — what 60 s runs show (docs/stability_analysis.md).
TEST(WristLinearizationTest, WithABoundaryLayerOnlyEachGammasOwnPointPredictsWhatItsRunDoes) {
  diagrams::WristConfig c;
  c.loop.law = "adaptive";
  c.loop.law_options.gamma_reading = control::GammaReading::kPerTick;
  c.loop.law_options.c_h_law = control::CHatLaw::kCorrected;
  c.loop.law_options.boundary_layer = 0.05;
  study::BoundarySearchOptions search;
  search.key = "adaptive.gamma";
  search.low = 0.05;
  search.high = 2.0;
  search.relative_tolerance = 0.01;
  const study::BoundarySearchResult base = study::FindStabilityBoundary(kWrist, c, {}, search);
  ASSERT_TRUE(base.found) << base.note;
  EXPECT_NEAR(base.boundary, 0.239, 0.01);
  search.own_operating_point = true;
  const study::BoundarySearchResult own = study::FindStabilityBoundary(kWrist, c, {}, search);
  EXPECT_FALSE(own.found);
  EXPECT_NE(own.note.find("stable at both ends"), std::string::npos) << own.note;
  // And a run above the base-point boundary settles: |τ| at the end of 12 s far below 1e-9 N m.
  c.loop.laws.SetNumber("adaptive.gamma", 0.5);
  const study::RunResult r = study::RunLoop(kWrist, c);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  EXPECT_LT(r.force.final_abs, 1e-9);
}

TEST(WristLinearizationTest, ThePredictedCdBoundaryAgreesWithTheSweepWithinTenPercent) {
  study::BoundarySearchOptions search;
  search.key = "impedance.c_d";
  search.low = 0.001;
  search.high = 0.8;
  const study::BoundarySearchResult predicted =
      study::FindStabilityBoundary(kWrist, Impedance(), {}, search);
  ASSERT_TRUE(predicted.found) << predicted.note;
  EXPECT_FALSE(predicted.stable_below);  // stable above: more damping, a smaller gain 1/C_d

  const forcesync::test::TestDirectory scratch("wrist_linearization_sweep");
  const std::filesystem::path& dir = scratch.path();
  const std::string file = (dir / "cd.yaml").string();
  // 60 s runs: near the boundary the oscillation grows by 1e-4 per tick, which 12 s hide.
  std::ofstream(file) << "rig: wrist\nbase:\n  run.controller: impedance\n  run.duration: 60\n"
                         "  log.period: 0.01\ngrid:\n  impedance.c_d: {lin: [0.04, 0.07], count: "
                         "13}\nmap: {x: impedance.c_d, stable: [converged]}\n";
  study::SweepRequest request;
  request.sweep_file = file;
  request.out = dir / "out";
  request.plots = false;
  const study::MpiSession mpi;
  ASSERT_TRUE(study::ExecuteSweep(request, mpi).complete);
  const study::SweepPlan plan = study::SweepPlan::Make(study::ReadSweepSpec(file));
  const study::SweepTable table(
      plan, study::SweepDirectory::Open(request.out, plan, {}, true, true).ReadRows());
  const study::AxisBoundary measured = study::MeasureAxisBoundary(table, "impedance.c_d");
  ASSERT_TRUE(measured.estimate) << table.CsvText();
  EXPECT_FALSE(measured.stable_below);
  EXPECT_LT(std::abs(predicted.boundary - *measured.estimate) / *measured.estimate, 0.10)
      << "predicted " << predicted.boundary << ", measured between " << *measured.first_unstable
      << " and " << *measured.last_stable;
  // And it falls inside the measured bracket (0.0025 wide).
  EXPECT_GE(predicted.boundary, *measured.first_unstable);
  EXPECT_LE(predicted.boundary, *measured.last_stable);
  std::printf("impedance.c_d boundary: predicted %.5f, measured between %.4f and %.4f\n",
              predicted.boundary, *measured.first_unstable, *measured.last_stable);
}

}  // namespace
}  // namespace forcesync::rigs
