#pragma once

#include <Eigen/Core>
#include <string>

#include "systems/framework/leaf_system.h"

namespace forcesync::control {

/// Smooths the position command X_d into a twice-differentiable reference (X_r, Ẋ_r, Ẍ_r) for the
/// inverse kinematics: a critically damped second-order filter on each Cartesian component
/// (EQUATIONS §8: differencing the sampled x_d diverges, the filter does not):
///
///     ẍ_r = ω_n² (x_d − x_r) − 2 ω_n ẋ_r.
///
/// Discrete at the controller period dt (default 1 ms, offset 0), docs/controller_recipe.md §4
/// stage 4, state (x_r, ẋ_r) per component:
///
///     outputs for tick k:  X_r,k, Ẋ_r,k (the state), Ẍ_r,k = ω_n² (X_d,k − X_r,k) − 2 ω_n Ẋ_r,k
///                          (algebraic in the tick-k command);
///     update (exact ZOH, X_d held):  [x_r; ẋ_r]_{k+1} = Φ [x_r; ẋ_r]_k + Γ x_d,k,
///                          [Φ Γ; 0 1] = expm([[0, 1, 0], [−ω_n², −2ω_n, ω_n²], [0, 0, 0]] dt).
///
///         ┌─────────────────┐──▶ X_r       Vector2d [m]
///   X_d ─▶│ ReferenceShaper │──▶ Xdot_r    Vector2d [m/s]
///         └─────────────────┘──▶ Xddot_r   Vector2d [m/s²]
/// Input: X_d Vector2d [m] (RestPosition's or FixedRestPosition's "X_d"). Outputs are computed at
/// the tick and held (no feedthrough, TimeInvariant).
/// Parameters: numeric "omega" ω_n [rad/s] in (0, 1e6] (the recipe's 25; EQUATIONS §8 and recipe
/// §9 for the stability boundary); structural: the initial X_r [m] (finite; the start tip position
/// φ(q0)), initial Ẋ_r = 0, period dt > 0 [s].
/// Discrete state (19): [X_r (2), Ẋ_r (2), held X_r, Ẋ_r, Ẍ_r (6), cache (9) of Φ, Γ and the ω_n
/// they were computed for (CachedSecondOrderStep)].
class ReferenceShaper final : public systems::LeafSystem {
 public:
  ReferenceShaper(std::string name, double omega, const Eigen::Vector2d& initial_position,
                  double period = 1e-3);

  const systems::InputPort<Eigen::Vector2d>& get_input() const { return xd_; }
  const systems::OutputPort<Eigen::Vector2d>& get_position_output() const { return xr_; }
  const systems::OutputPort<Eigen::Vector2d>& get_velocity_output() const { return vr_; }
  const systems::OutputPort<Eigen::Vector2d>& get_acceleration_output() const { return ar_; }
  double period() const { return period_; }

 private:
  double period_;
  int omega_;
  systems::InputPort<Eigen::Vector2d> xd_;
  systems::OutputPort<Eigen::Vector2d> xr_, vr_, ar_;
};

}  // namespace forcesync::control
