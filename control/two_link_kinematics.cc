#include "control/two_link_kinematics.h"

#include <cmath>

namespace forcesync::control {

TwoLinkKinematics::Trig TwoLinkKinematics::TrigOf(const Eigen::Vector2d& q) {
  Trig t;
  t.s1 = std::sin(q[0]);
  t.c1 = std::cos(q[0]);
  t.s2 = std::sin(q[1]);
  t.c2 = std::cos(q[1]);
  t.s12 = std::sin(q[0] + q[1]);
  t.c12 = std::cos(q[0] + q[1]);
  return t;
}

TwoLinkKinematics::TwoLinkKinematics(const TwoLinkGeometry& geometry, const std::string& who)
    : geometry_(geometry) {
  internal::CheckGeometry(who, geometry);
}

Eigen::Vector2d TwoLinkKinematics::ForwardKinematics(const Trig& t) const {
  const double l1 = geometry_.l1, l2 = geometry_.l2;
  return {l1 * t.c1 + l2 * t.c12, l1 * t.s1 + l2 * t.s12};
}

Eigen::Matrix2d TwoLinkKinematics::Jacobian(const Trig& t) const {
  const double l1 = geometry_.l1, l2 = geometry_.l2;
  Eigen::Matrix2d J;
  J << -l1 * t.s1 - l2 * t.s12, -l2 * t.s12, l1 * t.c1 + l2 * t.c12, l2 * t.c12;
  return J;
}

Eigen::Vector2d TwoLinkKinematics::JacobianTransposeTimes(const Trig& t,
                                                          const Eigen::Vector2d& force) const {
  const Eigen::Matrix2d J = Jacobian(t);
  return {J(0, 0) * force[0] + J(1, 0) * force[1], J(0, 1) * force[0] + J(1, 1) * force[1]};
}

Eigen::Vector2d TwoLinkKinematics::JacobianInverseTimes(const Trig& t,
                                                        const Eigen::Vector2d& v) const {
  const Eigen::Matrix2d J = Jacobian(t);
  const double inv_det = 1.0 / (J(0, 0) * J(1, 1) - J(0, 1) * J(1, 0));
  return {(J(1, 1) * v[0] - J(0, 1) * v[1]) * inv_det, (J(0, 0) * v[1] - J(1, 0) * v[0]) * inv_det};
}

Eigen::Vector2d TwoLinkKinematics::JacobianDotTimes(const Trig& t, const Eigen::Vector2d& qdot,
                                                    const Eigen::Vector2d& v) const {
  const double l1 = geometry_.l1, l2 = geometry_.l2;
  const double w12 = qdot[0] + qdot[1];
  const double jd11 = -l1 * t.c1 * qdot[0] - l2 * t.c12 * w12, jd12 = -l2 * t.c12 * w12;
  const double jd21 = -l1 * t.s1 * qdot[0] - l2 * t.s12 * w12, jd22 = -l2 * t.s12 * w12;
  return {jd11 * v[0] + jd12 * v[1], jd21 * v[0] + jd22 * v[1]};
}

bool TwoLinkKinematics::InverseKinematics(const Eigen::Vector2d& X, ElbowBranch elbow,
                                          double min_abs_sin_q2, Eigen::Vector2d* q) const {
  const double l1 = geometry_.l1, l2 = geometry_.l2;
  const double cq2 = (X[0] * X[0] + X[1] * X[1] - l1 * l1 - l2 * l2) / (2.0 * l1 * l2);
  if (!(cq2 >= -1.0 && cq2 <= 1.0)) return false;  // also refuses NaN
  const double sq = std::sqrt(1.0 - cq2 * cq2);
  if (!(sq >= min_abs_sin_q2)) return false;
  const double q2 = elbow == ElbowBranch::kPositive ? std::atan2(sq, cq2) : std::atan2(-sq, cq2);
  const double q1 = std::atan2(X[1], X[0]) - std::atan2(l2 * std::sin(q2), l1 + l2 * std::cos(q2));
  *q = Eigen::Vector2d(q1, q2);
  return true;
}

}  // namespace forcesync::control
