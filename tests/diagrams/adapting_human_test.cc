// AddAdaptingHuman in the rigs' loops (issue 9 item 6: a human who adapts).

#include "diagrams/adapting_human.h"

#include <gtest/gtest.h>

#include <cmath>

#include "diagrams/arm_config.h"
#include "diagrams/wrist_config.h"
#include "rigs/arm_rig.h"
#include "rigs/wrist_rig.h"
#include "study/loop_run.h"
#include "systems/framework/diagram_builder.h"
#include "systems/primitives/constant_source.h"

namespace forcesync::diagrams {
namespace {

TEST(AdaptingHumanTest, WithoutAdaptationNothingIsAddedAndTheNominalIntentionIsReturned) {
  systems::DiagramBuilder b("loop");
  auto* nominal = b.AddSystem<primitives::ConstantSource<double>>("nominal", 0.25);
  auto* tip =
      b.AddSystem<primitives::ConstantSource<Eigen::Vector2d>>("tip", Eigen::Vector2d(0.1, 0.2));
  auto* angle = b.AddSystem<primitives::ConstantSource<double>>("angle", 0.3);
  const systems::OutputPort<double> x_h =
      AddAdaptingHuman(b, 0.0, nominal->get_output(), ScalarSignal::Of(tip->get_output(), 0));
  EXPECT_EQ(&x_h.system(), static_cast<const systems::System*>(nominal));
  const systems::OutputPort<double> adapted =
      AddAdaptingHuman(b, 1.0, nominal->get_output(), ScalarSignal::Of(tip->get_output(), 0));
  EXPECT_EQ(adapted.system().name(), "adapting_intention");
  systems::DiagramBuilder joint("joint");
  auto* n2 = joint.AddSystem<primitives::ConstantSource<double>>("nominal", 0.25);
  auto* a2 = joint.AddSystem<primitives::ConstantSource<double>>("angle", 0.3);
  EXPECT_EQ(AddAdaptingHuman(joint, 1.0, n2->get_output(), ScalarSignal::Of(a2->get_output()))
                .system()
                .name(),
            "adapting_intention");
  (void)angle;
}

// In the paper's point-to-point loop a human who adapts meets the robot part way: the run ends
// short of the nominal target, the more so the faster the adaptation, with less force on the way
// (the human gives in) — and a small residual force left, as the two keep creeping together.
TEST(AdaptingHumanTest, InThePointToPointLoopRobotAndHumanMeetShortOfTheTarget) {
  double previous_end = 1e9, previous_rms = 1e9;
  for (double rate : {0.0, 0.5, 2.0}) {
    SCOPED_TRACE(rate);
    ArmConfig c;
    c.loop.scenario = Scenario::kPointToPoint;
    c.loop.law = "adaptive";
    c.arm.backend = plants::ArmBackend::kClosedForm;
    c.loop.human.adaptation_rate = rate;
    const study::RunResult r = study::RunLoop(rigs::ArmRig(), c);
    ASSERT_TRUE(r.status.ok()) << r.status.message;
    EXPECT_LT(std::abs(r.force.final_value), 0.04 * std::abs(r.force.initial_value));
    if (rate == 0.0) {
      EXPECT_NEAR(r.final_position, c.target, 0.01);
    }
    EXPECT_LT(r.final_position, previous_end - 0.005);  // the target lies beyond the start
    EXPECT_LT(r.force.rms, previous_rms);
    previous_end = r.final_position;
    previous_rms = r.force.rms;
  }
}

// On the wrist (joint space) the same: the intention adapts towards the joint's angle, and the
// joint stops short of the minimum-jerk target. Damping control: at the experiment's γ the
// adaptive law is too slow to reach the target in 12 s (docs/wrist_experiment.md §6).
TEST(AdaptingHumanTest, OnTheWristTheJointStopsShortOfTheTargetAsTheHumanGivesIn) {
  double previous_end = 1e9;
  for (double rate : {0.0, 1.0}) {
    SCOPED_TRACE(rate);
    WristConfig c;
    c.loop.law = "impedance";
    c.loop.human.adaptation_rate = rate;
    const study::RunResult r = study::RunLoop(rigs::WristRig(), c);
    ASSERT_TRUE(r.status.ok()) << r.status.message;
    if (rate == 0.0) {
      EXPECT_NEAR(r.final_position, c.target_angle, 0.05);
    }
    EXPECT_LT(r.final_position, previous_end - 0.01);
    previous_end = r.final_position;
  }
}

}  // namespace
}  // namespace forcesync::diagrams
