#include "hardware/safety/workspace_limits.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

namespace forcesync::hardware::safety {
namespace {

WorkspaceLimits Region() {
  WorkspaceLimits w;
  w.x_min_m = 0.1;
  w.x_max_m = 0.6;
  w.y_min_m = -0.3;
  w.y_max_m = 0.4;
  w.sensor_age_s = 0.005;
  return w;
}

TEST(WorkspaceLimitsTest, TheRegionIncludesItsEdges) {
  const WorkspaceLimits w = Region();
  EXPECT_TRUE(w.Contains(0.1, -0.3));
  EXPECT_TRUE(w.Contains(0.6, 0.4));
  EXPECT_FALSE(w.Contains(0.6000001, 0.0));
  EXPECT_FALSE(w.Contains(0.3, -0.3000001));
  EXPECT_FALSE(w.Contains(std::nan(""), 0.0));
}

TEST(WorkspaceLimitsTest, AValidRegionHasNoProblemsAndAnUnsetOneIsMissing) {
  EXPECT_TRUE(Problems(Region()).empty());
  const std::vector<std::string> p = Problems(WorkspaceLimits{}, "workspace.");
  ASSERT_EQ(p.size(), 5u);  // four edges and the sensor's age; the contact force has its default
  EXPECT_EQ(p[0],
            "workspace.x_min is missing: the supervisor needs the region the hand may move "
            "in [m]");
  EXPECT_EQ(p[4], "workspace.sensor_age is missing: the supervisor needs it [s, > 0]");
}

TEST(WorkspaceLimitsTest, EveryBadValueIsNamedWithWhatIsAllowed) {
  WorkspaceLimits w = Region();
  w.y_min_m = 0.4;  // = y_max
  w.x_max_m = std::numeric_limits<double>::infinity();
  w.contact_force_n = 0;
  w.deadline_misses = 0;
  const std::vector<std::string> p = Problems(w);
  ASSERT_EQ(p.size(), 4u);
  EXPECT_EQ(p[0], "x_max = inf is not allowed: it must be finite [m]");
  EXPECT_EQ(p[1], "y_min = 0.4 m is not below y_max = 0.4 m; it must be");
  EXPECT_EQ(p[2], "contact_force = 0 is not allowed: it must be finite and > 0 [N]");
  EXPECT_EQ(p[3], "deadline_misses = 0 is not allowed: it must be a whole number >= 1");
}

}  // namespace
}  // namespace forcesync::hardware::safety
