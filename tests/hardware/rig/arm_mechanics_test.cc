// ArmMechanics: Check() builds the arm's sample from the joints' (the hand by the forward
// kinematics of their angles) and its supervisor names the joint or the hand that breached;
// Trip() latches a cause once; the tare bias is told as the force along x at the hand; and the
// constructor refuses joints in two modes or a bad sensor mounting, listing every problem.

#include "hardware/rig/arm_mechanics.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

#include "plants/two_link_arm_model.h"

namespace forcesync::hardware::rig {
namespace {

using safety::SafetyFaultCause;
using ::testing::HasSubstr;
constexpr double kT = 1e-3;
constexpr double kQ1 = -std::numbers::pi / 3.0, kQ2 = 2.0 * std::numbers::pi / 3.0;

epos2::Epos2Config Drive(int node, epos2::Epos2Mode mode = epos2::Epos2Mode::kCurrent) {
  epos2::Epos2Config d;
  d.node_id = static_cast<std::uint8_t>(node);
  d.mode = mode;
  d.units = {.encoder_lines_per_revolution = 500,
             .gear_ratio = 50,
             .invert_direction = false,
             .torque_constant_nm_per_a = 0.0259,
             .gear_efficiency = 0.8};
  return d;
}

safety::SafetyLimits Limits() {
  safety::SafetyLimits l;
  l.angle_min_rad = -3.0;
  l.angle_max_rad = 3.0;
  l.velocity_rad_s = 3.0;
  l.braking_deceleration_rad_s2 = 30.0;
  l.current_a = 8.0;
  l.setpoint_rate = 20000.0;
  return l;
}

safety::WorkspaceLimits Workspace() {
  safety::WorkspaceLimits w;
  w.x_min_m = 0.0;
  w.x_max_m = 0.38;
  w.y_min_m = -0.1;
  w.y_max_m = 0.1;
  w.sensor_age_s = 0.2;
  return w;
}

std::array<RigMechanics::Joint, 2> Joints(epos2::Epos2Mode a = epos2::Epos2Mode::kCurrent,
                                          epos2::Epos2Mode b = epos2::Epos2Mode::kCurrent) {
  return {RigMechanics::Joint{Drive(1, a), Limits()}, RigMechanics::Joint{Drive(2, b), Limits()}};
}

ArmMechanics Arm(const world::SensorToHandMapping& hand = {}) {
  return ArmMechanics(Joints(), world::TwoLinkKinematics{}, hand, Workspace(), kT);
}

std::array<safety::SafetySample, 2> At(double q1, double q2, double v1 = 0, double v2 = 0) {
  std::array<safety::SafetySample, 2> s;
  s[0].angle_rad = q1;
  s[1].angle_rad = q2;
  s[0].velocity_rad_s = v1;
  s[1].velocity_rad_s = v2;
  for (safety::SafetySample& j : s) {
    j.tick = 7;
    j.time_s = 0.007;
  }
  return s;
}

TEST(ArmMechanics, AtTheStartPoseEveryJointMayMove) {
  ArmMechanics arm = Arm();
  EXPECT_TRUE(arm.Check(At(kQ1, kQ2)));
  EXPECT_FALSE(arm.tripped());
  EXPECT_EQ(arm.fault_node_id(), 0);
  EXPECT_EQ(arm.supervisor().checks(), 1u);
  ASSERT_EQ(arm.joints().size(), 2u);
  EXPECT_EQ(arm.joints()[1].drive.node_id, 2);
}

TEST(ArmMechanics, AHandOutsideTheWorkspaceTripsAtTheForwardKinematicsWithNoNode) {
  ArmMechanics arm = Arm();
  // q1 = −π/3 + 0.8: the hand is above y_max = 0.1 m, both joints well inside their limits.
  const double q1 = kQ1 + 0.8;
  const Eigen::Vector2d x =
      plants::TwoLinkArmModel(plants::TwoLinkArmParameters{}).ForwardKinematics({q1, kQ2});
  ASSERT_GT(x[1], 0.1);
  EXPECT_FALSE(arm.Check(At(q1, kQ2)));
  EXPECT_TRUE(arm.tripped());
  EXPECT_EQ(arm.fault().cause, SafetyFaultCause::kWorkspace);
  EXPECT_EQ(arm.fault_node_id(), 0);
  char at[64];
  std::snprintf(at, sizeof at, "the hand is at (%.4f, %.4f) m", x[0], x[1]);
  EXPECT_THAT(arm.fault().message, HasSubstr(at));
  EXPECT_EQ(arm.fault().tick, 7);
  // Latched: the start pose does not clear it.
  EXPECT_FALSE(arm.Check(At(kQ1, kQ2)));
}

// The pre-flight's start check: the hand at the angles read and at the start pose, by the forward
// kinematics, inside the workspace; a start pose that would put it outside is named as such.
TEST(ArmMechanics, TheStartCheckPutsTheHandNowAndAtTheStartPoseInsideTheWorkspace) {
  const ArmMechanics arm = Arm();
  const double here[2] = {kQ1, kQ2};
  const RigMechanics::StartCheck ok = arm.CheckStart(here, here);
  EXPECT_EQ(ok.name, "hand inside the workspace");
  EXPECT_TRUE(ok.ok) << ok.detail;
  EXPECT_NE(ok.detail.find("the hand at (0.2000, "), std::string::npos) << ok.detail;
  // The start pose with joint 1 turned 0.8 rad: the hand at y ≈ 0.14 m, above y_max = 0.1 m.
  const double away[2] = {kQ1 + 0.8, kQ2};
  const RigMechanics::StartCheck start = arm.CheckStart(here, away);
  EXPECT_FALSE(start.ok);
  EXPECT_NE(start.detail.find("would start at"), std::string::npos) << start.detail;
  EXPECT_NE(start.detail.find("arm.q1, arm.q2"), std::string::npos) << start.detail;
  const RigMechanics::StartCheck now = arm.CheckStart(away, here);
  EXPECT_FALSE(now.ok);
  EXPECT_NE(now.detail.find("the hand is at"), std::string::npos) << now.detail;
  EXPECT_THROW(arm.CheckStart(std::span<const double>(here, 1), here), std::invalid_argument);
}

TEST(ArmMechanics, TheHandsVelocityIsTheJacobiansOfTheJoints) {
  ArmMechanics arm = Arm();
  // At rest at (0.2, 0) m the hand is inside; turning joint 1 at 2.9 rad/s moves it along
  // J(q) q̇ = (0, 0.58) m/s, which takes it past y_max = 0.1 m within a tick plus the sensor's
  // age (0.19 s): the breach names where it would be.
  const Eigen::Vector2d v =
      plants::TwoLinkArmModel(plants::TwoLinkArmParameters{}).TipVelocity({kQ1, kQ2}, {2.9, 0.0});
  std::array<safety::SafetySample, 2> s = At(kQ1, kQ2, 2.9, 0.0);
  s[0].sensor_age_s = 0.19;  // the arm's sensor fields come from the first joint's sample
  const double ahead = kT + 0.19;
  const Eigen::Vector2d x1 = Eigen::Vector2d(0.2, 0.0) + v * ahead;
  ASSERT_GT(x1[1], 0.1) << "the case needs the hand to leave along y";
  EXPECT_FALSE(arm.Check(s));
  EXPECT_EQ(arm.fault().cause, SafetyFaultCause::kWorkspace);
  EXPECT_EQ(arm.fault_node_id(), 0);
  char at[64];
  std::snprintf(at, sizeof at, "would be at (%.4f, %.4f) m a tick on", x1[0], x1[1]);
  EXPECT_THAT(arm.fault().message, HasSubstr(at));
}

TEST(ArmMechanics, AJointOverItsVelocityLimitTripsNamingItsNode) {
  ArmMechanics arm = Arm();
  EXPECT_FALSE(arm.Check(At(kQ1, kQ2, 0.0, 3.5)));
  EXPECT_EQ(arm.fault().cause, SafetyFaultCause::kJointVelocity);
  EXPECT_THAT(arm.fault().message, HasSubstr("joint 2 (node 2)"));
  EXPECT_EQ(arm.fault_node_id(), 2);
  EXPECT_EQ(arm.supervisor().fault_joint(), 1);
}

TEST(ArmMechanics, TheSensorsAgeIsTheArmsNotAJoints) {
  ArmMechanics arm = Arm();
  std::array<safety::SafetySample, 2> s = At(kQ1, kQ2);
  s[1].sensor_age_s = 5.0;  // the second joint's sensor fields are not read
  EXPECT_TRUE(arm.Check(s));
  s[0].sensor_age_s = 0.3;  // > limits.sensor_age = 0.2 s
  EXPECT_FALSE(arm.Check(s));
  EXPECT_EQ(arm.fault().cause, SafetyFaultCause::kSensorStale);
  EXPECT_EQ(arm.fault_node_id(), 0);
}

TEST(ArmMechanics, CheckWantsOneSamplePerJoint) {
  ArmMechanics arm = Arm();
  const std::array<safety::SafetySample, 1> one{};
  EXPECT_THROW(arm.Check(one), std::invalid_argument);
}

TEST(ArmMechanics, TripLatchesTheFirstCauseWithItsJointsNode) {
  ArmMechanics arm = Arm();
  arm.Trip(SafetyFaultCause::kDriveEmcy, 12, 0.012, "EMCY 0x8611 following error", 1, 0x8611);
  EXPECT_TRUE(arm.tripped());
  EXPECT_EQ(arm.fault().cause, SafetyFaultCause::kDriveEmcy);
  EXPECT_EQ(arm.fault().tick, 12);
  EXPECT_EQ(arm.fault_node_id(), 2);
  EXPECT_THAT(arm.fault().message, HasSubstr("joint 2 (node 2): EMCY 0x8611"));
  // A second cause does not replace the first.
  arm.Trip(SafetyFaultCause::kRunError, 13, 0.013, "the tick failed");
  EXPECT_EQ(arm.fault().cause, SafetyFaultCause::kDriveEmcy);
  EXPECT_FALSE(arm.Check(At(kQ1, kQ2)));

  ArmMechanics other = Arm();
  other.Trip(SafetyFaultCause::kRunError, 3, 0.003, "the bus refused a frame");
  EXPECT_EQ(other.fault_node_id(), 0);  // the robot's own cause
  EXPECT_STREQ(other.fault().message, "the bus refused a frame");
}

TEST(ArmMechanics, TheTareBiasIsToldAsTheForceAlongXAtTheHand) {
  world::SensorToHandMapping hand;
  hand.in_plane = {world::SensorAxis::kY, world::SensorAxis::kZ};
  hand.mounting_angle_rad = 0.2;
  hand.sign = -1.0;
  const ArmMechanics arm = Arm(hand);
  const netft::NetFtWrench bias{{9.0, 1.5, -0.5}, {0.0, 0.0, 0.4}};
  const double q[2] = {0.3, 0.4};
  double f = 0.0;
  const std::string text = arm.DescribeTareBias(bias, q, &f);
  // f = −(cos φ F_y − sin φ F_z), φ = 0.3 + 0.4 + 0.2.
  const double phi = 0.9;
  const double expected = -(std::cos(phi) * 1.5 - std::sin(phi) * -0.5);
  EXPECT_NEAR(f, expected, 1e-12);
  char want[64];
  std::snprintf(want, sizeof want, "%.4f N along x at the hand", expected);
  EXPECT_EQ(text, want);
}

TEST(ArmMechanics, TheSensorsTorqueIsTzForTheLog) {
  const world::SensorToJointMapping m = Arm().sensor_mapping();
  EXPECT_EQ(m.axis, world::SensorAxis::kZ);
  EXPECT_EQ(m.sign, 1.0);
  EXPECT_EQ(m.lever_arm_m, 0.0);
}

TEST(ArmMechanics, EachJointsDriveTrainIsItsDrivesUnits) {
  const ArmMechanics arm = Arm();
  EXPECT_DOUBLE_EQ(arm.train(0).TorquePerAmpere(), 0.8 * 50 * 0.0259);
  EXPECT_DOUBLE_EQ(arm.train(1).MotorCurrent(1.036), 1.0);
}

std::string Refusal(const std::array<RigMechanics::Joint, 2>& joints,
                    const world::SensorToHandMapping& hand = {},
                    const safety::WorkspaceLimits& workspace = Workspace()) {
  try {
    ArmMechanics arm(joints, world::TwoLinkKinematics{}, hand, workspace, kT);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(ArmMechanics, JointsInTwoModesOrInVelocityModeAreRefused) {
  using M = epos2::Epos2Mode;
  EXPECT_THAT(Refusal(Joints(M::kCurrent, M::kPosition)),
              HasSubstr("ArmMechanics:\n  the joints' drive mode must be current for both"));
  EXPECT_THAT(Refusal(Joints(M::kVelocity, M::kVelocity)), HasSubstr("the joints' drive mode"));
  EXPECT_EQ(Refusal(Joints(M::kPosition, M::kProfilePosition)), "(accepted)");
  EXPECT_EQ(Refusal(Joints(M::kPosition, M::kPosition)), "(accepted)");
}

TEST(ArmMechanics, ABadMountingAndABadDriveTrainAreListedTogether) {
  world::SensorToHandMapping hand;
  hand.sign = 0.0;
  std::array<RigMechanics::Joint, 2> joints =
      Joints(epos2::Epos2Mode::kCurrent, epos2::Epos2Mode::kPosition);
  joints[1].drive.units.gear_efficiency = 1.2;
  const std::string text = Refusal(joints, hand);
  EXPECT_THAT(text, HasSubstr("the joints' drive mode"));
  EXPECT_THAT(text, HasSubstr("sensor_to_hand.sign = 0 is not allowed"));
  EXPECT_THAT(text, HasSubstr("joint2.epos2.efficiency"));
  hand = {};
  hand.in_plane = {world::SensorAxis::kX, world::SensorAxis::kX};
  EXPECT_THAT(Refusal(Joints(), hand), HasSubstr("sensor_to_hand.in_plane = xx"));
}

TEST(ArmMechanics, TheSupervisorsRefusalsComeThrough) {
  std::array<RigMechanics::Joint, 2> joints = Joints();
  joints[1].drive.node_id = 1;
  EXPECT_THAT(Refusal(joints), HasSubstr("joint 2: node id 1 is joint 1's too"));
  safety::WorkspaceLimits w = Workspace();
  w.x_min_m = 0.5;
  EXPECT_THAT(Refusal(Joints(), {}, w), HasSubstr("workspace.x_min = "));
}

}  // namespace
}  // namespace forcesync::hardware::rig
