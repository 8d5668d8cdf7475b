#include "diagrams/wrist_world.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "diagrams/wrist_controller.h"
#include "plants/human_limb.h"
#include "systems/framework/context.h"
#include "systems/simulation/simulator.h"

namespace forcesync::diagrams {
namespace {

bool HasSubsystem(const systems::Diagram& d, const std::string& name) {
  for (int i = 0; i < d.num_subsystems(); ++i)
    if (d.subsystem(i).name() == name) return true;
  return false;
}

// The hand holding still at θ_h = 0 (a point-to-point intention whose target is its start).
WristConfig StillHand(hardware::epos2::Epos2Mode mode) {
  WristConfig c;
  c.drive_mode = mode;
  c.target_angle = 0.0;
  return c;
}

struct WorldState {
  double angle, rate, current, true_torque, measured_torque;
};

// The world alone under a constant drive setpoint, simulated with the config's integrator; calls
// `visit(simulator, world)` and returns what it returns.
template <typename Visit>
auto WithWorld(const WristConfig& config, double setpoint, Visit visit) {
  const auto world = BuildWristWorld(config);
  auto context = world->CreateDefaultContext();
  context->FixInputPort(world->GetInputPort<double>(joint_ports::kDriveSetpoint), setpoint);
  systems::SimulatorConfig sim_config;
  sim_config.integrator = config.loop.integrator;
  sim_config.settings = config.loop.settings;
  systems::Simulator sim(*world, std::move(context), sim_config);
  return visit(sim, *world);
}

// Runs the world alone under a constant drive setpoint for t_final.
WorldState RunWorld(const WristConfig& config, double setpoint, double t_final) {
  return WithWorld(config, setpoint, [&](systems::Simulator& sim, const systems::Diagram& world) {
    const systems::SimulationStatus status = sim.AdvanceTo(t_final);
    EXPECT_TRUE(status.ok()) << status.message;
    sim.context().EvalOutputs();
    auto out = [&](const char* name) {
      return sim.context().GetOutput(world.GetOutputPort<double>(name));
    };
    return WorldState{out(joint_ports::kAngle), out(joint_ports::kAngularVelocity),
                      out("motor_current"), out("true_torque"), out(joint_ports::kExternalTorque)};
  });
}

double HandTorque(const WristConfig& c, double theta, double rate) {
  return plants::HumanLimb::PaperForce(c.loop.human.c_h, c.loop.human.k_h, c.loop.human.k1,
                                       c.loop.human.k2, theta, rate, 0.0);
}

// The world's exported angle at each controller tick t_k = k T, under a constant drive setpoint
// from t = 0 (the monitor sees the outputs after each event).
std::vector<double> AngleAtTicks(const WristConfig& config, double setpoint, int ticks) {
  return WithWorld(config, setpoint, [&](systems::Simulator& sim, const systems::Diagram& world) {
    std::vector<double> angles;
    const double T = config.loop.controller_period;
    for (int k = 0; k < ticks; ++k) {
      EXPECT_TRUE(sim.AdvanceTo(k * T).ok());
      sim.context().EvalOutputs();
      angles.push_back(sim.context().GetOutput(world.GetOutputPort<double>(joint_ports::kAngle)));
    }
    return angles;
  });
}

// timing.angle_delay = 1: the controller gets the angle of the previous tick (the EPOS2's TPDO,
// sampled at the previous SYNC); the joint itself moves as without the delay.
TEST(WristWorldTest, TheTimingModelsAngleIsOneTickOld) {
  WristConfig now = StillHand(hardware::epos2::Epos2Mode::kPosition);
  WristConfig old = now;
  old.timing.angle_delay = 1;
  EXPECT_TRUE(HasSubsystem(*BuildWristWorld(old), "angle_delay"));
  EXPECT_FALSE(HasSubsystem(*BuildWristWorld(now), "angle_delay"));
  const std::vector<double> a = AngleAtTicks(now, 0.1, 40), b = AngleAtTicks(old, 0.1, 40);
  EXPECT_EQ(b[0], now.StartPosition());
  for (int k = 1; k < 40; ++k) EXPECT_NEAR(b[k], a[k - 1], 1e-12) << "tick " << k;
  EXPECT_GT(a.back() - a[1], 1e-3);  // it moved
}

// A command handed to the bus L after the tick is taken at the drive's next cycle after it: with
// timing.from's 500 µs every tick and the drive's cycle 600 µs after the tick, nothing changes;
// with the cycle at the tick (drive.latency = 0), the command waits for the next one.
TEST(WristWorldTest, ALatencyFromARecordedRunIsTakenAtTheDrivesNextCycle) {
  const std::string csv = (std::filesystem::temp_directory_path() /
                           ("wrist_world_latency_" + std::to_string(::getpid()) + ".csv"))
                              .string();
  {
    std::ofstream f(csv);
    f << "tick,wake_up_us,compute_us,command_us\n0,12,30,500\n1,9,31,500\n";
  }
  WristConfig on_time = StillHand(hardware::epos2::Epos2Mode::kPosition);
  on_time.motion_regulator.offset = 6e-4;
  WristConfig late = on_time;
  late.timing.from = csv;
  EXPECT_TRUE(HasSubsystem(*BuildWristWorld(late), "command_latency"));
  const std::vector<double> a = AngleAtTicks(on_time, 0.1, 40), b = AngleAtTicks(late, 0.1, 40);
  for (int k = 0; k < 40; ++k) EXPECT_NEAR(b[k], a[k], 1e-12) << "tick " << k;
  on_time.motion_regulator.offset = late.motion_regulator.offset = 0.0;
  const std::vector<double> c = AngleAtTicks(on_time, 0.1, 40), d = AngleAtTicks(late, 0.1, 40);
  EXPECT_GT(c[1] - on_time.StartPosition(), 1e-6);  // moving after one tick
  EXPECT_EQ(d[1], on_time.StartPosition());         // not yet: the command came after the cycle
  EXPECT_GT(d[2] - on_time.StartPosition(), 1e-6);
  std::filesystem::remove(csv);
  late.timing.from = csv;  // gone: refused when the world is built, naming the key and the file
  try {
    BuildWristWorld(late);
    ADD_FAILURE() << "a missing latency.csv was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("timing.from = " + csv + ": not a regular file"),
              std::string::npos)
        << e.what();
  }
}

TEST(WristWorldTest, TheBoundaryMatchesTheController) {
  const WristConfig config;
  const auto world = BuildWristWorld(config);
  ASSERT_EQ(world->num_input_ports(), 1);
  EXPECT_EQ(world->input_port(0).name(), joint_ports::kDriveSetpoint);
  for (const char* name :
       {joint_ports::kExternalTorque, joint_ports::kAngle, joint_ports::kAngularVelocity,
        "true_torque", "intention", "motor_current", "motor_voltage", "current_demand"})
    EXPECT_NO_THROW(world->GetOutputPort<double>(name)) << name;
  for (const char* block :
       {"motion_regulator", "current_regulator", "motor", "joint", "human", "intention"})
    EXPECT_TRUE(HasSubsystem(*world, block)) << block;
  EXPECT_FALSE(HasSubsystem(*world, "force_sensor"));  // ideal by default: no sensor block
}

TEST(WristWorldTest, TheSensorModelIsInsertedOnlyWhenNotIdeal) {
  WristConfig config;
  config.loop.sensor.noise_stddev = 0.01;
  auto world = BuildWristWorld(config);
  EXPECT_TRUE(HasSubsystem(*world, "force_sensor"));
  EXPECT_FALSE(HasSubsystem(*world, "sensor_delay"));
  config.loop.sensor.delay_ticks = 3;
  world = BuildWristWorld(config);
  EXPECT_TRUE(HasSubsystem(*world, "sensor_delay"));
}

// Position mode against a hand that holds still at 0: the drive's integral action holds the
// setpoint exactly, and the motor current carries the hand's torque, i = τ/(η N k_t) (the hand
// applies −τ to the joint).
TEST(WristWorldTest, PositionModeHoldsTheSetpointAgainstTheHand) {
  const WristConfig config = StillHand(hardware::epos2::Epos2Mode::kPosition);
  const WorldState r = RunWorld(config, 0.05, 3.0);
  EXPECT_NEAR(r.angle, 0.05, 1e-7);
  EXPECT_NEAR(r.rate, 0.0, 1e-6);
  const double tau = HandTorque(config, 0.05, 0.0);
  EXPECT_NEAR(r.true_torque, tau, 1e-7);
  EXPECT_EQ(r.measured_torque, r.true_torque);  // ideal sensor
  EXPECT_NEAR(r.current, tau / config.motor.JointTorquePerAmpere(), 1e-6);
}

// Velocity mode: the PI holds the commanded rate against the hand's torque, which grows as a ramp
// (k_h ω per second, less k1 ω of δ): the PI's steady-state error for a ramp disturbance is
// (k_h − k1) ω / (η N k_t K_i,v) ≈ 9.4e-4 rad/s.
TEST(WristWorldTest, VelocityModeHoldsTheCommandedRate) {
  const WristConfig config = StillHand(hardware::epos2::Epos2Mode::kVelocity);
  const double w = 0.1;
  const WorldState r = RunWorld(config, w, 1.0);
  const double lag = (config.loop.human.k_h - config.loop.human.k1) * w /
                     (config.motor.JointTorquePerAmpere() * config.motion_regulator.velocity_ki);
  EXPECT_NEAR(r.rate, w - lag, 1e-4);
  EXPECT_NEAR(r.angle, 0.1, 2e-3);  // ≈ 0.1 rad/s × 1 s, less the start-up of the loop
}

// Current mode: a constant current is a constant joint torque η N k_t i; the joint settles where
// the hand's torque balances it, τ(θ) = η N k_t i.
TEST(WristWorldTest, CurrentModeSettlesWhereTheHandBalancesTheMotorTorque) {
  const WristConfig config = StillHand(hardware::epos2::Epos2Mode::kCurrent);
  const double i = 0.3, motor_torque = config.motor.JointTorquePerAmpere() * i;
  const WorldState r = RunWorld(config, i, 10.0);  // (J + … )/(c_h + b) ≈ 0.1 s: long settled
  EXPECT_NEAR(r.current, i, 1e-6);
  EXPECT_NEAR(HandTorque(config, r.angle, 0.0), motor_torque, 1e-6);
  EXPECT_NEAR(r.angle, motor_torque / config.loop.human.k_h,
              0.02 * motor_torque / config.loop.human.k_h);  // δ is small
}

}  // namespace
}  // namespace forcesync::diagrams
