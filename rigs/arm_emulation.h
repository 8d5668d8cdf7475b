#pragma once

#include "study/rig_emulation.h"

namespace forcesync::rigs {

/// The arm's robot emulated (`forcesync emulate --rig arm`, docs/rig_emulator.md "The arm"): two
/// EPOS2 nodes (joint1.node_id, joint2.node_id) on one CAN bus and the Net F/T box at the hand on
/// UDP around the simulated arm (emulation::SimulatedArmPhysics in an emulation::RigEmulator), its
/// keys those of emulation::ArmEmulatorConfig and of the arm.
class ArmEmulation final : public study::RigEmulation {
 public:
  std::vector<config::KeyInfo> EmulatorKeys() const override;
  std::vector<config::KeyInfo> WorldKeys() const override;
  std::unique_ptr<emulation::RigEmulator> Start(const study::EmulationRequest& request,
                                                emulation::EmulatorEventLog& log) const override;
};

}  // namespace forcesync::rigs
