#include "analysis/gnuplot_plot.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "analysis/atomic_file.h"
#include "analysis/scratch_directory.h"

namespace forcesync::analysis {
namespace {

constexpr const char* kWhat = "GnuplotPlot";

// A gnuplot single-quoted string: no escapes are processed, a quote is written twice.
std::string Quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'')
      out += "''";
    else if (c == '\n')
      out += ' ';
    else
      out += c;
  }
  return out + "'";
}

std::string Num(double v) {
  if (std::isnan(v)) return "NaN";
  if (std::isinf(v)) return v > 0 ? "Inf" : "-Inf";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.10g", v);
  return buffer;
}

const char* StyleText(GnuplotPlot::Style style) {
  switch (style) {
    case GnuplotPlot::Style::kLines:
      return "lines lw 2";
    case GnuplotPlot::Style::kPoints:
      return "points pt 7 ps 0.6";
    case GnuplotPlot::Style::kLinesPoints:
      return "linespoints lw 2 pt 7 ps 0.6";
    case GnuplotPlot::Style::kSteps:
      return "steps lw 2";
    case GnuplotPlot::Style::kDashed:
      return "lines lw 2 dt 2";
  }
  return "lines";
}

void CheckRange(const char* what, double lo, double hi) {
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(lo < hi))
    throw std::invalid_argument(std::string(kWhat) + ": " + what + " [" + Num(lo) + ", " + Num(hi) +
                                "] must be finite with lo < hi");
}

std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

bool LooksLikePng(const std::filesystem::path& path) {
  static const unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  std::ifstream in(path, std::ios::binary);
  unsigned char head[8] = {};
  in.read(reinterpret_cast<char*>(head), 8);
  return in.gcount() == 8 && std::memcmp(head, kSignature, 8) == 0;
}

}  // namespace

// ---- Panel ----

GnuplotPlot::Panel& GnuplotPlot::Panel::SetTitle(std::string title) {
  title_ = std::move(title);
  return *this;
}
GnuplotPlot::Panel& GnuplotPlot::Panel::SetXLabel(std::string label) {
  x_label_ = std::move(label);
  return *this;
}
GnuplotPlot::Panel& GnuplotPlot::Panel::SetYLabel(std::string label) {
  y_label_ = std::move(label);
  return *this;
}
GnuplotPlot::Panel& GnuplotPlot::Panel::SetLogY(bool log_y) {
  log_y_ = log_y;
  return *this;
}
GnuplotPlot::Panel& GnuplotPlot::Panel::SetXRange(double lo, double hi) {
  CheckRange("x range", lo, hi);
  x_range_.emplace(lo, hi);
  return *this;
}
GnuplotPlot::Panel& GnuplotPlot::Panel::SetYRange(double lo, double hi) {
  CheckRange("y range", lo, hi);
  y_range_.emplace(lo, hi);
  return *this;
}
GnuplotPlot::Panel& GnuplotPlot::Panel::SetKey(std::string key) {
  key_ = std::move(key);
  return *this;
}
GnuplotPlot::Panel& GnuplotPlot::Panel::AddSeries(std::string title, std::vector<double> x,
                                                  std::vector<double> y, Style style) {
  if (x.empty() || x.size() != y.size())
    throw std::invalid_argument(std::string(kWhat) + ": series '" + title + "' has " +
                                std::to_string(x.size()) + " x values and " +
                                std::to_string(y.size()) +
                                " y values (they must be equal and non-zero)");
  series_.push_back({std::move(title), std::move(x), std::move(y), style});
  return *this;
}
GnuplotPlot::Panel& GnuplotPlot::Panel::AddHorizontalLine(double y, std::string title) {
  if (!std::isfinite(y))
    throw std::invalid_argument(std::string(kWhat) + ": horizontal line '" + title +
                                "' at y = " + Num(y) + " is not finite");
  lines_.push_back({y, std::move(title)});
  return *this;
}

// ---- GnuplotPlot ----

GnuplotPlot::GnuplotPlot(std::string title) : title_(std::move(title)) { panels_.emplace_back(); }

GnuplotPlot& GnuplotPlot::SetTitle(std::string title) {
  title_ = std::move(title);
  return *this;
}
GnuplotPlot& GnuplotPlot::SetSize(int width, int height) {
  if (width < 16 || width > 20000 || height < 16 || height > 20000)
    throw std::invalid_argument(std::string(kWhat) + ": size " + std::to_string(width) + " × " +
                                std::to_string(height) + " px is outside 16..20000 per side");
  width_ = width;
  height_ = height;
  return *this;
}
GnuplotPlot& GnuplotPlot::SetGnuplotExecutable(std::string executable) {
  executable_ = std::move(executable);
  return *this;
}

int GnuplotPlot::height() const {
  if (height_ > 0) return height_;
  return num_panels() == 1 ? 600 : 400 * num_panels();
}

GnuplotPlot::Panel& GnuplotPlot::panel(int i) {
  if (i < 0 || i >= num_panels())
    throw std::out_of_range(std::string(kWhat) + ": panel " + std::to_string(i) + " of " +
                            std::to_string(num_panels()));
  return panels_[static_cast<size_t>(i)];
}
const GnuplotPlot::Panel& GnuplotPlot::panel(int i) const {
  return const_cast<GnuplotPlot*>(this)->panel(i);
}
GnuplotPlot::Panel& GnuplotPlot::AddPanel() { return panels_.emplace_back(); }

namespace {

/// Appends "x y" lines of the series as the figure can show them (GnuplotPlot::DecimatedPoints).
void AppendSeries(const GnuplotPlot::Series& s, int columns, std::string* out) {
  for (const GnuplotPlot::Point& p : GnuplotPlot::DecimatedPoints(s, columns))
    *out += Num(p.x) + " " + Num(p.y) + "\n";
}

}  // namespace

/// Decimated to `columns` pixel columns when the series has more than kDecimationFactor points
/// per column: each column keeps its first, lowest, highest and last point in order, so lines are
/// drawn through the same envelope. NaN points (gaps) are kept: a column with one ends in a gap.
std::vector<GnuplotPlot::Point> GnuplotPlot::DecimatedPoints(const Series& s, int columns) {
  const size_t n = s.x.size();
  std::vector<Point> out;
  if (columns < 1) columns = 1;
  if (n <= static_cast<size_t>(kDecimationFactor) * static_cast<size_t>(columns)) {
    out.reserve(n);
    for (size_t i = 0; i < n; ++i) out.push_back({s.x[i], s.y[i]});
    return out;
  }
  const size_t per = (n + columns - 1) / columns;
  out.reserve(5 * static_cast<size_t>(columns));
  for (size_t begin = 0; begin < n; begin += per) {
    const size_t end = std::min(n, begin + per);
    size_t lo = begin, hi = begin;
    bool gap = false;
    for (size_t i = begin; i < end; ++i) {
      if (std::isnan(s.y[i])) gap = true;
      if (s.y[i] < s.y[lo]) lo = i;
      if (s.y[i] > s.y[hi]) hi = i;
    }
    size_t keep[4] = {begin, std::min(lo, hi), std::max(lo, hi), end - 1};
    size_t last = n;
    for (size_t i : keep)
      if (i != last) {
        out.push_back({s.x[i], s.y[i]});
        last = i;
      }
    if (gap) out.push_back({s.x[end - 1], std::nan("")});
  }
  return out;
}

std::string GnuplotPlot::DataText() const {
  std::string out;
  int index = 0;
  for (size_t p = 0; p < panels_.size(); ++p) {
    for (const Series& s : panels_[p].series_) {
      if (index > 0) out += "\n\n";
      out += "# index " + std::to_string(index) + ": panel " + std::to_string(p + 1) + ", '" +
             s.title + "'\n";
      AppendSeries(s, width_, &out);
      ++index;
    }
  }
  return out;
}

std::string GnuplotPlot::ScriptText(const std::string& data_file,
                                    const std::string& png_file) const {
  std::ostringstream g;
  g << "# Made by forcesync::analysis::GnuplotPlot. Run: gnuplot <this file>\n"
    << "# Data: " << Quote(data_file) << ", one block per series, chosen with `index`.\n"
    << "set encoding utf8\n"
    << "set terminal pngcairo size " << width_ << "," << height() << " noenhanced font "
    << Quote(font_) << "\n"
    << "set output " << Quote(png_file) << "\n"
    << "set datafile missing 'NaN'\n"
    << "set grid\n";
  const bool multi = panels_.size() > 1;
  if (multi) {
    g << "set lmargin 12  # the same left margin in every panel, so that the x axes line up\n";
    g << "set multiplot layout " << panels_.size() << ",1";
    if (!title_.empty()) g << " title " << Quote(title_);
    g << "\n";
  }
  int index = 0;
  for (size_t p = 0; p < panels_.size(); ++p) {
    const Panel& panel = panels_[p];
    g << "\n# ---- panel " << p + 1 << (panel.title_.empty() ? "" : ": " + panel.title_)
      << " ----\n";
    std::string title = panel.title_;
    if (!multi && !title_.empty()) title = title.empty() ? title_ : title_ + " — " + title;
    g << (title.empty() ? "unset title" : "set title " + Quote(title)) << "\n";
    g << "set xlabel " << Quote(panel.x_label_) << "\n";
    g << "set ylabel " << Quote(panel.y_label_) << "\n";
    g << (panel.key_ == "off" ? std::string("unset key") : "set key opaque " + panel.key_) << "\n";
    g << (panel.log_y_ ? "set logscale y" : "unset logscale y") << "\n";
    g << "set format y \"%g\"\n";  // 0.001, not 0.0010000
    if (panel.x_range_)
      g << "set xrange [" << Num(panel.x_range_->first) << ":" << Num(panel.x_range_->second)
        << "]\n";
    else
      g << "set autoscale xfix  # x tight to the data\n";
    if (panel.y_range_)
      g << "set yrange [" << Num(panel.y_range_->first) << ":" << Num(panel.y_range_->second)
        << "]\n";
    else
      g << "set autoscale y\n";
    g << "plot ";
    bool first = true;
    for (const Series& s : panel.series_) {
      if (!first) g << ", \\\n     ";
      first = false;
      g << Quote(data_file) << " index " << index++ << " using 1:2 with " << StyleText(s.style)
        << " title " << Quote(s.title);
    }
    for (const HorizontalLine& line : panel.lines_) {
      g << ", \\\n     " << Num(line.y) << " with lines lw 1 dt 3 lc 'black' "
        << (line.title.empty() ? std::string("notitle") : "title " + Quote(line.title));
    }
    g << "\n";
  }
  if (multi) g << "\nunset multiplot\n";
  g << "unset output\n";
  return g.str();
}

void GnuplotPlot::CheckDrawable() const {
  for (size_t p = 0; p < panels_.size(); ++p)
    if (panels_[p].series_.empty())
      throw std::invalid_argument(
          std::string(kWhat) + ": panel " + std::to_string(p + 1) +
          (panels_[p].title_.empty() ? "" : " '" + panels_[p].title_ + "'") +
          " has no data series");
}

void GnuplotPlot::WritePngs(const std::vector<Figure>& figures) {
  if (figures.empty()) return;
  for (const Figure& f : figures) f.plot->CheckDrawable();
  std::vector<std::filesystem::path> pngs;
  for (const Figure& f : figures) pngs.push_back(f.png);
  AtomicFile::WriteAll(
      pngs,
      [&](const std::vector<std::filesystem::path>& temporaries) {
        ScratchDirectory scratch(kWhat, "forcesync-plot");
        std::string script =
            "# Made by forcesync::analysis::GnuplotPlot: " + std::to_string(figures.size()) +
            " figures, one gnuplot run\n";
        for (size_t i = 0; i < figures.size(); ++i) {
          const std::filesystem::path data = scratch.path() / ("plot" + std::to_string(i) + ".dat");
          AtomicFile::Write(data, figures[i].plot->DataText(), kWhat);
          script +=
              "\nreset\n" + figures[i].plot->ScriptText(data.string(), temporaries[i].string());
        }
        const std::filesystem::path script_file = scratch.path() / "plots.gp";
        const std::filesystem::path log = scratch.path() / "gnuplot.log";
        AtomicFile::Write(script_file, script, kWhat);
        const int status = RunGnuplot(kWhat, figures.front().plot->executable_, script_file, log);
        std::string names;
        for (const Figure& f : figures)
          names += (names.empty() ? "'" : ", '") + f.png.string() + "'";
        if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
          std::string output = ReadFile(log);
          while (!output.empty() && (output.back() == '\n' || output.back() == ' '))
            output.pop_back();
          const std::string how = WIFEXITED(status)
                                      ? "exit status " + std::to_string(WEXITSTATUS(status))
                                      : "killed by signal " + std::to_string(WTERMSIG(status));
          throw std::runtime_error(std::string(kWhat) + ": gnuplot failed (" + how + ") making " +
                                   names + ": " + output);
        }
        for (size_t i = 0; i < figures.size(); ++i)
          if (!LooksLikePng(temporaries[i]))
            throw std::runtime_error(std::string(kWhat) + ": gnuplot wrote no PNG for '" +
                                     figures[i].png.string() +
                                     "' (is its pngcairo terminal available?)");
      },
      kWhat);
}

void GnuplotPlot::WritePng(const std::filesystem::path& png, bool keep_sources) const {
  CheckDrawable();
  // Claims a temporary name beside the PNG first: fails early, naming the path, if it is
  // unwritable.
  const std::filesystem::path temporary = AtomicFile::CreateTemporaryBeside(png, kWhat);
  try {
    ScratchDirectory scratch(kWhat, "forcesync-plot");
    const std::filesystem::path data = scratch.path() / "plot.dat";
    const std::filesystem::path script = scratch.path() / "plot.gp";
    const std::filesystem::path log = scratch.path() / "gnuplot.log";
    AtomicFile::Write(data, DataText(), kWhat);
    AtomicFile::Write(script, ScriptText(data.string(), temporary.string()), kWhat);
    const int status = RunGnuplot(kWhat, executable_, script, log);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
      std::string output = ReadFile(log);
      while (!output.empty() && (output.back() == '\n' || output.back() == ' ')) output.pop_back();
      const std::string how = WIFEXITED(status)
                                  ? "exit status " + std::to_string(WEXITSTATUS(status))
                                  : "killed by signal " + std::to_string(WTERMSIG(status));
      throw std::runtime_error(std::string(kWhat) + ": gnuplot failed (" + how + ") making '" +
                               png.string() + "': " + output);
    }
    if (!LooksLikePng(temporary))
      throw std::runtime_error(std::string(kWhat) + ": gnuplot wrote no PNG for '" + png.string() +
                               "' (is its pngcairo terminal available?)");
    if (keep_sources) {
      std::filesystem::path stem = png;
      stem.replace_extension();
      std::filesystem::path kept_data = stem, kept_script = stem;
      kept_data += ".dat";
      kept_script += ".gp";
      AtomicFile::Write(kept_data, DataText(), kWhat);
      AtomicFile::Write(kept_script,
                        ScriptText(kept_data.filename().string(), png.filename().string()), kWhat);
    }
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove(temporary, ec);
    throw;
  }
  AtomicFile::Commit(temporary, png, kWhat);
}

}  // namespace forcesync::analysis
