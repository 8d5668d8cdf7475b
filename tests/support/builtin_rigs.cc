// Linked into the test executables whose tests name a rig by its registered name (a sweep file's
// `rig: arm`, a config resolved for `--rig wrist`): the arm and the wrist are registered before
// main(), as the forcesync tool registers them (apps/forcesync/main.cc).

#include "rigs/builtin_rigs.h"

#include "study/rig_definition.h"

namespace {

const bool kRegistered = [] {
  forcesync::rigs::RegisterBuiltInRigs(forcesync::study::RigRegistry::Global());
  return true;
}();

}  // namespace
