#include "plants/joint_human_limb.h"

#include <limits>

namespace forcesync::plants {

using systems::Context;
using systems::Feedthrough;

namespace {
constexpr double kMax = 1e12;
}  // namespace

JointHumanLimb::JointHumanLimb(std::string name, JointHumanLimbParameters p)
    : LeafSystem(std::move(name)), delta_(std::move(p.delta)) {
  const std::string who = "JointHumanLimb '" + this->name() + "': ";
  systems::CheckNonNegative(who + "damping c_h [N m s/rad]", p.c_h);
  systems::CheckPositive(who + "stiffness k_h [N m/rad]", p.k_h);
  systems::CheckNonNegative(who + "k1 [N m/rad]", p.k1);
  systems::CheckNonNegative(who + "k2 [N m s/rad]", p.k2);
  c_h_ = DeclareNumericParameter("c_h", p.c_h, 0.0, kMax, "N m s/rad");
  k_h_ = DeclareNumericParameter("k_h", p.k_h, std::numeric_limits<double>::min(), kMax, "N m/rad");
  k1_ = DeclareNumericParameter("k1", p.k1, 0.0, kMax, "N m/rad");
  k2_ = DeclareNumericParameter("k2", p.k2, 0.0, kMax, "N m s/rad");
  theta_h_ = DeclareInputPort<double>("theta_h");
  angle_ = DeclareInputPort<double>("angle");
  velocity_ = DeclareInputPort<double>("angular_velocity");
  const auto algebraic = Feedthrough::All().TimeInvariant();
  torque_ = DeclareOutputPort<double>("torque", &JointHumanLimb::CalcTorque, algebraic);
  on_joint_ =
      DeclareOutputPort<double>("torque_on_joint", &JointHumanLimb::CalcTorqueOnJoint, algebraic);
}

double JointHumanLimb::Torque(const Context& c) const {
  const double theta = EvalInput(c, angle_), rate = EvalInput(c, velocity_);
  const double theta_h = EvalInput(c, theta_h_);
  if (!delta_)
    return HumanLimb::PaperForce(parameter(c, c_h_), parameter(c, k_h_), parameter(c, k1_),
                                 parameter(c, k2_), theta, rate, theta_h);
  return parameter(c, c_h_) * rate + parameter(c, k_h_) * (theta - theta_h) + delta_(theta, rate);
}

}  // namespace forcesync::plants
