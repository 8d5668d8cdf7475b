#pragma once

#include <string>

#include "systems/framework/leaf_system.h"

namespace forcesync::control {

/// The controller's own model of a drive-driven joint and the gains of its computed-torque law.
struct JointComputedTorqueSettings {
  double inertia = 0.013375;         ///< Ĵ [kg m²] > 0 (link and reflected rotor)
  double viscous_friction = 0.02;    ///< b̂ [N m s/rad] ≥ 0
  double torque_per_ampere = 1.036;  ///< K̂_τ = η N k_t [N m/A] > 0
  double kp = 900.0;                 ///< [1/s²] ≥ 0 (ω² for ω = 30 rad/s)
  double kd = 60.0;                  ///< [1/s] ≥ 0 (2ζω, ζ = 1)
};

/// The current setpoint for a drive in current mode: computed torque on the controller's model of
/// the joint (Ĵ θ̈ + b̂ θ̇ = K̂_τ i − τ_ext, the human applying −τ), with PD feedback on the
/// shaped reference and the measured external torque compensated — the joint-space counterpart of
/// the arm's inner loop (6), which adds Jᵀ F:
///
///     i_d = [ Ĵ (θ̈_r + k_d (θ̇_r − θ̇) + k_p (θ_r − θ)) + b̂ θ̇ + τ ] / K̂_τ.
///
/// With a perfect model the tracking error obeys ë + k_d ė + k_p e = 0.
///
///                     ┌────────────────────────────┐
///   theta_r ─────────▶│                            │
///   thetadot_r ──────▶│                            │
///   thetaddot_r ─────▶│ JointComputedTorqueCurrent │──▶ current_setpoint   i_d [A]
///   theta ───────────▶│                            │
///   thetadot ────────▶│                            │
///   external_torque ─▶│                            │
///                     └────────────────────────────┘
/// Inputs: theta_r [rad], thetadot_r [rad/s], thetaddot_r [rad/s²] (ReferenceShaper<1>), theta
/// [rad], thetadot [rad/s], external_torque τ [N m] (paper's sign; JointMeasurementSampler's x,
/// xdot, f). Stateless and algebraic (Feedthrough::All().TimeInvariant()).
/// Parameters (numeric): "inertia" Ĵ > 0, "viscous_friction" b̂ ≥ 0, "torque_per_ampere" K̂_τ > 0,
/// "kp" ≥ 0, "kd" ≥ 0 (all ≤ 1e12). The drive limits the current; this block does not.
class JointComputedTorqueCurrent final : public systems::LeafSystem {
 public:
  JointComputedTorqueCurrent(std::string name, const JointComputedTorqueSettings& settings);

  const systems::InputPort<double>& get_position_reference_input() const { return theta_r_; }
  const systems::InputPort<double>& get_velocity_reference_input() const { return thetadot_r_; }
  const systems::InputPort<double>& get_acceleration_reference_input() const {
    return thetaddot_r_;
  }
  const systems::InputPort<double>& get_angle_input() const { return theta_; }
  const systems::InputPort<double>& get_angular_velocity_input() const { return thetadot_; }
  const systems::InputPort<double>& get_external_torque_input() const { return torque_; }
  const systems::OutputPort<double>& get_setpoint_output() const { return setpoint_; }

 private:
  void CalcSetpoint(const systems::Context& context, double* i_d) const;

  int J_, b_, K_, kp_, kd_;
  systems::InputPort<double> theta_r_, thetadot_r_, thetaddot_r_, theta_, thetadot_, torque_;
  systems::OutputPort<double> setpoint_;
};

}  // namespace forcesync::control
