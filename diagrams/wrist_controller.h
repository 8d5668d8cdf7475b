#pragma once

#include <memory>

#include "diagrams/wrist_config.h"
#include "systems/framework/diagram.h"

namespace forcesync::diagrams {

/// The port names of the wrist (joint-space) controller: what crosses between it and a world, the
/// simulated wrist (BuildWristWorld) or the robot's EPOS2 joint with its force/torque sensor.
namespace joint_ports {
inline constexpr const char* kExternalTorque = "external_torque";    ///< double [N m], paper's sign
inline constexpr const char* kAngle = "angle";                       ///< double [rad]
inline constexpr const char* kAngularVelocity = "angular_velocity";  ///< double [rad/s]
/// double, the command: θ_d [rad], θ̇_d [rad/s] or i_d [A] by config.drive_mode.
inline constexpr const char* kDriveSetpoint = "drive_setpoint";
}  // namespace joint_ports

/// The paper's controller for one joint driven by a drive that closes its own loop (Section 5.2:
/// the wrist of the robot "Nancy", a Maxon EPOS2 in position mode), as a diagram with the narrow
/// boundary of the real one: measurements in, the drive's setpoint out. Every block is discrete at
/// config.controller_period (1 ms); the same blocks as the arm's outer loop, in joint units
/// (x ↦ θ [rad], f ↦ τ [N m]):
///
///   external_torque ─┐
///   angle ───────────┤ JointMeasurementSampler ─f,x,ẋ─▶ outer loop (AddOuterLoop: impedance
///   angular_velocity ┘  "sensor"                        filter (12), the law, rest position (15))
///        ─x_d─▶ ReferenceShaper<1> "shaper" ─θ_r, θ̇_r, θ̈_r─▶ drive setpoint ─▶ drive_setpoint
///
/// The drive setpoint by config.drive_mode:
/// - position: θ_r, the shaped reference (the EPOS2's position regulator tracks it);
/// - velocity: JointVelocitySetpoint "setpoint", θ̇_r + k_θ (θ_r − θ);
/// - current: JointComputedTorqueCurrent "setpoint", computed torque on the controller's own joint
///   model (config.computed_torque) with the measured torque compensated.
///
/// Inputs (joint_ports): external_torque τ double [N m] (the paper's sign: τ < 0 when the joint
/// lags the intention), angle θ double [rad], angular_velocity θ̇ double [rad/s]. Output:
/// drive_setpoint double (rad, rad/s or A). Further outputs, for loggers and monitors: the outer
/// loop's (controller_ports: f_filtered [rad] (τ' of (12)), x0 [rad], x_d [rad], estimate with a
/// law, sampled_force [N m], sampled_x [rad], sampled_xdot [rad/s]) and theta_r [rad]. The law is
/// the one config.loop.law names, with its keys, the ĉ_h law and the robust variants. Nothing here
/// knows which world it runs against: the same diagram runs against the simulated wrist and against
/// the hardware. Throws std::invalid_argument / systems::ParameterError naming the key or block and
/// the value.
std::unique_ptr<systems::Diagram> BuildWristController(const WristConfig& config);

}  // namespace forcesync::diagrams
