#pragma once

#include <Eigen/Core>
#include <string>

#include "control/two_link_kinematics.h"
#include "systems/framework/leaf_system.h"

namespace forcesync::control {

/// Settings of InverseKinematics.
struct InverseKinematicsOptions {
  ElbowBranch elbow = ElbowBranch::kPositive;
  OutOfReachPolicy out_of_reach = OutOfReachPolicy::kThrow;
  /// A target whose elbow solution has |sin q2| below this (the arm (nearly) stretched or folded,
  /// J singular) counts as out of reach; in [0, 1).
  double min_abs_sin_q2 = 1e-6;
  double period = 1e-3;  ///< controller period dt [s], > 0
};

/// Closed-form inverse kinematics of the planar two-link arm, from the shaped Cartesian reference
/// to the joint reference of the inner loop (docs/controller_recipe.md §4 stage 5):
///
///     c = (x_r² + y_r² − l1² − l2²) / (2 l1 l2),   q_d2 = ±atan2(√(1 − c²), c)   (elbow branch),
///     q_d1 = atan2(y_r, x_r) − atan2(l2 sin q_d2, l1 + l2 cos q_d2),
///     q̇_d = J(q_d)⁻¹ Ẋ_r,   q̈_d = J(q_d)⁻¹ (Ẍ_r − J̇(q_d, q̇_d) q̇_d),
///
/// with J of (2) at the desired angles. Discrete at the controller period (default 1 ms, offset 0):
/// solved at each tick from the shaper's tick-k outputs and held, so that an unsolvable target can
/// be handled by OutOfReachPolicy (never a silent NaN): kThrow (default) throws std::domain_error
/// naming the block, the time and the target, which ends a Simulator run with
/// SimulationStatus::kBlockError; kHoldLast holds the last solution with zero rates and counts the
/// tick.
///
///             ┌───────────────────┐──▶ q_d                Vector2d [rad]
///   X_r ─────▶│                   │──▶ qdot_d             Vector2d [rad/s]
///   Xdot_r ──▶│ InverseKinematics │──▶ qddot_d            Vector2d [rad/s²]
///   Xddot_r ─▶│                   │──▶ unreachable_ticks  double, ticks held so far (kHoldLast)
///             └───────────────────┘
/// Inputs: X_r [m], Xdot_r [m/s], Xddot_r [m/s²], Vector2d (ReferenceShaper). Outputs are the
/// solution of the last tick, held (no feedthrough, TimeInvariant).
/// Parameters (structural): link lengths l1, l2 [m] > 0, the options above.
/// Discrete state: none with kThrow (each tick solves afresh); with kHoldLast the last solution
/// "last_q_d[0..1]" and "has_solution" (1 once a tick was solvable), which an unsolvable tick
/// holds. Cache (7): the held outputs q_d, q̇_d, q̈_d (6) and the unreachable-tick count.
class InverseKinematics final : public systems::LeafSystem {
 public:
  InverseKinematics(std::string name, const TwoLinkGeometry& geometry,
                    const InverseKinematicsOptions& options = {});

  const systems::InputPort<Eigen::Vector2d>& get_position_input() const { return X_; }
  const systems::InputPort<Eigen::Vector2d>& get_velocity_input() const { return V_; }
  const systems::InputPort<Eigen::Vector2d>& get_acceleration_input() const { return A_; }
  const systems::OutputPort<Eigen::Vector2d>& get_q_output() const { return q_; }
  const systems::OutputPort<Eigen::Vector2d>& get_qdot_output() const { return qd_; }
  const systems::OutputPort<Eigen::Vector2d>& get_qddot_output() const { return qdd_; }
  const systems::OutputPort<double>& get_unreachable_ticks_output() const { return bad_; }

  /// Solves for (q_d, q̇_d, q̈_d) with the block's arithmetic; returns false (and writes nothing)
  /// when the target is out of reach or singular.
  bool Solve(const Eigen::Vector2d& X, const Eigen::Vector2d& V, const Eigen::Vector2d& A,
             Eigen::Vector2d* q, Eigen::Vector2d* qdot, Eigen::Vector2d* qddot) const;

 private:
  void Update(const systems::Context& context, std::span<double> state) const;
  void CalcHeld(const systems::Context& context, int begin, Eigen::Vector2d* y) const;
  void CalcQ(const systems::Context& c, Eigen::Vector2d* y) const { CalcHeld(c, 0, y); }
  void CalcQdot(const systems::Context& c, Eigen::Vector2d* y) const { CalcHeld(c, 2, y); }
  void CalcQddot(const systems::Context& c, Eigen::Vector2d* y) const { CalcHeld(c, 4, y); }
  void CalcUnreachableTicks(const systems::Context& c, double* y) const;

  TwoLinkKinematics kinematics_;
  InverseKinematicsOptions options_;
  systems::InputPort<Eigen::Vector2d> X_, V_, A_;
  systems::OutputPort<Eigen::Vector2d> q_, qd_, qdd_;
  systems::OutputPort<double> bad_;
};

}  // namespace forcesync::control
