#pragma once

#include <chrono>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "hardware/epos2/epos2_mode.h"
#include "hardware/epos2/epos2_units.h"

namespace forcesync::hardware::epos2 {

/// The EPOS2 modes of operation (0x6060) this library drives.

/// Everything the EPOS2 drive class needs, in joint-side SI units; converted to the EPOS2's units
/// with `units` and written to the drive at start-up (Epos2Drive::Configure).
struct Epos2Config {
  std::uint8_t node_id = 1;  ///< 1..127, the drive's DIP-switch node id
  Epos2Mode mode = Epos2Mode::kCurrent;
  Epos2UnitConfig units;

  // Limits written to the drive (0x6410, 0x6065, 0x607F).
  double continuous_current_limit_a = 1.0;  ///< 0x6410:01, (0, 65.535] A
  double output_current_limit_a = 2.0;   ///< 0x6410:02, ≥ continuous, ≤ 2 × continuous (EPOS2)
  double max_following_error_rad = 0.1;  ///< 0x6065, joint rad > 0 (position modes fault above)
  double max_velocity_rad_s = 10.0;      ///< 0x607F and 0x6410:04 (joint), > 0
  // Profile position mode (also used by the quick stop ramp).
  double profile_velocity_rad_s = 1.0;           ///< 0x6081, (0, max_velocity]
  double profile_acceleration_rad_s2 = 10.0;     ///< 0x6083, > 0
  double profile_deceleration_rad_s2 = 10.0;     ///< 0x6084, > 0
  double quick_stop_deceleration_rad_s2 = 50.0;  ///< 0x6085, > 0

  // Heartbeats: either side's death stops the motor.
  /// The drive's heartbeat (0x1017), 1 .. 65535 ms.
  std::chrono::milliseconds drive_heartbeat_period{10};
  /// How long the master waits for the drive's heartbeat before reporting it lost; > the drive's
  /// heartbeat period.
  std::chrono::milliseconds drive_heartbeat_timeout{100};
  /// How long the drive waits for the MASTER's heartbeat before it faults (0x1016:01, 1 .. 65535
  /// ms); must exceed the master's heartbeat period (checked by Epos2Drive).
  std::chrono::milliseconds master_heartbeat_timeout{100};

  /// Transmission type of TPDO2 (statusword + current): 1 = every SYNC; n = every n-th SYNC
  /// (1..240), to cut bus load (docs/hardware_canopen.md, "Bus load").
  std::uint8_t status_every_n_syncs = 1;
  /// Period of the SYNCs the blocking start-up helpers (Enable, Disable) produce themselves.
  std::chrono::microseconds startup_sync_period{1000};
  /// How long a 402 state transition may take before it is reported failed (1 ms .. 60 s).
  std::chrono::milliseconds state_transition_timeout{500};
  /// How long Configure() waits for the boot-up message after NMT reset communication.
  std::chrono::milliseconds boot_timeout{2000};
};

/// Every violated rule of `config`, one sentence each naming the field, its value and what is
/// allowed; empty if it is valid.
std::vector<std::string> Problems(const Epos2Config& config);
/// Throws std::invalid_argument with all of Problems(config), one per line, if any.
void Validate(const Epos2Config& config);

}  // namespace forcesync::hardware::epos2
