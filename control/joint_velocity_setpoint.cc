#include "control/joint_velocity_setpoint.h"

namespace forcesync::control {

using systems::Context;
using systems::Feedthrough;

JointVelocitySetpoint::JointVelocitySetpoint(std::string name, double position_gain)
    : LeafSystem(std::move(name)) {
  systems::CheckParameterRange("JointVelocitySetpoint '" + this->name() + "': position_gain [1/s]",
                               position_gain, 0.0, 1e6);
  gain_ = DeclareNumericParameter("position_gain", position_gain, 0.0, 1e6, "1/s");
  // Multiplies the angle error in the setpoint: ramped.
  DeclareParameterRamp(gain_, systems::kBumplessRampTime);
  theta_r_ = DeclareInputPort<double>("theta_r");
  thetadot_r_ = DeclareInputPort<double>("thetadot_r");
  theta_ = DeclareInputPort<double>("theta");
  setpoint_ = DeclareOutputPort<double>("velocity_setpoint", &JointVelocitySetpoint::CalcSetpoint,
                                        Feedthrough::All().TimeInvariant());
}

void JointVelocitySetpoint::CalcSetpoint(const Context& c, double* y) const {
  *y = EvalInput(c, thetadot_r_) +
       parameter(c, gain_) * (EvalInput(c, theta_r_) - EvalInput(c, theta_));
}

}  // namespace forcesync::control
