#pragma once

#include "study/rig_hardware.h"

namespace forcesync::rigs {

/// The wrist on the robot (`forcesync hardware --rig wrist`): one EPOS2 joint on a CANopen bus and
/// an ATI Net F/T at the joint, through hardware::rig::JointRig (its keys: the rig file's, listed
/// by `forcesync hardware --list-keys`; docs/running_on_the_robot.md). The drive's mode and the
/// period follow the controller's drive.mode and controller.period.
class WristHardware final : public study::RigHardware {
 public:
  std::unique_ptr<study::HardwareSetup> NewSetup() const override;
  /// human.*, joint.*, motor.*, sensor.*, integrator.*, and drive.* but drive.mode.
  bool IsWorldKey(std::string_view key) const override;
  /// timing.jitter and timing.from are left out (the constant part, drive.latency and
  /// timing.angle_delay, stays); a measured latency becomes drive.latency, which must be below
  /// drive.period (the drive takes the command at its next cycle).
  std::vector<std::string> SetModelTiming(diagrams::RigConfig* config,
                                          std::optional<double> command_latency,
                                          const std::string& flag) const override;
  /// drive.latency over [0, 0.999 drive.period], linearly.
  std::vector<study::MarginKey> MarginKeys(const diagrams::RigConfig& config) const override;
};

}  // namespace forcesync::rigs
