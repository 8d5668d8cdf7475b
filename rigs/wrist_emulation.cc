#include "rigs/wrist_emulation.h"

#include "emulation/rig_emulator_config.h"

namespace forcesync::rigs {

std::vector<config::KeyInfo> WristEmulation::EmulatorKeys() const {
  return emulation::RigEmulatorConfig().EmulatorKeys();
}

std::vector<config::KeyInfo> WristEmulation::WorldKeys() const {
  return diagrams::WristConfig().KeyInfos();
}

std::unique_ptr<emulation::RigEmulator> WristEmulation::Start(
    const study::EmulationRequest& request, emulation::EmulatorEventLog& log) const {
  const emulation::RigEmulatorConfig config =
      emulation::ResolveRigEmulatorConfig(request.config).config;
  return std::make_unique<emulation::RigEmulator>(study::EmulatorOptionsOf(request),
                                                  emulation::WristEmulatedRig(config), log);
}

}  // namespace forcesync::rigs
