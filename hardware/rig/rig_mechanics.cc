#include "hardware/rig/rig_mechanics.h"

namespace forcesync::hardware::rig {

safety::SetpointKind SetpointKindOf(epos2::Epos2Mode mode) {
  switch (mode) {
    case epos2::Epos2Mode::kVelocity:
      return safety::SetpointKind::kVelocity;
    case epos2::Epos2Mode::kCurrent:
      return safety::SetpointKind::kCurrent;
    case epos2::Epos2Mode::kPosition:
    case epos2::Epos2Mode::kProfilePosition:
      break;
  }
  return safety::SetpointKind::kPosition;
}

}  // namespace forcesync::hardware::rig
