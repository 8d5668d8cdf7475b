// The predicted stability margin of a hardware run (study::PredictStabilityMargin) on the wrist:
// its loop at the defaults is predicted stable with each swept parameter's boundary or the bracket
// it is absent from; an adaptation gain far above the boundary is refused, naming the gain and
// its boundary, and so is a damping below its boundary; the learning law cannot be linearised (not
// predicted, not refused); a measured latency becomes the model's drive.latency, and one the model
// cannot hold is refused naming the flag. On the arm: the prediction linearises the closed-form
// arm and says so; the network law without a boundary layer, whose map jumps at rest, is not
// predicted (and not refused), with the boundary layer it is predicted stable; the arm's model has
// no command latency, so a measured one is refused naming the flag.

#include "study/stability_margin.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <string>

#include "diagrams/arm_config.h"
#include "diagrams/wrist_config.h"
#include "rigs/arm_rig.h"
#include "rigs/wrist_rig.h"
#include "study/usage_error.h"
#include "tests/support/test_directory.h"

namespace forcesync::study {
namespace {

const rigs::WristRig kWrist;
const rigs::ArmRig kArm;

diagrams::WristConfig Adaptive() {
  diagrams::WristConfig c;
  c.loop.law = "adaptive";
  return c;
}

const ParameterMargin* Find(const StabilityMargin& m, const std::string& key) {
  for (const ParameterMargin& p : m.parameters)
    if (p.swept.key == key) return &p;
  return nullptr;
}

// `m` is refused, with `key`'s boundary on one side (`below` its value) in (lo, hi), stable on the
// far side from the value, and the refusal naming it as `phrase`.
void ExpectRefusedAtBoundary(const StabilityMargin& m, const std::string& key, bool below,
                             double lo, double hi, const std::string& phrase) {
  ASSERT_TRUE(m.predicted) << m.not_predicted;
  EXPECT_FALSE(m.stable);
  ASSERT_TRUE(m.Refuses());
  const ParameterMargin* p = Find(m, key);
  ASSERT_NE(p, nullptr);
  const BoundarySearchResult& side = below ? p->below : p->above;
  ASSERT_TRUE(side.found);
  EXPECT_EQ(side.stable_below, below);
  EXPECT_GT(side.boundary, lo);
  EXPECT_LT(side.boundary, hi);
  const std::string why = m.Refusal();
  EXPECT_NE(why.find("predicted unstable"), std::string::npos) << why;
  EXPECT_NE(why.find(phrase), std::string::npos) << why;
  EXPECT_TRUE(StabilityMarginJson(m)["refused"].get<bool>());
}

// A latency.csv as `forcesync hardware` writes it, every tick's command latency `us`.
std::string LatencyFile(const test::TestDirectory& dir, const std::string& name, double us) {
  const std::string path = (dir.path() / name).string();
  std::ofstream out(path);
  out << "tick,wake_up_us,compute_us,command_us\n";
  for (int k = 0; k < 100; ++k) out << k << ",10,20," << us << "\n";
  return path;
}

TEST(StabilityMarginTest, TheWristsDefaultsArePredictedStableWithEachParametersMargin) {
  const auto start = std::chrono::steady_clock::now();
  const StabilityMargin m = PredictStabilityMargin(kWrist, Adaptive());
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_TRUE(m.predicted) << m.not_predicted;
  EXPECT_TRUE(m.stable);
  EXPECT_LT(m.transversal_radius, 1.0);
  EXPECT_FALSE(m.Refuses());
  EXPECT_EQ(m.timing, "rig file");
  EXPECT_LT(seconds, 60.0) << "a dry run must take seconds";
  const ParameterMargin* gamma = Find(m, "adaptive.gamma");
  ASSERT_NE(gamma, nullptr);
  EXPECT_DOUBLE_EQ(gamma->value, 0.06);
  EXPECT_DOUBLE_EQ(gamma->swept.low, 0.0006);
  EXPECT_DOUBLE_EQ(gamma->swept.high, 6.0);
  // γ's boundary at rest lies far above ×100 (docs/stability_analysis.md): none in the bracket.
  EXPECT_FALSE(gamma->above.found);
  EXPECT_TRUE(std::isnan(gamma->Nearest()) || gamma->Nearest() < gamma->value);
  const ParameterMargin* latency = Find(m, "drive.latency");
  ASSERT_NE(latency, nullptr);
  EXPECT_FALSE(latency->swept.log);
  EXPECT_TRUE(latency->below.key.empty());  // at 0: no room below
  EXPECT_FALSE(latency->above.key.empty());
  const ParameterMargin* period = Find(m, "controller.period");
  ASSERT_NE(period, nullptr);
  // No period boundary within x5 either way (docs/running_on_the_robot.md: the tick map over the
  // drive's common span; over one tick at 0.5 ms a false one appeared at 0.37 ms).
  EXPECT_FALSE(period->below.found);
  EXPECT_FALSE(period->above.found);
  ASSERT_NE(Find(m, "impedance.c_d"), nullptr);
  const nlohmann::json j = StabilityMarginJson(m);
  EXPECT_TRUE(j["stable"].get<bool>());
  EXPECT_FALSE(j["refused"].get<bool>());
  EXPECT_EQ(j["parameters"].size(), m.parameters.size());
  const std::vector<std::string> lines = StabilityMarginLines(m);
  ASSERT_FALSE(lines.empty());
  EXPECT_NE(lines[0].find("stable"), std::string::npos) << lines[0];
}

TEST(StabilityMarginTest, AGainFarAboveItsBoundaryIsRefusedNamingTheGainAndTheBoundary) {
  diagrams::WristConfig c = Adaptive();
  c.loop.laws.SetNumber("adaptive.gamma", 1e9);
  const StabilityMargin m = PredictStabilityMargin(kWrist, c);
  EXPECT_GE(m.transversal_radius, 1.0);
  ExpectRefusedAtBoundary(m, "adaptive.gamma", true, 1e7, 1e9,
                          "adaptive.gamma = 1e+09 is above its predicted boundary");
}

// The damping loop below its C_d boundary (0.0524 N m s/rad, docs/stability_analysis.md) ends its
// own 12 s run on a limit cycle at the drive's current limit, where the map looks stable; about
// the equilibrium it reaches at the default C_d it is unstable, and the boundary is named.
TEST(StabilityMarginTest, ADampingBelowItsBoundaryIsRefusedThoughItsOwnRunEndsOnALimitCycle) {
  diagrams::WristConfig c;
  c.SetValue("run.controller", "impedance");
  c.SetValue("drive.mode", "position");
  c.SetValue("impedance.c_d", "0.04");
  const StabilityMargin m = PredictStabilityMargin(kWrist, c);
  EXPECT_FALSE(m.at_fixed_point);
  EXPECT_EQ(m.reference, "impedance.c_d = 0.8");
  EXPECT_GE(m.reference_radius, 1.0);
  EXPECT_NE(
      m.Refusal().find("about the equilibrium the same loop reaches with impedance.c_d = 0.8"),
      std::string::npos)
      << m.Refusal();
  ExpectRefusedAtBoundary(m, "impedance.c_d", false, 0.05, 0.055,
                          "impedance.c_d = 0.04 is below its predicted boundary 0.05");
}

TEST(StabilityMarginTest, TheLearningLawIsNotPredictedAndNotRefused) {
  diagrams::WristConfig c;
  c.loop.law = "learning";
  const StabilityMargin m = PredictStabilityMargin(kWrist, c);
  EXPECT_FALSE(m.predicted);
  EXPECT_FALSE(m.Refuses());
  EXPECT_NE(m.not_predicted.find("states"), std::string::npos) << m.not_predicted;
}

TEST(StabilityMarginTest, AMeasuredLatencyIsTheModelsDriveLatency) {
  const test::TestDirectory dir("stability_margin_test");
  const MeasuredLatency l = ReadMeasuredLatency(LatencyFile(dir, "latency.csv", 250), "--flag");
  EXPECT_EQ(l.ticks, 100);
  EXPECT_DOUBLE_EQ(l.p99, 250e-6);
  EXPECT_DOUBLE_EQ(l.p50, 250e-6);
  // The directory of a run names its latency.csv.
  EXPECT_EQ(ReadMeasuredLatency(dir.path().string(), "--flag").ticks, 100);
  const StabilityMargin m = PredictStabilityMargin(kWrist, Adaptive(), &l);
  ASSERT_TRUE(m.predicted) << m.not_predicted;
  EXPECT_EQ(m.timing, "measured");
  const ParameterMargin* latency = Find(m, "drive.latency");
  ASSERT_NE(latency, nullptr);
  EXPECT_DOUBLE_EQ(latency->value, 250e-6);
  bool said = false;
  for (const std::string& n : m.notes) said |= n.find("measured command latency") != n.npos;
  EXPECT_TRUE(said);
}

TEST(StabilityMarginTest, ALatencyTheModelCannotHoldOrABadFileIsRefusedNamingTheFlag) {
  const test::TestDirectory dir("stability_margin_test");
  const MeasuredLatency slow = ReadMeasuredLatency(LatencyFile(dir, "slow.csv", 1500), "--flag");
  try {
    PredictStabilityMargin(kWrist, Adaptive(), &slow);
    FAIL() << "accepted a latency of 1.5 ms";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("--flag: the measured command latency 0.0015 s is not in "
                                         "[0, drive.period = 0.001) s"),
              std::string::npos)
        << e.what();
  }
  const std::string bad = (dir.path() / "bad.csv").string();
  std::ofstream(bad) << "tick,wake_up_us\n0,1\n";
  try {
    ReadMeasuredLatency(bad, "--flag");
    FAIL() << "accepted a file without command_us";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("--flag"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("command_us"), std::string::npos) << e.what();
  }
}

TEST(StabilityMarginTest, TheArmsMarginIsOfTheClosedFormArm) {
  diagrams::ArmConfig c;
  c.loop.law = "adaptive";
  const StabilityMargin m = PredictStabilityMargin(kArm, c);
  ASSERT_TRUE(m.predicted) << m.not_predicted;
  EXPECT_TRUE(m.stable) << m.transversal_radius;
  EXPECT_LT(m.transversal_radius, 1.0);
  bool said = false;
  for (const std::string& n : m.notes) said |= n.find("arm.backend = analytic") != n.npos;
  EXPECT_TRUE(said);
  // The arm adds no key of its own: the law's gain, the period and the damping are swept.
  EXPECT_EQ(m.parameters.size(), 3u);
  EXPECT_NE(Find(m, "adaptive.gamma"), nullptr);
}

// The network law's sgn term switches at f = 0: the map jumps at rest (its finite differences
// with h and 4h disagree by 3/4) and the linearisation's radius (407) says nothing about a loop
// whose run settles (docs/running_on_the_robot.md §9): not predicted, not refused. With the
// boundary layer the map is smooth there and the prediction stands.
TEST(StabilityMarginTest, TheArmsNetworkLawIsNotPredictedWhereItsMapJumpsAtRest) {
  diagrams::ArmConfig c;
  c.loop.law = "nn";
  const StabilityMargin jump = PredictStabilityMargin(kArm, c);
  EXPECT_FALSE(jump.predicted);
  EXPECT_FALSE(jump.Refuses());
  EXPECT_NE(jump.not_predicted.find("jumps at the equilibrium"), std::string::npos)
      << jump.not_predicted;
  EXPECT_NE(jump.not_predicted.find("robust.boundary_layer"), std::string::npos);
  c.SetValue("robust.boundary_layer", "0.05");
  const StabilityMargin smooth = PredictStabilityMargin(kArm, c);
  ASSERT_TRUE(smooth.predicted) << smooth.not_predicted;
  EXPECT_TRUE(smooth.stable) << smooth.transversal_radius;
}

TEST(StabilityMarginTest, TheArmsModelHasNoCommandLatencyToSet) {
  const test::TestDirectory dir("stability_margin_test");
  const MeasuredLatency l = ReadMeasuredLatency(LatencyFile(dir, "latency.csv", 250), "--flag");
  diagrams::ArmConfig c;
  c.loop.law = "adaptive";
  try {
    PredictStabilityMargin(kArm, c, &l);
    FAIL() << "set a latency the arm's model does not have";
  } catch (const UsageError& e) {
    EXPECT_NE(
        std::string(e.what()).find("--flag: the arm's simulated model has no command latency"),
        std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace forcesync::study
