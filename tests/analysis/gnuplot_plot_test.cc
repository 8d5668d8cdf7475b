#include "analysis/gnuplot_plot.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>

#include "tests/support/test_directory.h"

namespace forcesync::analysis {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

class GnuplotPlotTest : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = scratch_.path(); }

  static GnuplotPlot ForcePlot() {
    std::vector<double> t, f, g;
    for (int i = 0; i <= 1500; ++i) {
      t.push_back(i * 0.01);
      f.push_back(-2.577 * std::exp(-0.5 * t.back()));
      g.push_back(-2.577 * std::exp(-0.3 * t.back()));
    }
    GnuplotPlot plot("Point-to-point, x_h = 0.25 m");
    plot.panel()
        .SetXLabel("t [s]")
        .SetYLabel("f [N]")
        .AddSeries("adaptive (18)", t, f)
        .AddSeries("impedance, c_d = 150", t, g, GnuplotPlot::Style::kDashed)
        .AddHorizontalLine(-0.1, "−0.1 N");
    return plot;
  }

  forcesync::test::TestDirectory scratch_{"forcesync-gnuplot-test"};
  fs::path dir_;
};

struct PngSize {
  uint32_t width = 0, height = 0;
};

// Checks the PNG signature and reads the IHDR chunk (the first one) for the size.
PngSize ReadPngSize(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::vector<unsigned char> head(24);
  in.read(reinterpret_cast<char*>(head.data()), 24);
  EXPECT_EQ(in.gcount(), 24) << path;
  const unsigned char signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  EXPECT_TRUE(std::equal(signature, signature + 8, head.begin())) << path << " is not a PNG";
  EXPECT_EQ(std::string(head.begin() + 12, head.begin() + 16), "IHDR");
  auto be32 = [&](int at) {
    return (uint32_t{head[at]} << 24) | (uint32_t{head[at + 1]} << 16) |
           (uint32_t{head[at + 2]} << 8) | uint32_t{head[at + 3]};
  };
  return {be32(16), be32(20)};
}

TEST_F(GnuplotPlotTest, WritesAPngOfTheRequestedSize) {
  GnuplotPlot plot = ForcePlot();
  plot.SetSize(640, 480);
  const fs::path png = dir_ / "fig5.png";
  plot.WritePng(png);
  const PngSize size = ReadPngSize(png);
  EXPECT_EQ(size.width, 640u);
  EXPECT_EQ(size.height, 480u);
  // Only the PNG is left: no temporary file beside it.
  EXPECT_THAT(forcesync::test::EntryNames(dir_), ::testing::ElementsAre(fs::path("fig5.png")));
}

TEST_F(GnuplotPlotTest, TwoPanelsWithLogYAndDefaultSize) {
  GnuplotPlot plot = ForcePlot();
  std::vector<double> t, a;
  for (int i = 0; i <= 100; ++i) {
    t.push_back(0.15 * i);
    a.push_back(i == 50 ? std::nan("") : 2.577 * std::exp(-0.5 * t.back()));  // NaN: a gap
  }
  plot.AddPanel()
      .SetTitle("|f|, log scale")
      .SetXLabel("t [s]")
      .SetYLabel("|f| [N]")
      .SetLogY()
      .SetYRange(1e-4, 10)
      .SetKey("bottom left")
      .AddSeries("|f| adaptive", t, a, GnuplotPlot::Style::kLinesPoints)
      .AddHorizontalLine(0.1, "0.1 N");
  EXPECT_EQ(plot.num_panels(), 2);
  const fs::path png = dir_ / "two panels.png";  // a space in the name
  plot.WritePng(png);
  const PngSize size = ReadPngSize(png);
  EXPECT_EQ(size.width, 1000u);
  EXPECT_EQ(size.height, 800u);
}

TEST_F(GnuplotPlotTest, ScriptIsReadable) {
  GnuplotPlot plot = ForcePlot();
  plot.AddPanel().SetYLabel("it's").SetLogY().AddSeries("x", {0, 1}, {1, 2});
  const std::string script = plot.ScriptText("data.dat", "out.png");
  EXPECT_THAT(script, HasSubstr("set terminal pngcairo size 1000,800 noenhanced"));
  EXPECT_THAT(script, HasSubstr("set output 'out.png'"));
  EXPECT_THAT(script, HasSubstr("set multiplot layout 2,1 title 'Point-to-point, x_h = 0.25 m'"));
  EXPECT_THAT(script, HasSubstr("set ylabel 'f [N]'"));
  EXPECT_THAT(script,
              HasSubstr("'data.dat' index 0 using 1:2 with lines lw 2 title 'adaptive (18)'"));
  EXPECT_THAT(script, HasSubstr("'data.dat' index 1 using 1:2 with lines lw 2 dt 2"));
  EXPECT_THAT(script, HasSubstr("'data.dat' index 2 using 1:2"));
  EXPECT_THAT(script, HasSubstr("set ylabel 'it''s'"));  // quote doubled
  EXPECT_THAT(script, HasSubstr("set logscale y"));
  EXPECT_THAT(script, HasSubstr("unset multiplot"));
  const std::string data = plot.DataText();
  EXPECT_THAT(data, HasSubstr("# index 2: panel 2, 'x'\n0 1\n1 2\n"));
}

TEST_F(GnuplotPlotTest, KeepSourcesWritesAScriptThatRemakesTheFigure) {
  GnuplotPlot plot = ForcePlot();
  plot.SetSize(300, 200);
  plot.WritePng(dir_ / "fig.png", /*keep_sources=*/true);
  ASSERT_TRUE(fs::exists(dir_ / "fig.gp"));
  ASSERT_TRUE(fs::exists(dir_ / "fig.dat"));
  std::ifstream in(dir_ / "fig.gp");
  const std::string script((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_THAT(script, HasSubstr("set output 'fig.png'"));
  EXPECT_THAT(script, HasSubstr("'fig.dat' index 0"));
  fs::remove(dir_ / "fig.png");
  const std::string command = "cd '" + dir_.string() + "' && gnuplot fig.gp";
  ASSERT_EQ(std::system(command.c_str()), 0);
  EXPECT_EQ(ReadPngSize(dir_ / "fig.png").width, 300u);
}

TEST_F(GnuplotPlotTest, MissingGnuplotSaysHowToInstallIt) {
  GnuplotPlot plot = ForcePlot();
  plot.SetGnuplotExecutable("forcesync-no-such-gnuplot");
  try {
    plot.WritePng(dir_ / "x.png");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("gnuplot is not installed"));
    EXPECT_THAT(e.what(), HasSubstr("apt-get install gnuplot-nox"));
  }
  EXPECT_TRUE(forcesync::test::EntryNames(dir_).empty());
}

TEST_F(GnuplotPlotTest, UnwritablePathIsNamed) {
  GnuplotPlot plot = ForcePlot();
  const fs::path png = dir_ / "no" / "such" / "dir" / "x.png";
  try {
    plot.WritePng(png);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr(png.string()));
    EXPECT_THAT(e.what(), HasSubstr("No such file or directory"));
  }
  // A directory in the PNG's place.
  fs::create_directories(dir_ / "is_a_dir.png");
  EXPECT_THROW(plot.WritePng(dir_ / "is_a_dir.png"), std::runtime_error);
}

TEST_F(GnuplotPlotTest, GnuplotErrorsLeaveNoHalfPng) {
  GnuplotPlot plot = ForcePlot();
  plot.panel().SetKey("no such key position");  // gnuplot rejects it
  const fs::path png = dir_ / "bad.png";
  {
    std::ofstream old(png);
    old << "old content";
  }
  try {
    plot.WritePng(png);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("gnuplot failed"));
    EXPECT_THAT(e.what(), HasSubstr(png.string()));
    EXPECT_THAT(e.what(), HasSubstr("line"));  // gnuplot's own message, with the script line
  }
  // The old file is untouched and no temporary is left.
  std::ifstream in(png);
  std::string content;
  std::getline(in, content);
  EXPECT_EQ(content, "old content");
  EXPECT_THAT(forcesync::test::EntryNames(dir_), ::testing::ElementsAre(fs::path("bad.png")));
}

TEST_F(GnuplotPlotTest, SeveralFiguresInOneGnuplotRun) {
  GnuplotPlot a = ForcePlot(), b = ForcePlot(), c = ForcePlot();
  b.SetSize(320, 200);
  GnuplotPlot::WritePngs({{&a, dir_ / "a.png"}, {&b, dir_ / "b.png"}, {&c, dir_ / "c.png"}});
  EXPECT_EQ(ReadPngSize(dir_ / "a.png").width, 1000u);
  EXPECT_EQ(ReadPngSize(dir_ / "b.png").width, 320u);
  EXPECT_EQ(ReadPngSize(dir_ / "c.png").height, 600u);
  EXPECT_EQ(forcesync::test::EntryNames(dir_).size(), 3u);
}

TEST_F(GnuplotPlotTest, AFailedBatchCommitsNoFigure) {
  GnuplotPlot a = ForcePlot(), b = ForcePlot();
  b.SetGnuplotExecutable("forcesync-no-such-gnuplot");  // the first figure's program runs all
  a.SetGnuplotExecutable("forcesync-no-such-gnuplot");
  EXPECT_THROW(GnuplotPlot::WritePngs({{&a, dir_ / "a.png"}, {&b, dir_ / "b.png"}}),
               std::runtime_error);
  EXPECT_TRUE(forcesync::test::EntryNames(dir_).empty());
}

TEST_F(GnuplotPlotTest, LongSeriesAreDecimatedToTheFigureKeepingTheirEnvelope) {
  std::vector<double> t, f;
  for (int i = 0; i < 200000; ++i) {
    t.push_back(i * 1e-4);
    f.push_back(std::sin(0.01 * i) + (i == 123457 ? 5.0 : 0.0) + (i == 54321 ? -4.0 : 0.0));
  }
  GnuplotPlot plot;
  plot.SetSize(800, 400);
  plot.panel().AddSeries("f", t, f);
  const std::string data = plot.DataText();
  const long lines = std::count(data.begin(), data.end(), '\n');
  EXPECT_LE(lines, 4 * 800 + 2);  // at most 4 points per pixel column
  EXPECT_GT(lines, 800);
  // The extremes (two spikes) survive, and so do the first and last points.
  std::istringstream in(data);
  std::string line;
  double lo = 1e9, hi = -1e9, first_x = -1, last_x = -1;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    double x, y;
    ASSERT_EQ(std::sscanf(line.c_str(), "%lf %lf", &x, &y), 2) << line;
    if (first_x < 0) first_x = x;
    last_x = x;
    lo = std::min(lo, y);
    hi = std::max(hi, y);
  }
  EXPECT_NEAR(hi, *std::max_element(f.begin(), f.end()), 1e-6);  // as printed
  EXPECT_NEAR(lo, *std::min_element(f.begin(), f.end()), 1e-6);
  EXPECT_EQ(first_x, 0.0);
  EXPECT_NEAR(last_x, t.back(), 1e-12);
  // A short series is written point for point.
  GnuplotPlot small;
  small.panel().AddSeries("g", {0, 1, 2}, {3, 4, 5});
  EXPECT_THAT(small.DataText(), HasSubstr("0 3\n1 4\n2 5\n"));
}

TEST_F(GnuplotPlotTest, RefusesBadInput) {
  GnuplotPlot plot;
  EXPECT_THROW(plot.panel().AddSeries("a", {1, 2}, {1}), std::invalid_argument);
  EXPECT_THROW(plot.panel().AddSeries("a", {}, {}), std::invalid_argument);
  EXPECT_THROW(plot.SetSize(0, 100), std::invalid_argument);
  EXPECT_THROW(plot.panel().SetYRange(1, 1), std::invalid_argument);
  EXPECT_THROW(plot.panel(3), std::out_of_range);
  try {
    plot.WritePng(dir_ / "empty.png");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("panel 1 has no data series"));
  }
  EXPECT_TRUE(forcesync::test::EntryNames(dir_).empty());
}

}  // namespace
}  // namespace forcesync::analysis
