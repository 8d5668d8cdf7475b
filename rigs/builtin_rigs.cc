#include "rigs/builtin_rigs.h"

#include "rigs/arm_rig.h"
#include "rigs/wrist_rig.h"

namespace forcesync::rigs {

void RegisterBuiltInRigs(study::RigRegistry& registry) {
  if (registry.Find("arm") == nullptr) registry.Register(std::make_unique<ArmRig>());
  if (registry.Find("wrist") == nullptr) registry.Register(std::make_unique<WristRig>());
}

}  // namespace forcesync::rigs
