#pragma once

#include <memory>

#include "diagrams/arm_config.h"
#include "diagrams/outer_loop.h"
#include "systems/framework/diagram.h"

namespace forcesync::diagrams {

/// The port names of the paper's arm controller: what crosses between it and a world.
namespace arm_ports {
inline constexpr const char* kInteractionForce = "interaction_force";  ///< double [N], paper's sign
inline constexpr const char* kTipPosition = "tip_position";            ///< Vector2d [m]
inline constexpr const char* kTipVelocity = "tip_velocity";            ///< Vector2d [m/s]
inline constexpr const char* kJointState = "joint_state";    ///< Vector4d (q [rad], q̇ [rad/s])
inline constexpr const char* kJointTorque = "joint_torque";  ///< Vector2d [N m], the command
}  // namespace arm_ports

/// The paper's controller for the planar two-link arm (Section 5.1) as a diagram of its own, with
/// the narrow boundary a real robot's controller has: measurements in, a joint-torque command out.
/// Every block is discrete at config.controller_period:
///
///   interaction_force ─┐
///   tip_position ──────┤ MeasurementSampler ─f,x,ẋ─▶ outer loop (AddOuterLoop: impedance filter,
///   tip_velocity ──────┤  "sensor"                    the law, rest position) ─X_d─▶
///   joint_state ───────┘                    ReferenceShaper<2> "shaper" ─▶ inverse kinematics "ik"
///                               ─q_d─▶ AdaptiveInnerLoop (6)-(8) "inner_loop" ─▶ joint_torque
///
/// Inputs (arm_ports): interaction_force double [N] (the paper's sign: f < 0 when the robot lags
/// the intention), tip_position Vector2d [m], tip_velocity Vector2d [m/s], joint_state Vector4d.
/// Output: joint_torque Vector2d [N m]. Further outputs, for loggers and monitors: the outer loop's
/// (controller_ports: f_filtered [m], x0 [m], x_d [m], estimate with a law, sampled_force [N],
/// sampled_x [m], sampled_xdot [m/s]), upsilon_hat (Eigen::VectorXd, 3), joint_error Vector2d
/// [rad] (q_d − q), q_d Vector2d [rad]. The law is the one config.loop.law names (the intention
/// law registry); the inverse kinematics is closed-form (InverseKinematics) or integrated
/// (IntegratedInverseKinematics), config.ik_kind.
/// Nothing here knows which world it runs against. Throws std::invalid_argument /
/// systems::ParameterError naming the key or block and the value.
std::unique_ptr<systems::Diagram> BuildArmController(const ArmConfig& config);

/// The arm controller's outer loop (impedance filter, estimator, rest position) along x, started
/// at the tip position of config's start pose (the controller's own model of the arm), the
/// command's y held at the start's.
OuterLoopSettings ArmOuterLoopSettings(const ArmConfig& config);

}  // namespace forcesync::diagrams
