// JointMechanics (the wrist): Check() and Trip() are its SafetySupervisor's, and fault_node_id()
// names the drive's node for the drive's and the joint's causes, 0 for the sensor's, the
// interaction's, the deadlines' and the loop's.

#include "hardware/rig/joint_mechanics.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <stdexcept>

namespace forcesync::hardware::rig {
namespace {

using safety::SafetyFaultCause;
using ::testing::HasSubstr;
constexpr double kT = 1e-3;

epos2::Epos2Config Drive() {
  epos2::Epos2Config d;
  d.node_id = 5;
  d.mode = epos2::Epos2Mode::kPosition;
  return d;
}

safety::SafetyLimits Limits() {
  safety::SafetyLimits l;
  l.angle_min_rad = -0.5;
  l.angle_max_rad = 0.5;
  l.velocity_rad_s = 2.0;
  l.braking_deceleration_rad_s2 = 20.0;
  l.current_a = 5.0;
  l.contact_lever_arm_m = 0.05;  // |τ| ≤ 140 N × 0.05 m = 7 N m
  l.setpoint_rate = 2.0;
  l.sensor_age_s = 0.005;
  return l;
}

world::SensorToJointMapping Mapping() {
  return {world::SensorAxis::kZ, -1.0, 0.05, world::SensorAxis::kX};
}

JointMechanics Wrist() { return JointMechanics(Drive(), Limits(), Mapping(), kT); }

safety::SafetySample Quiet() {
  safety::SafetySample s;
  s.tick = 4;
  s.time_s = 0.004;
  return s;
}

/// The cause and node id after one Check() of `sample`.
std::pair<SafetyFaultCause, int> Breach(const safety::SafetySample& sample) {
  JointMechanics m = Wrist();
  const std::array<safety::SafetySample, 1> s{sample};
  EXPECT_FALSE(m.Check(s));
  return {m.fault().cause, m.fault_node_id()};
}

TEST(JointMechanics, AQuietSamplePassesAndNamesNoNode) {
  JointMechanics m = Wrist();
  const std::array<safety::SafetySample, 1> s{Quiet()};
  EXPECT_TRUE(m.Check(s));
  EXPECT_FALSE(m.tripped());
  EXPECT_EQ(m.fault_node_id(), 0);
  EXPECT_EQ(m.supervisor().checks(), 1u);
  ASSERT_EQ(m.joints().size(), 1u);
  EXPECT_EQ(m.joints()[0].drive.node_id, 5);
  EXPECT_EQ(m.sensor_mapping().lever_arm_m, 0.05);
}

TEST(JointMechanics, TheDrivesAndTheJointsCausesNameTheDrivesNode) {
  safety::SafetySample s = Quiet();
  s.velocity_rad_s = 2.5;
  EXPECT_EQ(Breach(s), std::pair(SafetyFaultCause::kJointVelocity, 5));
  s = Quiet();
  s.angle_rad = 0.6;
  EXPECT_EQ(Breach(s), std::pair(SafetyFaultCause::kJointLimit, 5));
  s = Quiet();
  s.current_a = 6.0;
  EXPECT_EQ(Breach(s), std::pair(SafetyFaultCause::kMotorCurrent, 5));
  s = Quiet();
  s.drive_heartbeat_lost = true;
  EXPECT_EQ(Breach(s), std::pair(SafetyFaultCause::kDriveHeartbeatLost, 5));
  s = Quiet();
  s.drive_operation_enabled = false;
  s.drive_state = "fault";
  EXPECT_EQ(Breach(s), std::pair(SafetyFaultCause::kDriveState, 5));
  s = Quiet();
  s.setpoint = 0.1;                      // 0.1 rad in one tick: 100 rad/s > setpoint_rate = 2 rad/s
  const auto [cause, node] = Breach(s);  // the rate, or the commanded stopping point
  EXPECT_TRUE(cause == SafetyFaultCause::kSetpointRate || cause == SafetyFaultCause::kJointLimit)
      << safety::SafetyFaultCauseName(cause);
  EXPECT_EQ(node, 5);
}

TEST(JointMechanics, TheSensorsTheInteractionsAndTheDeadlinesCausesNameNoNode) {
  safety::SafetySample s = Quiet();
  s.sensor_age_s = 0.01;
  EXPECT_EQ(Breach(s), std::pair(SafetyFaultCause::kSensorStale, 0));
  s = Quiet();
  s.sensor_condition = safety::SensorCondition::kSaturated;
  EXPECT_EQ(Breach(s), std::pair(SafetyFaultCause::kSensorSaturated, 0));
  s = Quiet();
  s.sensor_condition = safety::SensorCondition::kError;
  EXPECT_EQ(Breach(s), std::pair(SafetyFaultCause::kSensorStatus, 0));
  s = Quiet();
  s.external_torque_nm = 8.0;
  EXPECT_EQ(Breach(s), std::pair(SafetyFaultCause::kExternalTorque, 0));
  s = Quiet();
  s.contact_force_n = 150.0;
  EXPECT_EQ(Breach(s), std::pair(SafetyFaultCause::kContactForce, 0));
  s = Quiet();
  s.consecutive_deadline_misses = 3;
  EXPECT_EQ(Breach(s), std::pair(SafetyFaultCause::kDeadlineMisses, 0));
  s = Quiet();
  s.angle_rad = NAN;
  EXPECT_EQ(Breach(s), std::pair(SafetyFaultCause::kNonFinite, 0));
}

TEST(JointMechanics, TripLatchesOnceAndNamesTheNodeByTheCause) {
  JointMechanics m = Wrist();
  m.Trip(SafetyFaultCause::kRunError, 9, 0.009, "the bus refused a frame");
  EXPECT_TRUE(m.tripped());
  EXPECT_EQ(m.fault().cause, SafetyFaultCause::kRunError);
  EXPECT_STREQ(m.fault().message, "the bus refused a frame");
  EXPECT_EQ(m.fault_node_id(), 0);
  m.Trip(SafetyFaultCause::kDriveEmcy, 10, 0.010, "EMCY");  // latched already: ignored
  EXPECT_EQ(m.fault().cause, SafetyFaultCause::kRunError);
  const std::array<safety::SafetySample, 1> s{Quiet()};
  EXPECT_FALSE(m.Check(s));

  JointMechanics emcy = Wrist();
  emcy.Trip(SafetyFaultCause::kDriveEmcy, 2, 0.002, "EMCY 0x8611", 0, 0x8611);
  EXPECT_EQ(emcy.fault_node_id(), 5);
  EXPECT_EQ(emcy.fault().value, 0x8611);
}

TEST(JointMechanics, CheckWantsOneSample) {
  JointMechanics m = Wrist();
  const std::array<safety::SafetySample, 2> two{};
  EXPECT_THROW(m.Check(two), std::invalid_argument);
}

TEST(JointMechanics, TheTareBiasIsToldAsTheTorqueAboutTheJoint) {
  const JointMechanics m = Wrist();
  double tau = 0.0;
  // −(T_z + d F_y) = −(0.25 + 0.05 · 2) N m (sensor_to_joint_mapping_test.cc).
  const std::string text = m.DescribeTareBias({{0.0, 2.0, 1.0}, {0.0, 0.0, 0.25}}, {}, &tau);
  EXPECT_NEAR(tau, -0.35, 1e-12);
  EXPECT_EQ(text, "-0.35000 N m about the joint");
}

TEST(JointMechanics, BadLimitsOrPeriodAreRefused) {
  safety::SafetyLimits l = Limits();
  l.velocity_rad_s = -1.0;
  EXPECT_THROW(JointMechanics(Drive(), l, Mapping(), kT), std::invalid_argument);
  EXPECT_THROW(JointMechanics(Drive(), Limits(), Mapping(), 0.0), std::invalid_argument);
}

// The class comment: "the sensor's mapping to the joint axis (Problems() empty) ...;
// std::invalid_argument otherwise" — at construction, not later when the rig makes its sensor.
TEST(JointMechanics, ABadMappingIsRefused) {
  world::SensorToJointMapping m = Mapping();
  m.sign = 0.0;
  ASSERT_FALSE(world::Problems(m).empty());
  EXPECT_THROW(JointMechanics(Drive(), Limits(), m, kT), std::invalid_argument);
}

}  // namespace
}  // namespace forcesync::hardware::rig
