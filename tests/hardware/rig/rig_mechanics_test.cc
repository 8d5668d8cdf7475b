// SetpointKindOf: the supervisor checks a drive's command in the unit of its mode.

#include "hardware/rig/rig_mechanics.h"

#include <gtest/gtest.h>

namespace forcesync::hardware::rig {
namespace {

TEST(SetpointKindOf, EachModesCommandHasItsUnit) {
  EXPECT_EQ(SetpointKindOf(epos2::Epos2Mode::kPosition), safety::SetpointKind::kPosition);
  // The drive's own profile moves to a target angle: a position too.
  EXPECT_EQ(SetpointKindOf(epos2::Epos2Mode::kProfilePosition), safety::SetpointKind::kPosition);
  EXPECT_EQ(SetpointKindOf(epos2::Epos2Mode::kVelocity), safety::SetpointKind::kVelocity);
  EXPECT_EQ(SetpointKindOf(epos2::Epos2Mode::kCurrent), safety::SetpointKind::kCurrent);
  EXPECT_STREQ(safety::SetpointUnit(SetpointKindOf(epos2::Epos2Mode::kCurrent)), "A");
}

}  // namespace
}  // namespace forcesync::hardware::rig
