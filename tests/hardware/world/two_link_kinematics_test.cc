// hardware::world::TwoLinkKinematics: the robot side's forward kinematics of the arm against the
// simulated plant's model of the same arm (plants::TwoLinkArmModel, (1) and (2)), and its refusals.

#include "hardware/world/two_link_kinematics.h"

#include <gtest/gtest.h>

#include "plants/two_link_arm_model.h"

namespace forcesync::hardware::world {
namespace {

TEST(TwoLinkKinematics, TheHandsPositionAndVelocityAreThePlantModels) {
  const TwoLinkKinematics k{0.25, 0.2};
  plants::TwoLinkArmParameters p;
  p.l1 = 0.25;
  p.l2 = 0.2;
  const plants::TwoLinkArmModel model(p);
  for (const Eigen::Vector2d& q : {Eigen::Vector2d(-1.0471975511965976, 2.0943951023931953),
                                   Eigen::Vector2d(0.3, -0.7), Eigen::Vector2d(2.5, 1.2)}) {
    const Eigen::Vector2d qdot(0.4, -1.3);
    EXPECT_LT((k.Tip(q) - model.ForwardKinematics(q)).norm(), 1e-15) << q.transpose();
    EXPECT_LT((k.TipVelocity(q, qdot) - model.TipVelocity(q, qdot)).norm(), 1e-15) << q.transpose();
  }
  // The paper's start pose (−π/3, 2π/3): the hand at (l1/2 + l2/2, (√3/2)(l2 − l1)).
  const Eigen::Vector2d x = k.Tip({-1.0471975511965976, 2.0943951023931953});
  EXPECT_NEAR(x[0], 0.225, 1e-15);
  EXPECT_NEAR(x[1], std::sqrt(3.0) / 2 * (0.2 - 0.25), 1e-15);
}

TEST(TwoLinkKinematics, ALengthNotFiniteAndPositiveIsNamed) {
  EXPECT_TRUE(Problems(TwoLinkKinematics{}).empty());
  const std::vector<std::string> p = Problems(TwoLinkKinematics{0.0, -0.2}, "arm.");
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[0], "arm.l1 = 0 m is not allowed: a link length must be finite and > 0");
  EXPECT_EQ(p[1], "arm.l2 = -0.2 m is not allowed: a link length must be finite and > 0");
  EXPECT_EQ(Problems(TwoLinkKinematics{0.2, std::nan("")}).size(), 1u);
}

}  // namespace
}  // namespace forcesync::hardware::world
