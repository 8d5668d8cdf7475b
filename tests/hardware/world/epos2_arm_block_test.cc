// Epos2ArmBlock against two EPOS2 node emulators on one VirtualCanBus: in current mode the joint
// torques become each joint's motor current i = τ / (η N k_t) and both go to the gate in one
// review; in position mode the input is q_d, sent as it is; a quick-stop decision stops both
// drives; the outputs are the drives' feedback and the forward kinematics of the arm; and the
// constructor refuses what cannot drive an arm, naming it.

#include "hardware/world/epos2_arm_block.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "plants/two_link_arm_model.h"
#include "systems/framework/event_executor.h"
#include "tests/support/emulated_arm.h"

namespace forcesync::hardware::world {
namespace {

using ::testing::HasSubstr;
constexpr double kT = 1e-3;

/// A gate that records each review (its time and every setpoint it was handed) and answers as
/// told.
class RecordingGate final : public CommandGate {
 public:
  CommandDecision Review(double t, std::span<const double> setpoints) override {
    times.push_back(t);
    reviewed.emplace_back(setpoints.begin(), setpoints.end());
    if (quick_stop_from >= 0 && t >= quick_stop_from) return {CommandDecision::Action::kQuickStop};
    return {CommandDecision::Action::kSend};
  }
  void Sent(const CommandDecision& d, std::span<const double> s, bool a) override {
    decisions.push_back(d.action);
    sent.emplace_back(s.begin(), s.end());
    accepted.push_back(a);
  }
  std::vector<double> times;
  std::vector<std::vector<double>> reviewed, sent;
  std::vector<CommandDecision::Action> decisions;
  std::vector<bool> accepted;
  double quick_stop_from = -1;
};

std::array<JointDriveTrain, 2> Trains() {
  // The drives' own units (ArmJointUnits): η N k_t = 0.8 · 50 · 0.0259 = 1.036 N m/A.
  return {JointDriveTrain{50, 0.8, 0.0259, 1.0}, JointDriveTrain{50, 0.8, 0.0259, 1.0}};
}

TwoLinkKinematics Geometry() { return {0.25, 0.2}; }

// The simulated plant's model of the same arm, to check the robot side's kinematics against.
plants::TwoLinkArmParameters PlantOf(const TwoLinkKinematics& k) {
  plants::TwoLinkArmParameters g;
  g.l1 = k.l1_m;
  g.l2 = k.l2_m;
  g.lc1 = 0.12;
  return g;
}

TEST(Epos2ArmBlock, CurrentModeSendsEachJointsCurrentAndHandsBothToTheGateInOneReview) {
  test::EmulatedArmJoints arm(epos2::Epos2Mode::kCurrent);
  RecordingGate gate;
  Epos2ArmBlock block("arm", arm.drives(), Trains(), Geometry(), gate, kT);
  ASSERT_TRUE(block.current_mode());
  EXPECT_EQ(block.get_command_input().name(), "joint_torque");
  auto context = block.CreateDefaultContext();
  const Eigen::Vector2d tau(0.02, -0.01);  // [N m]
  context->FixInputPort(block.get_command_input(), tau);
  systems::EventExecutor executor(context.get());
  std::string message;
  for (long k = 0; k < 200; ++k) ASSERT_TRUE(arm.Tick(executor, k, nullptr, &message)) << message;

  // One review per tick, with both joints' setpoints, at the tick's time.
  ASSERT_EQ(gate.reviewed.size(), 200u);
  const double i1 = 0.02 / (0.8 * 50 * 0.0259), i2 = -0.01 / (0.8 * 50 * 0.0259);
  for (std::size_t k = 0; k < gate.reviewed.size(); ++k) {
    EXPECT_DOUBLE_EQ(gate.times[k], static_cast<double>(k) * kT);
    ASSERT_EQ(gate.reviewed[k].size(), 2u);
    EXPECT_DOUBLE_EQ(gate.reviewed[k][0], i1) << "tick " << k;
    EXPECT_DOUBLE_EQ(gate.reviewed[k][1], i2) << "tick " << k;
    EXPECT_EQ(gate.decisions[k], CommandDecision::Action::kSend);
    EXPECT_TRUE(gate.accepted[k]) << "tick " << k;
  }
  // The drives applied them: each measures its current (1 mA resolution) and the block reports it.
  EXPECT_NEAR(arm.drive(0).feedback().current_a, i1, 1.5e-3);
  EXPECT_NEAR(arm.drive(1).feedback().current_a, i2, 1.5e-3);
  const Eigen::Vector2d current = context->GetOutput(block.get_motor_current_output());
  EXPECT_NEAR(current[0], i1, 1.5e-3);
  EXPECT_NEAR(current[1], i2, 1.5e-3);
  // Pure inertias under opposite torques: joint 1 speeds up, joint 2 turns the other way.
  const Eigen::Vector4d x = context->GetOutput(block.get_joint_state_output());
  EXPECT_GT(x[2], 0.0);
  EXPECT_LT(x[3], 0.0);
  const Eigen::Vector2d state = context->GetOutput(block.get_drive_state_output());
  EXPECT_EQ(state[0], static_cast<double>(epos2::Cia402State::kOperationEnabled));
  EXPECT_EQ(state[1], static_cast<double>(epos2::Cia402State::kOperationEnabled));
}

TEST(Epos2ArmBlock, ItsOutputsAreTheDrivesFeedbackAndTheForwardKinematics) {
  test::EmulatedArmJoints arm(epos2::Epos2Mode::kCurrent);
  RecordingGate gate;
  Epos2ArmBlock block("arm", arm.drives(), Trains(), Geometry(), gate, kT);
  auto context = block.CreateDefaultContext();
  context->FixInputPort(block.get_command_input(), Eigen::Vector2d(0.03, 0.02));
  systems::EventExecutor executor(context.get());
  const plants::TwoLinkArmModel model(PlantOf(Geometry()));
  for (long k = 0; k < 150; ++k) {
    ASSERT_TRUE(arm.Tick(executor, k, nullptr));
    if (k % 10 != 9) continue;
    // The update latched the feedback the drives hold after this tick's poll.
    const epos2::Epos2Feedback& a = arm.drive(0).feedback();
    const epos2::Epos2Feedback& b = arm.drive(1).feedback();
    const Eigen::Vector2d q(a.position_rad, b.position_rad);
    const Eigen::Vector2d qdot(a.velocity_rad_s, b.velocity_rad_s);
    const Eigen::Vector4d x = context->GetOutput(block.get_joint_state_output());
    EXPECT_EQ(x, Eigen::Vector4d(q[0], q[1], qdot[0], qdot[1])) << "tick " << k;
    const Eigen::Vector2d tip = context->GetOutput(block.get_tip_position_output());
    const Eigen::Vector2d tip_v = context->GetOutput(block.get_tip_velocity_output());
    EXPECT_TRUE(tip.isApprox(model.ForwardKinematics(q), 1e-12)) << "tick " << k;
    EXPECT_TRUE(tip_v.isApprox(model.TipVelocity(q, qdot), 1e-12) || tip_v.norm() < 1e-15)
        << "tick " << k;
    // And by hand: X = (l1 cos q1 + l2 cos(q1 + q2), l1 sin q1 + l2 sin(q1 + q2)).
    EXPECT_NEAR(tip[0], 0.25 * std::cos(q[0]) + 0.2 * std::cos(q[0] + q[1]), 1e-12);
    EXPECT_NEAR(tip[1], 0.25 * std::sin(q[0]) + 0.2 * std::sin(q[0] + q[1]), 1e-12);
  }
  // The joints started at the paper's pose and moved under the torques.
  const Eigen::Vector4d x = context->GetOutput(block.get_joint_state_output());
  EXPECT_GT(x[0], -std::numbers::pi / 3.0 + 1e-3);
  EXPECT_GT(x[1], 2.0 * std::numbers::pi / 3.0 + 1e-3);
}

TEST(Epos2ArmBlock, PositionModeTakesQdAndSendsItAsEachJointsSetpoint) {
  test::EmulatedArmJoints arm(epos2::Epos2Mode::kPosition);
  RecordingGate gate;
  Epos2ArmBlock block("arm", arm.drives(), Trains(), Geometry(), gate, kT);
  EXPECT_FALSE(block.current_mode());
  EXPECT_EQ(block.get_command_input().name(), "q_d");
  auto context = block.CreateDefaultContext();
  const Eigen::Vector2d q_d(-std::numbers::pi / 3.0 + 0.05, 2.0 * std::numbers::pi / 3.0 - 0.04);
  context->FixInputPort(block.get_command_input(), q_d);
  systems::EventExecutor executor(context.get());
  for (long k = 0; k < 200; ++k) ASSERT_TRUE(arm.Tick(executor, k, nullptr));
  ASSERT_EQ(gate.reviewed.size(), 200u);
  for (const std::vector<double>& s : gate.reviewed) {
    ASSERT_EQ(s.size(), 2u);
    EXPECT_EQ(s[0], q_d[0]);  // an angle, not turned into a current
    EXPECT_EQ(s[1], q_d[1]);
  }
  // The drives closed their loops on it (a 5 ms lag: within a few encoder counts after 0.2 s).
  const Eigen::Vector4d x = context->GetOutput(block.get_joint_state_output());
  EXPECT_NEAR(x[0], q_d[0], 2e-3);
  EXPECT_NEAR(x[1], q_d[1], 2e-3);
}

TEST(Epos2ArmBlock, AQuickStopDecisionSendsEveryDrivesQuickStop) {
  test::EmulatedArmJoints arm(epos2::Epos2Mode::kCurrent);
  RecordingGate gate;
  gate.quick_stop_from = 0.050;
  Epos2ArmBlock block("arm", arm.drives(), Trains(), Geometry(), gate, kT);
  auto context = block.CreateDefaultContext();
  context->FixInputPort(block.get_command_input(), Eigen::Vector2d(0.02, 0.02));
  systems::EventExecutor executor(context.get());
  for (long k = 0; k < 200; ++k) ASSERT_TRUE(arm.Tick(executor, k, nullptr));
  for (int j = 0; j < 2; ++j) {
    EXPECT_EQ(arm.drive(j).last_controlword(), epos2::controlword::kQuickStop) << "joint " << j;
    const epos2::Cia402State s = arm.drive(j).state();
    EXPECT_TRUE(s == epos2::Cia402State::kQuickStopActive ||
                s == epos2::Cia402State::kSwitchOnDisabled)
        << "joint " << j << ": " << epos2::Cia402StateName(s);
  }
  const Eigen::Vector2d state = context->GetOutput(block.get_drive_state_output());
  EXPECT_NE(state[0], static_cast<double>(epos2::Cia402State::kOperationEnabled));
  EXPECT_NE(state[1], static_cast<double>(epos2::Cia402State::kOperationEnabled));
  ASSERT_GT(gate.decisions.size(), 50u);
  EXPECT_EQ(gate.decisions[49], CommandDecision::Action::kSend);
  EXPECT_EQ(gate.decisions[50], CommandDecision::Action::kQuickStop);
}

// The refusals need drives that exist, not drives that answer: Epos2Drive objects on a master
// whose bus has no node.
class Epos2ArmBlockRefusals : public ::testing::Test {
 protected:
  Epos2ArmBlockRefusals()
      : end_(bus_.Connect("master")),
        master_(*end_, {.node_id = 0x7F,
                        .heartbeat_period = std::chrono::milliseconds(10),
                        .sdo_timeout = std::chrono::milliseconds(100)}) {}

  epos2::Epos2Drive& Drive(int node, epos2::Epos2Mode mode) {
    drives_.push_back(
        std::make_unique<epos2::Epos2Drive>(master_, test::ArmDriveConfig(node, mode)));
    return *drives_.back();
  }
  std::string Refusal(std::array<epos2::Epos2Drive*, 2> drives,
                      const std::array<JointDriveTrain, 2>& trains = Trains(),
                      const TwoLinkKinematics& geometry = Geometry(), double period = kT) {
    try {
      Epos2ArmBlock block("arm", drives, trains, geometry, gate_, period);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "(accepted)";
  }

  can::VirtualCanBus bus_;
  std::unique_ptr<can::CanTransport> end_;
  canopen::CanOpenMaster master_;
  std::vector<std::unique_ptr<epos2::Epos2Drive>> drives_;
  RecordingGate gate_;
};

TEST_F(Epos2ArmBlockRefusals, ANullDrive) {
  epos2::Epos2Drive& a = Drive(1, epos2::Epos2Mode::kCurrent);
  EXPECT_THAT(Refusal({&a, nullptr}), HasSubstr("Epos2ArmBlock 'arm': a drive is null"));
  EXPECT_THAT(Refusal({nullptr, &a}), HasSubstr("a drive is null"));
}

TEST_F(Epos2ArmBlockRefusals, DrivesInTwoModes) {
  epos2::Epos2Drive& c = Drive(1, epos2::Epos2Mode::kCurrent);
  epos2::Epos2Drive& p = Drive(2, epos2::Epos2Mode::kPosition);
  EXPECT_THAT(Refusal({&c, &p}), HasSubstr("Epos2ArmBlock 'arm': both drives must be in one mode"));
  EXPECT_THAT(Refusal({&p, &c}), HasSubstr("both drives must be in one mode"));
  // Position and profile position are both position setpoints: one mode for the arm.
  epos2::Epos2Drive& pp = Drive(3, epos2::Epos2Mode::kProfilePosition);
  EXPECT_EQ(Refusal({&p, &pp}), "(accepted)");
}

TEST_F(Epos2ArmBlockRefusals, VelocityMode) {
  epos2::Epos2Drive& a = Drive(1, epos2::Epos2Mode::kVelocity);
  epos2::Epos2Drive& b = Drive(2, epos2::Epos2Mode::kVelocity);
  EXPECT_THAT(Refusal({&a, &b}),
              HasSubstr("Epos2ArmBlock 'arm': the drives' mode must be current or position"));
}

TEST_F(Epos2ArmBlockRefusals, BadGeometryOrPeriod) {
  epos2::Epos2Drive& a = Drive(1, epos2::Epos2Mode::kCurrent);
  epos2::Epos2Drive& b = Drive(2, epos2::Epos2Mode::kCurrent);
  TwoLinkKinematics g = Geometry();
  g.l1_m = 0.0;
  EXPECT_THAT(Refusal({&a, &b}, Trains(), g), HasSubstr("l1"));
  g = Geometry();
  g.l2_m = -0.2;
  EXPECT_THAT(Refusal({&a, &b}, Trains(), g), HasSubstr("l2"));
  EXPECT_THAT(Refusal({&a, &b}, Trains(), Geometry(), 0.0), HasSubstr("period"));
  EXPECT_EQ(Refusal({&a, &b}), "(accepted)");
}

// DESIGN.md ("Errors"): a refusal names the block, the parameter and the value — for the link
// lengths too.
TEST_F(Epos2ArmBlockRefusals, ABadLinkLengthIsRefusedNamingTheBlock) {
  epos2::Epos2Drive& a = Drive(1, epos2::Epos2Mode::kCurrent);
  epos2::Epos2Drive& b = Drive(2, epos2::Epos2Mode::kCurrent);
  TwoLinkKinematics g = Geometry();
  g.l1_m = 0.0;
  const std::string m = Refusal({&a, &b}, Trains(), g);
  EXPECT_THAT(m, HasSubstr("Epos2ArmBlock 'arm'"));
  EXPECT_THAT(m, HasSubstr("arm.l1 = 0 m"));
}

TEST_F(Epos2ArmBlockRefusals, ABadDriveTrainNamedByItsJoint) {
  epos2::Epos2Drive& a = Drive(1, epos2::Epos2Mode::kCurrent);
  epos2::Epos2Drive& b = Drive(2, epos2::Epos2Mode::kCurrent);
  std::array<JointDriveTrain, 2> trains = Trains();
  trains[1].gear_ratio = 0.0;
  const std::string m = Refusal({&a, &b}, trains);
  EXPECT_THAT(m, HasSubstr("Epos2ArmBlock 'arm'"));
  EXPECT_THAT(m, HasSubstr("joint2.gear_ratio"));
  EXPECT_THAT(m, ::testing::Not(HasSubstr("joint1.")));
  trains = Trains();
  trains[0].efficiency = 1.5;
  EXPECT_THAT(Refusal({&a, &b}, trains), HasSubstr("joint1.efficiency"));
}

}  // namespace
}  // namespace forcesync::hardware::world
