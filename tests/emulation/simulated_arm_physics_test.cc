#include "emulation/simulated_arm_physics.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>

#include "plants/two_link_arm_model.h"

namespace forcesync::emulation {
namespace {

using devices::DriveDemand;

constexpr double kMs = 1e-3;

// Both nodes step their joints by `steps` × 1 ms under their demands, node 1 first (as the rig
// emulator's pass does).
void StepBoth(SimulatedArmPhysics& arm, const DriveDemand& d1, const DriveDemand& d2, int steps) {
  for (int k = 0; k < steps; ++k) {
    arm.joint(0).Step(d1, kMs);
    arm.joint(1).Step(d2, kMs);
  }
}

TEST(SimulatedArmPhysicsTest, TheArmRestsAtItsStartPoseUntilStarted) {
  const ArmEmulatorConfig config;
  SimulatedArmPhysics arm(config);
  EXPECT_EQ(arm.joints(), 2);
  StepBoth(arm, {DriveDemand::Kind::kCurrent, 3.0}, {DriveDemand::Kind::kCurrent, 3.0}, 20);
  EXPECT_EQ(arm.time(), 0.0);
  EXPECT_EQ(arm.joint(0).Measure().position_rad, config.arm.arm.initial_q[0]);
  EXPECT_EQ(arm.joint(1).Measure().position_rad, config.arm.arm.initial_q[1]);
  EXPECT_NEAR(arm.state().tip.x(), config.arm.StartPosition(), 1e-12);
  EXPECT_EQ(arm.state().demand[0].kind, DriveDemand::Kind::kCurrent);
  EXPECT_THROW(arm.joint(2), std::out_of_range);
  EXPECT_THROW(arm.joint(0).Step({}, 0.0), std::invalid_argument);
}

// The world moves once both joints have been stepped over an interval.
TEST(SimulatedArmPhysicsTest, TheWorldAdvancesWhenBothJointsHaveStepped) {
  SimulatedArmPhysics arm{ArmEmulatorConfig{}};
  arm.Start();
  arm.joint(0).Step({}, kMs);
  EXPECT_EQ(arm.time(), 0.0);
  arm.joint(1).Step({}, kMs);
  EXPECT_NEAR(arm.time(), kMs, 1e-15);
  arm.joint(1).Step({}, 0.5 * kMs);
  EXPECT_NEAR(arm.time(), kMs, 1e-15);
  arm.joint(0).Step({}, kMs);  // joint 1 is behind: the world goes as far as it
  EXPECT_NEAR(arm.time(), 1.5 * kMs, 1e-15);
  EXPECT_TRUE(arm.status().ok());
}

// Current mode: node 1's current i drives joint 1 with τ = η N k_t i (clamped at the current
// limit), node 1 measures it. Against a run without it, the extra motion over the first t = 50
// ms is ½ M⁻¹(q0) (τ, 0) t² to first order (the regulator takes the setpoint at its first tick, 1
// ms in: t = 49 ms; M changes by < 5 % over the move): 10 % tolerance.
TEST(SimulatedArmPhysicsTest, ACurrentOnNode1DrivesJoint1) {
  const ArmEmulatorConfig config;
  SimulatedArmPhysics pushed(config), free(config);
  pushed.Start();
  free.Start();
  const double i = 1.0;
  StepBoth(pushed, {DriveDemand::Kind::kCurrent, i}, {DriveDemand::Kind::kCurrent, 0.0}, 50);
  StepBoth(free, {DriveDemand::Kind::kCurrent, 0.0}, {DriveDemand::Kind::kCurrent, 0.0}, 50);
  EXPECT_DOUBLE_EQ(pushed.joint(0).Measure().current_a, i);
  EXPECT_EQ(pushed.joint(1).Measure().current_a, 0.0);
  const plants::TwoLinkArmModel model(config.arm.arm.parameters);
  const Eigen::Vector2d qdd = model.MassMatrix(config.arm.arm.initial_q).inverse() *
                              Eigen::Vector2d(config.joints[0].TorquePerAmpere() * i, 0.0);
  const double t = 0.049;
  const Eigen::Vector2d expected = 0.5 * qdd * t * t;
  const Eigen::Vector2d moved = pushed.state().q - free.state().q;
  EXPECT_NEAR(moved[0], expected[0], 0.1 * std::abs(expected[0]));
  EXPECT_NEAR(moved[1], expected[1], 0.1 * std::abs(expected[1]));

  // Beyond the limit the current is clamped.
  StepBoth(pushed, {DriveDemand::Kind::kCurrent, 100.0}, {DriveDemand::Kind::kCurrent, -100.0}, 2);
  EXPECT_DOUBLE_EQ(pushed.joint(0).Measure().current_a, config.joints[0].current_limit);
  EXPECT_DOUBLE_EQ(pushed.joint(1).Measure().current_a, -config.joints[1].current_limit);
}

// Position mode through each node's regulator: both joints held at the start pose against the
// hand's push towards x_h = 0.25 m (f ≈ −k_h · 0.05 m) to within 0.01 rad after 1 s.
TEST(SimulatedArmPhysicsTest, PositionModeHoldsThePoseAgainstTheHand) {
  const ArmEmulatorConfig config;
  SimulatedArmPhysics arm(config);
  arm.Start();
  const Eigen::Vector2d q0 = config.arm.arm.initial_q;
  StepBoth(arm, {DriveDemand::Kind::kPosition, q0[0]}, {DriveDemand::Kind::kPosition, q0[1]}, 1000);
  EXPECT_NEAR(arm.state().q[0], q0[0], 0.01);
  EXPECT_NEAR(arm.state().q[1], q0[1], 0.01);
  EXPECT_LT(arm.state().force, -0.1);  // the hand pulls towards the intention
}

// The box reads the hand's push F = (−f, 0) in the task frame; in the last link's frame (the
// default) rotated by −(q1 + q2), so that R(q1 + q2) F_sensor = (−f, 0).
TEST(SimulatedArmPhysicsTest, TheSensorReadsTheHandsForceInItsFrame) {
  ArmEmulatorConfig config;
  for (const ArmSensorFrame frame : {ArmSensorFrame::kLink2, ArmSensorFrame::kTask}) {
    config.frame = frame;
    SimulatedArmPhysics arm(config);
    arm.Start();
    StepBoth(arm, {}, {}, 200);  // power off: the hand moves the arm
    const double f = arm.state().force;
    ASSERT_GT(std::abs(f), 0.01);
    const hardware::netft::NetFtWrench w = arm.SensorWrench();
    const double a = frame == ArmSensorFrame::kLink2 ? arm.state().q.sum() : 0.0;
    const double fx = std::cos(a) * w.force_N[0] - std::sin(a) * w.force_N[1];
    const double fy = std::sin(a) * w.force_N[0] + std::cos(a) * w.force_N[1];
    EXPECT_NEAR(fx, -f, 1e-12);
    EXPECT_NEAR(fy, 0.0, 1e-12);
    EXPECT_EQ(w.force_N[2], 0.0);
    EXPECT_EQ(w.torque_Nm, (std::array<double, 3>{0, 0, 0}));
  }
}

}  // namespace
}  // namespace forcesync::emulation
