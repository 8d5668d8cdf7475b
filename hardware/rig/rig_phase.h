#pragma once

#include <cstdint>
#include <string_view>

namespace forcesync::hardware::rig {

/// The phases of a hardware run (JointRig::Run; JointRig::Preflight runs kLimits through
/// kJointPosition), each with its entry, its work, its exit condition and its failure
/// (docs/running_on_the_robot.md, "The phases of a run"). In order:
enum class RigPhase : std::uint8_t {
  kNone,              ///< not started
  kPrivileges,        ///< the real-time privileges asked for (realtime.require: refused ends it)
  kLimits,            ///< pre-flight: every limit known
  kBootWait,          ///< pre-flight: the drive's last error read, NMT reset communication, boot-up
  kSdoConfiguration,  ///< pre-flight: identity, every start-up object written and read back
  kPdoMapping,        ///< pre-flight: the PDOs, each write read back
  kOperational,       ///< pre-flight: NMT start, the heartbeat reporting operational
  kFaultCheck,        ///< pre-flight: the drive not in fault (reset only with --reset-fault)
  kSensorStreaming,   ///< pre-flight: the Net F/T streaming with a healthy status
  kJointPosition,     ///< pre-flight: the joint inside its limits, the start angle reachable
  kTare,              ///< the tare (before the enable or after the approach: tare.when)
  kEnable,            ///< 402 operation enabled, holding the joint where it is
  kApproach,          ///< position mode: the minimum-jerk move to the controller's start angle
  kControl,           ///< the control loop
  kRamp,              ///< the controlled stop: the setpoint ramped to hold
  kStop,              ///< the drive disabled (or its quick stop watched)
};

/// "boot wait", "SDO configuration", "stop ramp", … ("" for kNone): the name in the report.
std::string_view RigPhaseName(RigPhase phase);

/// True for the phases that tick at the control period against the monotonic clock (tare,
/// approach, control, stop ramp: RealTimeRunner); the others are event-driven — woken by the bus,
/// the sensor or their own timers, at least every JointRig::kLongestWait.
bool IsPeriodic(RigPhase phase);

/// True for the pre-flight's phases (kLimits through kJointPosition).
bool IsPreflight(RigPhase phase);

}  // namespace forcesync::hardware::rig
