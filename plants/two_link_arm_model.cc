#include "plants/two_link_arm_model.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace forcesync::plants {

TwoLinkArmModel::TwoLinkArmModel(const TwoLinkArmParameters& parameters) : parameters_(parameters) {
  parameters_.Validate();
  upsilon_ = parameters_.InnerLoopParameters();
}

Eigen::Vector2d TwoLinkArmModel::ForwardKinematics(const Eigen::Vector2d& q) const {
  const double q12 = q[0] + q[1];
  return {parameters_.l1 * std::cos(q[0]) + parameters_.l2 * std::cos(q12),
          parameters_.l1 * std::sin(q[0]) + parameters_.l2 * std::sin(q12)};
}

Eigen::Matrix2d TwoLinkArmModel::Jacobian(const Eigen::Vector2d& q) const {
  const double q12 = q[0] + q[1];
  const double a1 = parameters_.l1 * std::sin(q[0]);
  const double b1 = parameters_.l1 * std::cos(q[0]);
  const double a2 = parameters_.l2 * std::sin(q12);
  const double b2 = parameters_.l2 * std::cos(q12);
  Eigen::Matrix2d J;
  J << -a1 - a2, -a2,  //
      b1 + b2, b2;
  return J;
}

Eigen::Vector2d TwoLinkArmModel::TipVelocity(const Eigen::Vector2d& q,
                                             const Eigen::Vector2d& qdot) const {
  return Jacobian(q) * qdot;
}

Eigen::Matrix2d TwoLinkArmModel::JacobianDot(const Eigen::Vector2d& q,
                                             const Eigen::Vector2d& qdot) const {
  const double q12 = q[0] + q[1];
  const double w12 = qdot[0] + qdot[1];
  const double a1 = parameters_.l1 * std::sin(q[0]) * qdot[0];
  const double b1 = parameters_.l1 * std::cos(q[0]) * qdot[0];
  const double a2 = parameters_.l2 * std::sin(q12) * w12;
  const double b2 = parameters_.l2 * std::cos(q12) * w12;
  Eigen::Matrix2d Jdot;
  Jdot << -b1 - b2, -b2,  //
      -a1 - a2, -a2;
  return Jdot;
}

Eigen::Vector2d TwoLinkArmModel::JacobianDotTimesQdot(const Eigen::Vector2d& q,
                                                      const Eigen::Vector2d& qdot) const {
  const double q12 = q[0] + q[1];
  const double w1sq = qdot[0] * qdot[0];
  const double w12 = qdot[0] + qdot[1];
  const double w12sq = w12 * w12;
  return {-parameters_.l1 * std::cos(q[0]) * w1sq - parameters_.l2 * std::cos(q12) * w12sq,
          -parameters_.l1 * std::sin(q[0]) * w1sq - parameters_.l2 * std::sin(q12) * w12sq};
}

Eigen::Matrix2d TwoLinkArmModel::MassMatrix(const Eigen::Vector2d& q) const {
  const double c2 = upsilon_[1] * std::cos(q[1]);
  Eigen::Matrix2d M;
  M << upsilon_[0] + 2.0 * c2, upsilon_[2] + c2,  //
      upsilon_[2] + c2, upsilon_[2];
  return M;
}

Eigen::Matrix2d TwoLinkArmModel::CoriolisMatrix(const Eigen::Vector2d& q,
                                                const Eigen::Vector2d& qdot) const {
  const double h = upsilon_[1] * std::sin(q[1]);
  Eigen::Matrix2d C;
  C << -h * qdot[1], -h * (qdot[0] + qdot[1]),  //
      h * qdot[0], 0.0;
  return C;
}

Eigen::Vector2d TwoLinkArmModel::CoriolisVector(const Eigen::Vector2d& q,
                                                const Eigen::Vector2d& qdot) const {
  const double h = upsilon_[1] * std::sin(q[1]);
  return {-h * qdot[1] * (2.0 * qdot[0] + qdot[1]), h * qdot[0] * qdot[0]};
}

Eigen::Vector2d TwoLinkArmModel::ForwardDynamics(const Eigen::Vector2d& q,
                                                 const Eigen::Vector2d& qdot,
                                                 const Eigen::Vector2d& tau,
                                                 const Eigen::Vector2d& tip_force) const {
  return ForwardDynamicsOf(ComputeTrig(q), qdot, tau, tip_force);
}

double TwoLinkArmModel::KineticEnergy(const Eigen::Vector2d& q, const Eigen::Vector2d& qdot) const {
  return 0.5 * qdot.dot(MassMatrix(q) * qdot);
}

Eigen::Vector2d TwoLinkArmModel::InverseKinematics(const Eigen::Vector2d& X,
                                                   ElbowSign elbow) const {
  const double l1 = parameters_.l1;
  const double l2 = parameters_.l2;
  const double r2 = X.squaredNorm();
  const double r = std::sqrt(r2);
  const double r_min = std::abs(l1 - l2);
  const double r_max = l1 + l2;
  // Points within a few ulps of the boundary count as reachable (FK of a stretched arm).
  const double tolerance = 8.0 * std::numeric_limits<double>::epsilon() * r_max;
  if (!std::isfinite(r) || r > r_max + tolerance || r < r_min - tolerance) {
    std::ostringstream message;
    message.precision(17);
    message << "TwoLinkArmModel::InverseKinematics: target X = (" << X[0] << ", " << X[1]
            << ") at distance " << r << " m from the base is out of reach; reachable: " << r_min
            << " m <= |X| <= " << r_max << " m (|l1 - l2| <= |X| <= l1 + l2)";
    throw std::domain_error(message.str());
  }
  const double c2 = std::clamp((r2 - l1 * l1 - l2 * l2) / (2.0 * l1 * l2), -1.0, 1.0);
  const double q2_magnitude = std::acos(c2);
  const double q2 = elbow == ElbowSign::kPositive ? q2_magnitude : -q2_magnitude;
  const double q1 = std::atan2(X[1], X[0]) - std::atan2(l2 * std::sin(q2), l1 + l2 * c2);
  // Wrap q1 into (−π, π].
  constexpr double kPi = std::numbers::pi;
  const double wrapped = std::remainder(q1, 2.0 * kPi);
  return {wrapped <= -kPi ? wrapped + 2.0 * kPi : wrapped, q2};
}

}  // namespace forcesync::plants
