#include "hardware/world/sensor_to_hand_mapping.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

// The Net F/T at the arm's hand (issue 17): the force it measures in its own frame, turned into
// the base frame through the joint angles and the mounting, and into the paper's f.

namespace forcesync::hardware::world {
namespace {

netft::NetFtWrench Force(double fx, double fy, double fz) {
  netft::NetFtWrench w;
  w.force_N = {fx, fy, fz};
  w.torque_Nm = {0.7, -0.2, 0.4};  // no torque enters the task force
  return w;
}

TEST(SensorToHandMappingTest, AlongTheStretchedArmTheSensorsXIsTheBasesX) {
  const SensorToHandMapping m;  // in-plane x, y; mounted along the last link; f = −F_x
  // The human pushes the hand towards −x with 3 N: the sensor measures F_x = −3 N, and the robot
  // pushes the human with f = +3 N along x (the human applies −f).
  EXPECT_DOUBLE_EQ(InteractionForceAlongX(m, 0.0, 0.0, Force(-3, 0, 5)), 3.0);
  const auto base = HandForceInBaseFrame(m, 0.0, 0.0, Force(-3, 1.5, 5));
  EXPECT_DOUBLE_EQ(base[0], -3.0);
  EXPECT_DOUBLE_EQ(base[1], 1.5);
}

TEST(SensorToHandMappingTest, TheLinksAnglesAndTheMountingRotateTheSensorsFrame) {
  const SensorToHandMapping m;
  // q1 = 90°: the last link, and the sensor's x, point along the base's y.
  const auto up = HandForceInBaseFrame(m, M_PI / 2, 0.0, Force(2, 0, 0));
  EXPECT_NEAR(up[0], 0.0, 1e-15);
  EXPECT_NEAR(up[1], 2.0, 1e-15);
  EXPECT_NEAR(InteractionForceAlongX(m, M_PI / 2, 0.0, Force(2, 0, 0)), 0.0, 1e-15);
  // q1 + q2 + mounting = 0: the sensor's frame is the base's, whatever the elbow does.
  SensorToHandMapping mounted;
  mounted.mounting_angle_rad = -0.8;
  const auto same = HandForceInBaseFrame(mounted, 0.3, 0.5, Force(1.25, -0.5, 9));
  EXPECT_NEAR(same[0], 1.25, 1e-15);
  EXPECT_NEAR(same[1], -0.5, 1e-15);
  // 30° in all: F = (1, 0) in the sensor's frame is (cos 30°, sin 30°) in the base's.
  const auto thirty = HandForceInBaseFrame(m, 0.2, M_PI / 6 - 0.2, Force(1, 0, 0));
  EXPECT_NEAR(thirty[0], std::cos(M_PI / 6), 1e-15);
  EXPECT_NEAR(thirty[1], 0.5, 1e-15);
}

TEST(SensorToHandMappingTest, TheInPlaneAxesAndTheSignChooseTheComponents) {
  SensorToHandMapping m;
  m.in_plane = {SensorAxis::kY, SensorAxis::kZ};
  m.sign = 1.0;
  const auto base = HandForceInBaseFrame(m, 0.0, 0.0, Force(7, 2, -1));
  EXPECT_DOUBLE_EQ(base[0], 2.0);
  EXPECT_DOUBLE_EQ(base[1], -1.0);
  EXPECT_DOUBLE_EQ(InteractionForceAlongX(m, 0.0, 0.0, Force(7, 2, -1)), 2.0);
}

TEST(SensorToHandMappingTest, EveryBadSettingIsNamed) {
  EXPECT_TRUE(Problems(SensorToHandMapping{}).empty());
  SensorToHandMapping m;
  m.in_plane = {SensorAxis::kZ, SensorAxis::kZ};
  m.mounting_angle_rad = std::numeric_limits<double>::quiet_NaN();
  m.sign = 0.5;
  const std::vector<std::string> p = Problems(m, "sensor_to_hand.");
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(p[0],
            "sensor_to_hand.in_plane = zz is not allowed: two different axes of the sensor's "
            "frame (xy, yz, zx, …)");
  EXPECT_EQ(p[1], "sensor_to_hand.mounting_angle = nan is not allowed: finite [rad]");
  EXPECT_EQ(p[2], "sensor_to_hand.sign = 0.5 is not allowed: +1 or -1");
}

}  // namespace
}  // namespace forcesync::hardware::world
