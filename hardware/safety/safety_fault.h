#pragma once

#include <cstdarg>
#include <cstdint>
#include <span>

#include "hardware/safety/safety_sample.h"

namespace forcesync::hardware::safety {

/// Why the safety supervisor stopped a run. Every cause has the same reaction: quick stop sent in
/// the tick it was detected, the fault latched (no command goes out until an explicit reset), the
/// log flushed, the run ended with a non-zero exit status (docs/running_on_the_robot.md, "Faults").
enum class SafetyFaultCause : std::uint8_t {
  kNone,
  kNonFinite,           ///< a measurement, the command or a controller value is NaN or Inf
  kDriveState,          ///< the drive left "operation enabled" (fault, quick stop, disabled)
  kDriveHeartbeatLost,  ///< no heartbeat from the drive within its consumer time
  kDriveEmcy,           ///< the drive sent an emergency message (error code ≠ 0)
  kDriveFeedbackStale,  ///< no position/velocity TPDO for longer than drive_feedback_age
  kSensorStale,         ///< the newest force/torque sample is older than sensor_age
  kSensorSaturated,     ///< the force/torque sensor reports transducer saturation
  kSensorStatus,        ///< the force/torque sensor reports another error or a monitor condition
  kJointLimit,          ///< the angle, or where the joint would stop, is outside its limits
  kJointVelocity,       ///< |θ̇| above its limit
  kMotorCurrent,        ///< |i| above its limit
  kExternalTorque,      ///< |τ| about the joint axis above its limit
  kContactForce,        ///< |F| at the sensor above its limit
  kWorkspace,           ///< an arm's hand, or where it would be a tick on, outside its region
  kSetpointLimit,       ///< the command itself outside the limits (angle, velocity or current)
  kSetpointRate,        ///< the command changed faster than setpoint_rate
  kDeadlineMisses,      ///< deadline_misses consecutive deadlines passed without a tick
  kRunError,            ///< the tick failed otherwise (a block threw, the bus refused a frame)
};

/// "non-finite", "drive-state", … (stable names for logs and summary.json).
const char* SafetyFaultCauseName(SafetyFaultCause cause);
/// One sentence: what the cause means.
const char* SafetyFaultCauseMeaning(SafetyFaultCause cause);

/// The latched fault: its cause, when it was detected, the value that breached and its limit
/// (NaN where there is none), and a sentence naming both. Fixed size: recording a fault in the
/// tick allocates nothing.
struct SafetyFault {
  SafetyFaultCause cause = SafetyFaultCause::kNone;
  long tick = -1;       ///< the tick of detection
  double time_s = 0.0;  ///< its time [s] from the start of the run
  double value = 0.0;   ///< what breached (unit of the limit)
  double limit = 0.0;
  char message[320] = {};
};

/// Fills `fault` with the cause, the tick and time of detection, the value that breached, its
/// limit and the sentence `format` (printf, truncated to the message's size): what a supervisor
/// records on a breach. Allocates nothing.
void RecordFault(SafetyFault* fault, SafetyFaultCause cause, long tick, double time_s, double value,
                 double limit, const char* format, std::va_list args);

/// The sensor's checks every supervisor runs (its status, then the age of its newest record
/// against `age_limit_s`): on a breach fills `fault` (RecordFault) and returns true. `where`
/// names the sensor's place in the sentence ("" for the joint's, " at the hand" for an arm's).
/// Allocates nothing.
bool RecordSensorFault(SafetyFault* fault, SensorCondition condition, std::uint32_t status,
                       double age_s, double age_limit_s, long tick, double time_s,
                       const char* where);

/// A value a supervisor requires finite, with its name for the fault's sentence.
struct NamedValue {
  const char* name;
  double value;
};
/// The first of `values` that is NaN or infinite, or null.
const NamedValue* FirstNonFinite(std::span<const NamedValue> values);

}  // namespace forcesync::hardware::safety
