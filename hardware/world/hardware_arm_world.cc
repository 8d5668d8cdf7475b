#include "hardware/world/hardware_arm_world.h"

#include "hardware/world/epos2_arm_block.h"
#include "hardware/world/hand_force_sensor_block.h"
#include "systems/framework/diagram_builder.h"

namespace forcesync::hardware::world {

std::unique_ptr<systems::Diagram> BuildHardwareArmWorld(
    std::array<epos2::Epos2Drive*, 2> drives, const std::array<JointDriveTrain, 2>& trains,
    const TwoLinkKinematics& geometry, const JointTorqueSensor& sensor,
    const SensorToHandMapping& mapping, CommandGate& gate, double period) {
  systems::DiagramBuilder b("world");
  auto* arm = b.AddSystem<Epos2ArmBlock>("arm", drives, trains, geometry, gate, period);
  auto* hand = b.AddSystem<HandForceSensorBlock>("hand_sensor", sensor, mapping, period);
  b.Connect(arm->get_joint_state_output(), hand->get_joint_state_input());
  b.ExportInput(arm->get_command_input(), arm->current_mode() ? "joint_torque" : "q_d");
  b.ExportOutput(hand->get_interaction_force_output(), "interaction_force");
  b.ExportOutput(arm->get_tip_position_output(), "tip_position");
  b.ExportOutput(arm->get_tip_velocity_output(), "tip_velocity");
  b.ExportOutput(arm->get_joint_state_output(), "joint_state");
  b.ExportOutput(arm->get_motor_current_output(), "motor_current");
  b.ExportOutput(arm->get_drive_state_output(), "drive_state");
  b.ExportOutput(hand->get_hand_force_output(), "hand_force");
  b.ExportOutput(hand->get_sensor_age_output(), "sensor_age");
  b.ExportOutput(hand->get_sensor_status_output(), "sensor_status");
  b.ExportOutput(hand->get_contact_force_output(), "contact_force");
  return b.Build();
}

}  // namespace forcesync::hardware::world
