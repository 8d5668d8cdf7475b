#include "systems/control/measurement_sampler.h"

namespace forcesync::control {

using systems::Context;
using systems::Feedthrough;

MeasurementSampler::MeasurementSampler(std::string name, int axis, double period, double f_bias)
    : LeafSystem(std::move(name)), axis_(axis), period_(period) {
  const std::string who = "MeasurementSampler '" + this->name() + "': ";
  systems::CheckParameterRange(who + "axis", axis, 0, 1);
  systems::CheckPositive(who + "period [s]", period);
  systems::CheckParameterRange(who + "f_bias [N]", f_bias, -1e300, 1e300);
  bias_ = DeclareNumericParameter("f_bias", f_bias, -1e300, 1e300);

  f_in_ = DeclareInputPort<double>("f_measured");
  x_in_ = DeclareInputPort<Eigen::Vector2d>("tip_position");
  v_in_ = DeclareInputPort<Eigen::Vector2d>("tip_velocity");
  js_in_ = DeclareInputPort<Eigen::Vector4d>("joint_state");

  DeclareDiscreteState(Eigen::VectorXd::Zero(9));
  DeclarePeriodicDiscreteUpdate(period, 0.0, [this](const Context& c, std::span<double> s) {
    s[0] = EvalInput(c, f_in_) + parameter(c, bias_);
    const Eigen::Vector2d& X = EvalInput(c, x_in_);
    const Eigen::Vector2d& V = EvalInput(c, v_in_);
    const Eigen::Vector4d& js = EvalInput(c, js_in_);
    s[1] = X[0];
    s[2] = X[1];
    s[3] = V[0];
    s[4] = V[1];
    for (int i = 0; i < 4; ++i) s[5 + i] = js[i];
  });

  const auto none = Feedthrough::None().TimeInvariant();
  f_out_ = DeclareOutputPort<double>(
      "f", [this](const Context& c, double* y) { *y = discrete_state(c)[0]; }, none);
  x_out_ = DeclareOutputPort<double>(
      "x", [this](const Context& c, double* y) { *y = discrete_state(c)[1 + axis_]; }, none);
  xd_out_ = DeclareOutputPort<double>(
      "xdot", [this](const Context& c, double* y) { *y = discrete_state(c)[3 + axis_]; }, none);
  F_out_ = DeclareOutputPort<Eigen::Vector2d>(
      "F",
      [this](const Context& c, Eigen::Vector2d* y) {
        y->setZero();
        (*y)[axis_] = discrete_state(c)[0];
      },
      none);
  auto pair = [this](int begin) {
    return [this, begin](const Context& c, Eigen::Vector2d* y) {
      const auto s = discrete_state(c);
      *y = Eigen::Vector2d(s[begin], s[begin + 1]);
    };
  };
  X_out_ = DeclareOutputPort<Eigen::Vector2d>("X", pair(1), none);
  V_out_ = DeclareOutputPort<Eigen::Vector2d>("Xdot", pair(3), none);
  q_out_ = DeclareOutputPort<Eigen::Vector2d>("q", pair(5), none);
  qd_out_ = DeclareOutputPort<Eigen::Vector2d>("qdot", pair(7), none);
}

}  // namespace forcesync::control
