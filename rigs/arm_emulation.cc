#include "rigs/arm_emulation.h"

#include "emulation/arm_emulator_config.h"
#include "emulation/simulated_arm_physics.h"

namespace forcesync::rigs {

std::vector<config::KeyInfo> ArmEmulation::EmulatorKeys() const {
  return emulation::ArmEmulatorConfig().EmulatorKeys();
}

std::vector<config::KeyInfo> ArmEmulation::WorldKeys() const {
  return diagrams::ArmConfig().KeyInfos();
}

std::unique_ptr<emulation::RigEmulator> ArmEmulation::Start(
    const study::EmulationRequest& request, emulation::EmulatorEventLog& log) const {
  const emulation::RigEmulatorOptions options = study::EmulatorOptionsOf(request);
  const emulation::ArmEmulatorConfig config = emulation::ResolveArmEmulatorConfig(request.config);
  return std::make_unique<emulation::RigEmulator>(options, emulation::ArmEmulatedRig(config), log);
}

}  // namespace forcesync::rigs
