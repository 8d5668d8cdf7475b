#pragma once

#include <string>

#include "systems/framework/leaf_system.h"

namespace forcesync::control {

/// The velocity setpoint for a drive in velocity mode, from the shaped joint reference: the
/// reference rate plus a proportional correction of the position error,
///
///     θ̇_d = θ̇_r + k_θ (θ_r − θ),
///
/// so that the joint tracks θ_r (and the outer loop's assumption x ≈ x_d holds) although the drive
/// only closes a velocity loop: without the correction the angle would drift by whatever the
/// drive's velocity loop lets slip.
///
///                ┌───────────────────────┐
///   theta_r ────▶│                       │
///   thetadot_r ─▶│ JointVelocitySetpoint │──▶ velocity_setpoint   θ̇_d [rad/s]
///   theta ──────▶│                       │
///                └───────────────────────┘
/// Inputs: theta_r θ_r [rad], thetadot_r θ̇_r [rad/s] (ReferenceShaper<1>'s X_r, Xdot_r), theta θ
/// [rad] (the sampled angle, JointMeasurementSampler's "x"). Stateless and algebraic: the output
/// reads all inputs (Feedthrough::All().TimeInvariant()), so it follows the tick's samples.
/// Parameter: numeric "position_gain" k_θ [1/s] in [0, 1e6].
class JointVelocitySetpoint final : public systems::LeafSystem {
 public:
  JointVelocitySetpoint(std::string name, double position_gain);

  const systems::InputPort<double>& get_position_reference_input() const { return theta_r_; }
  const systems::InputPort<double>& get_velocity_reference_input() const { return thetadot_r_; }
  const systems::InputPort<double>& get_angle_input() const { return theta_; }
  const systems::OutputPort<double>& get_setpoint_output() const { return setpoint_; }

 private:
  void CalcSetpoint(const systems::Context& context, double* y) const;

  int gain_;
  systems::InputPort<double> theta_r_, thetadot_r_, theta_;
  systems::OutputPort<double> setpoint_;
};

}  // namespace forcesync::control
