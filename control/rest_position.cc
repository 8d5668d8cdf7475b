#include "control/rest_position.h"

namespace forcesync::control {

using systems::Context;
using systems::Feedthrough;

RestPosition::RestPosition(std::string name, int axis, double other_axis_value,
                           double boundary_layer)
    : LeafSystem(std::move(name)),
      axis_(axis),
      other_(other_axis_value),
      boundary_layer_(boundary_layer) {
  const std::string who = "RestPosition '" + this->name() + "': ";
  systems::CheckNonNegative(who + "boundary_layer phi [N]", boundary_layer);
  systems::CheckParameterRange(who + "axis", axis, 0, 1);
  systems::CheckParameterRange(who + "other_axis_value [m]", other_axis_value, -1e300, 1e300);
  f_filtered_ = DeclareInputPort<double>("f_filtered");
  estimate_ = DeclareInputPort<IntentionEstimate>("estimate");
  f_ = DeclareInputPort<double>("f");
  x_ = DeclareInputPort<double>("x");
  xdot_ = DeclareInputPort<double>("xdot");
  const auto algebraic = Feedthrough::All().TimeInvariant();
  x0_ = DeclareOutputPort<double>("x0", &RestPosition::CalcRestPosition, algebraic);
  x_d_ = DeclareOutputPort<double>("x_d", &RestPosition::CalcCommand, algebraic);
  X_d_ = DeclareOutputPort<Eigen::Vector2d>("X_d", &RestPosition::CalcPlanarCommand, algebraic);
}

double RestPosition::RestOf(const Context& c) const {
  return Compute(EvalInput(c, f_filtered_), EvalInput(c, estimate_), EvalInput(c, f_),
                 EvalInput(c, x_), EvalInput(c, xdot_), boundary_layer_);
}

void RestPosition::CalcRestPosition(const Context& c, double* x0) const { *x0 = RestOf(c); }

void RestPosition::CalcCommand(const Context& c, double* x_d) const {
  *x_d = RestOf(c) - EvalInput(c, f_filtered_);  // (11), literally: f' cancels
}

void RestPosition::CalcPlanarCommand(const Context& c, Eigen::Vector2d* X_d) const {
  (*X_d)[axis_] = RestOf(c) - EvalInput(c, f_filtered_);
  (*X_d)[1 - axis_] = other_;
}

}  // namespace forcesync::control
