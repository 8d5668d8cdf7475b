#pragma once

#include <cstdint>
#include <vector>

#include "hardware/canopen/pdo_mapping.h"
#include "hardware/epos2/epos2_config.h"
#include "hardware/epos2/epos2_units.h"

namespace forcesync::hardware::epos2 {

/// Every SDO write Epos2Drive::Configure() makes, in order, with its reason (the PDO writes of
/// Epos2PdoLayout included, in CiA 301 order). Each is read back and compared after it is written.
/// The order (docs/hardware_canopen.md, "Start-up sequence"):
///   1. controlword 0x6040 = 0 (disable voltage): the power stage stays off while configuring;
///   2. modes of operation 0x6060;
///   3. motor data: continuous current limit 0x6410:01, then output current limit 0x6410:02
///      (≤ 2 × continuous), max speed in current mode 0x6410:04;
///   4. max profile velocity 0x607F, max following error 0x6065;
///   5. profile velocity, acceleration, deceleration, quick stop deceleration, motion profile type
///      (0x6081, 0x6083, 0x6084, 0x6085, 0x6086 = 0 trapezoidal);
///   6. heartbeats: producer 0x1017, consumer 0x1016:01 = master node << 16 | time;
///   7. COB-ID SYNC 0x1005 = 0x80;
///   8. the eight PDOs (RPDO1..4, TPDO1..4).
std::vector<canopen::SdoWriteStep> Epos2StartupWrites(const Epos2Config& config,
                                                      std::uint8_t master_node_id);
/// Steps 1.–7. above: the configuration (Epos2Operation's kConfiguration).
std::vector<canopen::SdoWriteStep> Epos2ConfigurationWrites(const Epos2Config& config,
                                                            std::uint8_t master_node_id);
/// Step 8. above: the PDOs (Epos2Operation's kPdoMapping).
std::vector<canopen::SdoWriteStep> Epos2PdoWrites(const Epos2Config& config);

}  // namespace forcesync::hardware::epos2
