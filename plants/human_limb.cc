#include "plants/human_limb.h"

#include <limits>

namespace forcesync::plants {

using systems::Context;
using systems::Feedthrough;

namespace {
constexpr double kMax = 1e12;
}

HumanLimb::HumanLimb(std::string name, HumanLimbParameters p)
    : LeafSystem(std::move(name)), axis_(p.axis), delta_(std::move(p.delta)) {
  const std::string who = "HumanLimb '" + this->name() + "': ";
  systems::CheckNonNegative(who + "damping c_h [N s/m]", p.c_h);
  systems::CheckPositive(who + "stiffness k_h [N/m]", p.k_h);
  systems::CheckNonNegative(who + "k1 [N/m]", p.k1);
  systems::CheckNonNegative(who + "k2 [N s/m]", p.k2);
  systems::CheckParameterRange(who + "axis", p.axis, 0, 1);
  c_h_ = DeclareNumericParameter("c_h", p.c_h, 0.0, kMax, "N s/m");
  k_h_ = DeclareNumericParameter("k_h", p.k_h, std::numeric_limits<double>::min(), kMax, "N/m");
  k1_ = DeclareNumericParameter("k1", p.k1, 0.0, kMax, "N/m");
  k2_ = DeclareNumericParameter("k2", p.k2, 0.0, kMax, "N s/m");
  xh_ = DeclareInputPort<double>("x_h");
  X_ = DeclareInputPort<Eigen::Vector2d>("tip_position");
  V_ = DeclareInputPort<Eigen::Vector2d>("tip_velocity");
  f_ = DeclareOutputPort<double>(
      "f", [this](const Context& c, double* y) { *y = Force(c); },
      Feedthrough::All().TimeInvariant());
  F_ = DeclareOutputPort<Eigen::Vector2d>(
      "force_on_robot",
      [this](const Context& c, Eigen::Vector2d* y) {
        y->setZero();
        (*y)[axis_] = -Force(c);
      },
      Feedthrough::All().TimeInvariant());
}

double HumanLimb::Force(const Context& c) const {
  const double x = EvalInput(c, X_)[axis_];
  const double xd = EvalInput(c, V_)[axis_];
  const double xh = EvalInput(c, xh_);
  if (!delta_)
    return PaperForce(parameter(c, c_h_), parameter(c, k_h_), parameter(c, k1_), parameter(c, k2_),
                      x, xd, xh);
  return parameter(c, c_h_) * xd + parameter(c, k_h_) * (x - xh) + delta_(x, xd);
}

}  // namespace forcesync::plants
