#include "emulation/simulated_wrist_physics.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "diagrams/wrist_config.h"
#include "diagrams/wrist_world.h"
#include "rigs/wrist_rig.h"
#include "study/loop_run.h"
#include "tests/support/counting_allocator.h"

namespace forcesync::emulation {
namespace {

const rigs::WristRig kWrist;

using devices::DriveDemand;
using diagrams::WristConfig;

DriveDemand::Kind KindOf(hardware::epos2::Epos2Mode mode) {
  switch (mode) {
    case hardware::epos2::Epos2Mode::kPosition:
      return DriveDemand::Kind::kPosition;
    case hardware::epos2::Epos2Mode::kVelocity:
      return DriveDemand::Kind::kVelocity;
    case hardware::epos2::Epos2Mode::kCurrent:
      return DriveDemand::Kind::kCurrent;
    case hardware::epos2::Epos2Mode::kProfilePosition:  // not a mode of the wrist's controller
      break;
  }
  return DriveDemand::Kind::kPowerOff;
}

struct ReplayError {
  double angle = 0, velocity = 0, current = 0, torque = 0;
};

// Runs `simulate --rig wrist`'s closed loop (study::RunLoop), then feeds the drive setpoints it
// logged, tick by tick, to SimulatedWristPhysics as the demand of its drive mode, and compares the
// joint's motion row by row. Rows are at the controller's ticks (log period = controller period):
// row k holds the setpoint the controller computed at t_k, which the world's regulator reads at
// t_k, and the state at t_k.
ReplayError Replay(const WristConfig& config) {
  const study::RunResult run = study::RunLoop(kWrist, config);
  EXPECT_TRUE(run.status.ok()) << run.status.message;
  const systems::Logger& log = *run.trajectory;
  const std::vector<double> t = log.Column("t"), theta = log.Column("theta"),
                            rate = log.Column("thetadot"), current = log.Column("current"),
                            tau = log.Column("tau"), setpoint = log.Column("setpoint");
  SimulatedWristPhysics physics(config);
  physics.Start();
  ReplayError e;
  const DriveDemand::Kind kind = KindOf(config.drive_mode);
  for (std::size_t k = 0; k + 1 < t.size(); ++k) {
    physics.Step({kind, setpoint[k]}, config.loop.controller_period);
    const auto& s = physics.state();
    EXPECT_NEAR(s.time, t[k + 1], 1e-12);
    e.angle = std::max(e.angle, std::abs(s.angle - theta[k + 1]));
    e.velocity = std::max(e.velocity, std::abs(s.angular_velocity - rate[k + 1]));
    e.current = std::max(e.current, std::abs(s.motor_current - current[k + 1]));
    e.torque = std::max(e.torque, std::abs(s.true_torque - tau[k + 1]));
  }
  EXPECT_TRUE(physics.status().ok()) << physics.status().message;
  std::printf(
      "[ figures  ] %s mode, %zu ticks: max |dtheta| %.3g rad, |dthetadot| %.3g rad/s, "
      "|di| %.3g A, |dtau| %.3g N m\n",
      std::string(hardware::epos2::Epos2ModeKey(config.drive_mode)).c_str(), t.size(), e.angle,
      e.velocity, e.current, e.torque);
  return e;
}

// The same demand gives the same joint motion as `simulate --rig wrist`. Both integrate the same
// blocks with rk4 at the same steps between the same events; the only difference is where the
// step ends fall: the physics sums its steps (t += dt), the loop computes k·dt, so the events of a
// tick can be reached through a last rk4 step a few ulps long. That moves the zero-order holds by
// ~1e-15 s, i.e. changes the state by ~|ẋ|·1e-15 (≲ 1e-12 for currents changing at 1e3 A/s):
// bounds of 1e-9 leave three orders of magnitude.
void ExpectSameMotion(const ReplayError& e) {
  EXPECT_LT(e.angle, 1e-9);
  EXPECT_LT(e.velocity, 1e-9);
  EXPECT_LT(e.current, 1e-9);
  EXPECT_LT(e.torque, 1e-9);
}

TEST(SimulatedWristPhysicsTest, PositionDemandsMoveTheJointAsSimulateRigWrist) {
  WristConfig config;  // point to point, adaptive, position mode: 12 s
  ExpectSameMotion(Replay(config));
}

TEST(SimulatedWristPhysicsTest, PositionDemandsWithADriveLatencyToo) {
  WristConfig config;
  config.SetValue("scenario", "periodic");
  config.SetValue("controller", "impedance");
  config.loop.duration = 3.0;
  config.motion_regulator.offset = 0.4e-3;  // drive.latency: the regulator's phase
  ExpectSameMotion(Replay(config));
}

TEST(SimulatedWristPhysicsTest, VelocityDemandsMoveTheJointAsSimulateRigWrist) {
  WristConfig config;
  config.drive_mode = hardware::epos2::Epos2Mode::kVelocity;
  config.loop.duration = 4.0;
  ExpectSameMotion(Replay(config));
}

// In the loop the current setpoint is sampled by the 1 kHz regulator; here it goes straight to
// the current regulator. A demand held over each tick is the same signal either way.
TEST(SimulatedWristPhysicsTest, CurrentDemandsMoveTheJointAsSimulateRigWrist) {
  WristConfig config;
  config.drive_mode = hardware::epos2::Epos2Mode::kCurrent;
  config.loop.duration = 4.0;
  ExpectSameMotion(Replay(config));
}

// Steps of any length (an emulator's poll intervals) give the motion of 1 ms steps up to rk4's
// truncation: the steps of 0.3 and 0.7 ms end inside the 50 µs grid, i.e. take partial rk4 steps.
// rk4's local error is O(h⁵); the default 50 µs steps already agree with CVODE at rtol 1e-8 to
// 5e-9 N m (docs/wrist_experiment.md §8), so 1e-6 rad / 1e-5 N m is a safe bound.
TEST(SimulatedWristPhysicsTest, StepsOfAnyLengthGiveTheSameMotion) {
  WristConfig config;
  config.loop.duration = 3.0;
  const study::RunResult run = study::RunLoop(kWrist, config);
  const std::vector<double> setpoint = run.trajectory->Column("setpoint");
  const std::vector<double> theta = run.trajectory->Column("theta");
  const std::vector<double> tau = run.trajectory->Column("tau");
  SimulatedWristPhysics physics(config);
  physics.Start();
  double max_angle = 0, max_torque = 0;
  for (std::size_t k = 0; k + 1 < setpoint.size(); ++k) {
    physics.Step({DriveDemand::Kind::kPosition, setpoint[k]}, 0.3e-3);
    physics.Step({DriveDemand::Kind::kPosition, setpoint[k]}, 0.7e-3);
    max_angle = std::max(max_angle, std::abs(physics.state().angle - theta[k + 1]));
    max_torque = std::max(max_torque, std::abs(physics.state().true_torque - tau[k + 1]));
  }
  std::printf("[ figures  ] 0.3 + 0.7 ms steps: max |dtheta| %.3g rad, |dtau| %.3g N m\n",
              max_angle, max_torque);
  EXPECT_LT(max_angle, 1e-6);
  EXPECT_LT(max_torque, 1e-5);
}

// Power off: no current, and the hand moves a free joint to where J θ̈ + b θ̇ = −τ comes to rest:
// τ = 0, i.e. k_h (θ − θ_h) = k1 θ / (1 + θ²) (δ at rest).
TEST(SimulatedWristPhysicsTest, PowerOffLeavesTheJointToTheHand) {
  const WristConfig config;  // intention 0 → 25° over [0, 2 s]
  SimulatedWristPhysics physics(config);
  physics.Start();
  double max_current = 0;
  for (int k = 0; k < 12000; ++k) {
    physics.Step({DriveDemand::Kind::kPowerOff, 123.0}, 1e-3);
    max_current = std::max(max_current, std::abs(physics.state().motor_current));
  }
  const auto& s = physics.state();
  // The current loop holds i at 0 against the back-EMF ramp k_t N θ̈ (≲ 15 V/s): its error is
  // that ramp over K_i,c = 3839 V/(A s), a few mA.
  EXPECT_LT(max_current, 0.02);
  EXPECT_EQ(s.current_demand, 0.0);
  const double theta_h = config.target_angle;
  const double rest =
      theta_h + (config.loop.human.k1 / config.loop.human.k_h) * s.angle / (1 + s.angle * s.angle);
  EXPECT_NEAR(s.angle, rest, 1e-4);
  EXPECT_NEAR(s.intention, theta_h, 1e-12);
  EXPECT_NEAR(s.true_torque, 0.0, 1e-3);
}

// Switching the kind restarts the regulator: after a long power-off the first position tick
// demands K_p (θ_d − θ) only — no integral wound up, no derivative or feed-forward of a jump.
TEST(SimulatedWristPhysicsTest, EnablingStartsTheRegulatorAfresh) {
  WristConfig config;
  config.target_angle = 0.0;  // the hand holds still at 0
  SimulatedWristPhysics physics(config);
  physics.Start();
  for (int k = 0; k < 500; ++k) physics.Step({DriveDemand::Kind::kPowerOff, 0.0}, 1e-3);
  const double theta = physics.state().angle;
  physics.Step({DriveDemand::Kind::kPosition, theta + 0.01}, 1e-4);  // the tick at 0.5 s
  EXPECT_NEAR(physics.state().current_demand, config.motion_regulator.position_kp * 0.01, 1e-9);
}

TEST(SimulatedWristPhysicsTest, BeforeStartTheWorldWaits) {
  const WristConfig config;
  SimulatedWristPhysics physics(config);
  EXPECT_FALSE(physics.started());
  for (int k = 0; k < 100; ++k) physics.Step({DriveDemand::Kind::kPosition, 0.3}, 1e-3);
  EXPECT_EQ(physics.state().time, 0.0);
  EXPECT_EQ(physics.Measure().position_rad, config.StartPosition());
  EXPECT_EQ(physics.Measure().velocity_rad_s, 0.0);
  EXPECT_EQ(physics.state().demand.kind, DriveDemand::Kind::kPosition);  // recorded
  physics.Start();
  physics.Step({DriveDemand::Kind::kPosition, 0.0}, 2e-3);
  EXPECT_NEAR(physics.state().time, 2e-3, 1e-15);
}

// The sensor model samples τ at the controller's ticks and holds it; a step ends with the tick at
// its end pending, so after the step to t the sensor shows the sample of the tick at t − 1 ms: the
// true torque of the step before, plus the bias.
TEST(SimulatedWristPhysicsTest, TheSensorTorqueIsTheWorldsSensorModel) {
  WristConfig config;
  config.loop.sensor.bias = 0.05;
  SimulatedWristPhysics physics(config);
  physics.Start();
  double previous_true_torque = 0.0;
  for (int k = 0; k < 1000; ++k) {
    previous_true_torque = physics.state().true_torque;
    physics.Step({DriveDemand::Kind::kPosition, 0.0}, 1e-3);
  }
  const auto& s = physics.state();
  EXPECT_NE(s.true_torque, 0.0);  // the hand pulls towards its intention
  EXPECT_NE(s.true_torque, previous_true_torque);
  EXPECT_NEAR(s.sensor_torque, previous_true_torque + 0.05, 1e-12);
}

TEST(SimulatedWristPhysicsTest, RefusesBadStepsAndConfigs) {
  const WristConfig config;
  SimulatedWristPhysics physics(config);
  physics.Start();
  EXPECT_THROW(physics.Step({DriveDemand::Kind::kPosition, 0.0}, 0.0), std::invalid_argument);
  EXPECT_THROW(physics.Step({DriveDemand::Kind::kPosition, 0.0}, -1e-3), std::invalid_argument);
  EXPECT_THROW(physics.Step({DriveDemand::Kind::kPosition, 0.0}, NAN), std::invalid_argument);
  WristConfig bad;
  bad.loop.human.k_h = -1.0;
  EXPECT_ANY_THROW(SimulatedWristPhysics{bad});
}

// A non-finite setpoint never reaches the world (the drive refuses them; here it is read as no
// demand), so the world never goes NaN from its input.
TEST(SimulatedWristPhysicsTest, ANonFiniteSetpointDoesNotPoisonTheWorld) {
  const WristConfig config;
  SimulatedWristPhysics physics(config);
  physics.Start();
  physics.Step({DriveDemand::Kind::kPosition, NAN}, 5e-3);
  EXPECT_TRUE(physics.status().ok());
  EXPECT_TRUE(std::isfinite(physics.state().angle));
}

TEST(SimulatedWristPhysicsTest, SteppingAllocatesNothing) {
  const WristConfig config;
  SimulatedWristPhysics physics(config);
  physics.Start();
  physics.Step({DriveDemand::Kind::kPosition, 0.0}, 1e-3);  // warm up
  const DriveDemand::Kind kinds[] = {DriveDemand::Kind::kPosition, DriveDemand::Kind::kVelocity,
                                     DriveDemand::Kind::kCurrent, DriveDemand::Kind::kPowerOff};
  test::AllocationCounter counter;
  for (int k = 0; k < 2000; ++k) {
    physics.Step({kinds[(k / 100) % 4], 0.01}, k % 2 ? 0.37e-3 : 0.63e-3);
    (void)physics.Measure();
  }
  EXPECT_EQ(counter.count(), 0);
}

}  // namespace
}  // namespace forcesync::emulation
