// The arm's world and the options that come with it: a recorded intention, the force sensor's
// bias, seeded noise and delay, and the integrated inverse kinematics of Section 4.

#include "diagrams/arm_world.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "diagrams/arm_config.h"
#include "rigs/arm_rig.h"
#include "study/loop_run.h"

namespace forcesync::diagrams {
namespace {

const rigs::ArmRig kArm;

ArmConfig Fast(double duration) {
  ArmConfig config;
  config.arm.backend = plants::ArmBackend::kClosedForm;
  config.loop.duration = duration;
  return config;
}

TEST(ArmWorldTest, ARecordedIntentionGivesTheRunOfTheSameCurve) {
  const std::filesystem::path csv = std::filesystem::path(testing::TempDir()) / "xh.csv";
  {
    std::ofstream out(csv);
    out << "t,x_h\n0,0.25\n100,0.25\n";  // the point-to-point intention, recorded
  }
  ArmConfig builtin = Fast(2.0), recorded = Fast(2.0);
  recorded.loop.intention_csv = csv.string();
  const study::RunResult a = study::RunLoop(kArm, builtin), b = study::RunLoop(kArm, recorded);
  ASSERT_TRUE(a.status.ok() && b.status.ok()) << b.status.message;
  EXPECT_EQ(a.Column("f"), b.Column("f"));
  recorded.loop.intention_csv =
      (std::filesystem::path(testing::TempDir()) / "missing.csv").string();
  EXPECT_THROW(study::RunLoop(kArm, recorded), std::exception);
}

TEST(ArmWorldTest, TheSensorsBiasNoiseAndDelayAreWhatTheControllerReads) {
  ArmConfig config = Fast(1.0);
  config.loop.sensor.bias = 0.3;
  config.loop.sensor.noise_stddev = 0.05;
  config.loop.sensor.seed = 7;
  config.loop.sensor.delay_ticks = 3;
  const study::RunResult r = study::RunLoop(kArm, config);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  const auto f = r.trajectory->Column("f"), measured = r.trajectory->Column("f_measured");
  ASSERT_EQ(f.size(), measured.size());
  // measured_k = f_{k−3} + bias + σ n_{k−3}; the first three read 0.
  for (int k = 0; k < 3; ++k) EXPECT_EQ(measured[k], 0.0);
  double sum = 0, sum2 = 0;
  const int n = static_cast<int>(f.size()) - 3;
  for (int k = 3; k < static_cast<int>(f.size()); ++k) {
    const double e = measured[k] - f[k - 3] - config.loop.sensor.bias;
    sum += e;
    sum2 += e * e;
  }
  const double mean = sum / n, stddev = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 4 * 0.05 / std::sqrt(n));
  EXPECT_NEAR(stddev, 0.05, 0.005);
  // The same seed, the same noise; another seed, other noise.
  EXPECT_EQ(study::RunLoop(kArm, config).trajectory->Column("f_measured"), measured);
  config.loop.sensor.seed = 8;
  EXPECT_NE(study::RunLoop(kArm, config).trajectory->Column("f_measured"), measured);
}

TEST(ArmWorldTest, ABiasedSensorMovesTheAdaptiveLawsRestByTheBiasOverTheStiffness) {
  // The adaptive law drives the MEASURED force to zero: the true force settles at −bias.
  ArmConfig config = Fast(15.0);
  config.loop.sensor.bias = 0.2;
  const study::RunResult r = study::RunLoop(kArm, config);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  EXPECT_NEAR(r.trajectory->Column("f").back(), -0.2, 0.01);
}

TEST(ArmWorldTest, TheIntegratedInverseKinematicsAlsoReachesTheIntention) {
  ArmConfig config = Fast(15.0);
  config.ik_kind = InverseKinematicsKind::kIntegrated;
  const study::RunResult r = study::RunLoop(kArm, config);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  EXPECT_LT(r.force.final_abs, 0.01);
  EXPECT_NEAR(r.final_position, 0.2519, 2e-3);
}

}  // namespace
}  // namespace forcesync::diagrams
