#include "diagrams/loop_settings.h"

namespace forcesync::diagrams {

InteractionUnits InteractionUnits::Cartesian() { return InteractionUnits{}; }

InteractionUnits InteractionUnits::Joint() {
  InteractionUnits u;
  u.force = "N m";
  u.position = "rad";
  u.velocity = "rad/s";
  u.mass = "N m s^2/rad";
  u.damping = "N m s/rad";
  u.stiffness = "N m/rad";
  return u;
}

}  // namespace forcesync::diagrams
