#include "control/fixed_rest_position.h"

#include <gtest/gtest.h>

namespace forcesync::control {
namespace {

// The damping-control baseline: x0 = x_start, x_d = x_start − f' (recipe §4 stage 3).
TEST(FixedRestPositionTest, CommandIsRestMinusFilteredForce) {
  FixedRestPosition rp("baseline", 0.2);
  auto c = rp.CreateDefaultContext();
  c->FixInputPort(rp.get_filtered_force_input(), -0.013);
  c->EvalOutputs();
  EXPECT_EQ(c->GetOutput(rp.get_rest_position_output()), 0.2);
  EXPECT_EQ(c->GetOutput(rp.get_command_output()), 0.2 + 0.013);
  EXPECT_EQ(c->GetOutput(rp.get_planar_command_output()), Eigen::Vector2d(0.2 + 0.013, 0.0));
  c->SetParameter(rp, "x_rest", 0.3);
  c->EvalOutputs();
  EXPECT_EQ(c->GetOutput(rp.get_command_output()), 0.3 + 0.013);
}

TEST(FixedRestPositionTest, RestPositionHasNoFeedthrough) {
  FixedRestPosition rp("baseline", 0.2);
  EXPECT_FALSE(rp.get_rest_position_output().base().feedthrough().Reads(0));
  EXPECT_TRUE(rp.get_command_output().base().feedthrough().Reads(0));
}

TEST(FixedRestPositionTest, RefusesBadParameters) {
  EXPECT_THROW(FixedRestPosition("b", NAN), systems::ParameterError);
  EXPECT_THROW(FixedRestPosition("b", 0.2, -1), systems::ParameterError);
}

}  // namespace
}  // namespace forcesync::control
