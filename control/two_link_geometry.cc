#include "control/two_link_geometry.h"

#include "systems/framework/framework_error.h"

namespace forcesync::control::internal {

void CheckGeometry(const std::string& who, const TwoLinkGeometry& g) {
  systems::CheckPositive(who + "link length l1 [m]", g.l1);
  systems::CheckPositive(who + "link length l2 [m]", g.l2);
}

}  // namespace forcesync::control::internal
