#pragma once

#include <Eigen/Core>
#include <string>

#include "control/two_link_geometry.h"

namespace forcesync::control {

/// The kinematics of the planar two-link arm as the controller models it (its link lengths only;
/// the plant has its own model, plants::TwoLinkArmModel), shared by InverseKinematics,
/// IntegratedInverseKinematics and AdaptiveInnerLoop:
///
///     X = φ(q) = (l1 c1 + l2 c12, l1 s1 + l2 s12)                          (1)
///     J(q) = [−l1 s1 − l2 s12, −l2 s12;  l1 c1 + l2 c12, l2 c12],  Ẋ = J q̇   (2)
///     J̇(q, q̇) v = (−(l1 c1 q̇1 + l2 c12 (q̇1+q̇2)) v1 − l2 c12 (q̇1+q̇2) v2,
///                  −(l1 s1 q̇1 + l2 s12 (q̇1+q̇2)) v1 − l2 s12 (q̇1+q̇2) v2)
///
/// with c1 = cos q1, s12 = sin(q1 + q2) etc. q [rad], X [m]. An immutable value; every function is
/// allocation-free.
class TwoLinkKinematics {
 public:
  /// sin/cos of q1, q2 and q1 + q2: computed once per q and shared by the functions below.
  struct Trig {
    double s1, c1, s2, c2, s12, c12;
  };
  static Trig TrigOf(const Eigen::Vector2d& q);

  /// Throws systems::ParameterError (prefixed by `who`) unless both lengths are finite and > 0.
  TwoLinkKinematics(const TwoLinkGeometry& geometry, const std::string& who);

  const TwoLinkGeometry& geometry() const { return geometry_; }
  Eigen::Vector2d ForwardKinematics(const Trig& t) const;
  Eigen::Matrix2d Jacobian(const Trig& t) const;
  /// J(q)ᵀ F [N m] for a tip force F [N].
  Eigen::Vector2d JacobianTransposeTimes(const Trig& t, const Eigen::Vector2d& force) const;
  /// J(q)⁻¹ v, by the explicit 2×2 inverse (J must be regular: |sin q2| > 0).
  Eigen::Vector2d JacobianInverseTimes(const Trig& t, const Eigen::Vector2d& v) const;
  /// J̇(q, q̇) v.
  Eigen::Vector2d JacobianDotTimes(const Trig& t, const Eigen::Vector2d& qdot,
                                   const Eigen::Vector2d& v) const;

  /// The closed-form inverse kinematics φ(q) = X on the given elbow branch: returns false (and
  /// writes nothing) if X is out of reach, not finite, or so close to the workspace boundary that
  /// |sin q2| < min_abs_sin_q2 (J nearly singular).
  bool InverseKinematics(const Eigen::Vector2d& X, ElbowBranch elbow, double min_abs_sin_q2,
                         Eigen::Vector2d* q) const;

 private:
  TwoLinkGeometry geometry_;
};

}  // namespace forcesync::control
