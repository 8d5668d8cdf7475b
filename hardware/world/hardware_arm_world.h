#pragma once

#include <array>
#include <memory>

#include "hardware/epos2/epos2_drive.h"
#include "hardware/world/command_gate.h"
#include "hardware/world/joint_drive_train.h"
#include "hardware/world/joint_torque_sensor.h"
#include "hardware/world/sensor_to_hand_mapping.h"
#include "hardware/world/two_link_kinematics.h"
#include "systems/framework/diagram.h"

namespace forcesync::hardware::world {

/// The robot's side of the arm controller's boundary — the two EPOS2 joints (Epos2ArmBlock "arm")
/// and the Net F/T at the hand (HandForceSensorBlock "hand_sensor") — as a diagram "world" with
/// the ports of the simulated arm world (diagrams/arm_world.h), so that the same arm controller
/// closes the loop on either (systems::BuildFeedbackLoop connects by port name), issue 17:
///
///   joint_torque ─▶ arm ──▶ joint_state ─┬──────────────▶ joint_state
///   (or q_d)          ├──▶ tip_position, tip_velocity, motor_current, drive_state
///                     └──────────────────┴▶ hand_sensor ─▶ interaction_force, hand_force,
///                                                          sensor_age, sensor_status,
///                                                          contact_force
///
/// Input: joint_torque Vector2d [N m] in current mode, q_d Vector2d [rad] in position mode (the
/// drives' mode). Outputs as listed (units in the blocks' comments); interaction_force,
/// tip_position, tip_velocity and joint_state are the controller's boundary, the others are for
/// the log and the supervisor. Discrete only, at `period` [s] > 0. Drives, sensor and gate must
/// outlive the diagram.
std::unique_ptr<systems::Diagram> BuildHardwareArmWorld(
    std::array<epos2::Epos2Drive*, 2> drives, const std::array<JointDriveTrain, 2>& trains,
    const TwoLinkKinematics& geometry, const JointTorqueSensor& sensor,
    const SensorToHandMapping& mapping, CommandGate& gate, double period);

}  // namespace forcesync::hardware::world
