#include "plants/geared_motor.h"

#include <Eigen/Core>
#include <limits>

namespace forcesync::plants {

using systems::Context;
using systems::Feedthrough;

namespace {
constexpr double kTiny = std::numeric_limits<double>::min();
constexpr double kMax = 1e12;
}  // namespace

void GearedMotorParameters::Validate(const std::string& who) const {
  systems::CheckPositive(who + "torque constant k_t [N m/A]", torque_constant);
  systems::CheckPositive(who + "resistance R [ohm]", resistance);
  systems::CheckPositive(who + "inductance L [H]", inductance);
  systems::CheckPositive(who + "gear ratio N", gear_ratio);
  systems::CheckPositive(who + "efficiency", efficiency);
  systems::CheckParameterRange(who + "efficiency", efficiency, kTiny, 1.0);
  systems::CheckNonNegative(who + "rotor inertia [kg m^2]", rotor_inertia);
}

GearedMotor::GearedMotor(std::string name, const GearedMotorParameters& p, double initial_current)
    : LeafSystem(std::move(name)), parameters_(p) {
  const std::string who = "GearedMotor '" + this->name() + "': ";
  p.Validate(who);
  systems::CheckParameterRange(who + "initial_current [A]", initial_current, -1e300, 1e300);
  k_t_ = DeclareNumericParameter("k_t", p.torque_constant, kTiny, kMax, "N m/A");
  R_ = DeclareNumericParameter("R", p.resistance, kTiny, kMax, "Ohm");
  L_ = DeclareNumericParameter("L", p.inductance, kTiny, kMax, "H");
  N_ = DeclareNumericParameter("N", p.gear_ratio, kTiny, kMax, "1");
  efficiency_ = DeclareNumericParameter("efficiency", p.efficiency, kTiny, 1.0, "1");
  voltage_ = DeclareInputPort<double>("voltage");
  velocity_ = DeclareInputPort<double>("angular_velocity");
  DeclareContinuousState(Eigen::VectorXd::Constant(1, initial_current), {"current"});
  current_ = DeclareOutputPort<double>("current", &GearedMotor::CalcCurrent, Feedthrough::None());
  torque_ =
      DeclareOutputPort<double>("joint_torque", &GearedMotor::CalcJointTorque, Feedthrough::None());
}

void GearedMotor::CalcCurrent(const Context& c, double* i) const { *i = continuous_state(c)[0]; }

void GearedMotor::CalcJointTorque(const Context& c, double* torque) const {
  *torque =
      parameter(c, efficiency_) * parameter(c, N_) * parameter(c, k_t_) * continuous_state(c)[0];
}

void GearedMotor::DoCalcTimeDerivatives(const Context& c, std::span<double> d) const {
  const double i = continuous_state(c)[0];
  const double back_emf = parameter(c, k_t_) * parameter(c, N_) * EvalInput(c, velocity_);
  d[0] = (EvalInput(c, voltage_) - parameter(c, R_) * i - back_emf) / parameter(c, L_);
}

}  // namespace forcesync::plants
