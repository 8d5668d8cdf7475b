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

TwoLinkArmModel::Trig TwoLinkArmModel::ComputeTrig(const Eigen::Vector2d& q) {
  Trig t;
  t.s1 = std::sin(q[0]);
  t.c1 = std::cos(q[0]);
  t.s2 = std::sin(q[1]);
  t.c2 = std::cos(q[1]);
  // sin/cos of q1 + q2 from the angle-sum identities: two fewer transcendental calls.
  t.s12 = t.s1 * t.c2 + t.c1 * t.s2;
  t.c12 = t.c1 * t.c2 - t.s1 * t.s2;
  return t;
}

Eigen::Vector2d TwoLinkArmModel::ForwardKinematicsOf(const Trig& t) const {
  return {parameters_.l1 * t.c1 + parameters_.l2 * t.c12,
          parameters_.l1 * t.s1 + parameters_.l2 * t.s12};
}

Eigen::Matrix2d TwoLinkArmModel::JacobianOf(const Trig& t) const {
  const double a1 = parameters_.l1 * t.s1;
  const double b1 = parameters_.l1 * t.c1;
  const double a2 = parameters_.l2 * t.s12;
  const double b2 = parameters_.l2 * t.c12;
  Eigen::Matrix2d J;
  J << -a1 - a2, -a2,  //
      b1 + b2, b2;
  return J;
}

Eigen::Vector2d TwoLinkArmModel::ForwardDynamicsOf(const Trig& t, const Eigen::Vector2d& qdot,
                                                   const Eigen::Vector2d& tau,
                                                   const Eigen::Vector2d& tip_force) const {
  const double l1 = parameters_.l1;
  const double l2 = parameters_.l2;
  // Right-hand side τ + Jᵀ F − C q̇.
  const double h = upsilon_[1] * t.s2;
  const double Fx = tip_force[0];
  const double Fy = tip_force[1];
  const double link2_moment = l2 * (t.c12 * Fy - t.s12 * Fx);  // (Jᵀ F)_2
  const double f1 = tau[0] + l1 * (t.c1 * Fy - t.s1 * Fx) + link2_moment +
                    h * qdot[1] * (2.0 * qdot[0] + qdot[1]);
  const double f2 = tau[1] + link2_moment - h * qdot[0] * qdot[0];
  // M q̈ = f, M = [m11 m12; m12 m22], solved by the explicit 2×2 inverse.
  const double m12 = upsilon_[2] + upsilon_[1] * t.c2;
  const double m11 = upsilon_[0] + 2.0 * upsilon_[1] * t.c2;
  const double m22 = upsilon_[2];
  const double inv_det = 1.0 / (m11 * m22 - m12 * m12);
  return {(m22 * f1 - m12 * f2) * inv_det, (m11 * f2 - m12 * f1) * inv_det};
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
