#include "analysis/gnuplot_heat_map.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "tests/support/test_directory.h"

namespace forcesync::analysis {
namespace {

using ::testing::HasSubstr;

GnuplotHeatMap ThreeByTwo() {
  // x: 10 20 40 (log), y: 1 2. Stable (category 0) left and bottom, unstable (1) top right.
  GnuplotHeatMap map("test");
  map.SetXAxis("omega [rad/s]", {10, 20, 40}, true).SetYAxis("dt [ms]", {1, 2});
  map.SetCategories({{"stable", "#00ff00"}, {"diverged", "#ff0000"}});
  map.SetCell(0, 0, 0).SetCell(1, 0, 0).SetCell(2, 0, 1);
  map.SetCell(0, 1, 0).SetCell(1, 1, 1).SetCell(2, 1, 1);
  map.SetStableCategories({true, false});
  return map;
}

TEST(GnuplotHeatMapTest, EdgesAreHalfwayBetweenCentres) {
  const std::vector<double> lin = GnuplotHeatMap::Edges({1, 2, 4}, false);
  EXPECT_EQ(lin, (std::vector<double>{0.5, 1.5, 3.0, 5.0}));
  const std::vector<double> log = GnuplotHeatMap::Edges({1, 4, 16}, true);
  ASSERT_EQ(log.size(), 4u);
  EXPECT_NEAR(log[0], 0.5, 1e-15);
  EXPECT_NEAR(log[1], 2.0, 1e-15);
  EXPECT_NEAR(log[2], 8.0, 1e-14);
  EXPECT_NEAR(log[3], 32.0, 1e-13);
}

TEST(GnuplotHeatMapTest, TheBoundaryRunsAlongTheEdgesBetweenStableAndUnstableCells) {
  const std::vector<GnuplotHeatMap::Segment> s = ThreeByTwo().BoundarySegments();
  // Bottom row: between x = 20 and 40 (a vertical edge at √800, y from 0.5 to 1.5); top row:
  // between 10 and 20 (at √200, y 1.5 .. 2.5); between the rows under x = 20 (horizontal, y 1.5).
  ASSERT_EQ(s.size(), 3u);
  auto has = [&](double x0, double y0, double x1, double y1) {
    for (const auto& g : s)
      if (std::abs(g.x0 - x0) < 1e-9 && std::abs(g.y0 - y0) < 1e-9 && std::abs(g.x1 - x1) < 1e-9 &&
          std::abs(g.y1 - y1) < 1e-9)
        return true;
    return false;
  };
  EXPECT_TRUE(has(std::sqrt(800.0), 0.5, std::sqrt(800.0), 1.5));
  EXPECT_TRUE(has(std::sqrt(200.0), 1.5, std::sqrt(200.0), 2.5));
  EXPECT_TRUE(has(std::sqrt(200.0), 1.5, std::sqrt(800.0), 1.5));
  const std::string data = ThreeByTwo().DataText();
  EXPECT_THAT(data, HasSubstr(" 65280\n"));     // #00ff00
  EXPECT_THAT(data, HasSubstr(" 16711680\n"));  // #ff0000
  const std::string script = ThreeByTwo().ScriptText("map.dat", "map.png");
  EXPECT_THAT(script, HasSubstr("set logscale x"));
  EXPECT_THAT(script, HasSubstr("keyentry"));
  EXPECT_THAT(script, HasSubstr("measured boundary"));
}

TEST(GnuplotHeatMapTest, WritesAPngOfTheRequestedSize) {
  if (std::system("gnuplot --version > /dev/null 2>&1") != 0) GTEST_SKIP() << "no gnuplot";
  const forcesync::test::TestDirectory scratch("heat_map_test");
  const std::filesystem::path& dir = scratch.path();
  GnuplotHeatMap map = ThreeByTwo();
  map.SetSize(640, 480);
  map.WritePng(dir / "map.png");
  std::ifstream in(dir / "map.png", std::ios::binary);
  unsigned char head[24] = {};
  in.read(reinterpret_cast<char*>(head), 24);
  ASSERT_EQ(in.gcount(), 24);
  EXPECT_EQ(std::string(reinterpret_cast<char*>(head) + 1, 3), "PNG");
  auto be32 = [&](int o) {
    return (head[o] << 24) | (head[o + 1] << 16) | (head[o + 2] << 8) | head[o + 3];
  };
  EXPECT_EQ(be32(16), 640);  // IHDR width
  EXPECT_EQ(be32(20), 480);  // IHDR height
}

TEST(GnuplotHeatMapTest, RefusesBadAxesCellsAndColours) {
  GnuplotHeatMap map;
  EXPECT_THROW(map.SetXAxis("x", {}), std::invalid_argument);
  EXPECT_THROW(map.SetXAxis("x", {1, 1}), std::invalid_argument);
  EXPECT_THROW(map.SetXAxis("x", {0, 1}, true), std::invalid_argument);
  EXPECT_THROW(map.SetCategories({{"a", "red"}}), std::invalid_argument);
  map.SetXAxis("x", {1, 2}).SetYAxis("y", {1});
  map.SetCategories({{"a", "#123456"}});
  EXPECT_THROW(map.SetCell(2, 0, 0), std::invalid_argument);
  EXPECT_THROW(map.SetCell(0, 0, 1), std::invalid_argument);
  EXPECT_THROW(map.SetStableCategories({true, false}), std::invalid_argument);
  EXPECT_THROW(map.SetSize(10, 100), std::invalid_argument);
  EXPECT_THROW(GnuplotHeatMap().DataText(), std::invalid_argument);
}

}  // namespace
}  // namespace forcesync::analysis
