#include "control/second_order_discretisation.h"

#include <gtest/gtest.h>

#include <cmath>

namespace forcesync::control {
namespace {

// The recipe's closed forms (§4 stages 1 and 4) for the two filters of the loop.
TEST(SecondOrderDiscretisationTest, PureDampingFilterMatchesClosedForm) {
  for (double dt : {5e-4, 1e-3, 2e-3}) {
    for (double m : {0.15, 1.5, 5.0}) {
      const double c = 150.0, beta = c / m, rho = std::exp(-beta * dt);
      const SecondOrderStep s = DiscretiseSecondOrder(0.0, -c / m, 1.0 / m, dt);
      EXPECT_NEAR(s.p11, 1.0, 1e-15);
      EXPECT_NEAR(s.p12, (1 - rho) / beta, 1e-16);
      EXPECT_NEAR(s.p21, 0.0, 1e-15);
      EXPECT_NEAR(s.p22, rho, 1e-14);
      EXPECT_NEAR(s.g1, (dt - (1 - rho) / beta) / c, 1e-17);
      EXPECT_NEAR(s.g2, (1 - rho) / c, 1e-16);
    }
  }
}

TEST(SecondOrderDiscretisationTest, CriticallyDampedShaperMatchesClosedForm) {
  for (double dt : {5e-4, 1e-3, 2e-3}) {
    for (double w : {20.0, 25.0, 50.0, 400.0}) {
      const double a = std::exp(-w * dt);
      const SecondOrderStep s = DiscretiseSecondOrder(-w * w, -2 * w, w * w, dt);
      // Relative 1e-12 (scaling and squaring loses a few digits for ω dt ≈ 1) plus 1e-15 absolute
      // (the closed form of g1 cancels for small ω dt).
      auto near = [](double x, double y) { return std::abs(x - y) <= 1e-12 * std::abs(y) + 1e-15; };
      EXPECT_TRUE(near(s.p11, a * (1 + w * dt))) << w << " " << dt;
      EXPECT_TRUE(near(s.p12, a * dt)) << w << " " << dt;
      EXPECT_TRUE(near(s.p21, -a * w * w * dt)) << w << " " << dt;
      EXPECT_TRUE(near(s.p22, a * (1 - w * dt))) << w << " " << dt;
      EXPECT_TRUE(near(s.g1, 1 - a * (1 + w * dt))) << w << " " << dt;
      EXPECT_TRUE(near(s.g2, a * w * w * dt)) << w << " " << dt;
    }
  }
}

TEST(SecondOrderDiscretisationTest, CacheRoundTripAndKey) {
  double slot[CachedSecondOrderStep::kSize];
  const SecondOrderStep s = DiscretiseSecondOrder(-4.0, -1.0, 2.0, 0.01);
  CachedSecondOrderStep::Store(1.0, 2.0, 3.0, s, slot);
  EXPECT_TRUE(CachedSecondOrderStep::Matches(slot, 1.0, 2.0, 3.0));
  EXPECT_FALSE(CachedSecondOrderStep::Matches(slot, 1.0, 2.0, 3.5));
  const SecondOrderStep t = CachedSecondOrderStep::Load(slot);
  EXPECT_EQ(t.p11, s.p11);
  EXPECT_EQ(t.g2, s.g2);
}

}  // namespace
}  // namespace forcesync::control
