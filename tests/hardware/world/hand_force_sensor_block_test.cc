// HandForceSensorBlock against the Net F/T box emulator (UDP on 127.0.0.1): the in-plane force the
// sensor measures, tared, turned into the base frame by the joint angles of the joint_state input
// and the sensor's mounting, f = sign · (R(q1 + q2 + mounting) F_sensor)_x, written out by hand
// here; the hand_force, age, status and |F| outputs; and a bad mapping refused, naming it.

#include "hardware/world/hand_force_sensor_block.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "systems/framework/event_executor.h"
#include "tests/support/emulated_arm.h"

namespace forcesync::hardware::world {
namespace {

using ::testing::HasSubstr;
constexpr double kT = 1e-3;
using Clock = std::chrono::steady_clock;

// F = (3, 1, −2) N in the sensor's frame; T for the log only.
const netft::NetFtWrench kWrench{{3.0, 1.0, -2.0}, {0.1, 0.2, 0.3}};

/// Ticks the block until the sensor has a record (at most 2 s), then `n` more.
void Ticks(systems::EventExecutor& executor, JointTorqueSensor& sensor, long* k, long n) {
  Clock::time_point next = Clock::now();
  const Clock::time_point give_up = next + std::chrono::seconds(2);
  for (long i = 0; i < n || (!sensor.reading().has_sample && Clock::now() < give_up); ++i) {
    std::this_thread::sleep_until(next);
    sensor.Update(Clock::now());
    ASSERT_TRUE(executor.Tick(static_cast<double>((*k)++) * kT).ok);
    next += std::chrono::milliseconds(1);
  }
  ASSERT_TRUE(sensor.reading().has_sample);
}

TEST(HandForceSensorBlock, TheForceAlongXIsTheSensorsForceTurnedByTheAnglesOfThisTick) {
  test::EmulatedHandSensor hand(kWrench);
  // The sensor's z then x axes in the arm's plane, the first 0.3 rad from the last link; the
  // handle on the tool side (sign −1).
  SensorToHandMapping mapping;
  mapping.in_plane = {SensorAxis::kZ, SensorAxis::kX};
  mapping.mounting_angle_rad = 0.3;
  mapping.sign = -1.0;
  HandForceSensorBlock block("hand_sensor", hand.sensor(), mapping, kT);
  auto context = block.CreateDefaultContext();
  context->FixInputPort(block.get_joint_state_input(), Eigen::Vector4d(0.4, 0.5, 0.7, -0.2));
  systems::EventExecutor executor(context.get());
  long k = 0;
  Ticks(executor, hand.sensor(), &k, 20);

  // φ = 0.4 + 0.5 + 0.3 = 1.2 rad; F_a = F_z = −2 N, F_b = F_x = 3 N.
  auto expect_at = [&](double phi, double fa, double fb, double magnitude) {
    const double bx = std::cos(phi) * fa - std::sin(phi) * fb;
    const double by = std::sin(phi) * fa + std::cos(phi) * fb;
    const Eigen::Vector2d base = context->GetOutput(block.get_hand_force_output());
    EXPECT_NEAR(base[0], bx, 1e-5);
    EXPECT_NEAR(base[1], by, 1e-5);
    EXPECT_NEAR(context->GetOutput(block.get_interaction_force_output()), -bx, 1e-5);
    EXPECT_NEAR(context->GetOutput(block.get_contact_force_output()), magnitude, 1e-5);
  };
  expect_at(1.2, -2.0, 3.0, std::sqrt(14.0));
  EXPECT_EQ(context->GetOutput(block.get_sensor_status_output()), 0.0);
  const double age = context->GetOutput(block.get_sensor_age_output());
  EXPECT_GE(age, 0.0);
  EXPECT_LT(age, 1.0);  // streaming at 1 kHz (generous for a loaded machine)

  // Other angles in the input: the next tick's force follows them (the velocities do not count).
  context->FixInputPort(block.get_joint_state_input(), Eigen::Vector4d(-1.0, 2.5, 0.0, 0.0));
  Ticks(executor, hand.sensor(), &k, 1);
  expect_at(1.8, -2.0, 3.0, std::sqrt(14.0));

  // The tare is subtracted before the rotation: F − bias = (2, 1, −1) N.
  hand.sensor().SetBias({{1.0, 0.0, -1.0}, {0.0, 0.0, 0.0}});
  Ticks(executor, hand.sensor(), &k, 5);
  expect_at(1.8, -1.0, 2.0, std::sqrt(6.0));
}

TEST(HandForceSensorBlock, TheSignTurnsTheForceTheSensorMeasuresIntoThePapersF) {
  test::EmulatedHandSensor hand(kWrench);
  SensorToHandMapping minus, plus;  // x, y in the plane, along the last link
  minus.sign = -1.0;
  plus.sign = 1.0;
  HandForceSensorBlock a("a", hand.sensor(), minus, kT);
  HandForceSensorBlock b("b", hand.sensor(), plus, kT);
  auto ca = a.CreateDefaultContext();
  auto cb = b.CreateDefaultContext();
  // q1 + q2 = 0: the sensor's x is the base's x, F_base = (3, 1) N.
  ca->FixInputPort(a.get_joint_state_input(), Eigen::Vector4d(0.6, -0.6, 0, 0));
  cb->FixInputPort(b.get_joint_state_input(), Eigen::Vector4d(0.6, -0.6, 0, 0));
  systems::EventExecutor ea(ca.get()), eb(cb.get());
  long k = 0;
  Ticks(ea, hand.sensor(), &k, 5);
  for (long i = 0; i < k; ++i) ASSERT_TRUE(eb.Tick(static_cast<double>(i) * kT).ok);
  EXPECT_NEAR(ca->GetOutput(a.get_interaction_force_output()), -3.0, 1e-5);
  EXPECT_NEAR(cb->GetOutput(b.get_interaction_force_output()), 3.0, 1e-5);
  EXPECT_NEAR(ca->GetOutput(a.get_hand_force_output())[1], 1.0, 1e-5);
}

TEST(HandForceSensorBlock, ASaturatedSensorsStatusIsPassedOn) {
  test::EmulatedHandSensor hand(kWrench);
  HandForceSensorBlock block("hand_sensor", hand.sensor(), SensorToHandMapping{}, kT);
  auto context = block.CreateDefaultContext();
  context->FixInputPort(block.get_joint_state_input(), Eigen::Vector4d::Zero());
  systems::EventExecutor executor(context.get());
  long k = 0;
  Ticks(executor, hand.sensor(), &k, 5);
  EXPECT_EQ(context->GetOutput(block.get_sensor_status_output()), 0.0);
  emulation::devices::NetFtBoxEmulator::Faults f;
  f.saturate = true;
  hand.box().SetFaults(f);
  Ticks(executor, hand.sensor(), &k, 100);
  EXPECT_EQ(context->GetOutput(block.get_sensor_status_output()), static_cast<double>(0x80020000u));
}

std::string Refusal(const JointTorqueSensor& sensor, const SensorToHandMapping& m,
                    double period = kT) {
  try {
    HandForceSensorBlock block("hand_sensor", sensor, m, period);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(HandForceSensorBlock, ABadMappingOrPeriodIsRefusedNamingIt) {
  test::EmulatedHandSensor hand(kWrench);
  SensorToHandMapping m;
  EXPECT_EQ(Refusal(hand.sensor(), m), "(accepted)");
  m.in_plane = {SensorAxis::kY, SensorAxis::kY};
  std::string text = Refusal(hand.sensor(), m);
  EXPECT_THAT(text, HasSubstr("HandForceSensorBlock 'hand_sensor':"));
  EXPECT_THAT(text, HasSubstr("sensor_to_hand.in_plane = yy"));
  m = SensorToHandMapping{};
  m.sign = 0.5;
  EXPECT_THAT(Refusal(hand.sensor(), m), HasSubstr("sensor_to_hand.sign = 0.5 is not allowed"));
  m = SensorToHandMapping{};
  m.mounting_angle_rad = std::nan("");
  EXPECT_THAT(Refusal(hand.sensor(), m), HasSubstr("sensor_to_hand.mounting_angle"));
  // Every problem at once.
  m.sign = 2.0;
  text = Refusal(hand.sensor(), m);
  EXPECT_THAT(text, HasSubstr("sensor_to_hand.mounting_angle"));
  EXPECT_THAT(text, HasSubstr("sensor_to_hand.sign"));
  EXPECT_THAT(Refusal(hand.sensor(), SensorToHandMapping{}, 0.0), HasSubstr("period"));
}

}  // namespace
}  // namespace forcesync::hardware::world
