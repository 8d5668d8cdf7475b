#pragma once

#include <Eigen/Core>
#include <string>

#include "control/intention_estimate.h"
#include "control/intention_law_options.h"
#include "systems/framework/leaf_system.h"

namespace forcesync::control {

/// The rest position of the impedance model (15)-(16), and the position command x_d = x0 − f' (11):
///
///     x_δ = k̂1 sgn(x f) x + k̂2 sgn(ẋ f) ẋ,     x0 = f' + x̂_h − ĉ_h ẋ + x_δ,     x_d = x0 − f'
///
/// (docs/controller_recipe.md §4 stage 3; x_d computed literally as x0 − f', sgn(0) = 0). Stateless
/// and algebraic: it evaluates whenever its inputs change, i.e. right after the estimator's update
/// at each tick, so it sees that tick's (pre-update) estimates and samples.
///
///                ┌──────────────┐
///   f_filtered ─▶│              │──▶ x0    double [m]     rest position (15)
///   estimate ───▶│ RestPosition │──▶ x_d   double [m]     x0 − f' (11)
///   f ──────────▶│  (15)-(16)   │──▶ X_d   Vector2d [m]   x_d on `axis`, `other_axis_value` on the
///   x ──────────▶│              │                         other (ReferenceShaper's input)
///   xdot ───────▶│              │
///                └──────────────┘
/// Inputs: f_filtered double [m] (f'_k, ImpedanceFilter), estimate IntentionEstimate (an intention
/// estimator's "estimate"), f double [N], x double [m], xdot double [m/s] (sampled,
/// MeasurementSampler). All outputs have direct feedthrough from all inputs (TimeInvariant).
/// Parameters (structural): axis ∈ {0, 1} along which the human acts; other_axis_value [m]
/// (finite), the constant command on the interaction-free axis (the recipe holds y_d = 0);
/// boundary_layer φ [N] ≥ 0 (IntentionLawOptions::boundary_layer: x_δ = (k̂1|x| + k̂2|ẋ|)
/// sat(f/φ); 0 = the paper's sgn, bit for bit). The x_d output makes a separate subtraction block
/// unnecessary.
class RestPosition final : public systems::LeafSystem {
 public:
  explicit RestPosition(std::string name, int axis = 0, double other_axis_value = 0.0,
                        double boundary_layer = 0.0);

  const systems::InputPort<double>& get_filtered_force_input() const { return f_filtered_; }
  const systems::InputPort<IntentionEstimate>& get_estimate_input() const { return estimate_; }
  const systems::InputPort<double>& get_force_input() const { return f_; }
  const systems::InputPort<double>& get_x_input() const { return x_; }
  const systems::InputPort<double>& get_xdot_input() const { return xdot_; }
  const systems::OutputPort<double>& get_rest_position_output() const { return x0_; }
  const systems::OutputPort<double>& get_command_output() const { return x_d_; }
  const systems::OutputPort<Eigen::Vector2d>& get_planar_command_output() const { return X_d_; }

  /// x0 of (15)-(16) for these values (the block's arithmetic), with the boundary layer φ [N].
  static double Compute(double f_filtered, const IntentionEstimate& e, double f, double x,
                        double xdot, double boundary_layer = 0.0) {
    const double x_delta = RobustTerm(e, f, x, xdot, boundary_layer);
    return f_filtered + e.x_h_hat - e.c_h_hat * xdot + x_delta;
  }
  double boundary_layer() const { return boundary_layer_; }

 private:
  double RestOf(const systems::Context& context) const;
  void CalcRestPosition(const systems::Context& context, double* x0) const;
  void CalcCommand(const systems::Context& context, double* x_d) const;
  void CalcPlanarCommand(const systems::Context& context, Eigen::Vector2d* X_d) const;

  int axis_;
  double other_;
  double boundary_layer_;
  systems::InputPort<double> f_filtered_;
  systems::InputPort<IntentionEstimate> estimate_;
  systems::InputPort<double> f_, x_, xdot_;
  systems::OutputPort<double> x0_, x_d_;
  systems::OutputPort<Eigen::Vector2d> X_d_;
};

}  // namespace forcesync::control
