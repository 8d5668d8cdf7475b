#include "plants/single_joint_plant.h"

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <sstream>
#include <utility>

#include "systems/framework/framework_error.h"

namespace forcesync::plants {
namespace {

// J > 0 as a closed range for DeclareNumericParameter: the smallest positive normal double.
constexpr double kSmallestPositive = std::numeric_limits<double>::min();
constexpr double kUnbounded = std::numeric_limits<double>::infinity();

void CheckFinite(const std::string& what, double value) {
  if (std::isfinite(value)) return;
  std::ostringstream message;
  message << what << " = " << value << " is not allowed; it must be finite";
  throw systems::ParameterError(message.str());
}

}  // namespace

SingleJointPlant::SingleJointPlant(std::string name, double J, double b, double initial_angle,
                                   double initial_velocity)
    : LeafSystem(std::move(name)) {
  const std::string label = "SingleJointPlant '" + this->name() + "': ";
  systems::CheckPositive(label + "inertia J [kg m^2]", J);
  systems::CheckNonNegative(label + "viscous friction b [N m s/rad]", b);
  CheckFinite(label + "initial_angle [rad]", initial_angle);
  CheckFinite(label + "initial_velocity [rad/s]", initial_velocity);

  motor_torque_ = DeclareInputPort<double>("motor_torque");
  external_torque_ = DeclareInputPort<double>("external_torque");
  J_ = DeclareNumericParameter("J", J, kSmallestPositive, kUnbounded, "kg m^2");
  b_ = DeclareNumericParameter("b", b, 0.0, kUnbounded, "N m s/rad");
  DeclareContinuousState(Eigen::Vector2d(initial_angle, initial_velocity),
                         {"angle", "angular_velocity"});
  angle_ = DeclareOutputPort<double>(
      "angle", [this](const systems::Context& c, double* y) { *y = continuous_state(c)[0]; },
      systems::Feedthrough::None());
  angular_velocity_ = DeclareOutputPort<double>(
      "angular_velocity",
      [this](const systems::Context& c, double* y) { *y = continuous_state(c)[1]; },
      systems::Feedthrough::None());
}

void SingleJointPlant::DoCalcTimeDerivatives(const systems::Context& context,
                                             std::span<double> derivatives) const {
  const std::span<const double> x = continuous_state(context);
  const double torque = EvalInput(context, motor_torque_) + EvalInput(context, external_torque_);
  derivatives[0] = x[1];
  derivatives[1] = (torque - parameter(context, b_) * x[1]) / parameter(context, J_);
}

}  // namespace forcesync::plants
