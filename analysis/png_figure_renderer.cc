#include "analysis/png_figure_renderer.h"

#include <fontconfig/fontconfig.h>
#include <ft2build.h>
#include FT_FREETYPE_H
#include <png.h>
#include <sys/mman.h>
#include <zlib.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <mutex>
#include <new>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

#include "analysis/atomic_file.h"

namespace forcesync::analysis {
namespace {

namespace fs = std::filesystem;
constexpr const char* kWhat = "PngFigureRenderer";
constexpr const char* kFontName = "DejaVu Sans";
constexpr const char* kFontPackage = "fonts-dejavu-core";

struct Rgb {
  unsigned char r, g, b;
};
constexpr Rgb kWhite{255, 255, 255};
constexpr Rgb kBlack{0, 0, 0};
constexpr Rgb kGrid{224, 224, 224};
// gnuplot's default line colours (linetypes 1..8), in the order a plot command uses them.
constexpr std::array<Rgb, 8> kPalette{{{0x94, 0x00, 0xD3},
                                       {0x00, 0x9E, 0x73},
                                       {0x56, 0xB4, 0xE9},
                                       {0xE6, 0x9F, 0x00},
                                       {0xF0, 0xE4, 0x42},
                                       {0x00, 0x72, 0xB2},
                                       {0xE5, 0x1E, 0x10},
                                       {0x00, 0x00, 0x00}}};

constexpr double kSeriesWidth = 2.0;  // px
constexpr double kLineDash[2] = {8.0, 6.0};
constexpr double kReferenceDash[2] = {4.0, 4.0};
constexpr double kPointRadius = 3.0;
constexpr int kTickLength = 6, kMinorTickLength = 3;
constexpr int kKeySample = 40;

/// The pixel size of a pango-style description "Family,11" (points at 96 dpi; 11 pt if absent).
int FontPixels(const std::string& font) {
  double points = 11.0;
  const size_t comma = font.rfind(',');
  if (comma != std::string::npos) {
    char* end = nullptr;
    const double v = std::strtod(font.c_str() + comma + 1, &end);
    if (end != font.c_str() + comma + 1 && std::isfinite(v) && v >= 4 && v <= 200) points = v;
  }
  return static_cast<int>(std::lround(points * 96.0 / 72.0));
}

/// Decodes UTF-8 (an invalid byte reads as U+FFFD).
std::u32string Utf8ToCodepoints(const std::string& text) {
  std::u32string out;
  for (size_t i = 0; i < text.size();) {
    const auto c = static_cast<unsigned char>(text[i]);
    int extra = c < 0x80 ? 0 : (c >> 5) == 6 ? 1 : (c >> 4) == 14 ? 2 : (c >> 3) == 30 ? 3 : -1;
    if (extra < 0) {
      out.push_back(0xFFFD);
      ++i;
      continue;
    }
    char32_t cp = extra == 0 ? c : c & (0x3F >> extra);
    bool ok = true;
    for (int k = 1; k <= extra; ++k) {
      if (i + k >= text.size()) {
        ok = false;
        break;
      }
      const auto d = static_cast<unsigned char>(text[i + k]);
      if ((d >> 6) != 2) {
        ok = false;
        break;
      }
      cp = (cp << 6) | (d & 0x3F);
    }
    if (!ok) {
      out.push_back(0xFFFD);
      ++i;
      continue;
    }
    out.push_back(cp);
    i += static_cast<size_t>(extra) + 1;
  }
  return out;
}

std::string FormatTick(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", v);
  return buffer;
}

/// The step for about `target` ticks over `span`: the 1, 2 or 5 × 10^k at or above span / target.
double NiceStep(double span, double target) {
  const double raw = span / std::max(1.0, target);
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double r = raw / magnitude;
  return magnitude * (r <= 1.0 ? 1.0 : r <= 2.0 ? 2.0 : r <= 5.0 ? 5.0 : 10.0);
}

struct Tick {
  double value;  // in data units
  bool major;
  std::string label;  // "" = none
};

/// One axis: its range, whether it is logarithmic, its ticks.
struct Axis {
  double lo = 0, hi = 1;
  bool log = false;
  std::vector<Tick> ticks;
  double Fraction(double v) const {
    if (log) return (std::log10(v) - std::log10(lo)) / (std::log10(hi) - std::log10(lo));
    return (v - lo) / (hi - lo);
  }
};

void LinearTicks(Axis* axis, double target) {
  const double step = NiceStep(axis->hi - axis->lo, target);
  axis->ticks.clear();
  const double first = std::ceil(axis->lo / step - 1e-9);
  for (double k = first; k * step <= axis->hi + step * 1e-9; k += 1.0) {
    double v = k * step;
    if (std::abs(v) < step * 1e-9) v = 0.0;
    axis->ticks.push_back({v, true, FormatTick(v)});
    if (axis->ticks.size() > 1000) break;
  }
}

/// Decades as major, labelled ticks (every k-th decade when more than `target` show), 2..9 × 10^k
/// as minor ones (labelled 2 and 5 when less than two decades show).
void LogTicks(Axis* axis, double target) {
  axis->ticks.clear();
  const int first = static_cast<int>(std::floor(std::log10(axis->lo) + 1e-9));
  const int last = static_cast<int>(std::ceil(std::log10(axis->hi) - 1e-9));
  int decades_shown = 0;
  for (int e = first; e <= last; ++e) {
    const double d = std::pow(10.0, e);
    if (d >= axis->lo * (1 - 1e-9) && d <= axis->hi * (1 + 1e-9)) ++decades_shown;
  }
  const bool label_minor = decades_shown < 2;
  const int every = std::max(1, static_cast<int>(std::ceil(decades_shown / std::max(1.0, target))));
  const bool minor = every == 1;  // no minor ticks between thinned decades
  for (int e = first; e <= last && axis->ticks.size() < 2000; ++e) {
    const double d = std::pow(10.0, e);
    for (int m = 1; m <= 9; ++m) {
      if (m > 1 && !minor) break;
      if (m == 1 && e % every != 0) continue;
      const double v = d * m;
      if (v < axis->lo * (1 - 1e-9) || v > axis->hi * (1 + 1e-9)) continue;
      const bool labelled = m == 1 || (label_minor && (m == 2 || m == 5));
      axis->ticks.push_back({v, m == 1 || labelled, labelled ? FormatTick(v) : std::string()});
    }
  }
}

bool Usable(double x, double y, bool log_y) {
  return std::isfinite(x) && std::isfinite(y) && (!log_y || y > 0);
}

/// A rectangle in pixels, inclusive.
struct Box {
  int left = 0, top = 0, right = 0, bottom = 0;
};

/// Liang–Barsky clipping of the segment a-b to [x0, x1] × [y0, y1]; false if nothing is left.
bool Clip(double x0, double y0, double x1, double y1, double* ax, double* ay, double* bx,
          double* by) {
  const double dx = *bx - *ax, dy = *by - *ay;
  double t0 = 0.0, t1 = 1.0;
  const double p[4] = {-dx, dx, -dy, dy};
  const double q[4] = {*ax - x0, x1 - *ax, *ay - y0, y1 - *ay};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0.0) {
      if (q[i] < 0.0) return false;
      continue;
    }
    const double t = q[i] / p[i];
    if (p[i] < 0.0) {
      if (t > t1) return false;
      t0 = std::max(t0, t);
    } else {
      if (t < t0) return false;
      t1 = std::min(t1, t);
    }
  }
  const double sx = *ax, sy = *ay;
  *ax = sx + t0 * dx;
  *ay = sy + t0 * dy;
  *bx = sx + t1 * dx;
  *by = sy + t1 * dy;
  return true;
}

/// The raster being drawn, with a coverage buffer so that one stroke (a series, a line) is
/// blended once per pixel however many of its segments touch it.
class Canvas {
 public:
  Canvas() = default;
  ~Canvas() { std::free(memory_); }
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;

  /// A white width × height raster. The memory is kept from figure to figure and asked for in
  /// 2 MB pages (madvise MADV_HUGEPAGE, where the kernel offers them): first touching a few MB
  /// in 4 kB pages costs ~20 µs a page on a virtual machine, more than drawing the figure.
  void Reset(int width, int height) {
    width_ = width;
    height_ = height;
    const size_t pixels = static_cast<size_t>(width) * static_cast<size_t>(height);
    if (4 * pixels > capacity_) {
      constexpr size_t kHugePage = size_t{2} << 20;
      const size_t bytes = (4 * pixels + kHugePage - 1) / kHugePage * kHugePage;
      std::free(memory_);
      memory_ = nullptr;
      capacity_ = 0;
      void* p = nullptr;
      if (posix_memalign(&p, kHugePage, bytes) != 0) throw std::bad_alloc();
      madvise(p, bytes, MADV_HUGEPAGE);  // advice only: 4 kB pages if refused
      memory_ = static_cast<unsigned char*>(p);
      capacity_ = bytes;
    }
    rgb_ = memory_;
    coverage_ = memory_ + 3 * pixels;
    std::memset(rgb_, 255, 3 * pixels);
    std::memset(coverage_, 0, pixels);
  }

  int width() const { return width_; }
  int height() const { return height_; }
  /// 3 × width × height bytes, RGB, top row first.
  const unsigned char* pixels() const { return rgb_; }

  void Blend(int x, int y, Rgb c, double alpha) {
    if (x < 0 || y < 0 || x >= width_ || y >= height_ || alpha <= 0) return;
    if (alpha > 1) alpha = 1;
    unsigned char* p = &rgb_[3 * (static_cast<size_t>(y) * width_ + x)];
    auto mix = [alpha](unsigned char from, unsigned char to) {
      return static_cast<unsigned char>(from + (to - from) * alpha + 0.5);  // ≥ 0: rounds
    };
    p[0] = mix(p[0], c.r);
    p[1] = mix(p[1], c.g);
    p[2] = mix(p[2], c.b);
  }
  void FillRect(Box b, Rgb c) {
    for (int y = std::max(0, b.top); y <= std::min(height_ - 1, b.bottom); ++y)
      for (int x = std::max(0, b.left); x <= std::min(width_ - 1, b.right); ++x) {
        unsigned char* p = &rgb_[3 * (static_cast<size_t>(y) * width_ + x)];
        p[0] = c.r, p[1] = c.g, p[2] = c.b;
      }
  }
  void HLine(int x0, int x1, int y, Rgb c) { FillRect({x0, y, x1, y}, c); }
  void VLine(int x, int y0, int y1, Rgb c) { FillRect({x, y0, x, y1}, c); }

  // ---- strokes: accumulate coverage inside `clip`, then Composite() ----
  void BeginStroke(Box clip) {
    clip_ = clip;
    dirty_ = {width_, height_, -1, -1};
  }
  /// A segment of `line_width` px between pixel-space points (pixel (i, j) covers [i, i+1) ×
  /// [j, j+1)), anti-aliased by the distance of each pixel centre to it.
  void StrokeSegment(double ax, double ay, double bx, double by, double line_width) {
    const double reach = line_width / 2.0 + 0.5;
    const int x0 = std::max(clip_.left, static_cast<int>(std::floor(std::min(ax, bx) - reach)));
    const int x1 = std::min(clip_.right, static_cast<int>(std::ceil(std::max(ax, bx) + reach)));
    const int y0 = std::max(clip_.top, static_cast<int>(std::floor(std::min(ay, by) - reach)));
    const int y1 = std::min(clip_.bottom, static_cast<int>(std::ceil(std::max(ay, by) + reach)));
    if (x0 > x1 || y0 > y1) return;
    const double dx = bx - ax, dy = by - ay, length2 = dx * dx + dy * dy;
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const double px = x + 0.5 - ax, py = y + 0.5 - ay;
        double t = length2 > 0 ? (px * dx + py * dy) / length2 : 0.0;
        t = std::clamp(t, 0.0, 1.0);
        const double ex = px - t * dx, ey = py - t * dy;
        const double d = std::sqrt(ex * ex + ey * ey);
        Cover(x, y, reach - d);
      }
  }
  void Disc(double cx, double cy, double radius) {
    const double reach = radius + 0.5;
    for (int y = std::max(clip_.top, static_cast<int>(std::floor(cy - reach)));
         y <= std::min(clip_.bottom, static_cast<int>(std::ceil(cy + reach))); ++y)
      for (int x = std::max(clip_.left, static_cast<int>(std::floor(cx - reach)));
           x <= std::min(clip_.right, static_cast<int>(std::ceil(cx + reach))); ++x)
        Cover(x, y, reach - std::hypot(x + 0.5 - cx, y + 0.5 - cy));
  }
  void Composite(Rgb c) {
    for (int y = dirty_.top; y <= dirty_.bottom; ++y)
      for (int x = dirty_.left; x <= dirty_.right; ++x) {
        unsigned char& a = coverage_[static_cast<size_t>(y) * width_ + x];
        if (a > 0) Blend(x, y, c, a / 255.0);
        a = 0;
      }
  }

 private:
  void Cover(int x, int y, double a) {
    if (a <= 0) return;
    unsigned char& cell = coverage_[static_cast<size_t>(y) * width_ + x];
    cell = std::max(cell, static_cast<unsigned char>(std::lround(std::min(1.0, a) * 255.0)));
    dirty_.left = std::min(dirty_.left, x);
    dirty_.right = std::max(dirty_.right, x);
    dirty_.top = std::min(dirty_.top, y);
    dirty_.bottom = std::max(dirty_.bottom, y);
  }

  int width_ = 0, height_ = 0;
  unsigned char* memory_ = nullptr;  // rgb_ then coverage_
  size_t capacity_ = 0;
  unsigned char* rgb_ = nullptr;
  unsigned char* coverage_ = nullptr;  // per pixel 0..255, zero outside a stroke
  Box clip_, dirty_;
};

/// Draws a polyline with an optional dash pattern (on, off in px) whose phase runs on along the
/// line and restarts after a gap.
class Pen {
 public:
  Pen(Canvas* canvas, double width, const double* dash) : c_(canvas), width_(width), dash_(dash) {}
  void Break() { phase_ = 0.0, on_ = true; }
  void Segment(double ax, double ay, double bx, double by) {
    if (!dash_) {
      c_->StrokeSegment(ax, ay, bx, by, width_);
      return;
    }
    const double length = std::hypot(bx - ax, by - ay);
    double at = 0.0;
    while (at < length) {
      const double left = dash_[on_ ? 0 : 1] - phase_;
      const double piece = std::min(left, length - at);
      if (on_) {
        const double t0 = at / length, t1 = (at + piece) / length;
        c_->StrokeSegment(ax + t0 * (bx - ax), ay + t0 * (by - ay), ax + t1 * (bx - ax),
                          ay + t1 * (by - ay), width_);
      }
      at += piece;
      phase_ += piece;
      if (phase_ >= dash_[on_ ? 0 : 1] - 1e-9) {
        phase_ = 0.0;
        on_ = !on_;
      }
    }
  }

 private:
  Canvas* c_;
  double width_;
  const double* dash_;
  double phase_ = 0.0;
  bool on_ = true;
};

enum class Align { kLeft, kCenter, kRight };

/// A FreeType face at one pixel size at a time, with a cache of rendered glyphs.
class Typeface {
 public:
  explicit Typeface(fs::path file) : file_(std::move(file)) {
    if (FT_Init_FreeType(&library_) != 0)
      throw std::runtime_error(std::string(kWhat) + ": FreeType could not be initialised");
    const FT_Error error = FT_New_Face(library_, file_.c_str(), 0, &face_);
    if (error != 0) {
      FT_Done_FreeType(library_);
      throw std::runtime_error(std::string(kWhat) + ": cannot load the font file '" +
                               file_.string() + "' (FreeType error " + std::to_string(error) +
                               "); the figures use " + kFontName + ", from the Debian package " +
                               kFontPackage);
    }
  }
  ~Typeface() {
    FT_Done_Face(face_);
    FT_Done_FreeType(library_);
  }
  Typeface(const Typeface&) = delete;
  Typeface& operator=(const Typeface&) = delete;

  const fs::path& file() const { return file_; }

  void SetPixels(int pixels) {
    if (pixels == pixels_) return;
    FT_Set_Pixel_Sizes(face_, 0, static_cast<FT_UInt>(pixels));
    pixels_ = pixels;
    ascender_ = static_cast<int>(face_->size->metrics.ascender >> 6);
    line_height_ =
        static_cast<int>((face_->size->metrics.ascender - face_->size->metrics.descender) >> 6);
  }
  int line_height() const { return line_height_; }

  int Width(const std::string& text) {
    int w = 0;
    for (char32_t cp : Utf8ToCodepoints(text)) w += GlyphOf(cp).advance;
    return w;
  }

  /// Draws `text` with the top of its line box at `top`, aligned at `x`.
  void Draw(Canvas* canvas, const std::string& text, int x, int top, Align align, Rgb colour) {
    DrawTo(text, x, top, align,
           [&](int px, int py, double a) { canvas->Blend(px, py, colour, a); });
  }
  /// Draws `text` turned 90° counter-clockwise (read bottom to top), its line box's left edge at
  /// `left` and the text centred on `centre_y`.
  void DrawUpwards(Canvas* canvas, const std::string& text, int left, int centre_y, Rgb colour) {
    const int w = Width(text);
    const int bottom = centre_y + w / 2;
    DrawTo(text, 0, 0, Align::kLeft,
           [&](int px, int py, double a) { canvas->Blend(left + py, bottom - px, colour, a); });
  }

 private:
  struct Glyph {
    int left = 0, top = 0, width = 0, rows = 0, advance = 0;
    std::vector<unsigned char> alpha;
  };

  const Glyph& GlyphOf(char32_t cp) {
    const uint64_t key = (static_cast<uint64_t>(pixels_) << 32) | cp;
    auto it = cache_.find(key);
    if (it != cache_.end()) return it->second;
    Glyph g;
    if (FT_Load_Char(face_, cp, FT_LOAD_RENDER) == 0) {
      const FT_GlyphSlot slot = face_->glyph;
      const FT_Bitmap& b = slot->bitmap;
      g.left = slot->bitmap_left;
      g.top = slot->bitmap_top;
      g.width = static_cast<int>(b.width);
      g.rows = static_cast<int>(b.rows);
      g.advance = static_cast<int>(slot->advance.x >> 6);
      g.alpha.resize(static_cast<size_t>(g.width) * g.rows);
      if (b.pixel_mode == FT_PIXEL_MODE_GRAY)
        for (int r = 0; r < g.rows; ++r)
          std::memcpy(&g.alpha[static_cast<size_t>(r) * g.width], b.buffer + r * b.pitch,
                      static_cast<size_t>(g.width));
    }
    return cache_.emplace(key, std::move(g)).first->second;
  }

  template <class Plot>
  void DrawTo(const std::string& text, int x, int top, Align align, Plot plot) {
    if (align != Align::kLeft) {
      const int w = Width(text);
      x -= align == Align::kCenter ? w / 2 : w;
    }
    const int baseline = top + ascender_;
    int pen = x;
    for (char32_t cp : Utf8ToCodepoints(text)) {
      const Glyph& g = GlyphOf(cp);
      for (int r = 0; r < g.rows; ++r)
        for (int c = 0; c < g.width; ++c) {
          const unsigned char a = g.alpha[static_cast<size_t>(r) * g.width + c];
          if (a) plot(pen + g.left + c, baseline - g.top + r, a / 255.0);
        }
      pen += g.advance;
    }
  }

  fs::path file_;
  FT_Library library_ = nullptr;
  FT_Face face_ = nullptr;
  int pixels_ = 0, ascender_ = 0, line_height_ = 0;
  std::unordered_map<uint64_t, Glyph> cache_;
};

}  // namespace

/// What a renderer keeps between figures.
class PngFigureRenderer::Resources {
 public:
  explicit Resources(fs::path font_file) : typeface(std::move(font_file)) {}
  Typeface typeface;
  Canvas canvas;
};

// ---------------------------------------------------------------------------- finding the font

std::vector<fs::path> PngFigureRenderer::FontSearchPaths() {
  return {"/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",     // Debian, Ubuntu
          "/usr/share/fonts/TTF/DejaVuSans.ttf",                 // Arch
          "/usr/share/fonts/dejavu/DejaVuSans.ttf",              // Fedora (older)
          "/usr/share/fonts/dejavu-sans-fonts/DejaVuSans.ttf"};  // Fedora
}

namespace {

/// fontconfig's file for "DejaVu Sans" if its match is that family (fontconfig substitutes
/// another family when DejaVu is missing), else "".
fs::path FontconfigMatch() {
  FcConfig* config = FcInitLoadConfigAndFonts();
  if (!config) return {};
  fs::path found;
  FcPattern* pattern = FcNameParse(reinterpret_cast<const FcChar8*>(kFontName));
  if (pattern) {
    FcConfigSubstitute(config, pattern, FcMatchPattern);
    FcDefaultSubstitute(pattern);
    FcResult result = FcResultNoMatch;
    FcPattern* match = FcFontMatch(config, pattern, &result);
    if (match) {
      FcChar8* file = nullptr;
      FcChar8* family = nullptr;
      if (FcPatternGetString(match, FC_FAMILY, 0, &family) == FcResultMatch &&
          FcPatternGetString(match, FC_FILE, 0, &file) == FcResultMatch &&
          std::strcmp(reinterpret_cast<const char*>(family), kFontName) == 0)
        found = reinterpret_cast<const char*>(file);
      FcPatternDestroy(match);
    }
    FcPatternDestroy(pattern);
  }
  FcConfigDestroy(config);
  return found;
}

}  // namespace

fs::path PngFigureRenderer::FindDefaultFont() {
  static std::mutex mutex;
  static fs::path found;
  std::lock_guard<std::mutex> lock(mutex);
  if (found.empty()) found = FindFont(FontSearchPaths(), true);
  return found;
}

fs::path PngFigureRenderer::FindFont(const std::vector<fs::path>& search_paths,
                                     bool ask_fontconfig) {
  // The known paths first: fontconfig's start-up (reading its caches) costs ~10 ms, a quarter of
  // a short run.
  std::error_code ec;
  for (const fs::path& candidate : search_paths)
    if (fs::is_regular_file(candidate, ec)) return candidate;
  if (ask_fontconfig) {
    const fs::path file = FontconfigMatch();
    if (!file.empty() && fs::is_regular_file(file, ec)) return file;
  }
  std::string looked;
  for (const fs::path& candidate : search_paths)
    looked += (looked.empty() ? "" : ", ") + candidate.string();
  throw std::runtime_error(std::string(kWhat) + ": font '" + kFontName + "' not found (not at " +
                           (looked.empty() ? std::string("any path") : looked) +
                           (ask_fontconfig ? "; fontconfig has no such family" : "") +
                           "): install the Debian package " + kFontPackage + " (apt-get install " +
                           kFontPackage + "), or draw with gnuplot (plots.renderer=gnuplot)");
}

// ---------------------------------------------------------------------------- the renderer

PngFigureRenderer::PngFigureRenderer(fs::path font_file)
    : resources_(std::make_unique<Resources>(font_file.empty() ? FindDefaultFont()
                                                               : std::move(font_file))) {}
PngFigureRenderer::~PngFigureRenderer() = default;
PngFigureRenderer::PngFigureRenderer(PngFigureRenderer&&) noexcept = default;
PngFigureRenderer& PngFigureRenderer::operator=(PngFigureRenderer&&) noexcept = default;

const fs::path& PngFigureRenderer::font_file() const { return resources_->typeface.file(); }

namespace {

using Panel = GnuplotPlot::Panel;

/// The data range of the panel's x (tight) and y (finite values, with log-y positive ones, and
/// the reference lines), for autoscaling; false if there is none.
bool DataRange(const Panel& panel, bool x_axis, double* lo, double* hi) {
  *lo = std::numeric_limits<double>::infinity();
  *hi = -*lo;
  for (const auto& s : panel.series())
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (!Usable(s.x[i], s.y[i], panel.log_y())) continue;
      const double v = x_axis ? s.x[i] : s.y[i];
      *lo = std::min(*lo, v);
      *hi = std::max(*hi, v);
    }
  if (!x_axis)
    for (const auto& line : panel.horizontal_lines())
      if (!panel.log_y() || line.y > 0) {
        *lo = std::min(*lo, line.y);
        *hi = std::max(*hi, line.y);
      }
  return *lo <= *hi;
}

Axis XAxis(const Panel& panel) {
  Axis a;
  if (panel.x_range()) {
    a.lo = panel.x_range()->first;
    a.hi = panel.x_range()->second;
  } else if (DataRange(panel, true, &a.lo, &a.hi)) {
    if (a.lo == a.hi) {
      const double d = a.lo == 0 ? 1.0 : std::abs(a.lo) * 0.1;
      a.lo -= d;
      a.hi += d;
    }
  } else {
    a.lo = 0, a.hi = 1;
  }
  return a;
}

Axis YAxis(const Panel& panel, double target_ticks) {
  Axis a;
  a.log = panel.log_y();
  if (panel.y_range()) {
    a.lo = panel.y_range()->first;
    a.hi = panel.y_range()->second;
    if (a.log && a.lo <= 0) a.lo = a.hi / 1e6;  // gnuplot refuses it; keep six decades
  } else if (DataRange(panel, false, &a.lo, &a.hi)) {
    if (a.log) {
      a.lo = std::pow(10.0, std::floor(std::log10(a.lo) + 1e-12));
      a.hi = std::pow(10.0, std::ceil(std::log10(a.hi) - 1e-12));
      if (a.lo >= a.hi) a.hi = a.lo * 10.0;
    } else {
      if (a.lo == a.hi) {
        const double d = a.lo == 0 ? 1.0 : std::abs(a.lo) * 0.1;
        a.lo -= d;
        a.hi += d;
      }
      // Widened to the enclosing ticks, as gnuplot's autoscale does.
      const double step = NiceStep(a.hi - a.lo, target_ticks);
      a.lo = std::floor(a.lo / step + 1e-9) * step;
      a.hi = std::ceil(a.hi / step - 1e-9) * step;
    }
  } else {
    a.lo = a.log ? 1.0 : 0.0;
    a.hi = a.log ? 10.0 : 1.0;
  }
  if (a.log)
    LogTicks(&a, target_ticks);
  else
    LinearTicks(&a, target_ticks);
  return a;
}

struct KeyPlacement {
  bool off = false, box = false;
  int vertical = -1;   // -1 top, 0 centre, 1 bottom
  int horizontal = 1;  // -1 left, 0 centre, 1 right
};

KeyPlacement ParseKey(const std::string& key) {
  KeyPlacement k;
  std::istringstream words(key);
  std::string w;
  bool saw_vertical = false;
  while (words >> w) {
    if (w == "off") k.off = true;
    if (w == "box") k.box = true;
    if (w == "top") k.vertical = -1, saw_vertical = true;
    if (w == "bottom") k.vertical = 1, saw_vertical = true;
    if (w == "left") k.horizontal = -1;
    if (w == "right") k.horizontal = 1;
    if (w == "center" || w == "centre") {
      if (saw_vertical)
        k.horizontal = 0;
      else
        k.vertical = 0, saw_vertical = true;
    }
  }
  return k;
}

const double* DashOf(GnuplotPlot::Style style) {
  return style == GnuplotPlot::Style::kDashed ? kLineDash : nullptr;
}
bool HasLine(GnuplotPlot::Style style) { return style != GnuplotPlot::Style::kPoints; }
bool HasPoints(GnuplotPlot::Style style) {
  return style == GnuplotPlot::Style::kPoints || style == GnuplotPlot::Style::kLinesPoints;
}

}  // namespace

namespace {

/// Where one panel goes: its frame (the axes' box), its axes (ranges and ticks), its title; and
/// data → pixel space, the range's ends on the centres of the frame's pixels.
struct PanelLayout {
  Box area;
  Axis x, y;
  std::string title;
  double X(double v) const { return area.left + 0.5 + x.Fraction(v) * (area.right - area.left); }
  double Y(double v) const { return area.bottom + 0.5 - y.Fraction(v) * (area.bottom - area.top); }
  Box Inside() const { return {area.left + 1, area.top + 1, area.right - 1, area.bottom - 1}; }
};

/// The panels in equal bands below the figure's title (`top` px), one left margin for all of them
/// so that their x axes line up (gnuplot's `set lmargin`), room below for the x tick labels and
/// label, left for the y tick labels and the rotated y label, above for the title.
std::vector<PanelLayout> LayOut(const GnuplotPlot& plot, Typeface& font, int top) {
  const int line = font.line_height();
  const int panels = plot.num_panels();
  const double band = static_cast<double>(plot.height() - top) / panels;
  std::vector<PanelLayout> layouts(static_cast<size_t>(panels));
  int y_tick_width = 0;
  bool any_y_label = false;
  for (int p = 0; p < panels; ++p) {
    const Panel& panel = plot.panel(p);
    PanelLayout& l = layouts[static_cast<size_t>(p)];
    l.title = panel.title();
    if (panels == 1 && !plot.title().empty())  // as the gnuplot script titles one panel
      l.title = l.title.empty() ? plot.title() : plot.title() + " — " + l.title;
    const int band_top = top + static_cast<int>(std::lround(band * p));
    const int band_bottom = top + static_cast<int>(std::lround(band * (p + 1))) - 1;
    l.area.top = band_top + (l.title.empty() ? line / 2 + 4 : line + 12);
    l.area.bottom = band_bottom - (line + kTickLength) - (panel.x_label().empty() ? 4 : line + 8);
    l.area.bottom = std::max(l.area.bottom, l.area.top + 8);
    l.y = YAxis(panel, std::max(2.0, (l.area.bottom - l.area.top) / 50.0));
    for (const Tick& t : l.y.ticks)
      if (!t.label.empty()) y_tick_width = std::max(y_tick_width, font.Width(t.label));
    any_y_label = any_y_label || !panel.y_label().empty();
  }
  const int left = 8 + (any_y_label ? line + 8 : 0) + y_tick_width + 8;
  const int last_column = plot.width() - 1;
  for (int p = 0; p < panels; ++p) {
    PanelLayout& l = layouts[static_cast<size_t>(p)];
    l.area.left = left;
    l.x = XAxis(plot.panel(p));
    l.area.right = last_column - 20;
    LinearTicks(&l.x, std::max(2.0, (l.area.right - l.area.left) / 110.0));
    // The rightmost tick label may reach past the frame: keep room for half of it.
    if (!l.x.ticks.empty())
      l.area.right =
          std::min(l.area.right, last_column - (font.Width(l.x.ticks.back().label) / 2 + 4));
    l.area.right = std::max(l.area.right, l.area.left + 8);
  }
  return layouts;
}

void DrawGrid(Canvas* canvas, const PanelLayout& l) {
  const Box& a = l.area;
  for (const Tick& t : l.x.ticks) {
    const int x = static_cast<int>(std::floor(l.X(t.value)));
    if (x > a.left && x < a.right) canvas->VLine(x, a.top, a.bottom, kGrid);
  }
  for (const Tick& t : l.y.ticks) {
    if (!t.major) continue;
    const int y = static_cast<int>(std::floor(l.Y(t.value)));
    if (y > a.top && y < a.bottom) canvas->HLine(a.left, a.right, y, kGrid);
  }
}

void DrawReferenceLines(Canvas* canvas, const Panel& panel, const PanelLayout& l) {
  const Box& a = l.area;
  for (const auto& ref : panel.horizontal_lines()) {
    if (l.y.log && ref.y <= 0) continue;
    canvas->BeginStroke(l.Inside());
    Pen pen(canvas, 1.0, kReferenceDash);
    double y0 = l.Y(ref.y), x0 = a.left + 0.5, x1 = a.right + 0.5, y1 = y0;
    if (Clip(a.left, a.top, a.right + 1, a.bottom + 1, &x0, &y0, &x1, &y1))
      pen.Segment(x0, y0, x1, y1);
    canvas->Composite(kBlack);
  }
}

/// Every series in its palette colour and style, in order (later ones on top, as gnuplot draws),
/// through the points GnuplotPlot::DecimatedPoints keeps for `columns` pixel columns.
void DrawSeries(Canvas* canvas, const Panel& panel, const PanelLayout& l, int columns) {
  // Segments are clipped to a margin around the frame first (so that pixel coordinates stay
  // small), then each pixel to the inside of the frame.
  const Box& a = l.area;
  const double clip_x0 = a.left - 50.0, clip_x1 = a.right + 50.0;
  const double clip_y0 = a.top - 50.0, clip_y1 = a.bottom + 50.0;
  size_t colour = 0;
  for (const auto& s : panel.series()) {
    const GnuplotPlot::Style style = s.style;
    canvas->BeginStroke(l.Inside());
    Pen pen(canvas, kSeriesWidth, DashOf(style));
    auto segment = [&](double ax, double ay, double bx, double by) {
      if (Clip(clip_x0, clip_y0, clip_x1, clip_y1, &ax, &ay, &bx, &by)) pen.Segment(ax, ay, bx, by);
    };
    bool have = false;
    double last_x = 0, last_y = 0;
    for (const GnuplotPlot::Point& q : GnuplotPlot::DecimatedPoints(s, columns)) {
      const double x = l.X(q.x), y = l.Y(q.y);
      // A gap: NaN, ±inf, a value ≤ 0 with log-y, or a range too wide for doubles.
      if (!Usable(q.x, q.y, l.y.log) || !std::isfinite(x) || !std::isfinite(y)) {
        have = false;
        pen.Break();
        continue;
      }
      if (HasPoints(style) && x > clip_x0 && x < clip_x1 && y > clip_y0 && y < clip_y1)
        canvas->Disc(x, y, kPointRadius);
      if (have && HasLine(style)) {
        if (style == GnuplotPlot::Style::kSteps) {
          segment(last_x, last_y, x, last_y);
          segment(x, last_y, x, y);
        } else {
          segment(last_x, last_y, x, y);
        }
      }
      have = true;
      last_x = x;
      last_y = y;
    }
    canvas->Composite(kPalette[colour++ % kPalette.size()]);
  }
}

/// The frame, the ticks (inward, mirrored), their labels, the axis labels and the title.
void DrawFrameAndLabels(Canvas* canvas, Typeface& font, const Panel& panel, const PanelLayout& l) {
  const Box& a = l.area;
  const int line = font.line_height();
  canvas->HLine(a.left, a.right, a.top, kBlack);
  canvas->HLine(a.left, a.right, a.bottom, kBlack);
  canvas->VLine(a.left, a.top, a.bottom, kBlack);
  canvas->VLine(a.right, a.top, a.bottom, kBlack);
  for (const Tick& t : l.x.ticks) {
    const int x = static_cast<int>(std::floor(l.X(t.value)));
    if (x < a.left || x > a.right) continue;
    canvas->VLine(x, a.bottom - kTickLength, a.bottom, kBlack);
    canvas->VLine(x, a.top, a.top + kTickLength, kBlack);
    font.Draw(canvas, t.label, x, a.bottom + kTickLength, Align::kCenter, kBlack);
  }
  for (const Tick& t : l.y.ticks) {
    const int y = static_cast<int>(std::floor(l.Y(t.value)));
    if (y < a.top || y > a.bottom) continue;
    const int length = t.major ? kTickLength : kMinorTickLength;
    canvas->HLine(a.left, a.left + length, y, kBlack);
    canvas->HLine(a.right - length, a.right, y, kBlack);
    if (!t.label.empty())
      font.Draw(canvas, t.label, a.left - 8, y - line / 2, Align::kRight, kBlack);
  }
  if (!panel.x_label().empty())
    font.Draw(canvas, panel.x_label(), (a.left + a.right) / 2, a.bottom + kTickLength + line + 4,
              Align::kCenter, kBlack);
  if (!panel.y_label().empty())
    font.DrawUpwards(canvas, panel.y_label(), 8, (a.top + a.bottom) / 2, kBlack);
  if (!l.title.empty())
    font.Draw(canvas, l.title, (a.left + a.right) / 2, a.top - line - 6, Align::kCenter, kBlack);
}

/// The key: one row per titled series and reference line, on white, at the corner it names.
void DrawKey(Canvas* canvas, Typeface& font, const Panel& panel, const PanelLayout& l) {
  const KeyPlacement key = ParseKey(panel.key());
  if (key.off) return;
  struct Entry {
    const std::string* title;
    Rgb colour;
    const double* dash;
    double width;
    bool line, points;
  };
  std::vector<Entry> entries;
  size_t colour = 0;
  for (const auto& s : panel.series()) {
    const Rgb c = kPalette[colour++ % kPalette.size()];
    if (!s.title.empty())
      entries.push_back(
          {&s.title, c, DashOf(s.style), kSeriesWidth, HasLine(s.style), HasPoints(s.style)});
  }
  for (const auto& ref : panel.horizontal_lines())
    if (!ref.title.empty())
      entries.push_back({&ref.title, kBlack, kReferenceDash, 1.0, true, false});
  if (entries.empty()) return;
  const Box& a = l.area;
  const int line = font.line_height();
  int text_width = 0;
  for (const Entry& e : entries) text_width = std::max(text_width, font.Width(*e.title));
  const int key_width = 8 + text_width + 8 + kKeySample + 8;
  const int key_height = static_cast<int>(entries.size()) * line + 8;
  const int inset = 8;
  int kx = key.horizontal < 0   ? a.left + inset
           : key.horizontal > 0 ? a.right - inset - key_width
                                : (a.left + a.right - key_width) / 2;
  int ky = key.vertical < 0   ? a.top + inset
           : key.vertical > 0 ? a.bottom - inset - key_height
                              : (a.top + a.bottom - key_height) / 2;
  kx = std::max(kx, a.left + 1);
  ky = std::max(ky, a.top + 1);
  const Box box{kx, ky, std::min(a.right - 1, kx + key_width),
                std::min(a.bottom - 1, ky + key_height)};
  canvas->FillRect(box, kWhite);
  if (key.box) {
    canvas->HLine(box.left, box.right, box.top, kBlack);
    canvas->HLine(box.left, box.right, box.bottom, kBlack);
    canvas->VLine(box.left, box.top, box.bottom, kBlack);
    canvas->VLine(box.right, box.top, box.bottom, kBlack);
  }
  for (size_t i = 0; i < entries.size(); ++i) {
    const Entry& e = entries[i];
    const int row_top = ky + 4 + static_cast<int>(i) * line;
    font.Draw(canvas, *e.title, kx + 8 + text_width, row_top, Align::kRight, kBlack);
    const double sy = row_top + line / 2 + 0.5;
    const double sx0 = kx + 8 + text_width + 8, sx1 = sx0 + kKeySample;
    canvas->BeginStroke(box);
    if (e.line) {
      Pen pen(canvas, e.width, e.dash);
      pen.Segment(sx0, sy, sx1, sy);
    }
    if (e.points) canvas->Disc((sx0 + sx1) / 2, sy, kPointRadius);
    canvas->Composite(e.colour);
  }
}

}  // namespace

PngFigureRenderer::Image PngFigureRenderer::Render(const GnuplotPlot& plot) {
  Draw(plot);
  const Canvas& canvas = resources_->canvas;
  const unsigned char* rgb = canvas.pixels();
  return {canvas.width(), canvas.height(),
          std::vector<unsigned char>(rgb, rgb + 3 * static_cast<size_t>(canvas.width()) *
                                                    static_cast<size_t>(canvas.height()))};
}

void PngFigureRenderer::Draw(const GnuplotPlot& plot) {
  plot.CheckDrawable();
  Typeface& font = resources_->typeface;
  font.SetPixels(FontPixels(plot.font()));
  Canvas& canvas = resources_->canvas;
  canvas.Reset(plot.width(), plot.height());
  int top = 0;  // the figure's title above several panels (one panel carries it itself)
  if (plot.num_panels() > 1 && !plot.title().empty()) {
    font.Draw(&canvas, plot.title(), plot.width() / 2, 6, Align::kCenter, kBlack);
    top = font.line_height() + 10;
  }
  const std::vector<PanelLayout> layouts = LayOut(plot, font, top);
  for (int p = 0; p < plot.num_panels(); ++p) {
    const Panel& panel = plot.panel(p);
    const PanelLayout& l = layouts[static_cast<size_t>(p)];
    DrawGrid(&canvas, l);
    DrawReferenceLines(&canvas, panel, l);
    DrawSeries(&canvas, panel, l, plot.width());
    DrawFrameAndLabels(&canvas, font, panel, l);
    DrawKey(&canvas, font, panel, l);
  }
}

namespace {

// libpng reports errors through a callback that must not return: it records the message and
// jumps back to WriteRgbPng's setjmp.
struct PngErrorMessage {
  char text[256];
};
void OnPngError(png_structp png, png_const_charp message) {
  auto* error = static_cast<PngErrorMessage*>(png_get_error_ptr(png));
  std::snprintf(error->text, sizeof error->text, "%s", message);
  png_longjmp(png, 1);
}
void OnPngWarning(png_structp, png_const_charp) {}

/// Writes an 8-bit RGB PNG to `path`; false with `error` set on failure. Plain C objects only
/// between setjmp and the jump. No row filter and deflate's run-length strategy at level 1: a
/// figure is mostly runs of white, which this compresses to within 1.3× of zlib's default size
/// in a third of its time.
bool WriteRgbPng(const char* path, const unsigned char* rgb, int width, int height,
                 PngErrorMessage* error) {
  FILE* file = std::fopen(path, "wb");
  if (!file) {
    std::snprintf(error->text, sizeof error->text, "%s", std::strerror(errno));
    return false;
  }
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, error, OnPngError, OnPngWarning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    std::snprintf(error->text, sizeof error->text, "libpng could not allocate its state");
    png_destroy_write_struct(&png, &info);
    std::fclose(file);
    return false;
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    std::fclose(file);
    return false;
  }
  png_init_io(png, file);
  png_set_compression_level(png, 1);
  png_set_compression_strategy(png, Z_RLE);
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_NONE);
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 8,
               PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < height; ++y)
    png_write_row(png, rgb + static_cast<size_t>(y) * static_cast<size_t>(width) * 3);
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  if (std::fclose(file) != 0) {
    std::snprintf(error->text, sizeof error->text, "%s", std::strerror(errno));
    return false;
  }
  return true;
}

/// Writes the raster to `file` (an existing temporary); std::runtime_error naming `png` otherwise.
void EncodePng(const Canvas& image, const fs::path& file, const fs::path& png) {
  PngErrorMessage error{};
  if (!WriteRgbPng(file.c_str(), image.pixels(), image.width(), image.height(), &error))
    throw std::runtime_error(std::string(kWhat) + ": cannot write '" + png.string() +
                             "': " + error.text);
}

}  // namespace

void PngFigureRenderer::WritePng(const GnuplotPlot& plot, const fs::path& png) {
  WritePngs({{&plot, png}});
}

void PngFigureRenderer::WritePngs(const std::vector<GnuplotPlot::Figure>& figures) {
  if (figures.empty()) return;
  for (const GnuplotPlot::Figure& f : figures) f.plot->CheckDrawable();
  std::vector<fs::path> pngs;
  for (const GnuplotPlot::Figure& f : figures) pngs.push_back(f.png);
  AtomicFile::WriteAll(
      pngs,
      [&](const std::vector<fs::path>& temporaries) {
        for (size_t i = 0; i < figures.size(); ++i) {
          Draw(*figures[i].plot);
          EncodePng(resources_->canvas, temporaries[i], figures[i].png);
        }
      },
      kWhat);
}

}  // namespace forcesync::analysis
