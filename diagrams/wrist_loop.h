#pragma once

#include <memory>

#include "diagrams/wrist_loop_config.h"
#include "diagrams/wrist_world.h"
#include "control/intention_estimate.h"
#include "systems/framework/diagram.h"
#include "systems/simulation/logger.h"

namespace forcesync::diagrams {

/// The paper's experiment (Section 5.2) as a closed loop: the wrist controller
/// (BuildWristController) and a world (BuildWristWorld by default) as two diagrams closed by port
/// name (systems::BuildFeedbackLoop):
///
///   ┌─────────────── "wrist_<scenario>_<controller>" ───────────────┐
///   │   ┌────────────┐ drive_setpoint  ┌─────────┐                  │
///   │   │ controller │────────────────▶│  world  │                  │
///   │   │            │◀────────────────│         │                  │
///   │   └────────────┘ external_torque, angle, angular_velocity     │
///   └────────────────────────────────────────────────────────────────┘
///
/// Swapping the world is the factory argument of BuildWristLoop; the controller is the same
/// diagram whatever it runs against.
struct WristLoop {
  std::unique_ptr<systems::Diagram> diagram;
  WristLoopConfig config;
  const systems::Diagram* controller = nullptr;  ///< subsystem "controller"
  const systems::Diagram* world = nullptr;       ///< subsystem "world"

  /// The ports the trajectory, the metrics and the monitors read. The world-specific ones are
  /// invalid when the world does not export them (a robot knows no true torque or intention).
  systems::OutputPort<double> measured_torque;   ///< world.external_torque [N m]
  systems::OutputPort<double> true_torque;       ///< world.true_torque [N m] (else invalid)
  systems::OutputPort<double> intention;         ///< world.intention [rad] (else invalid)
  systems::OutputPort<double> motor_current;     ///< world.motor_current [A] (else invalid)
  systems::OutputPort<double> angle;             ///< world.angle [rad]
  systems::OutputPort<double> angular_velocity;  ///< world.angular_velocity [rad/s]
  systems::OutputPort<double> filtered_torque;   ///< controller.f_filtered [rad]
  systems::OutputPort<double> rest_position;     ///< controller.x0 [rad]
  systems::OutputPort<double> command;           ///< controller.x_d [rad]
  systems::OutputPort<double> reference;         ///< controller.theta_r [rad]
  systems::OutputPort<double> setpoint;          ///< controller.drive_setpoint
  systems::OutputPort<control::IntentionEstimate> estimate;  ///< invalid for impedance

  /// The torque the metrics are about: true_torque if the world has it, else measured_torque.
  const systems::OutputPort<double>& torque() const {
    return true_torque.valid() ? true_torque : measured_torque;
  }

  /// Adds the trajectory columns to `logger`: t, theta, thetadot, theta_h (if the world has an
  /// intention), tau (torque()), x0, xd, theta_r, setpoint, current (if the world has one), then
  /// xh_hat, ch_hat, k1_hat, k2_hat (estimator controllers only), tau_filtered, and tau_measured
  /// when the sensor is not ideal or the world has no true torque.
  void AddTrajectoryColumns(systems::Logger* logger) const;
};

/// Builds the loop of `config` against the world `world` makes. Throws std::invalid_argument
/// (config) or systems::ParameterError (a block) with the offending key or block and value, and
/// systems::DiagramError when the world's boundary does not fit the controller's (naming the
/// ports). Besides the joint_ports boundary the world may export "true_torque", "intention" and
/// "motor_current" (double).
WristLoop BuildWristLoop(const WristLoopConfig& config,
                         const WristWorldFactory& world = BuildWristWorld);

}  // namespace forcesync::diagrams
