#pragma once

#include <chrono>
#include <cstdint>

#include "emulation/devices/emulated_node_link.h"
#include "emulation/devices/epos2_emulator_config.h"
#include "hardware/canopen/nmt.h"
#include "hardware/canopen/object_dictionary.h"
#include "hardware/canopen/sdo_server.h"

namespace forcesync::emulation::devices {

/// The object dictionary of an emulated EPOS2 and its SDO server (CiA 301 §7.2.4).
///
/// The dictionary holds the objects this library uses, with the EPOS2 70/10's types, access
/// rights, defaults and ranges (docs/hardware_canopen.md, "The EPOS2 node emulator"): identity,
/// error register and history, COB-IDs, heartbeats, the eight PDOs' parameters with EPOS2-like
/// asynchronous defaults, the 402 objects, the mode setting values, motor data and the profile.
/// CheckValue() adds the firmware's value rules the ranges cannot say — modes −3, −2, −1, 1 only;
/// output current ≤ 2 × continuous; profile velocity ≤ max profile velocity; velocity setting
/// within ± max profile velocity; 0x1003:00 only cleared — as an SDO abort code (0 accepts).
///
/// HandleRequest() answers a request on 0x600 + node through the link's Respond (so the latency
/// knob delays it): expedited and segmented (canopen::SdoServer, a segmented transfer abandoned
/// for 1 s aborted by Poll()), logged ("sdo-upload", "sdo-download", "sdo-abort"). No answer
/// while the node is NMT stopped or the silence knob is on ("sdo-ignored"). Not thread-safe.
class EmulatedSdoServer {
 public:
  using Clock = std::chrono::steady_clock;

  EmulatedSdoServer(EmulatedNodeLink& link, const Epos2EmulatorConfig& config);

  canopen::ObjectDictionary& dictionary() { return od_; }
  const canopen::ObjectDictionary& dictionary() const { return od_; }
  std::uint32_t CheckValue(const canopen::ObjectEntry& entry, std::int64_t value) const;

  bool IsRequest(const can::CanFrame& frame) const;
  void HandleRequest(const can::CanFrame& frame, Clock::time_point now, canopen::NmtState nmt);
  void Poll(Clock::time_point now);
  Clock::time_point deadline() const { return sdo_.deadline(); }
  /// Forgets a transfer in progress (NMT reset communication).
  void Reset() { sdo_.Reset(); }

  void SetSilent(bool silent) { silent_ = silent; }
  bool silent() const { return silent_; }
  std::uint64_t requests() const { return requests_; }
  std::uint64_t ignored() const { return ignored_; }

 private:
  void Build(const Epos2EmulatorConfig& config);

  EmulatedNodeLink& link_;
  canopen::ObjectDictionary od_;
  canopen::SdoServer sdo_;
  bool silent_ = false;
  std::uint64_t requests_ = 0;
  std::uint64_t ignored_ = 0;
};

}  // namespace forcesync::emulation::devices
