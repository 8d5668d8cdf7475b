#include "hardware/world/joint_drive_train.h"

#include <gtest/gtest.h>

#include <limits>

namespace forcesync::hardware::world {
namespace {

// A maxon EC 45 flat (k_t = 0.0369 N m/A) behind a 50:1 gearhead of 70 % efficiency (the wrist's
// motor model, plants/): 1.2915 N m per ampere at the joint.
JointDriveTrain Ec45() {
  JointDriveTrain t;
  t.gear_ratio = 50;
  t.efficiency = 0.7;
  t.torque_constant_nm_per_a = 0.0369;
  return t;
}

TEST(JointDriveTrainTest, TorqueAndCurrentAreEachOthersInverse) {
  const JointDriveTrain t = Ec45();
  EXPECT_DOUBLE_EQ(t.TorquePerAmpere(), 0.7 * 50 * 0.0369);
  EXPECT_NEAR(t.MotorCurrent(2.583), 2.0, 1e-12);  // 2.583 N m needs 2 A
  EXPECT_NEAR(t.JointTorque(t.MotorCurrent(-1.7)), -1.7, 1e-15);
  JointDriveTrain reversed = t;
  reversed.sign = -1.0;  // the motor mounted the other way round
  EXPECT_NEAR(reversed.MotorCurrent(2.583), -2.0, 1e-12);
  EXPECT_NEAR(reversed.JointTorque(-2.0), 2.583, 1e-12);
}

TEST(JointDriveTrainTest, EveryBadValueIsNamedWithWhatIsAllowed) {
  EXPECT_TRUE(Problems(Ec45()).empty());
  JointDriveTrain t;
  t.gear_ratio = 0;
  t.efficiency = 1.2;
  t.torque_constant_nm_per_a = std::numeric_limits<double>::infinity();
  t.sign = 0;
  const std::vector<std::string> p = Problems(t, "joint1.");
  ASSERT_EQ(p.size(), 4u);
  EXPECT_EQ(p[0],
            "joint1.gear_ratio = 0 is not allowed: motor turns per joint turn, finite and > 0");
  EXPECT_EQ(p[1], "joint1.efficiency = 1.2 is not allowed: in (0, 1]");
  EXPECT_EQ(p[2], "joint1.torque_constant = inf is not allowed: [N m/A], finite and > 0");
  EXPECT_EQ(p[3], "joint1.sign = 0 is not allowed: +1 or -1");
}

}  // namespace
}  // namespace forcesync::hardware::world
