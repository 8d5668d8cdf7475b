#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "config/config_request.h"
#include "config/key_table.h"
#include "emulation/emulator_event_log.h"
#include "emulation/rig_emulator.h"

namespace forcesync::study {

/// What `forcesync emulate` asks a rig's emulator to play.
struct EmulationRequest {
  config::ConfigRequest config;      ///< --config, --set and the flags that stand for keys
  std::string can;                   ///< the CAN side (emulation::RigEmulatorOptions::can)
  std::string netft;                 ///< the Net F/T box's HOST:PORT
  std::vector<std::string> faults;   ///< --fault specs (emulation::ParseEmulatorFault)
  std::optional<double> duration_s;  ///< stop after this long [s] (> 0)
};

/// The options of a RigEmulator from `request`'s flags (can, netft, the faults parsed, duration),
/// the rig's config left for the rig to fill. Throws UsageError naming a bad --fault.
emulation::RigEmulatorOptions EmulatorOptionsOf(const EmulationRequest& request);

/// A rig's emulated robot (RigDefinition::emulation()): the devices of the rig, played on their
/// real protocols around its simulated world, for a controller to run against.
class RigEmulation {
 public:
  virtual ~RigEmulation() = default;
  /// The emulator's own keys (its devices'), with their defaults and meanings.
  virtual std::vector<config::KeyInfo> EmulatorKeys() const = 0;
  /// The rig's keys the emulated world reads (those of `simulate --rig NAME`).
  virtual std::vector<config::KeyInfo> WorldKeys() const = 0;
  /// Resolves and checks `request` and opens the devices: an emulator ready to Run(). Throws
  /// config::UsageError for anything that stops it from starting. `log` must outlive it.
  virtual std::unique_ptr<emulation::RigEmulator> Start(const EmulationRequest& request,
                                                        emulation::EmulatorEventLog& log) const = 0;
};

}  // namespace forcesync::study
