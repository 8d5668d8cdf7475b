#include "hardware/safety/safety_fault.h"

#include <cmath>
#include <cstdarg>
#include <cstdio>

namespace forcesync::hardware::safety {

const char* SafetyFaultCauseName(SafetyFaultCause cause) {
  switch (cause) {
    case SafetyFaultCause::kNone:
      return "none";
    case SafetyFaultCause::kNonFinite:
      return "non-finite";
    case SafetyFaultCause::kDriveState:
      return "drive-state";
    case SafetyFaultCause::kDriveHeartbeatLost:
      return "drive-heartbeat-lost";
    case SafetyFaultCause::kDriveEmcy:
      return "drive-emcy";
    case SafetyFaultCause::kDriveFeedbackStale:
      return "drive-feedback-stale";
    case SafetyFaultCause::kSensorStale:
      return "sensor-stale";
    case SafetyFaultCause::kSensorSaturated:
      return "sensor-saturated";
    case SafetyFaultCause::kSensorStatus:
      return "sensor-status";
    case SafetyFaultCause::kJointLimit:
      return "joint-limit";
    case SafetyFaultCause::kJointVelocity:
      return "joint-velocity";
    case SafetyFaultCause::kMotorCurrent:
      return "motor-current";
    case SafetyFaultCause::kExternalTorque:
      return "external-torque";
    case SafetyFaultCause::kContactForce:
      return "contact-force";
    case SafetyFaultCause::kWorkspace:
      return "workspace";
    case SafetyFaultCause::kSetpointLimit:
      return "setpoint-limit";
    case SafetyFaultCause::kSetpointRate:
      return "setpoint-rate";
    case SafetyFaultCause::kDeadlineMisses:
      return "deadline-misses";
    case SafetyFaultCause::kRunError:
      return "run-error";
  }
  return "?";
}

const char* SafetyFaultCauseMeaning(SafetyFaultCause cause) {
  switch (cause) {
    case SafetyFaultCause::kNone:
      return "no fault";
    case SafetyFaultCause::kNonFinite:
      return "a measurement, the command or a value inside the controller is NaN or Inf";
    case SafetyFaultCause::kDriveState:
      return "the drive is no longer in operation enabled (it faulted, quick-stopped or was "
             "disabled)";
    case SafetyFaultCause::kDriveHeartbeatLost:
      return "the drive's heartbeat did not arrive within its consumer time (drive off, bus "
             "unplugged or overloaded)";
    case SafetyFaultCause::kDriveEmcy:
      return "the drive sent an emergency message (EMCY) with an error code";
    case SafetyFaultCause::kDriveFeedbackStale:
      return "the drive has not answered the SYNC with its position and velocity for too long";
    case SafetyFaultCause::kSensorStale:
      return "the force/torque sensor sent no record for longer than the sensor age limit";
    case SafetyFaultCause::kSensorSaturated:
      return "the force/torque sensor reports transducer saturation: the load is beyond its "
             "range";
    case SafetyFaultCause::kSensorStatus:
      return "the force/torque sensor reports an error (or a monitor condition) in its status "
             "word";
    case SafetyFaultCause::kJointLimit:
      return "the joint angle, or where the joint would stop from its present speed, is outside "
             "the angle limits";
    case SafetyFaultCause::kJointVelocity:
      return "the joint moves faster than the velocity limit";
    case SafetyFaultCause::kMotorCurrent:
      return "the motor current is above the current limit";
    case SafetyFaultCause::kExternalTorque:
      return "the external torque about the joint axis is above its limit";
    case SafetyFaultCause::kContactForce:
      return "the force the sensor measures is above the contact force limit";
    case SafetyFaultCause::kWorkspace:
      return "the arm's hand left the region it may move in (or would, a tick later)";
    case SafetyFaultCause::kSetpointLimit:
      return "the controller commanded an angle, velocity or current outside the limits";
    case SafetyFaultCause::kSetpointRate:
      return "the controller's command changed faster than the setpoint rate limit";
    case SafetyFaultCause::kDeadlineMisses:
      return "the loop missed its deadline several times in a row (the host is overloaded or "
             "was stopped)";
    case SafetyFaultCause::kRunError:
      return "the loop could not carry out a tick (a block failed or the bus refused a frame)";
  }
  return "?";
}

void RecordFault(SafetyFault* fault, SafetyFaultCause cause, long tick, double time_s, double value,
                 double limit, const char* format, std::va_list args) {
  fault->cause = cause;
  fault->tick = tick;
  fault->time_s = time_s;
  fault->value = value;
  fault->limit = limit;
  std::vsnprintf(fault->message, sizeof fault->message, format, args);
}

namespace {
bool Record(SafetyFault* fault, SafetyFaultCause cause, long tick, double time_s, double value,
            double limit, const char* format, ...) __attribute__((format(printf, 7, 8)));
bool Record(SafetyFault* fault, SafetyFaultCause cause, long tick, double time_s, double value,
            double limit, const char* format, ...) {
  va_list args;
  va_start(args, format);
  RecordFault(fault, cause, tick, time_s, value, limit, format, args);
  va_end(args);
  return true;
}
}  // namespace

bool RecordSensorFault(SafetyFault* fault, SensorCondition condition, std::uint32_t status,
                       double age_s, double age_limit_s, long tick, double time_s,
                       const char* where) {
  const auto code = static_cast<unsigned>(status);
  switch (condition) {
    case SensorCondition::kOk:
      break;
    case SensorCondition::kSaturated:
      return Record(fault, SafetyFaultCause::kSensorSaturated, tick, time_s, status, 0.0,
                    "the force/torque sensor%s is saturated (status 0x%08X) at t = %.4f s", where,
                    code, time_s);
    case SensorCondition::kMonitorCondition:
      return Record(fault, SafetyFaultCause::kSensorStatus, tick, time_s, status, 0.0,
                    "the force/torque sensor%s reports a monitor condition (status 0x%08X: a "
                    "threshold set on the sensor tripped) at t = %.4f s",
                    where, code, time_s);
    case SensorCondition::kError:
      return Record(fault, SafetyFaultCause::kSensorStatus, tick, time_s, status, 0.0,
                    "the force/torque sensor%s reports an error (status 0x%08X) at t = %.4f s",
                    where, code, time_s);
  }
  if (age_s > age_limit_s)
    return Record(fault, SafetyFaultCause::kSensorStale, tick, time_s, age_s, age_limit_s,
                  "the newest force/torque sample%s is %.4f s old, limit %.4f s (t = %.4f s)",
                  where, age_s, age_limit_s, time_s);
  return false;
}

const NamedValue* FirstNonFinite(std::span<const NamedValue> values) {
  for (const NamedValue& v : values)
    if (!std::isfinite(v.value)) return &v;
  return nullptr;
}

}  // namespace forcesync::hardware::safety
