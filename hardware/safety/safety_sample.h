#pragma once

#include <cstdint>

namespace forcesync::hardware::safety {

/// How the force/torque sensor rates its newest record (from its status word).
enum class SensorCondition : std::uint8_t {
  kOk,
  kMonitorCondition,  ///< a threshold configured on the sensor tripped
  kSaturated,         ///< transducer saturation (the load is beyond the range)
  kError,             ///< any other error bit
};

/// Everything the safety supervisor checks in one tick, gathered by the rig after the tick's
/// measurements and the controller's command are known and before the command is sent. Joint-side
/// SI units. Strings are static texts (no allocation).
struct SafetySample {
  long tick = 0;
  double time_s = 0.0;  ///< [s] from the start of the run
  /// The command about to be sent, in the unit of the supervisor's SetpointKind.
  double setpoint = 0.0;

  double angle_rad = 0.0;
  double velocity_rad_s = 0.0;
  double current_a = 0.0;
  double external_torque_nm = 0.0;  ///< about the joint axis, tared
  double contact_force_n = 0.0;     ///< |F| at the sensor, tared
  double sensor_age_s = 0.0;        ///< age of the newest force/torque record
  SensorCondition sensor_condition = SensorCondition::kOk;
  std::uint32_t sensor_status = 0;    ///< its status word, for the fault message
  double drive_feedback_age_s = 0.0;  ///< age of the newest position/velocity TPDO

  bool drive_operation_enabled = true;
  const char* drive_state = "";  ///< the drive's state name, for the fault message
  bool drive_heartbeat_lost = false;
  /// Emergency messages with an error code (≠ 0) received since the run started, and the last.
  std::uint64_t drive_emcy_count = 0;
  std::uint16_t drive_emcy_code = 0;
  const char* drive_emcy_text = "";  ///< the vendor's name of the code ("" if unknown)

  /// Deadlines passed in a row without a tick (0 when this tick started on time).
  long consecutive_deadline_misses = 0;
};

}  // namespace forcesync::hardware::safety
