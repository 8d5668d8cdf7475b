#pragma once

#include <Eigen/Core>
#include <string>

#include "systems/framework/leaf_system.h"

namespace forcesync::control {

/// The damping-control baseline's rest position ("impedance control", Section 5.1, docs/equations.md §2):
/// x0 fixed at the start position, so x_d = x0 − f' (11). Use it with an ImpedanceFilter whose
/// g_d = 0 (pure damping c_d; the recipe's c_d = 150 N s/m, m_d = 1.5 kg) and no estimator.
///
///                ┌───────────────────┐──▶ x0    double [m]     x_rest
///   f_filtered ─▶│ FixedRestPosition │──▶ x_d   double [m]     x_rest − f'
///                └───────────────────┘──▶ X_d   Vector2d [m]   x_d on `axis`, other_axis_value
///                                                               on the other
///
/// Input: f_filtered double [m] (f'_k, ImpedanceFilter). x0 has no feedthrough; x_d and X_d read
/// f_filtered directly (all TimeInvariant). Stateless.
/// Parameters: numeric "x_rest" [m] (any finite value; the recipe's x_start = 0.2 m); structural
/// axis ∈ {0, 1}, other_axis_value [m] (finite; the recipe's y_d = 0).
class FixedRestPosition final : public systems::LeafSystem {
 public:
  FixedRestPosition(std::string name, double x_rest, int axis = 0, double other_axis_value = 0.0);

  const systems::InputPort<double>& get_filtered_force_input() const { return f_filtered_; }
  const systems::OutputPort<double>& get_rest_position_output() const { return x0_; }
  const systems::OutputPort<double>& get_command_output() const { return x_d_; }
  const systems::OutputPort<Eigen::Vector2d>& get_planar_command_output() const { return X_d_; }

 private:
  void CalcRestPosition(const systems::Context& context, double* x0) const;
  void CalcCommand(const systems::Context& context, double* x_d) const;
  void CalcPlanarCommand(const systems::Context& context, Eigen::Vector2d* X_d) const;

  int axis_;
  double other_;
  int x_rest_;
  systems::InputPort<double> f_filtered_;
  systems::OutputPort<double> x0_, x_d_;
  systems::OutputPort<Eigen::Vector2d> X_d_;
};

}  // namespace forcesync::control
