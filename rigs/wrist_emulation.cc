#include "rigs/wrist_emulation.h"

#include "config/usage_error.h"
#include "emulation/emulator_fault.h"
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
  emulation::RigEmulatorOptions options;
  options.config = emulation::ResolveRigEmulatorConfig(request.config).config;
  options.can = request.can;
  options.netft = request.netft;
  for (const std::string& f : request.faults) {
    try {
      options.faults.push_back(emulation::ParseEmulatorFault(f));
    } catch (const std::invalid_argument& e) {
      throw config::UsageError(e.what());
    }
  }
  options.duration_s = request.duration_s;
  return std::make_unique<emulation::RigEmulator>(options, log);
}

}  // namespace forcesync::rigs
