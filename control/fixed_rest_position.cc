#include "control/fixed_rest_position.h"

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
  x_rest_ = DeclareNumericParameter("x_rest", x_rest, -1e300, 1e300, "m");
  // x0 = x_rest is the output itself: ramped.
  DeclareParameterRamp(x_rest_, systems::kBumplessRampTime);
  f_filtered_ = DeclareInputPort<double>("f_filtered");
  x0_ = DeclareOutputPort<double>("x0", &FixedRestPosition::CalcRestPosition,
                                  Feedthrough::None().TimeInvariant());
  x_d_ = DeclareOutputPort<double>("x_d", &FixedRestPosition::CalcCommand,
                                   Feedthrough::All().TimeInvariant());
  X_d_ = DeclareOutputPort<Eigen::Vector2d>("X_d", &FixedRestPosition::CalcPlanarCommand,
                                            Feedthrough::All().TimeInvariant());
}

void FixedRestPosition::CalcRestPosition(const Context& c, double* x0) const {
  *x0 = parameter(c, x_rest_);
}

void FixedRestPosition::CalcCommand(const Context& c, double* x_d) const {
  *x_d = parameter(c, x_rest_) - EvalInput(c, f_filtered_);
}

void FixedRestPosition::CalcPlanarCommand(const Context& c, Eigen::Vector2d* X_d) const {
  (*X_d)[axis_] = parameter(c, x_rest_) - EvalInput(c, f_filtered_);
  (*X_d)[1 - axis_] = other_;
}

}  // namespace forcesync::control
