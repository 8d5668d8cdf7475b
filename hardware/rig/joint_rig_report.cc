#include "hardware/rig/joint_rig_report.h"

namespace forcesync::hardware::rig {

const char* RigRunOutcomeName(RigRunOutcome outcome) {
  switch (outcome) {
    case RigRunOutcome::kCompleted:
      return "completed";
    case RigRunOutcome::kOperatorStop:
      return "operator_stop";
    case RigRunOutcome::kFault:
      return "fault";
    case RigRunOutcome::kPreflightFailed:
      return "preflight_failed";
    case RigRunOutcome::kError:
      return "error";
  }
  return "?";
}

bool PreflightReport::ok() const {
  if (items.empty() || stop.requested) return false;
  for (const PreflightItem& i : items)
    if (!i.ok) return false;
  return true;
}

std::string PreflightReport::FirstFailure() const {
  for (const PreflightItem& i : items)
    if (!i.ok) return i.name + ": " + i.detail;
  if (stop.requested) return "stopped by the operator in phase \"" + stop.phase + "\"";
  return items.empty() ? "the pre-flight check did not run" : "";
}

}  // namespace forcesync::hardware::rig
