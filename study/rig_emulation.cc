#include "study/rig_emulation.h"

#include <stdexcept>

#include "config/usage_error.h"
#include "emulation/emulator_fault.h"

namespace forcesync::study {

emulation::RigEmulatorOptions EmulatorOptionsOf(const EmulationRequest& request) {
  emulation::RigEmulatorOptions options;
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
  return options;
}

}  // namespace forcesync::study
