#pragma once

#include <chrono>
#include <cstdint>
#include <vector>

#include "hardware/canopen/can_bus_load.h"
#include "hardware/canopen/pdo_mapping.h"
#include "hardware/epos2/epos2_config.h"

namespace forcesync::hardware::epos2 {

/// The PDO layout this library configures on an EPOS2 for a 1 kHz control loop
/// (docs/hardware_canopen.md, "PDO layout"):
///
///   RPDO1 0x200+id  sync (type 1)   the mode's setpoint: 0x2062 INT32 qc | 0x206B INT32 rpm |
///                                   0x2030 INT16 mA | 0x607A INT32 qc (profile position)
///   RPDO2 0x300+id  async (255)     controlword 0x6040 UINT16 — sent only when it changes, and
///                                   applied on arrival, so a quick stop does not wait for a SYNC
///   TPDO1 0x180+id  sync (type 1)   position actual 0x6064 INT32 qc, velocity actual 0x606C INT32
///   rpm TPDO2 0x280+id  sync (type n)   statusword 0x6041 UINT16, current actual 0x6078 INT16 mA
///   RPDO3/4, TPDO3/4                invalid (bit 31 set), so no default PDO loads the bus
///
/// TPDO COB-IDs have bit 30 set (no RTR). Stateless value type.
class Epos2PdoLayout {
 public:
  /// status_every_n_syncs: TPDO2's transmission type, 1..240.
  Epos2PdoLayout(std::uint8_t node_id, Epos2Mode mode, std::uint8_t status_every_n_syncs = 1);

  const canopen::PdoConfiguration& setpoint_rpdo() const { return pdos_[0]; }
  const canopen::PdoConfiguration& controlword_rpdo() const { return pdos_[1]; }
  const canopen::PdoConfiguration& motion_tpdo() const { return pdos_[4]; }
  const canopen::PdoConfiguration& status_tpdo() const { return pdos_[5]; }
  /// All eight PDO configurations in start-up order: RPDO1..4, TPDO1..4.
  const std::vector<canopen::PdoConfiguration>& all() const { return pdos_; }
  std::uint8_t node_id() const { return node_id_; }

  /// The frames one joint puts on the bus at `control_rate_hz` (one SYNC per cycle, counted per
  /// joint; divide its share by the joints sharing it), with the master's and the drive's
  /// heartbeats. The controlword RPDO is event-driven and left out (it is silent while running).
  std::vector<canopen::PeriodicFrame> BusFrames(
      double control_rate_hz, std::chrono::milliseconds master_heartbeat_period,
      std::chrono::milliseconds drive_heartbeat_period) const;

 private:
  std::vector<canopen::PdoConfiguration> pdos_;
  std::uint8_t node_id_;
  std::uint8_t status_every_n_syncs_;
};

/// The frames of several joints on one bus, each with its layout, at `control_rate_hz`: one SYNC
/// and one master heartbeat for all of them (the master's), each joint's PDOs and drive
/// heartbeat (its name prefixed "node N "). What CanBusLoad() takes to check a multi-joint rig's
/// bus (docs/hardware_canopen.md, "PDO layout": two arm joints in current mode with the
/// statusword every 2nd SYNC load a 1 Mbit/s bus 58.6 % at 1 kHz, worst-case stuffing).
std::vector<canopen::PeriodicFrame> BusFramesOfJoints(
    const std::vector<Epos2PdoLayout>& joints, double control_rate_hz,
    std::chrono::milliseconds master_heartbeat_period,
    std::chrono::milliseconds drive_heartbeat_period);

/// The setpoint object of `mode` and its type.
canopen::PdoMappedObject SetpointObject(Epos2Mode mode);

}  // namespace forcesync::hardware::epos2
