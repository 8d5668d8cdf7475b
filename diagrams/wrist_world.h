#pragma once

#include <memory>

#include "diagrams/wrist_config.h"
#include "systems/framework/diagram.h"

namespace forcesync::diagrams {

/// The simulated world of the paper's experiment (Section 5.2), on the other side of the wrist
/// controller's boundary (joint_ports): an EPOS2 drive model, the motor and its transmission, the
/// wrist joint, the hand that guides it towards the intention θ_h(t), and the torque sensor:
///
///   drive_setpoint ─▶ Epos2MotionRegulator "motion_regulator" (1 kHz, config.drive_mode)
///        ─i_d─▶ Epos2CurrentRegulator "current_regulator" (10 kHz PI, ±0.9 V_CC) ─u─▶
///        GearedMotor "motor" (L di/dt = u − R i − k_t N θ̇) ─τ_m = η N k_t i─▶
///        SingleJointPlant "joint" (J θ̈ + b θ̇ = τ_m + τ_ext, J = J_link + N² J_rotor) ─θ, θ̇─┐
///   ┌───────────────────────────────────────────────────────────────────────────────────────┘
///   └─▶ JointHumanLimb "human" (τ = c_h θ̇ + k_h (θ − θ_h) + δ; τ_ext = −τ) ◀─ θ_h "intention"
///        τ ─▶ sensor model ("force_sensor", "sensor_delay"; only when not ideal) ─▶
///        external_torque
///
/// Input: drive_setpoint double (θ_d [rad], θ̇_d [rad/s] or i_d [A] by config.drive_mode).
/// Outputs: external_torque double [N m] (what the sensor measures, the paper's sign), angle θ
/// [rad], angular_velocity θ̇ [rad/s] (the drive's encoder, exact); for loggers and monitors:
/// true_torque τ [N m] (the limb's), intention θ_h [rad], motor_current i [A], motor_voltage u
/// [V], current_demand i_d [A]. The intention is AddIntentionSource's: minimum-jerk point to point,
/// forward and back between two angles (periodic, arbitrary), or a recording; with
/// human.adaptation_rate > 0 it adapts towards the joint's angle (AddAdaptingHuman). The joint
/// starts at rest at config.StartPosition(); no gravity acts about its axis.
std::unique_ptr<systems::Diagram> BuildWristWorld(const WristConfig& config);

/// The name of BuildWristWorldWithDemandKind's second input.
inline constexpr char kDriveDemandKind[] = "drive_demand_kind";

/// BuildWristWorld's world, wired the same, with the drive's power stage switched at run time: a
/// second input "drive_demand_kind" (plants::Epos2DemandKind: power off, position, velocity,
/// current) chooses what drive_setpoint means (θ_d [rad], θ̇_d [rad/s], i_d [A]) tick by tick, as
/// the state machine of an emulated EPOS2 does; config.drive_mode is not used. The motion
/// regulator restarts from zero when the kind changes, power off demands no current at once, and
/// a current demand goes straight to the current regulator (Epos2MotionRegulator with
/// demand_kind_input). For the rig emulator (emulation/simulated_wrist_physics.h).
std::unique_ptr<systems::Diagram> BuildWristWorldWithDemandKind(const WristConfig& config);

}  // namespace forcesync::diagrams
