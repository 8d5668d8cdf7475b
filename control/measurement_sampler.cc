#include "control/measurement_sampler.h"

namespace forcesync::control {

using systems::Context;
using systems::Feedthrough;

MeasurementSampler::MeasurementSampler(std::string name, int axis, double period, double f_bias)
    : LeafSystem(std::move(name)), axis_(axis), period_(period) {
  const std::string who = "MeasurementSampler '" + this->name() + "': ";
  systems::CheckParameterRange(who + "axis", axis, 0, 1);
  systems::CheckPositive(who + "period [s]", period);
  systems::CheckParameterRange(who + "f_bias [N]", f_bias, -1e300, 1e300);
  bias_ = DeclareNumericParameter("f_bias", f_bias, -1e300, 1e300, "N");
  // Added to the sample: a step of the bias would be a step of the force. Ramped.
  DeclareParameterRamp(bias_, systems::kBumplessRampTime);

  f_in_ = DeclareInputPort<double>("f_measured");
  x_in_ = DeclareInputPort<Eigen::Vector2d>("tip_position");
  v_in_ = DeclareInputPort<Eigen::Vector2d>("tip_velocity");
  js_in_ = DeclareInputPort<Eigen::Vector4d>("joint_state");

  DeclareCache(Eigen::VectorXd::Zero(9));
  DeclarePeriodicDiscreteUpdate(period, 0.0, &MeasurementSampler::Sample);

  const auto held = Feedthrough::None().TimeInvariant();
  f_out_ = DeclareOutputPort<double>("f", &MeasurementSampler::CalcForce, held);
  x_out_ = DeclareOutputPort<double>("x", &MeasurementSampler::CalcX, held);
  xd_out_ = DeclareOutputPort<double>("xdot", &MeasurementSampler::CalcXdot, held);
  F_out_ = DeclareOutputPort<Eigen::Vector2d>("F", &MeasurementSampler::CalcForceVector, held);
  X_out_ = DeclareOutputPort<Eigen::Vector2d>("X", &MeasurementSampler::CalcTipPosition, held);
  V_out_ = DeclareOutputPort<Eigen::Vector2d>("Xdot", &MeasurementSampler::CalcTipVelocity, held);
  q_out_ = DeclareOutputPort<Eigen::Vector2d>("q", &MeasurementSampler::CalcQ, held);
  qd_out_ = DeclareOutputPort<Eigen::Vector2d>("qdot", &MeasurementSampler::CalcQdot, held);
}

void MeasurementSampler::Sample(const Context& c, std::span<double>) const {
  std::span<double> s = mutable_cache(c);
  s[0] = EvalInput(c, f_in_) + parameter(c, bias_);
  const Eigen::Vector2d& X = EvalInput(c, x_in_);
  const Eigen::Vector2d& V = EvalInput(c, v_in_);
  const Eigen::Vector4d& js = EvalInput(c, js_in_);
  s[1] = X[0];
  s[2] = X[1];
  s[3] = V[0];
  s[4] = V[1];
  for (int i = 0; i < 4; ++i) s[5 + i] = js[i];
}

void MeasurementSampler::CalcHeldPair(const Context& c, int begin, Eigen::Vector2d* y) const {
  const auto s = cache(c);
  *y = Eigen::Vector2d(s[begin], s[begin + 1]);
}

void MeasurementSampler::CalcForceVector(const Context& c, Eigen::Vector2d* y) const {
  y->setZero();
  (*y)[axis_] = cache(c)[0];
}

}  // namespace forcesync::control
