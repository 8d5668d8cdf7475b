#include "emulation/rig_physics.h"

namespace forcesync::emulation {

using devices::DriveDemand;

plants::Epos2DemandKind DemandKindOf(DriveDemand::Kind kind) {
  switch (kind) {
    case DriveDemand::Kind::kPosition:
      return plants::Epos2DemandKind::kPosition;
    case DriveDemand::Kind::kVelocity:
      return plants::Epos2DemandKind::kVelocity;
    case DriveDemand::Kind::kCurrent:
      return plants::Epos2DemandKind::kCurrent;
    case DriveDemand::Kind::kPowerOff:
      break;
  }
  return plants::Epos2DemandKind::kPowerOff;
}

std::string_view DemandName(DriveDemand::Kind k) {
  switch (k) {
    case DriveDemand::Kind::kPowerOff:
      return "power-off";
    case DriveDemand::Kind::kPosition:
      return "position";
    case DriveDemand::Kind::kVelocity:
      return "velocity";
    case DriveDemand::Kind::kCurrent:
      return "current";
  }
  return "?";
}

}  // namespace forcesync::emulation
