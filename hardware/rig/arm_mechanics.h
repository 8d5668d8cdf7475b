#pragma once

#include <array>

#include "hardware/rig/rig_mechanics.h"
#include "hardware/safety/arm_safety_supervisor.h"
#include "hardware/safety/workspace_limits.h"
#include "hardware/world/joint_drive_train.h"
#include "hardware/world/sensor_to_hand_mapping.h"
#include "hardware/world/two_link_kinematics.h"

namespace forcesync::hardware::rig {

/// A planar two-link arm with the force/torque sensor at its hand (the paper's Section 5.1
/// robot), issue 17: two EPOS2 joints and the sensor's in-plane force as the world of the arm's
/// controller (world::BuildHardwareArmWorld: "arm", "hand_sensor"), supervised by one
/// safety::ArmSafetySupervisor (each joint's drive, angle, velocity, current and command; the
/// hand's workspace, its contact force, the sensor, the deadlines), whose breach quick-stops both
/// joints in the tick.
///
/// Parameters: the two joints (their drives both in current mode — the inner loop's torques
/// become currents through each joint's η N k_t, its drive's units — or both in position mode;
/// distinct node ids; limits as ArmSafetySupervisor takes them), the arm's link lengths
/// (`geometry`, the controller's model: the forward kinematics of the hand's position), the
/// sensor's mounting at the hand (Problems() empty), the workspace (Problems() empty) and the tick
/// period > 0 [s]; std::invalid_argument listing every problem otherwise. The sensor's torque
/// reported by the rig's JointTorqueSensor is T_z of the tared wrench (the torque about the
/// sensor's z axis, for the log only: the arm's controller takes the force).
class ArmMechanics final : public RigMechanics {
 public:
  ArmMechanics(const std::array<Joint, 2>& joints, const world::TwoLinkKinematics& geometry,
               const world::SensorToHandMapping& hand, const safety::WorkspaceLimits& workspace,
               double period_s);

  const std::vector<Joint>& joints() const override { return joints_; }
  world::SensorToJointMapping sensor_mapping() const override;
  std::unique_ptr<systems::Diagram> BuildWorld(std::span<epos2::Epos2Drive* const> drives,
                                               const world::JointTorqueSensor& sensor,
                                               world::CommandGate& gate,
                                               double period_s) const override;
  bool Check(std::span<const safety::SafetySample> joints) override;
  void Trip(safety::SafetyFaultCause cause, long tick, double time_s, const char* text,
            int joint = -1, double value = 0.0) override;
  bool tripped() const override { return supervisor_.tripped(); }
  const safety::SafetyFault& fault() const override { return supervisor_.fault(); }
  int fault_node_id() const override { return supervisor_.fault_node_id(); }
  void SetReference(int joint, double setpoint) override {
    supervisor_.SetReference(joint, setpoint);
  }
  std::string DescribeLimits() const override;
  /// "hand inside the workspace": the hand, by the forward kinematics, inside the workspace at
  /// the angles read and at the start pose (else the first tick, or the approach, would trip).
  StartCheck CheckStart(std::span<const double> angles,
                        std::span<const double> start) const override;
  std::string DescribeTareBias(const netft::NetFtWrench& bias, std::span<const double> q,
                               double* at_controller) const override;

  const safety::ArmSafetySupervisor& supervisor() const { return supervisor_; }
  /// Joint j's drive train (its drive's gear ratio, efficiency and k_t).
  const world::JointDriveTrain& train(int j) const { return trains_.at(j); }

 private:
  std::vector<Joint> joints_;
  std::array<world::JointDriveTrain, 2> trains_;
  world::TwoLinkKinematics arm_;
  world::SensorToHandMapping hand_;
  safety::ArmSafetySupervisor supervisor_;
};

}  // namespace forcesync::hardware::rig
