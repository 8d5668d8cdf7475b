#include "plants/planar_human_limb.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace forcesync::plants {
namespace {

TEST(PlanarHumanLimbTest, DefaultActsAlongXOnlyLikeHumanLimb) {
  PlanarHumanLimb planar("planar");
  HumanLimb single("single");
  auto cp = planar.CreateDefaultContext();
  auto cs = single.CreateDefaultContext();
  const Eigen::Vector2d X(0.21, 0.05), V(0.03, -0.2);
  cp->FixInputPort(planar.get_intention_input(), Eigen::Vector2d(0.25, 1.0));
  cp->FixInputPort(planar.get_tip_position_input(), X);
  cp->FixInputPort(planar.get_tip_velocity_input(), V);
  cs->FixInputPort(single.get_intention_input(), 0.25);
  cs->FixInputPort(single.get_tip_position_input(), X);
  cs->FixInputPort(single.get_tip_velocity_input(), V);
  cp->EvalOutputs();
  cs->EvalOutputs();
  const Eigen::Vector2d f = cp->GetOutput(planar.get_force_output());
  EXPECT_EQ(f[0], cs->GetOutput(single.get_force_output()));
  EXPECT_EQ(f[1], 0.0);  // interaction-free axis
  EXPECT_EQ(cp->GetOutput(planar.get_force_on_robot_output()), -f);
}

TEST(PlanarHumanLimbTest, PerAxisParameters) {
  PlanarHumanLimbParameters p;
  p.active = {true, true};
  p.k_h = Eigen::Vector2d(50.0, 20.0);
  p.c_h = Eigen::Vector2d(1.0, 3.0);
  p.delta[1] = [](double, double) { return 0.0; };
  PlanarHumanLimb limb("planar", p);
  auto c = limb.CreateDefaultContext();
  EXPECT_EQ(c->GetParameter(limb, "k_h[1]"), 20.0);
  c->FixInputPort(limb.get_intention_input(), Eigen::Vector2d(0.25, 0.1));
  c->FixInputPort(limb.get_tip_position_input(), Eigen::Vector2d(0.2, 0.0));
  c->FixInputPort(limb.get_tip_velocity_input(), Eigen::Vector2d(0.0, 0.5));
  c->EvalOutputs();
  const Eigen::Vector2d f = c->GetOutput(limb.get_force_output());
  EXPECT_NEAR(f[0], -2.576923076923077, 1e-12);
  EXPECT_NEAR(f[1], 3.0 * 0.5 + 20.0 * (0.0 - 0.1), 1e-15);
}

TEST(PlanarHumanLimbTest, RefusesBadParameters) {
  PlanarHumanLimbParameters p;
  p.active = {false, false};
  EXPECT_THROW(PlanarHumanLimb("planar", p), systems::ParameterError);
  p.active = {false, true};
  p.k_h[1] = -1.0;
  try {
    PlanarHumanLimb("planar", p);
    FAIL();
  } catch (const systems::ParameterError& e) {
    EXPECT_THAT(e.what(),
                ::testing::AllOf(::testing::HasSubstr("PlanarHumanLimb 'planar'"),
                                 ::testing::HasSubstr("k_h[1]"), ::testing::HasSubstr("-1")));
  }
}

}  // namespace
}  // namespace forcesync::plants
