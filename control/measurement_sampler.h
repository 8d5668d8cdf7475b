#pragma once

#include <Eigen/Core>
#include <string>

#include "systems/framework/leaf_system.h"

namespace forcesync::control {

/// The controller's sensor read: samples the interaction force and the arm's state at every
/// controller tick and holds them until the next (recipe §2: f_k, x_k, ẋ_k, q_k, q̇_k, no noise,
/// no delay). Discrete, period `period` [s] (default 1 ms), offset 0.
///
///                 ┌────────────────────┐──▶ f       double [N]     f_k + f_bias
///   f_measured ──▶│                    │──▶ x       double [m]     X_k[axis]
///   tip_position ▶│ MeasurementSampler │──▶ xdot    double [m/s]   Ẋ_k[axis]
///   tip_velocity ▶│  (sample & hold)   │──▶ F       Vector2d [N]   f_k on `axis`, 0 on the other
///   joint_state ─▶│                    │──▶ X, Xdot Vector2d [m], [m/s]  tip position, velocity
///                 └────────────────────┘──▶ q, qdot Vector2d [rad], [rad/s]
///
/// Inputs: f_measured double [N], the interaction force with the paper's sign (docs/equations.md §1:
/// f < 0 when the robot lags the intention; plants::HumanLimb's "f"); tip_position, tip_velocity
/// Vector2d [m], [m/s] (base X, Y); joint_state Eigen::Vector4d (q1, q2 [rad], q̇1, q̇2 [rad/s]),
/// as output by plants::TwoLinkArmPlant.
///
/// Outputs: all show the discrete state (Feedthrough::None().TimeInvariant()): the values sampled
/// at the last tick, held. "F" is the measured interaction force as a planar vector in the paper's
/// sign (the force the human applies to the robot is −F); AdaptiveInnerLoop compensates it.
///
/// State: none (sample and hold remembers nothing the next tick needs). Cache (9): the samples of
/// the last tick, [f, X (2), Ẋ (2), q (2), q̇ (2)], initially 0 (overwritten at t = 0).
///
/// Parameters: numeric "f_bias" [N] (a constant sensor offset added to f; default 0, any finite
/// value); structural `axis` ∈ {0 (X), 1 (Y)}, the direction the human acts along; period > 0 [s].
class MeasurementSampler final : public systems::LeafSystem {
 public:
  MeasurementSampler(std::string name, int axis = 0, double period = 1e-3, double f_bias = 0.0);

  const systems::InputPort<double>& get_force_input() const { return f_in_; }
  const systems::InputPort<Eigen::Vector2d>& get_tip_position_input() const { return x_in_; }
  const systems::InputPort<Eigen::Vector2d>& get_tip_velocity_input() const { return v_in_; }
  const systems::InputPort<Eigen::Vector4d>& get_joint_state_input() const { return js_in_; }

  const systems::OutputPort<double>& get_force_output() const { return f_out_; }
  const systems::OutputPort<double>& get_x_output() const { return x_out_; }
  const systems::OutputPort<double>& get_xdot_output() const { return xd_out_; }
  const systems::OutputPort<Eigen::Vector2d>& get_force_vector_output() const { return F_out_; }
  const systems::OutputPort<Eigen::Vector2d>& get_tip_position_output() const { return X_out_; }
  const systems::OutputPort<Eigen::Vector2d>& get_tip_velocity_output() const { return V_out_; }
  const systems::OutputPort<Eigen::Vector2d>& get_q_output() const { return q_out_; }
  const systems::OutputPort<Eigen::Vector2d>& get_qdot_output() const { return qd_out_; }

  int axis() const { return axis_; }
  double period() const { return period_; }

 private:
  void Sample(const systems::Context& context, std::span<double> state) const;
  void CalcHeldPair(const systems::Context& context, int begin, Eigen::Vector2d* y) const;
  void CalcForce(const systems::Context& c, double* y) const { *y = cache(c)[0]; }
  void CalcX(const systems::Context& c, double* y) const { *y = cache(c)[1 + axis_]; }
  void CalcXdot(const systems::Context& c, double* y) const { *y = cache(c)[3 + axis_]; }
  void CalcForceVector(const systems::Context& context, Eigen::Vector2d* y) const;
  void CalcTipPosition(const systems::Context& c, Eigen::Vector2d* y) const {
    CalcHeldPair(c, 1, y);
  }
  void CalcTipVelocity(const systems::Context& c, Eigen::Vector2d* y) const {
    CalcHeldPair(c, 3, y);
  }
  void CalcQ(const systems::Context& c, Eigen::Vector2d* y) const { CalcHeldPair(c, 5, y); }
  void CalcQdot(const systems::Context& c, Eigen::Vector2d* y) const { CalcHeldPair(c, 7, y); }

  int axis_;
  double period_;
  int bias_;
  systems::InputPort<double> f_in_;
  systems::InputPort<Eigen::Vector2d> x_in_, v_in_;
  systems::InputPort<Eigen::Vector4d> js_in_;
  systems::OutputPort<double> f_out_, x_out_, xd_out_;
  systems::OutputPort<Eigen::Vector2d> F_out_, X_out_, V_out_, q_out_, qd_out_;
};

}  // namespace forcesync::control
