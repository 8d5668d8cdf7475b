#include "control/joint_measurement_sampler.h"

#include <Eigen/Core>

namespace forcesync::control {

using systems::Context;
using systems::Feedthrough;

JointMeasurementSampler::JointMeasurementSampler(std::string name, double period)
    : LeafSystem(std::move(name)), period_(period) {
  systems::CheckPositive("JointMeasurementSampler '" + this->name() + "': period [s]", period);
  torque_in_ = DeclareInputPort<double>("external_torque");
  angle_in_ = DeclareInputPort<double>("angle");
  velocity_in_ = DeclareInputPort<double>("angular_velocity");
  DeclareCache(Eigen::VectorXd::Zero(3));
  DeclarePeriodicDiscreteUpdate(period, 0.0, &JointMeasurementSampler::Sample);
  const auto held = Feedthrough::None().TimeInvariant();
  f_ = DeclareOutputPort<double>("f", &JointMeasurementSampler::CalcTorque, held);
  x_ = DeclareOutputPort<double>("x", &JointMeasurementSampler::CalcAngle, held);
  xdot_ = DeclareOutputPort<double>("xdot", &JointMeasurementSampler::CalcRate, held);
}

void JointMeasurementSampler::Sample(const Context& c, std::span<double>) const {
  std::span<double> held = mutable_cache(c);
  held[0] = EvalInput(c, torque_in_);
  held[1] = EvalInput(c, angle_in_);
  held[2] = EvalInput(c, velocity_in_);
}

}  // namespace forcesync::control
