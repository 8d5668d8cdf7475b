#pragma once

#include <array>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "config/key_table.h"
#include "hardware/rig/arm_mechanics.h"
#include "hardware/rig/joint_rig_config.h"
#include "hardware/safety/workspace_limits.h"
#include "hardware/world/sensor_to_hand_mapping.h"
#include "hardware/world/two_link_kinematics.h"

namespace forcesync::hardware::rig {

/// Everything about a two-joint arm that a hardware run needs besides the controller (issue 17):
/// what every rig shares (`rig`: the CAN bus and the master, the Net F/T, the tare, real time,
/// start and stop — the wrist's keys of those sections), each joint's EPOS2 and limits, the
/// sensor's mounting at the hand, the workspace and the arm's interaction limits. Its keys (the
/// rig file's, `forcesync hardware --rig arm --list-keys`):
/// - can.*, netft.*, tare.*, realtime.*, start.*, stop.*: as the wrist's (JointRigConfig);
/// - joint1.epos2.*, joint2.epos2.*: each joint's drive, the wrist's epos2.* keys (node id —
///   defaults 1 and 2, distinct —, encoder, gear ratio, k_t, efficiency, direction, the drive's
///   own limits, heartbeats); jointJ.limits.{angle_min, angle_max, velocity,
///   braking_deceleration, current, setpoint_rate, drive_feedback_age}: its supervisor's limits;
/// - joints.mode: current (the paper's arm: the inner loop's torques become currents through
///   each joint's η N k_t) | position (drives that close their own loops: the controller's q_d);
/// - sensor_to_hand.{in_plane, mounting_angle, sign}: world::SensorToHandMapping;
/// - workspace.{x_min, x_max, y_min, y_max} [m]: the region the hand stays in;
/// - limits.{contact_force, sensor_age, deadline_misses}: the arm's own (at the hand, the loop).
/// Values the integrator must give start unset; Problems() names each one that still is. The
/// arm's link lengths are the controller's model (`geometry`, set from the controller's config,
/// not a key). Units SI; times in seconds in the keys.
struct ArmRigConfig {
  ArmRigConfig();

  JointRigConfig rig;  ///< the shared sections (its drive, limits, mapping unread)
  std::array<JointRigConfig, 2> joints;  ///< jointJ.*: only each one's drive and limits are read
  epos2::Epos2Mode mode = epos2::Epos2Mode::kCurrent;  ///< joints.mode
  world::SensorToHandMapping hand;
  safety::WorkspaceLimits workspace;
  world::TwoLinkKinematics geometry;  ///< the controller's arm.l1, arm.l2 (not a key)

  static const config::KeyTable<ArmRigConfig>& Table();
  /// Sets one value by its dotted key. std::invalid_argument naming the key and, for an unknown
  /// key, listing the known ones; for a bad value, what is allowed. Unchanged on error.
  config::KeyAssignment SetValue(std::string_view key, std::string_view value);
  static bool IsKey(std::string_view key);
  std::vector<config::KeyInfo> Keys() const;
  /// Every violated rule and every required value still unset, one sentence each naming the key
  /// (the rig's shared rules, each joint's as JointRigConfig's with "jointJ." before its keys,
  /// the node ids distinct, the sensor's mounting, the workspace).
  std::vector<std::string> Problems() const;
  /// The arm's mechanics from a config with no Problems() (std::invalid_argument otherwise).
  std::unique_ptr<ArmMechanics> Mechanics() const;
  /// Joint j's drive with the arm's mode.
  epos2::Epos2Config Drive(int j) const;
};

}  // namespace forcesync::hardware::rig
