#include "control/joint_computed_torque_current.h"

#include <limits>

namespace forcesync::control {

using systems::Context;
using systems::Feedthrough;

namespace {
constexpr double kTiny = std::numeric_limits<double>::min();
constexpr double kMax = 1e12;
}  // namespace

JointComputedTorqueCurrent::JointComputedTorqueCurrent(std::string name,
                                                       const JointComputedTorqueSettings& s)
    : LeafSystem(std::move(name)) {
  const std::string who = "JointComputedTorqueCurrent '" + this->name() + "': ";
  systems::CheckPositive(who + "inertia [kg m^2]", s.inertia);
  systems::CheckNonNegative(who + "viscous_friction [N m s/rad]", s.viscous_friction);
  systems::CheckPositive(who + "torque_per_ampere [N m/A]", s.torque_per_ampere);
  systems::CheckNonNegative(who + "kp [1/s^2]", s.kp);
  systems::CheckNonNegative(who + "kd [1/s]", s.kd);
  J_ = DeclareNumericParameter("inertia", s.inertia, kTiny, kMax, "kg m^2");
  b_ = DeclareNumericParameter("viscous_friction", s.viscous_friction, 0.0, kMax, "N m s/rad");
  K_ = DeclareNumericParameter("torque_per_ampere", s.torque_per_ampere, kTiny, kMax, "N m/A");
  kp_ = DeclareNumericParameter("kp", s.kp, 0.0, kMax, "1/s^2");
  kd_ = DeclareNumericParameter("kd", s.kd, 0.0, kMax, "1/s");
  // The current is an algebraic function of all five: every change is ramped.
  for (int p : {J_, b_, K_, kp_, kd_}) DeclareParameterRamp(p, systems::kBumplessRampTime);
  theta_r_ = DeclareInputPort<double>("theta_r");
  thetadot_r_ = DeclareInputPort<double>("thetadot_r");
  thetaddot_r_ = DeclareInputPort<double>("thetaddot_r");
  theta_ = DeclareInputPort<double>("theta");
  thetadot_ = DeclareInputPort<double>("thetadot");
  torque_ = DeclareInputPort<double>("external_torque");
  setpoint_ =
      DeclareOutputPort<double>("current_setpoint", &JointComputedTorqueCurrent::CalcSetpoint,
                                Feedthrough::All().TimeInvariant());
}

void JointComputedTorqueCurrent::CalcSetpoint(const Context& c, double* i_d) const {
  const double rate = EvalInput(c, thetadot_);
  const double v = EvalInput(c, thetaddot_r_) +
                   parameter(c, kd_) * (EvalInput(c, thetadot_r_) - rate) +
                   parameter(c, kp_) * (EvalInput(c, theta_r_) - EvalInput(c, theta_));
  *i_d =
      (parameter(c, J_) * v + parameter(c, b_) * rate + EvalInput(c, torque_)) / parameter(c, K_);
}

}  // namespace forcesync::control
