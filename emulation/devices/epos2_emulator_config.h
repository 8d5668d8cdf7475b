#pragma once

#include <cstdint>
#include <string>

#include "hardware/epos2/epos2_units.h"

namespace forcesync::emulation::devices {

/// Identity and units of an emulated EPOS2 node (Epos2NodeEmulator and its services).
struct Epos2EmulatorConfig {
  std::uint8_t node_id = 1;  ///< 1..127
  /// Converts the joint's SI values to the drive's counts, rpm and mA (the same conversions the
  /// master uses; the encoder lines are also the default of 0x2210:01).
  hardware::epos2::Epos2UnitConfig units;
  std::string device_name = "EPOS2 70/10";   ///< 0x1008 (VISIBLE_STRING, read by segmented upload)
  std::uint32_t product_code = 0x00000000;   ///< 0x1018:02 (not the real product's code)
  std::uint32_t serial_number = 0x00000001;  ///< 0x1018:04
  /// SDO requests silently dropped from the start (the "SDO silence" knob, also SetSdoSilent).
  bool sdo_silent = false;
};

}  // namespace forcesync::emulation::devices
