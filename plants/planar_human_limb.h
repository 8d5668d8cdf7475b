#pragma once

#include <Eigen/Core>
#include <array>
#include <string>

#include "plants/human_limb.h"
#include "systems/framework/leaf_system.h"

namespace forcesync::plants {

/// Parameters of PlanarHumanLimb, per base axis (X, Y); ranges as in HumanLimbParameters.
struct PlanarHumanLimbParameters {
  Eigen::Vector2d c_h = Eigen::Vector2d(1.0, 1.0);    ///< [N s/m], ≥ 0
  Eigen::Vector2d k_h = Eigen::Vector2d(50.0, 50.0);  ///< [N/m], > 0
  Eigen::Vector2d k1 = Eigen::Vector2d(0.4, 0.4);     ///< [N/m], ≥ 0
  Eigen::Vector2d k2 = Eigen::Vector2d(0.1, 0.1);     ///< [N s/m], ≥ 0
  /// Which axes the human acts along; an inactive axis is interaction-free (f = 0 there). At least
  /// one must be active. Default: X only, the paper.
  std::array<bool, 2> active = {true, false};
  /// Custom δ per axis (empty: the paper's −(k1 x − k2 ẋ)/(1 + x² + ẋ²) with that axis' k1, k2).
  std::array<LimbDisturbance, 2> delta;
};

/// The limb model (4), (13) of HumanLimb applied independently along each active base axis i:
///
///     f_i = c_h,i ẋ_i + k_h,i (x_i − x_h,i) + δ_i(x_i, ẋ_i),   f_i = 0 on an inactive axis,
///
/// with the same sign convention (EQUATIONS §1: f_i < 0 when x_i < x_h,i; the human pushes the
/// robot with −f). Continuous and stateless.
///
///                 ┌─────────────────┐
///   x_h ─────────▶│                 │──▶ f                Vector2d [N]   per axis, paper's sign
///   tip_position ▶│ PlanarHumanLimb │
///   tip_velocity ▶│                 │──▶ force_on_robot   Vector2d [N]   −f
///                 └─────────────────┘
///
/// Inputs: x_h Vector2d [m] (the intention per axis; an inactive component is ignored),
/// tip_position Vector2d [m], tip_velocity Vector2d [m/s]. Outputs: direct feedthrough from all
/// (Feedthrough::All().TimeInvariant()).
/// Parameters: numeric "c_h[i]", "k_h[i]", "k1[i]", "k2[i]" for the active axes i (ranges as in
/// HumanLimb); structural: active, delta.
class PlanarHumanLimb final : public systems::LeafSystem {
 public:
  explicit PlanarHumanLimb(std::string name, PlanarHumanLimbParameters parameters = {});

  const systems::InputPort<Eigen::Vector2d>& get_intention_input() const { return xh_; }
  const systems::InputPort<Eigen::Vector2d>& get_tip_position_input() const { return X_; }
  const systems::InputPort<Eigen::Vector2d>& get_tip_velocity_input() const { return V_; }
  const systems::OutputPort<Eigen::Vector2d>& get_force_output() const { return f_; }
  const systems::OutputPort<Eigen::Vector2d>& get_force_on_robot_output() const { return F_; }
  bool active(int axis) const { return active_[axis]; }

 private:
  Eigen::Vector2d Force(const systems::Context& c) const;

  std::array<bool, 2> active_;
  std::array<LimbDisturbance, 2> delta_;
  int c_h_[2] = {-1, -1}, k_h_[2] = {-1, -1}, k1_[2] = {-1, -1}, k2_[2] = {-1, -1};
  systems::InputPort<Eigen::Vector2d> xh_, X_, V_;
  systems::OutputPort<Eigen::Vector2d> f_, F_;
};

}  // namespace forcesync::plants
