#pragma once

#include <string>

#include "control/axis_vector.h"
#include "systems/framework/leaf_system.h"

namespace forcesync::control {

/// Smooths the position command x_d into a twice-differentiable reference (x_r, ẋ_r, ẍ_r) for the
/// inverse kinematics or a drive's position loop: a critically damped second-order filter on each
/// of N components (docs/equations.md §8: differencing the sampled x_d diverges, the filter does
/// not):
///
///     ẍ_r = ω_n² (x_d − x_r) − 2 ω_n ẋ_r.
///
/// Discrete at the controller period dt (default 1 ms, offset 0), docs/controller_recipe.md §4
/// stage 4, state (x_r, ẋ_r) per component:
///
///     outputs for tick k:  x_r,k, ẋ_r,k (the state), ẍ_r,k = ω_n² (x_d,k − x_r,k) − 2 ω_n ẋ_r,k
///                          (algebraic in the tick-k command);
///     update (exact ZOH, x_d held):  [x_r; ẋ_r]_{k+1} = Φ [x_r; ẋ_r]_k + Γ x_d,k,
///                          [Φ Γ; 0 1] = expm([[0, 1, 0], [−ω_n², −2ω_n, ω_n²], [0, 0, 0]] dt).
///
///         ┌─────────────────┐──▶ X_r       AxisVector<N> [m or rad]
///   X_d ─▶│ ReferenceShaper │──▶ Xdot_r    AxisVector<N> [m/s or rad/s]
///         └─────────────────┘──▶ Xddot_r   AxisVector<N> [m/s² or rad/s²]
/// Ports: AxisVector<N> (double for N = 1: a joint's angle; Eigen::Vector2d for N = 2: the arm's
/// tip). Input X_d (RestPosition's or FixedRestPosition's "X_d" for the arm, "x_d" for a joint).
/// Outputs are computed at the tick and held (no feedthrough, TimeInvariant).
/// Parameters: numeric "omega" ω_n [rad/s] in (0, 1e6] (the recipe's 25; docs/equations.md §8
/// and recipe §9 for the stability boundary); structural: the initial x_r (finite; the start
/// position), initial ẋ_r = 0, period dt > 0 [s].
/// Discrete state (2N): x_r, ẋ_r per component ("X_r[i]", "Xdot_r[i]"; "x_r", "xdot_r" for N = 1).
/// Cache (3N + 9): the held outputs x_r,k, ẋ_r,k, ẍ_r,k, and Φ, Γ with the ω_n they were computed
/// for (CachedSecondOrderStep).
template <int N>
class ReferenceShaper final : public systems::LeafSystem {
 public:
  using Signal = AxisVector<N>;

  ReferenceShaper(std::string name, double omega, const Signal& initial_position,
                  double period = 1e-3);

  const systems::InputPort<Signal>& get_input() const { return xd_; }
  const systems::OutputPort<Signal>& get_position_output() const { return xr_; }
  const systems::OutputPort<Signal>& get_velocity_output() const { return vr_; }
  const systems::OutputPort<Signal>& get_acceleration_output() const { return ar_; }
  double period() const { return period_; }

 private:
  void Update(const systems::Context& context, std::span<double> state) const;
  void CalcHeld(const systems::Context& context, int which, Signal* y) const;
  void CalcPosition(const systems::Context& c, Signal* y) const { CalcHeld(c, 0, y); }
  void CalcVelocity(const systems::Context& c, Signal* y) const { CalcHeld(c, 1, y); }
  void CalcAcceleration(const systems::Context& c, Signal* y) const { CalcHeld(c, 2, y); }

  double period_;
  int omega_;
  systems::InputPort<Signal> xd_;
  systems::OutputPort<Signal> xr_, vr_, ar_;
};

extern template class ReferenceShaper<1>;
extern template class ReferenceShaper<2>;

}  // namespace forcesync::control
