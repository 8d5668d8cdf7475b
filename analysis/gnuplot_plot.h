#pragma once

#include <deque>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace forcesync::analysis {

/// A figure: one or more panels stacked vertically (a multiplot), each with named data series
/// y(x), axis labels (put the units in them, e.g. "f [N]"), an optional title, log-y, ranges and
/// horizontal reference lines (a threshold, an intention x_h). Drawn by gnuplot (WritePng,
/// WritePngs, below) or in process by PngFigureRenderer, which reads the same description through
/// the const accessors (analysis::WritePlots chooses, plots.renderer). WritePng writes the data
/// to a temporary .dat file (one block per series, addressed by `index`) and a readable .gp script
/// (pngcairo terminal, UTF-8, no enhanced-text markup, so "x_h" prints as written), runs `gnuplot`,
/// and renames the finished PNG into place: a failure leaves no half PNG. The PNG is exactly
/// width × height pixels.
///
/// Errors (std::runtime_error): gnuplot not installed (how to install it), gnuplot failing (its
/// stderr), an unwritable output path (named). Bad input (std::invalid_argument): x and y of
/// different sizes or empty, a panel without series, a size out of range.
///
///   GnuplotPlot plot("Point-to-point, x_h = 0.25 m");
///   plot.panel().SetYLabel("f [N]").SetXLabel("t [s]").AddSeries("adaptive", t, f);
///   plot.AddPanel().SetYLabel("|f| [N]").SetLogY().AddSeries("adaptive", t, abs_f);
///   plot.WritePng("fig5.png");
class GnuplotPlot {
 public:
  enum class Style { kLines, kPoints, kLinesPoints, kSteps, kDashed };

  struct Series {
    std::string title;
    std::vector<double> x, y;
    Style style = Style::kLines;
  };
  struct HorizontalLine {
    double y;
    std::string title;
  };

  /// One panel (one set of axes).
  class Panel {
   public:
    Panel& SetTitle(std::string title);
    Panel& SetXLabel(std::string label);
    Panel& SetYLabel(std::string label);
    Panel& SetLogY(bool log_y = true);
    /// Fixed ranges (lo < hi); unset: autoscaled (x tight to the data).
    Panel& SetXRange(double lo, double hi);
    Panel& SetYRange(double lo, double hi);
    /// gnuplot key placement, e.g. "top right" (default), "bottom left", "off".
    Panel& SetKey(std::string key);
    /// Adds y(x); x and y must have the same, non-zero size. NaN values leave gaps.
    Panel& AddSeries(std::string title, std::vector<double> x, std::vector<double> y,
                     Style style = Style::kLines);
    /// A dashed horizontal line at y (title "" keeps it out of the key).
    Panel& AddHorizontalLine(double y, std::string title = "");

    const std::string& title() const { return title_; }
    const std::string& x_label() const { return x_label_; }
    const std::string& y_label() const { return y_label_; }
    bool log_y() const { return log_y_; }
    const std::optional<std::pair<double, double>>& x_range() const { return x_range_; }
    const std::optional<std::pair<double, double>>& y_range() const { return y_range_; }
    const std::string& key() const { return key_; }
    const std::vector<Series>& series() const { return series_; }
    const std::vector<HorizontalLine>& horizontal_lines() const { return lines_; }

   private:
    friend class GnuplotPlot;
    std::string title_, x_label_, y_label_, key_ = "top right";
    bool log_y_ = false;
    std::optional<std::pair<double, double>> x_range_, y_range_;
    std::vector<Series> series_;
    std::vector<HorizontalLine> lines_;
  };

  explicit GnuplotPlot(std::string title = "");

  GnuplotPlot& SetTitle(std::string title);
  /// Pixels, 16..20000 each. Default: 1000 wide, 600 high for one panel, 400 per panel for more.
  GnuplotPlot& SetSize(int width, int height);
  /// The gnuplot program (default "gnuplot", searched on PATH).
  GnuplotPlot& SetGnuplotExecutable(std::string executable);

  /// Panel i (panel 0 always exists). References stay valid when panels are added.
  Panel& panel(int i = 0);
  const Panel& panel(int i = 0) const;
  /// Adds a panel below the others and returns it.
  Panel& AddPanel();
  int num_panels() const { return static_cast<int>(panels_.size()); }
  const std::string& title() const { return title_; }
  /// The figures' font, a pango description ("Sans,11": every figure of the reports has it).
  const std::string& font() const { return font_; }
  /// The PNG's size in pixels.
  int width() const { return width_; }
  int height() const;

  /// The data file's text: one block per series (all panels, in order), separated by two blank
  /// lines, each headed by a comment naming it; columns x y. A series of more than
  /// kDecimationFactor × width points is decimated to what the figure can show: per pixel column
  /// its first, lowest, highest and last point in order (the drawn envelope is unchanged; the data
  /// files of a run, its CSV, are untouched).
  std::string DataText() const;
  static constexpr int kDecimationFactor = 2;
  /// The points of `series` that DataText writes, in order, for a figure `columns` pixels wide: all
  /// of them, or the decimated envelope described there (a gap is a point with y NaN). Used by
  /// every renderer, so that gnuplot and the built-in one draw the same points.
  struct Point {
    double x, y;
  };
  static std::vector<Point> DecimatedPoints(const Series& series, int columns);
  /// The gnuplot script that reads `data_file` and writes `png_file` (paths as written in it).
  std::string ScriptText(const std::string& data_file, const std::string& png_file) const;

  /// Renders to `png` (see the class comment). With keep_sources, also writes "<png minus .png>.gp"
  /// and ".dat" beside it, the script naming the data and the PNG by file name, so that running
  /// `gnuplot <name>.gp` in that directory remakes the figure.
  void WritePng(const std::filesystem::path& png, bool keep_sources = false) const;

  /// Renders several figures with one gnuplot process (starting gnuplot costs more than drawing a
  /// figure). Each PNG is written atomically; on failure none of them is committed, and the error
  /// names the figures and gnuplot's message.
  struct Figure {
    const GnuplotPlot* plot;
    std::filesystem::path png;
  };
  static void WritePngs(const std::vector<Figure>& figures);

  /// Throws std::invalid_argument naming the first panel without series (every renderer calls it).
  void CheckDrawable() const;

 private:
  std::string title_;
  int width_ = 1000, height_ = 0;  // height_ 0: by the number of panels
  std::string font_ = "Sans,11";
  std::string executable_ = "gnuplot";
  std::deque<Panel> panels_;
};

}  // namespace forcesync::analysis
