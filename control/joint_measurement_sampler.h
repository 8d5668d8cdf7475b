#pragma once

#include <string>

#include "systems/framework/leaf_system.h"

namespace forcesync::control {

/// The joint-space controller's sensor read (the wrist of the paper's Section 5.2): samples the
/// external torque and the joint's angle and rate at every controller tick and holds them until the
/// next. Discrete, period `period` [s] (default 1 ms), offset 0. Its outputs carry the names the
/// outer loop reads (MeasurementSampler's "f", "x", "xdot"), in joint units:
///
///                     ┌─────────────────────────┐──▶ f      double [N m]    τ_k
///   external_torque ─▶│ JointMeasurementSampler │──▶ x      double [rad]    θ_k
///   angle ───────────▶│    (sample & hold)      │──▶ xdot   double [rad/s]  θ̇_k
///   angular_velocity ▶│                         │
///                     └─────────────────────────┘
///
/// Inputs: external_torque τ [N m] with the paper's sign (τ < 0 when the joint lags the intention;
/// plants::JointHumanLimb's "torque", or a torque sensor reading mapped to the joint axis), angle
/// θ [rad], angular_velocity θ̇ [rad/s] (a simulated joint, or a drive's position and velocity
/// actual values). Outputs show the samples of the last tick (Feedthrough::None().TimeInvariant()).
/// State: none. Cache (3): [τ_k, θ_k, θ̇_k], initially 0 (overwritten at t = 0). Structural
/// parameter: period > 0 [s].
class JointMeasurementSampler final : public systems::LeafSystem {
 public:
  explicit JointMeasurementSampler(std::string name, double period = 1e-3);

  const systems::InputPort<double>& get_external_torque_input() const { return torque_in_; }
  const systems::InputPort<double>& get_angle_input() const { return angle_in_; }
  const systems::InputPort<double>& get_angular_velocity_input() const { return velocity_in_; }
  const systems::OutputPort<double>& get_force_output() const { return f_; }
  const systems::OutputPort<double>& get_x_output() const { return x_; }
  const systems::OutputPort<double>& get_xdot_output() const { return xdot_; }
  double period() const { return period_; }

 private:
  void Sample(const systems::Context& context, std::span<double> state) const;
  void CalcTorque(const systems::Context& c, double* y) const { *y = cache(c)[0]; }
  void CalcAngle(const systems::Context& c, double* y) const { *y = cache(c)[1]; }
  void CalcRate(const systems::Context& c, double* y) const { *y = cache(c)[2]; }

  double period_;
  systems::InputPort<double> torque_in_, angle_in_, velocity_in_;
  systems::OutputPort<double> f_, x_, xdot_;
};

}  // namespace forcesync::control
