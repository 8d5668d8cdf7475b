#include "hardware/safety/arm_safety_supervisor.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <string>

#include "tests/support/counting_allocator.h"

// The arm's safety supervisor (issue 17): each joint's checks and the arm's own (the sensor at
// the hand, the workspace, the contact force, the deadlines); any breach latches one fault for the
// whole arm and names the joint (its node) that breached, or none.

namespace forcesync::hardware::safety {
namespace {

constexpr double kT = 1e-3;

SafetyLimits JointLimits() {
  SafetyLimits l;
  l.angle_min_rad = -1.5;
  l.angle_max_rad = 1.5;
  l.velocity_rad_s = 2.0;
  l.braking_deceleration_rad_s2 = 20.0;
  l.current_a = 4.0;
  l.setpoint_rate = 400.0;  // A/s: 0.4 A per tick
  l.drive_feedback_age_s = 0.02;
  return l;
}

WorkspaceLimits Workspace() {
  WorkspaceLimits w;
  w.x_min_m = 0.1;
  w.x_max_m = 0.6;
  w.y_min_m = -0.3;
  w.y_max_m = 0.4;
  w.sensor_age_s = 0.005;
  return w;
}

ArmSafetySupervisor MakeArm() {
  return ArmSafetySupervisor(
      {{1, JointLimits(), SetpointKind::kCurrent}, {2, JointLimits(), SetpointKind::kCurrent}},
      Workspace(), kT);
}

SafetySample GoodJoint() {
  SafetySample s;
  s.setpoint = 0.2;
  s.angle_rad = 0.3;
  s.velocity_rad_s = 0.1;
  s.current_a = 0.2;
  s.drive_feedback_age_s = 0.001;
  s.drive_state = "operation enabled";
  // What the arm does not read from a joint: the joint's interaction and sensor fields.
  s.external_torque_nm = 1e9;
  s.contact_force_n = 1e9;
  s.sensor_age_s = 1e9;
  s.consecutive_deadline_misses = 1000;
  return s;
}

class Arm : public ::testing::Test {
 protected:
  Arm() : arm_(MakeArm()) {
    joints_ = {GoodJoint(), GoodJoint()};
    arm_.SetReference(0, 0.2);
    arm_.SetReference(1, 0.2);
  }
  ArmSafetySample Good() {
    ArmSafetySample s;
    s.tick = 42;
    s.time_s = 0.042;
    s.joints = joints_;
    s.hand_x_m = 0.35;
    s.hand_y_m = 0.1;
    s.hand_vx_m_s = 0.05;
    s.contact_force_n = 12.0;
    s.sensor_age_s = 0.001;
    return s;
  }
  // Checks `s`, expects a trip with `cause` of joint `joint` (−1: the arm's); returns the message.
  std::string Trips(const ArmSafetySample& s, SafetyFaultCause cause, int joint) {
    EXPECT_FALSE(arm_.Check(s));
    EXPECT_TRUE(arm_.tripped());
    EXPECT_EQ(arm_.fault().cause, cause)
        << SafetyFaultCauseName(arm_.fault().cause) << ": " << arm_.fault().message;
    EXPECT_EQ(arm_.fault_joint(), joint) << arm_.fault().message;
    EXPECT_EQ(arm_.fault().tick, s.tick);
    return arm_.fault().message;
  }
  ArmSafetySupervisor arm_;
  std::array<SafetySample, 2> joints_;
};

TEST_F(Arm, AGoodTickPassesWhateverTheJointsInteractionFieldsSay) {
  EXPECT_TRUE(arm_.Check(Good()));
  EXPECT_FALSE(arm_.tripped());
  EXPECT_EQ(arm_.fault_node_id(), 0);
  EXPECT_EQ(arm_.checks(), 1u);
}

TEST_F(Arm, EitherNodesDriveFaultStopsTheArmAndNamesTheNode) {
  joints_[1].drive_heartbeat_lost = true;
  const std::string m = Trips(Good(), SafetyFaultCause::kDriveHeartbeatLost, 1);
  EXPECT_EQ(arm_.fault_node_id(), 2);
  EXPECT_NE(m.find("joint 2 (node 2)"), std::string::npos) << m;
  // Latched: a good tick after it is refused too, until Reset().
  joints_[1].drive_heartbeat_lost = false;
  EXPECT_FALSE(arm_.Check(Good()));
  const std::array<double, 2> hold = {0.2, 0.2};
  arm_.Reset(hold);
  EXPECT_TRUE(arm_.Check(Good()));
}

TEST_F(Arm, NodeOnesEmcyAndEachJointsMotionAndCommandAreChecked) {
  joints_[0].drive_emcy_count = 1;
  joints_[0].drive_emcy_code = 0x8611;
  EXPECT_NE(Trips(Good(), SafetyFaultCause::kDriveEmcy, 0).find("node 1"), std::string::npos);
  const std::array<double, 2> hold = {0.2, 0.2};
  arm_.Reset(hold);
  joints_ = {GoodJoint(), GoodJoint()};
  joints_[1].velocity_rad_s = 2.5;
  Trips(Good(), SafetyFaultCause::kJointVelocity, 1);
  arm_.Reset(hold);
  joints_ = {GoodJoint(), GoodJoint()};
  joints_[0].angle_rad = 1.49;  // moving up at 0.1 rad/s: stops inside; at 1 rad/s it does not
  joints_[0].velocity_rad_s = 1.0;
  Trips(Good(), SafetyFaultCause::kJointLimit, 0);
  arm_.Reset(hold);
  joints_ = {GoodJoint(), GoodJoint()};
  joints_[1].setpoint = 4.5;  // A, over the current limit
  Trips(Good(), SafetyFaultCause::kSetpointLimit, 1);
}

TEST_F(Arm, AStaleOrFaultySensorAtTheHandIsTheArmsCause) {
  ArmSafetySample s = Good();
  s.sensor_age_s = 0.006;
  const std::string m = Trips(s, SafetyFaultCause::kSensorStale, -1);
  EXPECT_EQ(arm_.fault_node_id(), 0);
  EXPECT_NE(m.find("0.0060 s old"), std::string::npos) << m;
  const std::array<double, 2> hold = {0.2, 0.2};
  arm_.Reset(hold);
  s = Good();
  s.sensor_condition = SensorCondition::kSaturated;
  s.sensor_status = 0x10000;
  Trips(s, SafetyFaultCause::kSensorSaturated, -1);
}

TEST_F(Arm, TheHandOutsideTheWorkspaceOrLeavingItWithinATick) {
  ArmSafetySample s = Good();
  s.hand_x_m = 0.62;
  EXPECT_NE(Trips(s, SafetyFaultCause::kWorkspace, -1).find("is at (0.6200, 0.1000)"),
            std::string::npos);
  const std::array<double, 2> hold = {0.2, 0.2};
  arm_.Reset(hold);
  // 0.1 mm inside the edge, moving out at 0.5 m/s: 0.5 mm out a tick (and 1 ms of age) later.
  s = Good();
  s.hand_y_m = 0.3999;
  s.hand_vx_m_s = 0.0;
  s.hand_vy_m_s = 0.5;
  EXPECT_NE(Trips(s, SafetyFaultCause::kWorkspace, -1).find("would be at"), std::string::npos);
  arm_.Reset(hold);
  s.hand_vy_m_s = -0.5;  // moving in: fine
  EXPECT_TRUE(arm_.Check(s));
}

TEST_F(Arm, TheContactForceAtTheHandIsIsoTs15066sByDefault) {
  EXPECT_DOUBLE_EQ(arm_.workspace().contact_force_n, 140.0);
  ArmSafetySample s = Good();
  s.contact_force_n = 140.5;
  Trips(s, SafetyFaultCause::kContactForce, -1);
}

TEST_F(Arm, DeadlineMissesAndNonFiniteHandValues) {
  ArmSafetySample s = Good();
  s.consecutive_deadline_misses = 3;
  Trips(s, SafetyFaultCause::kDeadlineMisses, -1);
  const std::array<double, 2> hold = {0.2, 0.2};
  arm_.Reset(hold);
  s = Good();
  s.hand_vx_m_s = std::numeric_limits<double>::quiet_NaN();
  Trips(s, SafetyFaultCause::kNonFinite, -1);
  arm_.Reset(hold);
  joints_[0].current_a = std::numeric_limits<double>::infinity();
  Trips(Good(), SafetyFaultCause::kNonFinite, 0);
}

TEST_F(Arm, TripNamesTheNodeItIsGivenAndKeepsTheFirstCause) {
  arm_.Trip(SafetyFaultCause::kDriveHeartbeatLost, 7, 0.007, "heartbeat not seen for 30 ms", 1);
  arm_.Trip(SafetyFaultCause::kRunError, 8, 0.008, "later");
  EXPECT_EQ(arm_.fault().cause, SafetyFaultCause::kDriveHeartbeatLost);
  EXPECT_EQ(arm_.fault_node_id(), 2);
  EXPECT_STREQ(arm_.fault().message, "joint 2 (node 2): heartbeat not seen for 30 ms");
}

TEST(ArmSafetySupervisorTest, EveryProblemOfTheConfigurationIsNamed) {
  SafetyLimits no_current = JointLimits();
  no_current.current_a = SafetyLimits::kNotSet;
  WorkspaceLimits w = Workspace();
  w.x_min_m = 0.7;  // above x_max
  w.y_max_m = WorkspaceLimits::kNotSet;
  w.sensor_age_s = -1;
  try {
    ArmSafetySupervisor({{1, JointLimits(), SetpointKind::kCurrent},
                         {1, no_current, SetpointKind::kCurrent},
                         {128, JointLimits(), SetpointKind::kPosition}},
                        w, 0.0);
    ADD_FAILURE() << "a bad configuration was taken";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    for (const char* part :
         {"joint 2: node id 1 is joint 1's too", "joint 2: limits.current is missing",
          "joint 3: node id 128 is not allowed: a CANopen node id is 1 to 127",
          "workspace.y_max is missing", "workspace.sensor_age = -1 is not allowed",
          "the tick period = 0"})
      EXPECT_NE(m.find(part), std::string::npos) << part << "\n" << m;
    // The x edges are valid numbers in the wrong order; y's is missing, so no order sentence.
    EXPECT_NE(m.find("workspace.x_min = 0.7 m is not below workspace.x_max = 0.6 m"),
              std::string::npos)
        << m;
    EXPECT_EQ(m.find("workspace.y_min = "), std::string::npos) << m;
  }
  EXPECT_THROW(ArmSafetySupervisor({}, Workspace(), kT), std::invalid_argument);
}

TEST_F(Arm, CheckingTrippingAndResettingAllocateNothing) {
  ArmSafetySample bad = Good();
  bad.hand_x_m = 1.0;
  const std::array<double, 2> hold = {0.2, 0.2};
  long allocations = -1;
  {
    test::AllocationCounter counter;
    for (int i = 0; i < 1000; ++i) arm_.Check(Good());
    arm_.Check(bad);
    arm_.Reset(hold);
    arm_.Trip(SafetyFaultCause::kRunError, 1, 0.001, "a text copied into the fixed message", 0);
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0);
}

}  // namespace
}  // namespace forcesync::hardware::safety
