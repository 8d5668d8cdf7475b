#pragma once

#include <Eigen/Core>
#include <cmath>

#include "plants/two_link_arm_parameters.h"

namespace forcesync::plants {

/// Which of the two inverse-kinematics solutions to take: the sign of the elbow angle q2.
/// The paper's start pose q = (−π/3, 2π/3) is the kPositive branch.
enum class ElbowSign { kPositive, kNegative };

/// Closed-form model of the planar two-link arm moving in a horizontal plane (no gravity).
///
/// Joint angles q = (q1, q2) [rad]: q1 is link 1's angle from the base X axis, q2 is link 2's
/// angle relative to link 1 (both counter-clockwise about the plane normal). The tip is at the end
/// of link 2.
/// - Kinematics (1), (2): X = φ(q) = (l1 cos q1 + l2 cos(q1+q2), l1 sin q1 + l2 sin(q1+q2)) [m],
///   Ẋ = J(q) q̇.
/// - Dynamics (3) with G = 0: M(q) q̈ + C(q, q̇) q̇ = τ + Jᵀ(q) F, where τ [N m] are the joint
///   torques and F [N] is the planar force applied on the tip, in base (X, Y) components.
///
/// With Υ = TwoLinkArmParameters::InnerLoopParameters() and h = Υ2 sin q2:
///   M = [Υ1 + 2Υ2 cos q2, Υ3 + Υ2 cos q2; Υ3 + Υ2 cos q2, Υ3],
///   C = [−h q̇2, −h (q̇1 + q̇2); h q̇1, 0]   (Christoffel form: Ṁ − 2C is skew-symmetric).
///
/// An immutable value: every function is const, allocation-free and safe to call concurrently.
/// Inputs are not checked in the hot functions (no NaN checks); the constructor validates the
/// parameters.
class TwoLinkArmModel {
 public:
  /// Throws std::invalid_argument if `parameters.Validate()` does.
  explicit TwoLinkArmModel(const TwoLinkArmParameters& parameters = {});

  const TwoLinkArmParameters& parameters() const { return parameters_; }

  /// Tip position X = φ(q) [m], (1).
  Eigen::Vector2d ForwardKinematics(const Eigen::Vector2d& q) const;

  /// sin and cos of q1, q2 and q1 + q2: what every function of q below needs. Computing them once
  /// per state and passing them to the overloads that take them saves the transcendental calls
  /// (the plant does so: its outputs and derivatives share one evaluation per state).
  struct Trig {
    double s1, c1, s2, c2, s12, c12;
  };
  static Trig ComputeTrig(const Eigen::Vector2d& q);
  /// The same quantities from precomputed sin/cos (results identical to the q overloads up to the
  /// angle-sum identity's rounding). Inline (defined below the class).
  Eigen::Vector2d ForwardKinematicsOf(const Trig& t) const;
  Eigen::Matrix2d JacobianOf(const Trig& t) const;
  Eigen::Vector2d ForwardDynamicsOf(const Trig& t, const Eigen::Vector2d& qdot,
                                    const Eigen::Vector2d& tau,
                                    const Eigen::Vector2d& tip_force) const;

  /// Tip Jacobian J(q) = ∂φ/∂q [m/rad], so that Ẋ = J q̇ (2).
  Eigen::Matrix2d Jacobian(const Eigen::Vector2d& q) const;

  /// Tip velocity Ẋ = J(q) q̇ [m/s].
  Eigen::Vector2d TipVelocity(const Eigen::Vector2d& q, const Eigen::Vector2d& qdot) const;

  /// Time derivative J̇(q, q̇) of the Jacobian along the motion [m/(rad s)].
  Eigen::Matrix2d JacobianDot(const Eigen::Vector2d& q, const Eigen::Vector2d& qdot) const;

  /// The velocity-product part of the tip acceleration, J̇(q, q̇) q̇ [m/s²], so that
  /// Ẍ = J q̈ + J̇ q̇.
  Eigen::Vector2d JacobianDotTimesQdot(const Eigen::Vector2d& q, const Eigen::Vector2d& qdot) const;

  /// Joint-space mass matrix M(q) [kg m²] of (3); symmetric positive definite.
  Eigen::Matrix2d MassMatrix(const Eigen::Vector2d& q) const;

  /// The Christoffel-form Coriolis/centrifugal matrix C(q, q̇) [kg m²/s] of (3) (see the class
  /// comment); Ṁ − 2C is skew-symmetric.
  Eigen::Matrix2d CoriolisMatrix(const Eigen::Vector2d& q, const Eigen::Vector2d& qdot) const;

  /// The Coriolis/centrifugal torque C(q, q̇) q̇ [N m] of (3).
  Eigen::Vector2d CoriolisVector(const Eigen::Vector2d& q, const Eigen::Vector2d& qdot) const;

  /// Joint accelerations q̈ [rad/s²] solving (3): M q̈ + C q̇ = τ + Jᵀ F_tip, with joint torques
  /// `tau` [N m] and the force `tip_force` [N] applied on the tip (base X, Y components).
  Eigen::Vector2d ForwardDynamics(const Eigen::Vector2d& q, const Eigen::Vector2d& qdot,
                                  const Eigen::Vector2d& tau,
                                  const Eigen::Vector2d& tip_force) const;

  /// Kinetic energy ½ q̇ᵀ M(q) q̇ [J] (the arm's only energy: no gravity, no springs).
  double KineticEnergy(const Eigen::Vector2d& q, const Eigen::Vector2d& qdot) const;

  /// Joint angles q with φ(q) = X, closed form; q2 ∈ [0, π] for kPositive and [−π, 0] for
  /// kNegative, q1 ∈ (−π, π]. Throws std::domain_error naming the target and the reachable annulus
  /// |l1 − l2| ≤ |X| ≤ l1 + l2 when X is out of reach or not finite.
  Eigen::Vector2d InverseKinematics(const Eigen::Vector2d& X, ElbowSign elbow) const;

 private:
  TwoLinkArmParameters parameters_;
  Eigen::Vector3d upsilon_;  // Υ, see TwoLinkArmParameters::InnerLoopParameters().
};

// The functions of precomputed sin/cos are inline: they run in every right-hand side of the
// plant, where a call costs as much as their arithmetic.
inline TwoLinkArmModel::Trig TwoLinkArmModel::ComputeTrig(const Eigen::Vector2d& q) {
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

inline Eigen::Vector2d TwoLinkArmModel::ForwardKinematicsOf(const Trig& t) const {
  return {parameters_.l1 * t.c1 + parameters_.l2 * t.c12,
          parameters_.l1 * t.s1 + parameters_.l2 * t.s12};
}

inline Eigen::Matrix2d TwoLinkArmModel::JacobianOf(const Trig& t) const {
  const double a1 = parameters_.l1 * t.s1;
  const double b1 = parameters_.l1 * t.c1;
  const double a2 = parameters_.l2 * t.s12;
  const double b2 = parameters_.l2 * t.c12;
  Eigen::Matrix2d J;
  J << -a1 - a2, -a2,  //
      b1 + b2, b2;
  return J;
}

inline Eigen::Vector2d TwoLinkArmModel::ForwardDynamicsOf(const Trig& t,
                                                          const Eigen::Vector2d& qdot,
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

}  // namespace forcesync::plants
