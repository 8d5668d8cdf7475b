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
#include "study/loop_run.h"
#include "study/mpi_session.h"
#include "study/run_output.h"
#include "study/stability_boundary_search.h"
#include "study/stability_map.h"
#include "study/sweep_directory.h"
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

// The equilibrium's tick map spans as many controller ticks as the loop's sampled blocks need to
// be at the same phase again: 2 at 0.5 ms against the drive's 1 ms cycle; periods that do not
// come into phase within 1000 ticks are refused, naming them.
TEST(WristLinearizationTest, TheTickMapSpansTheLoopsCommonSamplingPeriod) {
  diagrams::WristConfig c = Impedance();
  c.loop.controller_period = 0.0005;
  const study::LoopLinearization half = study::LinearizeLoop(kWrist, c);
  EXPECT_EQ(half.ticks, 2);
  EXPECT_NEAR(half.span, 0.001, 1e-15);
  EXPECT_EQ(study::LinearizeLoop(kWrist, Impedance()).ticks, 1);
  c.loop.controller_period = 0.0003371;
  try {
    study::LinearizeLoop(kWrist, c);
    ADD_FAILURE() << "an aperiodic tick map was linearised";
  } catch (const study::UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("(periods 0.0001, 0.0003371, 0.001 s) do not come back to "
                                         "the same phase within 1000 controller periods"),
              std::string::npos)
        << e.what();
  }
}

// With a boundary layer the equilibria form a set along which the stability varies (the rest
// position's gain on τ at rest is (k̂1 |θ| + k̂2 |θ̇|)/φ, and where k̂ ends depends on γ): about the
// base run's point the per-tick adaptive law has a γ boundary at 0.239, which its runs do not
// have (γ = 0.5 settles). About each γ's own point — continued along the branch of equilibria
// where a γ's own run does not settle — the boundary is 1.33, and 60 s runs settle at γ = 1.2
// and not at 1.25 (docs/stability_analysis.md, "Linearisation against the sweep").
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
  ASSERT_TRUE(own.found) << own.note;
  EXPECT_TRUE(own.stable_below);
  bool continued = false;
  for (const study::BoundaryStep& s : own.steps) continued |= s.about == "continuation";
  EXPECT_TRUE(continued) << "no value was linearised along the branch";
  c.loop.duration = 60;
  auto final_torque = [&c](double gamma) {
    c.loop.laws.SetNumber("adaptive.gamma", gamma);
    const study::RunResult r = study::RunLoop(kWrist, c);
    EXPECT_TRUE(r.status.ok()) << r.status.message;
    return r.force.final_abs;
  };
  EXPECT_LT(final_torque(0.5), 1e-9);  // above the base point's boundary
  EXPECT_LT(final_torque(1.2), 1e-9);
  EXPECT_GT(final_torque(1.25), 1e-3);  // a limit cycle: it does not settle
  EXPECT_LT(std::abs(own.boundary - std::sqrt(1.2 * 1.25)) / std::sqrt(1.2 * 1.25), 0.10)
      << own.boundary;
}

// The boundary a sweep (`forcesync sweep`'s library path) measures along its one grid axis `key`.
study::AxisBoundary MeasureBoundary(const std::filesystem::path& dir, const std::string& yaml,
                                    const std::string& key) {
  std::filesystem::create_directories(dir);
  const std::string file = (dir / "sweep.yaml").string();
  std::ofstream(file) << yaml;
  study::SweepRequest request;
  request.sweep_file = file;
  request.out = dir / "out";
  request.plots = false;
  const study::MpiSession mpi;
  EXPECT_TRUE(study::ExecuteSweep(request, mpi).complete);
  const study::SweepPlan plan = study::SweepPlan::Make(study::ReadSweepSpec(file));
  const study::SweepTable table(
      plan, study::SweepDirectory::Open(request.out, plan, {}, true, true).ReadRows());
  const study::AxisBoundary measured = study::MeasureAxisBoundary(table, key);
  EXPECT_TRUE(measured.estimate) << table.CsvText();
  return measured;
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
  // 60 s runs: near the boundary the oscillation grows by 1e-4 per tick, which 12 s hide.
  const study::AxisBoundary measured =
      MeasureBoundary(scratch.path(),
                      "rig: wrist\nbase:\n  run.controller: impedance\n  run.duration: 60\n"
                      "  log.period: 0.01\ngrid:\n  impedance.c_d: {lin: [0.04, 0.07], count: "
                      "13}\nmap: {x: impedance.c_d, stable: [converged]}\n",
                      "impedance.c_d");
  ASSERT_TRUE(measured.estimate);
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

// The wrist's stability map along γ (examples/sweeps/wrist_gamma_period_{per-tick,continuous}
// .yaml; docs/stability_analysis.md, "The wrist's stability map"): the experiment's adaptive
// configuration of `forcesync paper --rig wrist` (the corrected ĉ_h law, a boundary layer of
// 0.05 N m, the k̂ projected), at the controller periods 0.5 and 1 ms against the drive's 1 kHz
// cycle, with the angle as sampled and a tick old (the EPOS2's TPDO): the γ boundary that 30 s
// runs measure (5 % steps) is predicted by the own-point linearisation within 10 %, in the
// per-tick reading, and at 1 ms in the continuous one (γ/dt). (At 2 ms the runs fail far below
// the prediction — a large-signal limit cycle; the docs say why.)
TEST(WristLinearizationTest, TheStabilityMapsGammaBoundaryIsPredictedWithinTenPercent) {
  const forcesync::test::TestDirectory scratch("wrist_gamma_map");
  struct Cell {
    const char* reading;
    double period;
    int angle_delay;
    double low, high;  // the sweep's γ range
  };
  const Cell cells[] = {{"per-tick", 0.0005, 0, 0.3, 0.6},
                        {"per-tick", 0.0005, 1, 0.3, 0.6},
                        {"per-tick", 0.001, 0, 0.5, 1.0},
                        {"per-tick", 0.001, 1, 0.5, 1.0},
                        {"continuous", 0.001, 1, 500, 1000}};
  int i = 0;
  for (const Cell& cell : cells) {
    diagrams::WristConfig c;
    c.loop.law = "adaptive";
    c.loop.law_options.gamma_reading = std::string(cell.reading) == "per-tick"
                                           ? control::GammaReading::kPerTick
                                           : control::GammaReading::kContinuous;
    c.loop.law_options.c_h_law = control::CHatLaw::kCorrected;
    c.loop.law_options.boundary_layer = 0.05;
    c.loop.law_options.c_h_hat_max = 0.1;
    c.loop.law_options.k1_hat_max = 0.02;
    c.loop.law_options.k2_hat_max = 0.01;
    c.loop.controller_period = cell.period;
    c.timing.angle_delay = cell.angle_delay;
    c.loop.laws.SetNumber("adaptive.gamma", cell.low / 20);
    study::BoundarySearchOptions search;
    search.key = "adaptive.gamma";
    search.low = cell.low / 20;
    search.high = cell.high * 4;
    search.relative_tolerance = 0.005;
    search.own_operating_point = true;
    const study::BoundarySearchResult predicted =
        study::FindStabilityBoundary(kWrist, c, {}, search);
    ASSERT_TRUE(predicted.found) << predicted.note;
    EXPECT_TRUE(predicted.stable_below);

    const std::string yaml = study::Printf(
        "rig: wrist\nbase:\n  run.controller: adaptive\n  estimator.gamma_reading: %s\n"
        "  estimator.c_h_law: corrected\n  robust.boundary_layer: 0.05\n"
        "  robust.c_h_hat_max: 0.1\n  robust.k1_hat_max: 0.02\n  robust.k2_hat_max: 0.01\n"
        "  controller.period: %g\n  timing.angle_delay: %d\n  run.duration: 30\n"
        "  log.period: 0.01\ngrid:\n  adaptive.gamma: {log: [%g, %g], count: 15}\n"
        "map: {x: adaptive.gamma, stable: [converged]}\n",
        cell.reading, cell.period, cell.angle_delay, cell.low, cell.high);
    const study::AxisBoundary measured =
        MeasureBoundary(scratch.path() / std::to_string(i++), yaml, "adaptive.gamma");
    ASSERT_TRUE(measured.estimate);
    EXPECT_TRUE(measured.stable_below);
    const double error = std::abs(predicted.boundary - *measured.estimate) / *measured.estimate;
    EXPECT_LT(error, 0.10) << cell.reading << " " << cell.period << " s, delay " << cell.angle_delay
                           << ": predicted " << predicted.boundary << ", measured between "
                           << *measured.last_stable << " and " << *measured.first_unstable;
    std::printf(
        "%s gamma at %g s, angle delay %d: predicted %.4g, measured between %.4g and "
        "%.4g (%+.1f %%)\n",
        cell.reading, cell.period, cell.angle_delay, predicted.boundary, *measured.last_stable,
        *measured.first_unstable, 100 * (predicted.boundary / *measured.estimate - 1));
  }
}

}  // namespace
}  // namespace forcesync::rigs
