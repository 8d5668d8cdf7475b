#include "analysis/png_figure_renderer.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <png.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "tests/support/test_directory.h"

namespace forcesync::analysis {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using Style = GnuplotPlot::Style;

struct Rgb {
  int r = 0, g = 0, b = 0;
  bool operator==(const Rgb&) const = default;
};
// gnuplot's first three default line colours, which the class comment promises.
constexpr Rgb kViolet{0x94, 0x00, 0xD3};
constexpr Rgb kGreen{0x00, 0x9E, 0x73};
constexpr Rgb kBlue{0x56, 0xB4, 0xE9};
constexpr Rgb kWhite{255, 255, 255};

/// A PNG decoded with libpng's own reader (not the renderer's raster).
struct Decoded {
  int width = 0, height = 0;
  std::vector<unsigned char> rgb;
  Rgb at(int x, int y) const {
    const unsigned char* p = &rgb[3 * (static_cast<size_t>(y) * width + x)];
    return {p[0], p[1], p[2]};
  }
  bool Black(int x, int y) const { return at(x, y) == Rgb{0, 0, 0}; }
  /// Text is drawn in black, anti-aliased over white or the grey grid: grey and darker than the
  /// grid (224).
  bool TextLike(int x, int y) const {
    const Rgb c = at(x, y);
    return std::max({c.r, c.g, c.b}) - std::min({c.r, c.g, c.b}) < 16 && c.r < 160;
  }
};

Decoded ReadPng(const fs::path& path) {
  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  Decoded d;
  if (!png_image_begin_read_from_file(&image, path.c_str())) {
    ADD_FAILURE() << path << ": " << image.message;
    return d;
  }
  image.format = PNG_FORMAT_RGB;
  d.width = static_cast<int>(image.width);
  d.height = static_cast<int>(image.height);
  d.rgb.resize(PNG_IMAGE_SIZE(image));
  if (!png_image_finish_read(&image, nullptr, d.rgb.data(), 0, nullptr))
    ADD_FAILURE() << path << ": " << image.message;
  return d;
}

/// The frame of the (only) panel, found in the pixels: the rows and columns that are black for
/// more than half of the figure's width or the frame's height (nothing else is that long).
struct Frame {
  int left = -1, top = -1, right = -1, bottom = -1;
  /// The row data y lands on for a linear axis [lo, hi]: the range's ends on the frame's rows.
  double Row(double fraction) const { return bottom + 0.5 - fraction * (bottom - top); }
  int Column(double fraction) const {
    return static_cast<int>(std::floor(left + 0.5 + fraction * (right - left)));
  }
};

Frame FindFrame(const Decoded& d) {
  Frame f;
  for (int y = 0; y < d.height; ++y) {
    int black = 0;
    for (int x = 0; x < d.width; ++x) black += d.Black(x, y);
    if (black > d.width / 2) {
      if (f.top < 0) f.top = y;
      f.bottom = y;
    }
  }
  for (int x = 0; x < d.width; ++x) {
    int black = 0;
    for (int y = f.top; y <= f.bottom && f.top >= 0; ++y) black += d.Black(x, y);
    if (black > (f.bottom - f.top) / 2) {
      if (f.left < 0) f.left = x;
      f.right = x;
    }
  }
  EXPECT_GE(f.top, 0);
  EXPECT_GT(f.bottom, f.top + 100);
  EXPECT_GT(f.right, f.left + 100);
  return f;
}

/// The rows of column x whose colour is exactly c.
std::vector<int> RowsOf(const Decoded& d, int x, Rgb c) {
  std::vector<int> rows;
  for (int y = 0; y < d.height; ++y)
    if (d.at(x, y) == c) rows.push_back(y);
  return rows;
}

class PngFigureRendererTest : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = scratch_.path(); }

  /// A 640 × 400 figure with fixed ranges x [0, 1], y [0, 10], no title, labels or key.
  static GnuplotPlot Bare() {
    GnuplotPlot plot;
    plot.SetSize(640, 400);
    plot.panel().SetXRange(0, 1).SetYRange(0, 10).SetKey("off");
    return plot;
  }
  /// y = value over x in [0, 1] (101 points).
  static std::vector<double> X() {
    std::vector<double> x;
    for (int i = 0; i <= 100; ++i) x.push_back(i / 100.0);
    return x;
  }
  static std::vector<double> Constant(double value) { return std::vector<double>(101, value); }

  Decoded Draw(const GnuplotPlot& plot, const std::string& name = "fig.png") {
    PngFigureRenderer().WritePng(plot, dir_ / name);
    return ReadPng(dir_ / name);
  }

  forcesync::test::TestDirectory scratch_{"forcesync-png-renderer-test"};
  fs::path dir_;
};

TEST_F(PngFigureRendererTest, WritesThePlotsSizeOnAWhiteBackground) {
  GnuplotPlot plot = Bare();
  plot.panel().AddSeries("a", X(), Constant(2.5));
  const Decoded d = Draw(plot);
  EXPECT_EQ(d.width, 640);
  EXPECT_EQ(d.height, 400);
  EXPECT_EQ(d.at(0, 0), kWhite);
  EXPECT_EQ(d.at(639, 399), kWhite);
  EXPECT_EQ(d.at(639, 0), kWhite);
  size_t white = 0;
  for (int y = 0; y < d.height; ++y)
    for (int x = 0; x < d.width; ++x) white += d.at(x, y) == kWhite;
  EXPECT_GT(white, 0.8 * d.width * d.height);
}

TEST_F(PngFigureRendererTest, AHorizontalSeriesLandsOnItsRowInTheFirstPaletteColour) {
  GnuplotPlot plot = Bare();
  plot.panel().AddSeries("a", X(), Constant(2.5));
  const Decoded d = Draw(plot);
  const Frame f = FindFrame(d);
  const int expected = static_cast<int>(std::floor(f.Row(0.25)));
  for (double fraction : {0.1, 0.5, 0.9}) {
    const std::vector<int> rows = RowsOf(d, f.Column(fraction), kViolet);
    ASSERT_FALSE(rows.empty()) << "no series colour at x = " << fraction;
    for (int row : rows) EXPECT_NEAR(row, expected, 1) << "x = " << fraction;
  }
}

TEST_F(PngFigureRendererTest, TwoSeriesGetDifferentColoursOnTheirOwnRows) {
  GnuplotPlot plot = Bare();
  plot.panel().AddSeries("a", X(), Constant(2.5)).AddSeries("b", X(), Constant(7.5));
  const Decoded d = Draw(plot);
  const Frame f = FindFrame(d);
  const int x = f.Column(0.5);
  const std::vector<int> a = RowsOf(d, x, kViolet), b = RowsOf(d, x, kGreen);
  ASSERT_FALSE(a.empty());
  ASSERT_FALSE(b.empty());
  EXPECT_NEAR(a.front(), std::floor(f.Row(0.25)), 1);
  EXPECT_NEAR(b.front(), std::floor(f.Row(0.75)), 1);
}

TEST_F(PngFigureRendererTest, ANanLeavesAGap) {
  std::vector<double> y = Constant(5.0);
  for (int i = 40; i <= 60; ++i) y[static_cast<size_t>(i)] = std::nan("");
  GnuplotPlot plot = Bare();
  plot.panel().AddSeries("a", X(), y);
  const Decoded d = Draw(plot);
  const Frame f = FindFrame(d);
  EXPECT_FALSE(RowsOf(d, f.Column(0.2), kViolet).empty());
  EXPECT_FALSE(RowsOf(d, f.Column(0.8), kViolet).empty());
  // Nothing of the series' colour, even blended, in the gap's columns.
  const int row = static_cast<int>(f.Row(0.5));
  for (double fraction : {0.45, 0.5, 0.55})
    for (int dy = -4; dy <= 4; ++dy) {
      const Rgb c = d.at(f.Column(fraction), row + dy);
      EXPECT_TRUE(c.r == c.g && c.g == c.b) << "x = " << fraction << ", row " << row + dy;
    }
}

TEST_F(PngFigureRendererTest, ADashedLineHasGapsAndASolidOneHasNone) {
  GnuplotPlot plot = Bare();
  plot.panel()
      .AddSeries("solid", X(), Constant(2.5))
      .AddSeries("dashed", X(), Constant(7.5), Style::kDashed);
  const Decoded d = Draw(plot);
  const Frame f = FindFrame(d);
  auto runs_of_gaps = [&](Rgb c) {
    int row = -1;  // the line's full-coverage row, where a dash is on
    for (int x = f.left + 10; x < f.right - 10 && row < 0; ++x)
      if (!RowsOf(d, x, c).empty()) row = RowsOf(d, x, c).front();
    EXPECT_GE(row, 0);
    int gaps = 0;
    bool in_gap = false;
    for (int x = f.left + 10; x < f.right - 10; ++x) {
      const bool coloured = d.at(x, row) == c;
      if (!coloured && !in_gap) ++gaps;
      in_gap = !coloured;
    }
    return gaps;
  };
  EXPECT_EQ(runs_of_gaps(kViolet), 0);
  EXPECT_GE(runs_of_gaps(kGreen), 20);  // 8 px on, 6 off over ~600 px
}

TEST_F(PngFigureRendererTest, LogYPutsDecadesAtEqualSpacing) {
  GnuplotPlot plot = Bare();
  plot.panel()
      .SetYRange(1e-3, 10)
      .SetLogY()
      .AddSeries("a", X(), Constant(1e-2))
      .AddSeries("b", X(), Constant(1e-1))
      .AddSeries("c", X(), Constant(1.0));
  const Decoded d = Draw(plot);
  const Frame f = FindFrame(d);
  const int x = f.Column(0.5);
  const std::vector<int> a = RowsOf(d, x, kViolet), b = RowsOf(d, x, kGreen),
                         c = RowsOf(d, x, kBlue);
  ASSERT_FALSE(a.empty());
  ASSERT_FALSE(b.empty());
  ASSERT_FALSE(c.empty());
  const double decade = (f.bottom - f.top) / 4.0;  // 1e-3 .. 1e1
  EXPECT_NEAR(a.front() - b.front(), decade, 1.5);
  EXPECT_NEAR(b.front() - c.front(), decade, 1.5);
  EXPECT_NEAR(a.front(), f.Row(0.25), 1.5);
}

TEST_F(PngFigureRendererTest, ValuesOutsideAFixedRangeAreClipped) {
  GnuplotPlot plot = Bare();
  plot.panel().AddSeries("above", X(), Constant(20.0)).AddSeries("below", X(), Constant(-5));
  const Decoded d = Draw(plot);
  for (int y = 0; y < d.height; ++y)
    for (int x = 0; x < d.width; ++x) {
      const Rgb c = d.at(x, y);
      ASSERT_TRUE(c.r == c.g && c.g == c.b) << "a clipped series drew at " << x << ", " << y;
    }
}

TEST_F(PngFigureRendererTest, StepsHoldTheValueUntilTheNextPoint) {
  GnuplotPlot plot = Bare();
  plot.panel().AddSeries("a", {0.0, 0.5, 1.0}, {2.0, 8.0, 8.0}, Style::kSteps);
  const Decoded d = Draw(plot);
  const Frame f = FindFrame(d);
  // Held at 2 until x = 0.5 (a straight line would be at 5 at x = 0.25), then at 8.
  const std::vector<int> early = RowsOf(d, f.Column(0.25), kViolet);
  ASSERT_FALSE(early.empty());
  EXPECT_NEAR(early.front(), std::floor(f.Row(0.2)), 1);
  const std::vector<int> late = RowsOf(d, f.Column(0.75), kViolet);
  ASSERT_FALSE(late.empty());
  EXPECT_NEAR(late.front(), std::floor(f.Row(0.8)), 1);
  // The riser at x = 0.5 spans rows from y = 8 to y = 2.
  const std::vector<int> riser = RowsOf(d, f.Column(0.5), kViolet);
  ASSERT_FALSE(riser.empty());
  EXPECT_GT(riser.back() - riser.front(), 0.55 * (f.bottom - f.top));
}

TEST_F(PngFigureRendererTest, TheTitleIsDrawnAboveTheFrame) {
  auto text_above_frame = [&](const std::string& title, const std::string& name) {
    GnuplotPlot plot = Bare();
    plot.SetTitle(title);
    plot.panel().AddSeries("a", X(), Constant(2.5));
    const Decoded d = Draw(plot, name);
    const Frame f = FindFrame(d);
    int text = 0;
    // Above the frame, right of the y tick labels (the top one reaches above the frame).
    for (int y = 0; y < f.top - 1; ++y)
      for (int x = f.left; x <= f.right; ++x) text += d.TextLike(x, y);
    return text;
  };
  EXPECT_GT(text_above_frame("Point-to-point: interaction force f [N]", "titled.png"), 100);
  EXPECT_EQ(text_above_frame("", "untitled.png"), 0);
}

TEST_F(PngFigureRendererTest, TheKeyIsWhereItIsAskedForAndAbsentWhenOff) {
  // Text-like pixels in a quadrant of the frame (inside it, away from the series at y = 5).
  auto key_pixels = [&](const std::string& key, bool top, bool right) {
    GnuplotPlot plot = Bare();
    plot.panel().SetKey(key).AddSeries("adaptive (18)", X(), Constant(5.0));
    const Decoded d = Draw(plot, "key.png");
    const Frame f = FindFrame(d);
    const int mid_y = (f.top + f.bottom) / 2, mid_x = (f.left + f.right) / 2;
    // 10 px clear of the frame and its inward ticks.
    const int y0 = top ? f.top + 10 : mid_y + 10, y1 = top ? mid_y - 10 : f.bottom - 10;
    const int x0 = right ? mid_x : f.left + 10, x1 = right ? f.right - 10 : mid_x;
    int n = 0;
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) n += d.TextLike(x, y);
    return n;
  };
  EXPECT_GT(key_pixels("top right", true, true), 50);
  EXPECT_EQ(key_pixels("off", true, true), 0);
  EXPECT_GT(key_pixels("bottom left", false, false), 50);
  EXPECT_EQ(key_pixels("bottom left", true, true), 0);
}

TEST_F(PngFigureRendererTest, ReplacesAnExistingPngAndLeavesNoTemporary) {
  {
    std::ofstream old(dir_ / "fig.png");
    old << "an older figure";
  }
  GnuplotPlot plot = Bare();
  plot.panel().AddSeries("a", X(), Constant(2.5));
  EXPECT_EQ(Draw(plot).width, 640);
  EXPECT_EQ(forcesync::test::EntryNames(dir_), std::vector<fs::path>{"fig.png"});
}

TEST_F(PngFigureRendererTest, AnUnwritableDirectoryIsNamedAndNothingIsLeft) {
  GnuplotPlot plot = Bare();
  plot.panel().AddSeries("a", X(), Constant(2.5));
  const fs::path missing = dir_ / "no-such-directory" / "fig.png";
  try {
    PngFigureRenderer().WritePngs({{&plot, dir_ / "good.png"}, {&plot, missing}});
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr(missing.string()));
  }
  // All or nothing: the figure that could be written is not committed either.
  EXPECT_TRUE(forcesync::test::EntryNames(dir_).empty());
}

TEST_F(PngFigureRendererTest, WhatGnuplotPlotRefusesIsRefused) {
  GnuplotPlot plot = Bare();
  EXPECT_THROW(plot.panel().AddSeries("empty", {}, {}), std::invalid_argument);
  plot.panel().AddSeries("a", X(), Constant(2.5));
  plot.AddPanel().SetTitle("nothing here");
  try {
    PngFigureRenderer().WritePng(plot, dir_ / "fig.png");
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("nothing here"));
  }
  EXPECT_TRUE(forcesync::test::EntryNames(dir_).empty());
}

TEST_F(PngFigureRendererTest, AFontThatCannotBeLoadedIsNamedWithItsPackage) {
  const fs::path font = dir_ / "NoSuchFont.ttf";
  try {
    PngFigureRenderer renderer(font);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr(font.string()));
    EXPECT_THAT(e.what(), HasSubstr("fonts-dejavu-core"));
  }
}

TEST_F(PngFigureRendererTest, AMissingFontIsNamedWithWhereItWasLookedForAndItsPackage) {
  const fs::path nowhere = dir_ / "fonts" / "DejaVuSans.ttf";
  try {
    PngFigureRenderer::FindFont({nowhere}, false);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("'DejaVu Sans' not found"));
    EXPECT_THAT(e.what(), HasSubstr(nowhere.string()));
    EXPECT_THAT(e.what(), HasSubstr("fonts-dejavu-core"));
  }
  // A file at a searched path is taken as it is.
  fs::create_directories(nowhere.parent_path());
  fs::copy_file(PngFigureRenderer::FindDefaultFont(), nowhere);
  EXPECT_EQ(PngFigureRenderer::FindFont({dir_ / "missing.ttf", nowhere}, false), nowhere);
}

TEST_F(PngFigureRendererTest, FindsDejaVuSans) {
  const fs::path font = PngFigureRenderer::FindDefaultFont();
  EXPECT_EQ(font.filename(), "DejaVuSans.ttf");
  EXPECT_TRUE(fs::is_regular_file(font));
  EXPECT_EQ(PngFigureRenderer().font_file(), font);
}

TEST_F(PngFigureRendererTest, StackedPanelsShareTheirLeftEdge) {
  GnuplotPlot plot("two panels");
  plot.SetSize(640, 800);
  plot.panel().SetYLabel("f [N]").SetKey("off").AddSeries("f", X(), Constant(2.5));
  plot.AddPanel().SetYLabel("|f| [N]").SetLogY().SetKey("off").AddSeries("|f|", X(),
                                                                         Constant(1e-4));
  const Decoded d = Draw(plot);
  // The frames' left columns: the column black over most of each half's height.
  auto left_edge = [&](int y0, int y1) {
    for (int x = 0; x < d.width; ++x) {
      int black = 0;
      for (int y = y0; y < y1; ++y) black += d.Black(x, y);
      if (black > (y1 - y0) / 2) return x;
    }
    return -1;
  };
  const int upper = left_edge(0, 400), lower = left_edge(400, 800);
  EXPECT_GT(upper, 0);
  EXPECT_EQ(upper, lower);
}

}  // namespace
}  // namespace forcesync::analysis
