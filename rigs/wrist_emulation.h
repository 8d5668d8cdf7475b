#pragma once

#include "study/rig_emulation.h"

namespace forcesync::rigs {

/// The wrist's robot emulated (`forcesync emulate --rig wrist`, docs/rig_emulator.md): one EPOS2
/// node on the CAN side and one Net F/T box on UDP around the simulated wrist world
/// (emulation::RigEmulator), its keys those of emulation::RigEmulatorConfig and of the wrist.
class WristEmulation final : public study::RigEmulation {
 public:
  std::vector<config::KeyInfo> EmulatorKeys() const override;
  std::vector<config::KeyInfo> WorldKeys() const override;
  std::unique_ptr<emulation::RigEmulator> Start(const study::EmulationRequest& request,
                                                emulation::EmulatorEventLog& log) const override;
};

}  // namespace forcesync::rigs
