// summary.json's metrics of a run (MetricsJson), the same names on every rig: the interaction
// force's figures (f0, f_end, rms_f, peak_abs_f, …), final_position, the units they are in, then
// the rig's own metrics; null where a figure does not exist (NaN, no rows).

#include "study/run_output.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "diagrams/arm_config.h"
#include "diagrams/wrist_config.h"
#include "rigs/arm_rig.h"
#include "rigs/wrist_rig.h"
#include "study/loop_run.h"

namespace forcesync::study {
namespace {

TEST(RunOutputTest, TheMetricsHaveTheSameNamesOnEveryRigAndTheRigsUnits) {
  const rigs::ArmRig arm;
  const rigs::WristRig wrist;
  diagrams::ArmConfig a;
  a.arm.backend = plants::ArmBackend::kClosedForm;
  a.loop.duration = 0.5;
  diagrams::WristConfig w;
  w.loop.duration = 0.5;
  const RunResult ra = RunLoop(arm, a), rw = RunLoop(wrist, w);
  const nlohmann::json ma = MetricsJson(arm, ra), mw = MetricsJson(wrist, rw);
  for (const char* key : {"rows", "t_end", "f0", "f_end", "rms_f", "peak_abs_f", "threshold",
                          "settling_time", "settles", "first_below_time", "rms_per_period",
                          "peak_per_period", "max_abs_estimate", "final_position", "units"}) {
    EXPECT_TRUE(ma.contains(key)) << key;
    EXPECT_TRUE(mw.contains(key)) << key;
  }
  EXPECT_EQ(ma["units"]["force"], "N");
  EXPECT_EQ(ma["units"]["position"], "m");
  EXPECT_EQ(mw["units"]["force"], "N m");
  EXPECT_EQ(mw["units"]["position"], "rad");
  // The values are the run's, under the generic names.
  EXPECT_EQ(ma["f0"].get<double>(), ra.force.initial_value);
  EXPECT_EQ(mw["rms_f"].get<double>(), rw.force.rms);
  EXPECT_EQ(mw["final_position"].get<double>(), rw.Column("theta").back());
  // Each rig's own metrics, and only its own.
  EXPECT_TRUE(ma.contains("max_joint_error"));
  EXPECT_FALSE(ma.contains("max_abs_current"));
  EXPECT_TRUE(mw.contains("max_abs_current"));
  EXPECT_TRUE(mw.contains("max_tracking_error"));
  EXPECT_FALSE(mw.contains("max_joint_error"));
}

TEST(RunOutputTest, AFigureThatDoesNotExistIsNull) {
  const rigs::ArmRig arm;
  RunResult empty;
  empty.config = std::make_unique<diagrams::ArmConfig>();
  const nlohmann::json m = MetricsJson(arm, empty);
  EXPECT_EQ(m["rows"], 0);
  EXPECT_TRUE(m["rms_f"].is_null());
  EXPECT_TRUE(m["max_joint_error"].is_null());
  EXPECT_TRUE(FiniteJson(std::nan("")).is_null());
  EXPECT_TRUE(FiniteJson(INFINITY).is_null());
  EXPECT_EQ(FiniteJson(1.5), 1.5);
}

}  // namespace
}  // namespace forcesync::study
