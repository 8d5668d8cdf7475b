#include "systems/control/fixed_rest_position.h"

namespace forcesync::control {

using systems::Context;
using systems::Feedthrough;

FixedRestPosition::FixedRestPosition(std::string name, double x_rest, int axis,
                                     double other_axis_value)
    : LeafSystem(std::move(name)), axis_(axis), other_(other_axis_value) {
  const std::string who = "FixedRestPosition '" + this->name() + "': ";
  systems::CheckParameterRange(who + "x_rest [m]", x_rest, -1e300, 1e300);
  systems::CheckParameterRange(who + "axis", axis, 0, 1);
  systems::CheckParameterRange(who + "other_axis_value [m]", other_axis_value, -1e300, 1e300);
  x_rest_ = DeclareNumericParameter("x_rest", x_rest, -1e300, 1e300);
  fp_ = DeclareInputPort<double>("f_filtered");
  x0_ = DeclareOutputPort<double>(
      "x0", [this](const Context& c, double* y) { *y = parameter(c, x_rest_); },
      Feedthrough::None().TimeInvariant());
  xd_ = DeclareOutputPort<double>(
      "x_d",
      [this](const Context& c, double* y) { *y = parameter(c, x_rest_) - EvalInput(c, fp_); },
      Feedthrough::All().TimeInvariant());
  Xd_ = DeclareOutputPort<Eigen::Vector2d>(
      "X_d",
      [this](const Context& c, Eigen::Vector2d* y) {
        (*y)[axis_] = parameter(c, x_rest_) - EvalInput(c, fp_);
        (*y)[1 - axis_] = other_;
      },
      Feedthrough::All().TimeInvariant());
}

}  // namespace forcesync::control
