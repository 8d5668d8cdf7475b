// The ideal joint used behind the emulated drive in tests.

#include "emulation/devices/ideal_joint_physics.h"

#include <gtest/gtest.h>

#include <cmath>

namespace forcesync::emulation::devices {
namespace {

TEST(IdealJointPhysics, PositionDemandIsFollowedThroughAFirstOrderLag) {
  IdealJointPhysics j({.time_constant_s = 0.01, .inertia_kg_m2 = 0.02, .torque_per_amp_nm = 2});
  j.Step({DriveDemand::Kind::kPosition, 1.0}, 0.01);  // one time constant
  EXPECT_NEAR(j.Measure().position_rad, 1 - std::exp(-1.0), 1e-12);
  EXPECT_NEAR(j.Measure().velocity_rad_s, std::exp(-1.0) / 0.01, 1e-9);
  for (int i = 0; i < 100; ++i) j.Step({DriveDemand::Kind::kPosition, 1.0}, 0.001);
  EXPECT_NEAR(j.Measure().position_rad, 1.0, 1e-4);
}

TEST(IdealJointPhysics, CurrentDemandAcceleratesTheInertia) {
  IdealJointPhysics j({.time_constant_s = 0.01, .inertia_kg_m2 = 0.02, .torque_per_amp_nm = 2});
  j.Step({DriveDemand::Kind::kCurrent, 0.5}, 0.1);  // α = 2 · 0.5 / 0.02 = 50 rad/s²
  EXPECT_NEAR(j.Measure().velocity_rad_s, 5.0, 1e-12);
  EXPECT_NEAR(j.Measure().position_rad, 0.25, 1e-12);
  EXPECT_DOUBLE_EQ(j.Measure().current_a, 0.5);
  j.Step({DriveDemand::Kind::kPowerOff, 0}, 0.1);
  EXPECT_DOUBLE_EQ(j.Measure().velocity_rad_s, 0);
  EXPECT_DOUBLE_EQ(j.Measure().current_a, 0);
}

TEST(IdealJointPhysics, VelocityDemandAndItsCurrent) {
  IdealJointPhysics j({.time_constant_s = 0.01, .inertia_kg_m2 = 0.02, .torque_per_amp_nm = 2});
  j.Step({DriveDemand::Kind::kVelocity, 2.0}, 1.0);
  EXPECT_NEAR(j.Measure().velocity_rad_s, 2.0, 1e-9);
  EXPECT_NEAR(j.Measure().position_rad, 2.0 - 2.0 * 0.01, 1e-9);
  EXPECT_THROW(IdealJointPhysics({.time_constant_s = 0}), std::invalid_argument);
}

}  // namespace
}  // namespace forcesync::emulation::devices
