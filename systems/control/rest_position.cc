#include "systems/control/rest_position.h"

namespace forcesync::control {

using systems::Context;
using systems::Feedthrough;

RestPosition::RestPosition(std::string name, int axis, double other_axis_value)
    : LeafSystem(std::move(name)), axis_(axis), other_(other_axis_value) {
  const std::string who = "RestPosition '" + this->name() + "': ";
  systems::CheckParameterRange(who + "axis", axis, 0, 1);
  systems::CheckParameterRange(who + "other_axis_value [m]", other_axis_value, -1e300, 1e300);
  fp_ = DeclareInputPort<double>("f_filtered");
  estimate_ = DeclareInputPort<IntentionEstimate>("estimate");
  f_ = DeclareInputPort<double>("f");
  x_ = DeclareInputPort<double>("x");
  xd_ = DeclareInputPort<double>("xdot");
  auto x0 = [this](const Context& c) {
    return Compute(EvalInput(c, fp_), EvalInput(c, estimate_), EvalInput(c, f_), EvalInput(c, x_),
                   EvalInput(c, xd_));
  };
  x0_ = DeclareOutputPort<double>(
      "x0", [x0](const Context& c, double* y) { *y = x0(c); }, Feedthrough::All().TimeInvariant());
  xd_out_ = DeclareOutputPort<double>(
      "x_d", [this, x0](const Context& c, double* y) { *y = x0(c) - EvalInput(c, fp_); },
      Feedthrough::All().TimeInvariant());
  Xd_ = DeclareOutputPort<Eigen::Vector2d>(
      "X_d",
      [this, x0](const Context& c, Eigen::Vector2d* y) {
        (*y)[axis_] = x0(c) - EvalInput(c, fp_);
        (*y)[1 - axis_] = other_;
      },
      Feedthrough::All().TimeInvariant());
}

}  // namespace forcesync::control
