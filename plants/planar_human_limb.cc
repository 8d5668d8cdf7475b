#include "plants/planar_human_limb.h"

#include <limits>

namespace forcesync::plants {

using systems::Context;
using systems::Feedthrough;

namespace {
constexpr double kMax = 1e12;
}

PlanarHumanLimb::PlanarHumanLimb(std::string name, PlanarHumanLimbParameters p)
    : LeafSystem(std::move(name)), active_(p.active), delta_(std::move(p.delta)) {
  const std::string who = "PlanarHumanLimb '" + this->name() + "': ";
  if (!active_[0] && !active_[1])
    throw systems::ParameterError(who + "active: at least one axis must be active, got none");
  for (int i = 0; i < 2; ++i) {
    if (!active_[i]) continue;
    std::string a = "[";  // (not "[" + …: GCC 12 raises a false -Wrestrict there)
    a += std::to_string(i);
    a += ']';
    systems::CheckNonNegative(who + "damping c_h" + a + " [N s/m]", p.c_h[i]);
    systems::CheckPositive(who + "stiffness k_h" + a + " [N/m]", p.k_h[i]);
    systems::CheckNonNegative(who + "k1" + a + " [N/m]", p.k1[i]);
    systems::CheckNonNegative(who + "k2" + a + " [N s/m]", p.k2[i]);
    c_h_[i] = DeclareNumericParameter("c_h" + a, p.c_h[i], 0.0, kMax);
    k_h_[i] =
        DeclareNumericParameter("k_h" + a, p.k_h[i], std::numeric_limits<double>::min(), kMax);
    k1_[i] = DeclareNumericParameter("k1" + a, p.k1[i], 0.0, kMax);
    k2_[i] = DeclareNumericParameter("k2" + a, p.k2[i], 0.0, kMax);
  }
  xh_ = DeclareInputPort<Eigen::Vector2d>("x_h");
  X_ = DeclareInputPort<Eigen::Vector2d>("tip_position");
  V_ = DeclareInputPort<Eigen::Vector2d>("tip_velocity");
  f_ = DeclareOutputPort<Eigen::Vector2d>(
      "f", [this](const Context& c, Eigen::Vector2d* y) { *y = Force(c); },
      Feedthrough::All().TimeInvariant());
  F_ = DeclareOutputPort<Eigen::Vector2d>(
      "force_on_robot", [this](const Context& c, Eigen::Vector2d* y) { *y = -Force(c); },
      Feedthrough::All().TimeInvariant());
}

Eigen::Vector2d PlanarHumanLimb::Force(const Context& c) const {
  const Eigen::Vector2d& X = EvalInput(c, X_);
  const Eigen::Vector2d& V = EvalInput(c, V_);
  const Eigen::Vector2d& xh = EvalInput(c, xh_);
  Eigen::Vector2d f = Eigen::Vector2d::Zero();
  for (int i = 0; i < 2; ++i) {
    if (!active_[i]) continue;
    const double ch = parameter(c, c_h_[i]), kh = parameter(c, k_h_[i]);
    if (delta_[i])
      f[i] = ch * V[i] + kh * (X[i] - xh[i]) + delta_[i](X[i], V[i]);
    else
      f[i] = HumanLimb::PaperForce(ch, kh, parameter(c, k1_[i]), parameter(c, k2_[i]), X[i], V[i],
                                   xh[i]);
  }
  return f;
}

}  // namespace forcesync::plants
