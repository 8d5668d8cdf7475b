// BuildHardwareArmWorld on two EPOS2 node emulators (VirtualCanBus) and the Net F/T box emulator
// (127.0.0.1): the world has the ports of the arm controller's boundary (diagrams::arm_ports) and
// the log's, and diagrams::BuildArmController closes the loop with it by port name
// (systems::BuildFeedbackLoop): in current mode each tick's joint torques reach the gate as the
// joints' currents, in position mode the controller's q_d does.

#include "hardware/world/hardware_arm_world.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "diagrams/arm_config.h"
#include "diagrams/arm_controller.h"
#include "systems/framework/event_executor.h"
#include "systems/framework/feedback_loop.h"
#include "tests/support/emulated_arm.h"

namespace forcesync::hardware::world {
namespace {

namespace ports = diagrams::arm_ports;
constexpr double kT = 1e-3;

class RecordingGate final : public CommandGate {
 public:
  CommandDecision Review(double, std::span<const double> setpoints) override {
    reviewed.emplace_back(setpoints.begin(), setpoints.end());
    return {CommandDecision::Action::kSend};
  }
  void Sent(const CommandDecision&, std::span<const double>, bool a) override {
    accepted.push_back(a);
  }
  std::vector<std::vector<double>> reviewed;
  std::vector<bool> accepted;
};

std::array<JointDriveTrain, 2> Trains() {
  return {JointDriveTrain{50, 0.8, 0.0259, 1.0}, JointDriveTrain{50, 0.8, 0.0259, 1.0}};
}

// The sensor reads 1.5 N along its x (the last link's direction at mounting 0), nothing else.
const netft::NetFtWrench kWrench{{1.5, 0.0, 0.0}, {0.0, 0.0, 0.0}};

TEST(BuildHardwareArmWorld, HasTheArmControllersPortsAndTheLogs) {
  test::EmulatedArmJoints arm(epos2::Epos2Mode::kCurrent);
  test::EmulatedHandSensor hand(kWrench);
  RecordingGate gate;
  const auto world = BuildHardwareArmWorld(arm.drives(), Trains(), TwoLinkKinematics{},
                                           hand.sensor(), SensorToHandMapping{}, gate, kT);
  EXPECT_EQ(world->name(), "world");
  ASSERT_EQ(world->num_input_ports(), 1);
  EXPECT_EQ(world->input_port(0).name(), ports::kJointTorque);
  EXPECT_NO_THROW(world->GetInputPort<Eigen::Vector2d>(ports::kJointTorque));
  EXPECT_NO_THROW(world->GetOutputPort<double>(ports::kInteractionForce));
  EXPECT_NO_THROW(world->GetOutputPort<Eigen::Vector2d>(ports::kTipPosition));
  EXPECT_NO_THROW(world->GetOutputPort<Eigen::Vector2d>(ports::kTipVelocity));
  EXPECT_NO_THROW(world->GetOutputPort<Eigen::Vector4d>(ports::kJointState));
  for (const char* name : {"motor_current", "drive_state", "hand_force"})
    EXPECT_NO_THROW(world->GetOutputPort<Eigen::Vector2d>(name)) << name;
  for (const char* name : {"sensor_age", "sensor_status", "contact_force"})
    EXPECT_NO_THROW(world->GetOutputPort<double>(name)) << name;
  EXPECT_EQ(world->num_output_ports(), 10);
  EXPECT_NO_THROW(world->GetSubsystemByName("arm"));
  EXPECT_NO_THROW(world->GetSubsystemByName("hand_sensor"));
}

TEST(BuildHardwareArmWorld, InPositionModeItsInputIsQd) {
  test::EmulatedArmJoints arm(epos2::Epos2Mode::kPosition);
  test::EmulatedHandSensor hand(kWrench);
  RecordingGate gate;
  const auto world = BuildHardwareArmWorld(arm.drives(), Trains(), TwoLinkKinematics{},
                                           hand.sensor(), SensorToHandMapping{}, gate, kT);
  ASSERT_EQ(world->num_input_ports(), 1);
  EXPECT_EQ(world->input_port(0).name(), "q_d");
}

TEST(BuildHardwareArmWorld, TheArmControllerClosesTheLoopAndItsTorquesReachTheGateAsCurrents) {
  test::EmulatedArmJoints arm(epos2::Epos2Mode::kCurrent);
  test::EmulatedHandSensor hand(kWrench);
  RecordingGate gate;
  const diagrams::ArmConfig config;  // the paper's arm, its start pose where the joints are
  auto loop = systems::BuildFeedbackLoop(
      "loop", diagrams::BuildArmController(config),
      BuildHardwareArmWorld(arm.drives(), Trains(),
                            {config.arm.parameters.l1, config.arm.parameters.l2}, hand.sensor(),
                            SensorToHandMapping{}, gate, config.loop.controller_period));
  auto context = loop->CreateDefaultContext();
  systems::EventExecutor executor(context.get());
  const auto& controller =
      static_cast<const systems::Diagram&>(loop->GetSubsystemByName("controller"));
  const auto& world = static_cast<const systems::Diagram&>(loop->GetSubsystemByName("world"));
  const auto torque = controller.GetOutputPort<Eigen::Vector2d>(ports::kJointTorque);
  const auto sampled = controller.GetOutputPort<double>("sampled_force");
  const auto f = world.GetOutputPort<double>(ports::kInteractionForce);
  const auto tip = world.GetOutputPort<Eigen::Vector2d>(ports::kTipPosition);
  const auto joint_state = world.GetOutputPort<Eigen::Vector4d>(ports::kJointState);
  Eigen::Vector4d q_start = Eigen::Vector4d::Zero();
  bool moved = false;
  std::string message;
  for (long k = 0; k < 100; ++k) {
    ASSERT_TRUE(arm.Tick(executor, k, &hand.sensor(), &message)) << message;
    // The publish sent THIS tick's command: the controller's torques as each joint's current.
    ASSERT_EQ(gate.reviewed.size(), static_cast<std::size_t>(k + 1));
    const Eigen::Vector2d tau = context->GetOutput(torque);
    EXPECT_NEAR(gate.reviewed.back()[0], tau[0] / (0.8 * 50 * 0.0259), 1e-12) << "tick " << k;
    EXPECT_NEAR(gate.reviewed.back()[1], tau[1] / (0.8 * 50 * 0.0259), 1e-12) << "tick " << k;
    EXPECT_TRUE(gate.accepted.back());
    // The hand's force of this tick is at the angles the arm latched in this tick (the arm's
    // update reads no input and runs first, the hand sensor's reads joint_state).
    const Eigen::Vector4d q = context->GetOutput(joint_state);
    EXPECT_DOUBLE_EQ(
        context->GetOutput(f),
        InteractionForceAlongX(SensorToHandMapping{}, q[0], q[1], hand.sensor().reading().wrench))
        << "tick " << k;
    if (k == 0) q_start = q;
    moved = moved || q[0] != q_start[0] || q[1] != q_start[1];
  }
  EXPECT_TRUE(moved);  // the joints moved: the check above tells the ticks' angles apart
  // The controller read the world's measurements: the tip at the start pose (0.2, 0) m and the
  // sensor's force, sign −1 along the base's x at q1 + q2 = π/3.
  const Eigen::Vector2d x = context->GetOutput(tip);
  EXPECT_NEAR(x[0], 0.2, 0.01);
  EXPECT_NEAR(x[1], 0.0, 0.01);
  EXPECT_NEAR(context->GetOutput(sampled), context->GetOutput(f), 1e-3);
  EXPECT_LT(context->GetOutput(f), 0.0);
}

TEST(BuildHardwareArmWorld, InPositionModeTheControllersQdReachesTheGate) {
  test::EmulatedArmJoints arm(epos2::Epos2Mode::kPosition);
  test::EmulatedHandSensor hand(kWrench);
  RecordingGate gate;
  const diagrams::ArmConfig config;
  auto loop = systems::BuildFeedbackLoop(
      "loop", diagrams::BuildArmController(config),
      BuildHardwareArmWorld(arm.drives(), Trains(),
                            {config.arm.parameters.l1, config.arm.parameters.l2}, hand.sensor(),
                            SensorToHandMapping{}, gate, config.loop.controller_period));
  auto context = loop->CreateDefaultContext();
  systems::EventExecutor executor(context.get());
  const auto& controller =
      static_cast<const systems::Diagram&>(loop->GetSubsystemByName("controller"));
  const auto q_d = controller.GetOutputPort<Eigen::Vector2d>("q_d");
  for (long k = 0; k < 50; ++k) {
    ASSERT_TRUE(arm.Tick(executor, k, &hand.sensor()));
    const Eigen::Vector2d q = context->GetOutput(q_d);
    EXPECT_EQ(gate.reviewed.back()[0], q[0]) << "tick " << k;
    EXPECT_EQ(gate.reviewed.back()[1], q[1]) << "tick " << k;
  }
  // Near the start pose (−π/3, 2π/3).
  EXPECT_NEAR(gate.reviewed.back()[0], -M_PI / 3, 0.05);
  EXPECT_NEAR(gate.reviewed.back()[1], 2 * M_PI / 3, 0.05);
}

}  // namespace
}  // namespace forcesync::hardware::world
