#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "analysis/gnuplot_plot.h"

namespace forcesync::analysis {

/// Draws the figure a GnuplotPlot describes in this process and writes it as a PNG (libpng, text
/// with FreeType), without starting gnuplot: start-up alone costs gnuplot 0.05 s, more than a
/// short run. It reads the plot only through its public accessors and draws the points
/// GnuplotPlot::DecimatedPoints gives (the same as gnuplot's data file), so both renderers show
/// the same data.
///
/// What is drawn (docs/cli.md, "Figures"): a white width × height RGB image; the figure's title
/// above the panels (with one panel, "title — panel title" as the gnuplot script writes it); per
/// panel a black frame with inward ticks on all four sides at "nice" steps (1, 2, 5 × 10^k; log-y:
/// every decade, minor ticks at 2..9, and 2, 5 × 10^k labelled when less than two decades show),
/// tick labels in %g, a light grey grid at the major ticks, the x label centred below, the y label
/// rotated 90° left of the axis (read bottom to top, as gnuplot does), the panel title above;
/// every series in the colour of gnuplot's default palette in the order of the panel
/// (#9400D3, #009E73, #56B4E9, #E69F00, #F0E442, #0072B2, #E51E10, black, then repeating), 2 px
/// anti-aliased lines, dashed 8 on / 6 off, points as 3 px discs, steps as gnuplot's `steps`;
/// NaN, ±inf and, with log-y, values ≤ 0 leave gaps; horizontal reference lines black, 1 px,
/// dashed 4 / 4; everything clipped to the fixed ranges. Autoscaled ranges: x tight to the data,
/// y widened to the enclosing ticks (decades with log-y), as gnuplot does. The key: white,
/// opaque, inside the axes at the corner `key` names ("top|bottom|center" and
/// "left|right|center" in any order; "box" adds a border; other words are ignored; "off": none),
/// one row per titled series and reference line, the title right-aligned before a 40 px sample.
///
/// Font: DejaVu Sans at the size of GnuplotPlot::font() ("Sans,11": 11 pt at 96 dpi = 15 px;
/// the family is not used), found at the paths of FontSearchPaths(), else with fontconfig.
///
/// Errors: std::runtime_error naming the font and the Debian package that provides it
/// (fonts-dejavu-core) when it is not found or cannot be loaded, and naming the path when a PNG
/// cannot be written (nothing is left behind: the PNG goes to a temporary file beside it that is
/// renamed into place); std::invalid_argument for what GnuplotPlot refuses (a panel without
/// series).
///
/// State: the loaded face, a glyph cache and the raster, kept from figure to figure (not
/// thread-safe: one renderer per thread).
///
///   PngFigureRenderer renderer;
///   renderer.WritePng(plot, "force.png");
class PngFigureRenderer {
 public:
  /// An 8-bit RGB raster, top row first: rgb[3 * (y * width + x) + channel].
  struct Image {
    int width = 0, height = 0;
    std::vector<unsigned char> rgb;
  };

  /// Loads `font_file` (a TrueType/OpenType file), or DejaVu Sans found as FindDefaultFont() does
  /// if it is empty.
  explicit PngFigureRenderer(std::filesystem::path font_file = {});
  ~PngFigureRenderer();
  PngFigureRenderer(PngFigureRenderer&&) noexcept;
  PngFigureRenderer& operator=(PngFigureRenderer&&) noexcept;

  /// Draws the figure (see the class comment) and returns a copy of the raster.
  Image Render(const GnuplotPlot& plot);
  /// Renders and writes `png` atomically.
  void WritePng(const GnuplotPlot& plot, const std::filesystem::path& png);
  /// Renders every figure first, then writes each atomically; on failure none is committed.
  void WritePngs(const std::vector<GnuplotPlot::Figure>& figures);

  /// The font file in use.
  const std::filesystem::path& font_file() const;

  /// DejaVu Sans (regular): the first file of FontSearchPaths() that exists, else fontconfig's
  /// match for "DejaVu Sans" if it is that family (the paths first: fontconfig's start-up costs
  /// ~10 ms). Throws std::runtime_error naming the font,
  /// where it looked and the Debian package fonts-dejavu-core. Found once per process.
  static std::filesystem::path FindDefaultFont();
  /// The first of `search_paths` that is a file, else (if `ask_fontconfig`) fontconfig's match
  /// for DejaVu Sans; std::runtime_error naming the font, the paths and the package otherwise.
  static std::filesystem::path FindFont(const std::vector<std::filesystem::path>& search_paths,
                                        bool ask_fontconfig);
  /// Where DejaVuSans.ttf is looked for without fontconfig: Debian's fonts-dejavu-core
  /// (/usr/share/fonts/truetype/dejavu/), then the layouts of other distributions.
  static std::vector<std::filesystem::path> FontSearchPaths();

 private:
  void Draw(const GnuplotPlot& plot);  // into resources_'s raster
  class Resources;  // the FreeType face, its glyph cache, the raster (kept out of this header)
  std::unique_ptr<Resources> resources_;
};

}  // namespace forcesync::analysis
