#include "hardware/rig/rig_phase.h"

namespace forcesync::hardware::rig {

std::string_view RigPhaseName(RigPhase phase) {
  switch (phase) {
    case RigPhase::kNone:
      return "";
    case RigPhase::kPrivileges:
      return "real-time privileges";
    case RigPhase::kLimits:
      return "limits";
    case RigPhase::kBootWait:
      return "boot wait";
    case RigPhase::kSdoConfiguration:
      return "SDO configuration";
    case RigPhase::kPdoMapping:
      return "PDO mapping";
    case RigPhase::kOperational:
      return "operational";
    case RigPhase::kFaultCheck:
      return "fault check";
    case RigPhase::kSensorStreaming:
      return "sensor streaming";
    case RigPhase::kJointPosition:
      return "joint position";
    case RigPhase::kTare:
      return "tare";
    case RigPhase::kEnable:
      return "enable";
    case RigPhase::kApproach:
      return "approach";
    case RigPhase::kControl:
      return "control";
    case RigPhase::kRamp:
      return "stop ramp";
    case RigPhase::kStop:
      return "stop";
  }
  return "?";
}

bool IsPeriodic(RigPhase phase) {
  return phase == RigPhase::kTare || phase == RigPhase::kApproach || phase == RigPhase::kControl ||
         phase == RigPhase::kRamp;
}

bool IsPreflight(RigPhase phase) {
  return phase >= RigPhase::kLimits && phase <= RigPhase::kJointPosition;
}

}  // namespace forcesync::hardware::rig
