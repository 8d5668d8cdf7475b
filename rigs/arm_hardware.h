#pragma once

#include "study/rig_hardware.h"

namespace forcesync::rigs {

/// The arm on the robot (`forcesync hardware --rig arm`, issue 17): two EPOS2 joints on one
/// CANopen bus and an ATI Net F/T at the hand, through hardware::rig::JointRig with
/// hardware::rig::ArmMechanics (its keys: hardware::rig::ArmRigConfig's, listed by
/// `forcesync hardware --rig arm --list-keys`; docs/running_on_the_robot.md §9). The period follows
/// the controller's controller.period, the forward kinematics its arm.l1, arm.l2, and the joints
/// start at its arm.q1, arm.q2.
class ArmHardware final : public study::RigHardware {
 public:
  std::unique_ptr<study::HardwareSetup> NewSetup() const override;
  /// human.*, sensor.*, integrator.* and arm.backend: the simulated world's alone.
  bool IsWorldKey(std::string_view key) const override;
  /// The prediction's model is the closed-form arm (arm.backend = analytic: the Simbody arm's
  /// equations, to ~1e-13; 30x faster to linearise, and the arm the emulator plays);
  /// the arm's model has no command latency, so a measured one is refused naming `flag`.
  std::vector<std::string> SetModelTiming(diagrams::RigConfig* config,
                                          std::optional<double> command_latency,
                                          const std::string& flag) const override;
};

}  // namespace forcesync::rigs
