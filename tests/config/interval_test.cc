#include "config/interval.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace forcesync::config {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(IntervalTest, EndsAndInfinitiesAreAsStated) {
  const Interval p = Positive("s");
  EXPECT_FALSE(p.Contains(0.0));
  EXPECT_TRUE(p.Contains(1e-300));
  EXPECT_FALSE(p.Contains(kInf));
  EXPECT_FALSE(p.Contains(std::nan("")));
  EXPECT_EQ(p.Text(), "> 0 s");
  EXPECT_TRUE(NonNegative().Contains(0.0));
  EXPECT_EQ(NonNegative("N").Text(), ">= 0 N");
  EXPECT_EQ(AnyFinite("m").Text(), "finite m");
  EXPECT_FALSE(AnyFinite().Contains(-kInf));
  const Interval c = Closed(1e-6, 0.1, "s");
  EXPECT_TRUE(c.Contains(0.1));
  EXPECT_FALSE(c.Contains(0.10000001));
  EXPECT_EQ(c.Text(), "[1e-6, 0.1] s");
  EXPECT_EQ(OpenClosed(0, 1).Text(), "(0, 1]");
  EXPECT_EQ(Open(0, 1).Text(), "(0, 1)");
}

TEST(IntervalTest, InfinityAndZeroCanBeAllowedOnPurpose) {
  const Interval off = PositiveOrInfinite("s");
  EXPECT_TRUE(off.Contains(kInf));
  EXPECT_FALSE(off.Contains(0.0));
  EXPECT_EQ(off.Text(), "(0, inf] s");
  Interval automatic = Closed(1e-6, 1e6, "s");
  automatic.allow_zero = true;
  EXPECT_TRUE(automatic.Contains(0.0));
  EXPECT_EQ(automatic.Text(), "0 or [1e-6, 1e6] s");
  Interval texted = Closed(1, 10);
  texted.text = "1 to 10 ticks";
  EXPECT_EQ(texted.Text(), "1 to 10 ticks");
}

}  // namespace
}  // namespace forcesync::config
