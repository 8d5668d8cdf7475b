#include "control/joint_velocity_setpoint.h"

#include <gtest/gtest.h>

#include <string>

#include "systems/framework/context.h"

namespace forcesync::control {
namespace {

TEST(JointVelocitySetpointTest, IsTheReferenceRatePlusAPositionCorrection) {
  const JointVelocitySetpoint law("setpoint", 20.0);
  auto c = law.CreateDefaultContext();
  c->FixInputPort(law.get_position_reference_input(), 0.30);
  c->FixInputPort(law.get_velocity_reference_input(), 0.5);
  c->FixInputPort(law.get_angle_input(), 0.29);
  c->EvalOutputs();
  EXPECT_NEAR(c->GetOutput(law.get_setpoint_output()), 0.5 + 20.0 * 0.01, 1e-14);
  c->SetParameter(law, "position_gain", 0.0);  // pure feed-forward of the reference rate
  c->EvalOutputs();
  EXPECT_EQ(c->GetOutput(law.get_setpoint_output()), 0.5);
}

TEST(JointVelocitySetpointTest, PortsAndRefusal) {
  const JointVelocitySetpoint law("setpoint", 1.0);
  EXPECT_EQ(law.input_port(0).name(), "theta_r");
  EXPECT_EQ(law.input_port(1).name(), "thetadot_r");
  EXPECT_EQ(law.input_port(2).name(), "theta");
  EXPECT_EQ(law.output_port(0).name(), "velocity_setpoint");
  EXPECT_TRUE(law.output_port(0).feedthrough().all());
  EXPECT_TRUE(law.output_port(0).feedthrough().time_invariant());
  try {
    JointVelocitySetpoint bad("setpoint", -1.0);
    FAIL();
  } catch (const systems::ParameterError& e) {
    EXPECT_NE(
        std::string(e.what()).find("JointVelocitySetpoint 'setpoint': position_gain [1/s] = -1"),
        std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace forcesync::control
