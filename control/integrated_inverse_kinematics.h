#pragma once

#include <Eigen/Core>
#include <string>

#include "control/two_link_kinematics.h"
#include "systems/framework/leaf_system.h"

namespace forcesync::control {

/// Settings of IntegratedInverseKinematics.
struct IntegratedInverseKinematicsOptions {
  OutOfReachPolicy singular = OutOfReachPolicy::kThrow;  ///< what to do when J(q) is singular
  /// J(q) counts as singular when |sin q2| of the measured q is below this; in [0, 1).
  double min_abs_sin_q2 = 1e-6;
  double period = 1e-3;  ///< controller period dt [s], > 0
};

/// The paper's joint reference (Section 4): q_d = ∫ J⁻¹(q) Ẋ_d dt, with the measured q. Discrete at
/// the controller period (default 1 ms, offset 0), forward Euler: at tick k, from the measured
/// q_k, q̇_k and the shaped reference,
///
///     q̇_d,k = J(q_k)⁻¹ Ẋ_r,k,   q̈_d,k = J(q_k)⁻¹ (Ẍ_r,k − J̇(q_k, q̇_k) q̇_d,k),
///     output q_d,k (the state), q̇_d,k, q̈_d,k;   update q_d,k+1 = q_d,k + dt q̇_d,k.
///
/// Unlike InverseKinematics it needs no reach check (it never solves φ(q) = X) but it drifts: q_d
/// follows Ẋ_r, not X_r. The docs/controller_recipe.md loop uses InverseKinematics; this variant is
/// for comparing with the paper's formulation. A singular J(q) (|sin q2| small) is handled by
/// OutOfReachPolicy: kThrow (std::domain_error naming block, time and q) or kHoldLast (q_d held,
/// q̇_d = q̈_d = 0, tick counted in "singular_ticks").
///
///             ┌─────────────────────────────┐──▶ q_d             Vector2d [rad]
///   Xdot_r ──▶│                             │──▶ qdot_d          Vector2d [rad/s]
///   Xddot_r ─▶│ IntegratedInverseKinematics │──▶ qddot_d         Vector2d [rad/s²]
///   q ───────▶│                             │──▶ singular_ticks  double
///   qdot ────▶│                             │
///             └─────────────────────────────┘
/// Inputs: Xdot_r [m/s], Xddot_r [m/s²] (ReferenceShaper), q [rad], qdot [rad/s] (sampled,
/// MeasurementSampler), all Vector2d. Outputs held (no feedthrough, TimeInvariant).
/// Parameters (structural): link lengths l1, l2 > 0 [m], the initial q_d [rad] (finite; the arm's
/// start q0), the options above.
/// Discrete state (2): q_d ("q_d[0]", "q_d[1]"), the integrated joint reference for the next tick.
/// Cache (7): the held outputs q_d,k, q̇_d,k, q̈_d,k (6) and the singular-tick count.
class IntegratedInverseKinematics final : public systems::LeafSystem {
 public:
  IntegratedInverseKinematics(std::string name, const TwoLinkGeometry& geometry,
                              const Eigen::Vector2d& initial_q_d,
                              const IntegratedInverseKinematicsOptions& options = {});

  const systems::InputPort<Eigen::Vector2d>& get_velocity_input() const { return V_; }
  const systems::InputPort<Eigen::Vector2d>& get_acceleration_input() const { return A_; }
  const systems::InputPort<Eigen::Vector2d>& get_q_input() const { return q_in_; }
  const systems::InputPort<Eigen::Vector2d>& get_qdot_input() const { return qd_in_; }
  const systems::OutputPort<Eigen::Vector2d>& get_q_output() const { return q_; }
  const systems::OutputPort<Eigen::Vector2d>& get_qdot_output() const { return qd_; }
  const systems::OutputPort<Eigen::Vector2d>& get_qddot_output() const { return qdd_; }
  const systems::OutputPort<double>& get_singular_ticks_output() const { return bad_; }

 private:
  void Update(const systems::Context& context, std::span<double> q_d) const;
  void CalcHeld(const systems::Context& context, int begin, Eigen::Vector2d* y) const;
  void CalcQ(const systems::Context& c, Eigen::Vector2d* y) const { CalcHeld(c, 0, y); }
  void CalcQdot(const systems::Context& c, Eigen::Vector2d* y) const { CalcHeld(c, 2, y); }
  void CalcQddot(const systems::Context& c, Eigen::Vector2d* y) const { CalcHeld(c, 4, y); }
  void CalcSingularTicks(const systems::Context& c, double* y) const;

  TwoLinkKinematics kinematics_;
  IntegratedInverseKinematicsOptions options_;
  double period_;
  systems::InputPort<Eigen::Vector2d> V_, A_, q_in_, qd_in_;
  systems::OutputPort<Eigen::Vector2d> q_, qd_, qdd_;
  systems::OutputPort<double> bad_;
};

}  // namespace forcesync::control
