#pragma once

#include "study/rig_definition.h"

namespace forcesync::rigs {

/// Registers the arm (ArmRig, Section 5.1) and the wrist (WristRig, Section 5.2) in `registry`
/// (once: a second call does nothing). The forcesync tool calls it before parsing its arguments.
void RegisterBuiltInRigs(study::RigRegistry& registry = study::RigRegistry::Global());

}  // namespace forcesync::rigs
