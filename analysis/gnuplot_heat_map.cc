#include "analysis/gnuplot_heat_map.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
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

constexpr const char* kWhat = "GnuplotHeatMap";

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
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.10g", v);
  return buffer;
}

// The tics of an axis: a mark at every cell's centre, a label (3 significant digits) at no more
// than kMaxTicLabels of them, evenly spaced, the first and the last always — a 49-value axis
// labelled at every value is unreadable.
constexpr size_t kMaxTicLabels = 10;
std::string Tics(const std::vector<double>& centres) {
  const size_t n = centres.size();
  const size_t every = (n + kMaxTicLabels - 1) / kMaxTicLabels;
  std::string s;
  for (size_t i = 0; i < n; ++i) {
    char label[32];
    const double a = std::abs(centres[i]);
    std::snprintf(label, sizeof label, a >= 1e3 && a < 1e6 ? "%.0f" : "%.3g", centres[i]);
    // The last always; a regular one not crowding it.
    const bool labelled =
        every <= 1 || i + 1 == n || (i % every == 0 && n - 1 - i >= (every + 1) / 2);
    s += (i ? ", " : "") + (labelled ? "\"" + std::string(label) + "\" " : std::string("\"\" ")) +
         Num(centres[i]) + (labelled ? "" : " 1");
  }
  return s;
}

void CheckAxis(const char* which, const std::vector<double>& c, bool log) {
  if (c.empty())
    throw std::invalid_argument(std::string(kWhat) + ": the " + which + " axis has no centres");
  for (size_t i = 0; i < c.size(); ++i) {
    if (!std::isfinite(c[i]) || (log && !(c[i] > 0)))
      throw std::invalid_argument(std::string(kWhat) + ": " + which + " centre " + Num(c[i]) +
                                  (log ? " must be finite and > 0 (log axis)" : " must be finite"));
    if (i > 0 && !(c[i] > c[i - 1]))
      throw std::invalid_argument(std::string(kWhat) + ": " + which +
                                  " centres must be strictly increasing (" + Num(c[i - 1]) +
                                  " then " + Num(c[i]) + ")");
  }
}

bool IsColour(const std::string& s) {
  if (s.size() != 7 || s[0] != '#') return false;
  for (size_t i = 1; i < 7; ++i)
    if (!std::isxdigit(static_cast<unsigned char>(s[i]))) return false;
  return true;
}

}  // namespace

GnuplotHeatMap::GnuplotHeatMap(std::string title) : title_(std::move(title)) {}

GnuplotHeatMap& GnuplotHeatMap::SetXAxis(std::string label, std::vector<double> centres, bool log) {
  CheckAxis("x", centres, log);
  x_label_ = std::move(label);
  x_ = std::move(centres);
  x_log_ = log;
  cells_.assign(x_.size() * std::max<size_t>(y_.size(), 1), -1);
  return *this;
}

GnuplotHeatMap& GnuplotHeatMap::SetYAxis(std::string label, std::vector<double> centres, bool log) {
  CheckAxis("y", centres, log);
  y_label_ = std::move(label);
  y_ = std::move(centres);
  y_log_ = log;
  cells_.assign(std::max<size_t>(x_.size(), 1) * y_.size(), -1);
  return *this;
}

GnuplotHeatMap& GnuplotHeatMap::SetCategories(std::vector<Category> categories) {
  for (const Category& c : categories)
    if (!IsColour(c.colour))
      throw std::invalid_argument(std::string(kWhat) + ": category '" + c.name + "' colour '" +
                                  c.colour + "' is not #RRGGBB");
  categories_ = std::move(categories);
  return *this;
}

GnuplotHeatMap& GnuplotHeatMap::SetCell(int ix, int iy, int category) {
  if (ix < 0 || iy < 0 || ix >= static_cast<int>(x_.size()) || iy >= static_cast<int>(y_.size()))
    throw std::invalid_argument(std::string(kWhat) + ": cell (" + std::to_string(ix) + ", " +
                                std::to_string(iy) + ") is outside the " +
                                std::to_string(x_.size()) + " x " + std::to_string(y_.size()) +
                                " grid (set both axes first)");
  if (category < -1 || category >= static_cast<int>(categories_.size()))
    throw std::invalid_argument(std::string(kWhat) + ": category " + std::to_string(category) +
                                " is out of range (" + std::to_string(categories_.size()) +
                                " categories; -1 = none)");
  cells_[static_cast<size_t>(iy) * x_.size() + static_cast<size_t>(ix)] = category;
  return *this;
}

GnuplotHeatMap& GnuplotHeatMap::SetStableCategories(std::vector<bool> stable) {
  if (stable.size() != categories_.size())
    throw std::invalid_argument(std::string(kWhat) + ": " + std::to_string(stable.size()) +
                                " stability flags for " + std::to_string(categories_.size()) +
                                " categories");
  stable_ = std::move(stable);
  return *this;
}

GnuplotHeatMap& GnuplotHeatMap::SetSize(int width, int height) {
  if (width < 16 || width > 20000 || height < 16 || height > 20000)
    throw std::invalid_argument(std::string(kWhat) + ": size " + std::to_string(width) + " x " +
                                std::to_string(height) + " is out of 16..20000");
  width_ = width;
  height_ = height;
  return *this;
}

GnuplotHeatMap& GnuplotHeatMap::SetGnuplotExecutable(std::string executable) {
  executable_ = std::move(executable);
  return *this;
}

std::vector<double> GnuplotHeatMap::Edges(const std::vector<double>& c, bool log) {
  std::vector<double> e(c.size() + 1);
  auto mid = [log](double a, double b) { return log ? std::sqrt(a * b) : 0.5 * (a + b); };
  if (c.size() == 1) {
    e[0] = log ? c[0] / std::sqrt(2.0) : c[0] - 0.5 * std::max(std::abs(c[0]), 1.0) * 0.5;
    e[1] = log ? c[0] * std::sqrt(2.0) : c[0] + 0.5 * std::max(std::abs(c[0]), 1.0) * 0.5;
    return e;
  }
  for (size_t i = 1; i < c.size(); ++i) e[i] = mid(c[i - 1], c[i]);
  e.front() = log ? c.front() * c.front() / e[1] : 2 * c.front() - e[1];
  e.back() = log ? c.back() * c.back() / e[c.size() - 1] : 2 * c.back() - e[c.size() - 1];
  return e;
}

int GnuplotHeatMap::CellAt(int ix, int iy) const {
  return cells_[static_cast<size_t>(iy) * x_.size() + static_cast<size_t>(ix)];
}

std::vector<GnuplotHeatMap::Segment> GnuplotHeatMap::BoundarySegments() const {
  std::vector<Segment> out;
  if (stable_.empty() || x_.empty() || y_.empty()) return out;
  const std::vector<double> ex = Edges(x_, x_log_), ey = Edges(y_, y_log_);
  // A neighbour pair counts only when both cells have a category: a missing run is no evidence.
  auto differs = [&](int a, int b) { return a >= 0 && b >= 0 && stable_[a] != stable_[b]; };
  const int nx = static_cast<int>(x_.size()), ny = static_cast<int>(y_.size());
  for (int iy = 0; iy < ny; ++iy)
    for (int ix = 0; ix < nx; ++ix) {
      if (ix + 1 < nx && differs(CellAt(ix, iy), CellAt(ix + 1, iy)))
        out.push_back({ex[ix + 1], ey[iy], ex[ix + 1], ey[iy + 1]});
      if (iy + 1 < ny && differs(CellAt(ix, iy), CellAt(ix, iy + 1)))
        out.push_back({ex[ix], ey[iy + 1], ex[ix + 1], ey[iy + 1]});
    }
  return out;
}

void GnuplotHeatMap::Check() const {
  if (x_.empty() || y_.empty())
    throw std::invalid_argument(std::string(kWhat) + ": set both axes before drawing");
  if (categories_.empty()) throw std::invalid_argument(std::string(kWhat) + ": no categories");
}

std::string GnuplotHeatMap::DataText() const {
  Check();
  const std::vector<double> ex = Edges(x_, x_log_), ey = Edges(y_, y_log_);
  std::string out = "# cells: x y xlow xhigh ylow yhigh colour\n";
  for (size_t iy = 0; iy < y_.size(); ++iy)
    for (size_t ix = 0; ix < x_.size(); ++ix) {
      const int c = CellAt(static_cast<int>(ix), static_cast<int>(iy));
      if (c < 0) continue;
      const long colour = std::strtol(categories_[c].colour.c_str() + 1, nullptr, 16);
      out += Num(x_[ix]) + ' ' + Num(y_[iy]) + ' ' + Num(ex[ix]) + ' ' + Num(ex[ix + 1]) + ' ' +
             Num(ey[iy]) + ' ' + Num(ey[iy + 1]) + ' ' + std::to_string(colour) + '\n';
    }
  out += "\n\n# boundary: x y dx dy\n";
  for (const Segment& s : BoundarySegments())
    out += Num(s.x0) + ' ' + Num(s.y0) + ' ' + Num(s.x1 - s.x0) + ' ' + Num(s.y1 - s.y0) + '\n';
  return out;
}

std::string GnuplotHeatMap::ScriptText(const std::string& data_file,
                                       const std::string& png_file) const {
  Check();
  const std::vector<double> ex = Edges(x_, x_log_), ey = Edges(y_, y_log_);
  std::ostringstream s;
  s << "# Made by forcesync::analysis::GnuplotHeatMap\n";
  s << "set terminal pngcairo size " << width_ << "," << height_ << " font 'Sans,11' noenhanced\n";
  s << "set encoding utf8\nset output " << Quote(png_file) << "\n";
  if (!title_.empty()) s << "set title " << Quote(title_) << "\n";
  s << "set xlabel " << Quote(x_label_) << "\nset ylabel " << Quote(y_label_) << "\n";
  if (x_log_) s << "set logscale x\n";
  if (y_log_) s << "set logscale y\n";
  s << "set xrange [" << Num(ex.front()) << ":" << Num(ex.back()) << "]\n";
  s << "set yrange [" << Num(ey.front()) << ":" << Num(ey.back()) << "]\n";
  s << "set xtics (" << Tics(x_) << ")\nset ytics (" << Tics(y_)
    << ")\nset key outside right top\nset tics out nomirror\n";
  s << "plot " << Quote(data_file)
    << " index 0 using 1:2:3:4:5:6:7 with boxxyerror fs solid 1.0 border lc rgb '#ffffff' "
       "lc rgb variable notitle";
  for (const Category& c : categories_)
    s << ", \\\n  keyentry with boxes fs solid 1.0 lc rgb " << Quote(c.colour) << " title "
      << Quote(c.name);
  if (!BoundarySegments().empty())
    s << ", \\\n  " << Quote(data_file)
      << " index 1 using 1:2:3:4 with vectors nohead lw 4 lc rgb '#000000' title "
         "'measured boundary'";
  s << "\nunset output\n";
  return s.str();
}

void GnuplotHeatMap::WritePng(const std::filesystem::path& png) const {
  Check();
  const std::filesystem::path temporary = AtomicFile::CreateTemporaryBeside(png, kWhat);
  try {
    ScratchDirectory scratch(kWhat, "forcesync-map");
    const std::filesystem::path data = scratch.path() / "map.dat";
    const std::filesystem::path script = scratch.path() / "map.gp";
    const std::filesystem::path log = scratch.path() / "gnuplot.log";
    AtomicFile::Write(data, DataText(), kWhat);
    AtomicFile::Write(script, ScriptText(data.string(), temporary.string()), kWhat);
    const int status = RunGnuplot(kWhat, executable_, script, log);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
      std::ifstream in(log);
      std::ostringstream text;
      text << in.rdbuf();
      std::string output = text.str();
      while (!output.empty() && (output.back() == '\n' || output.back() == ' ')) output.pop_back();
      throw std::runtime_error(std::string(kWhat) + ": gnuplot failed making '" + png.string() +
                               "': " + output);
    }
    std::ifstream in(temporary, std::ios::binary);
    char head[4] = {};
    in.read(head, 4);
    if (in.gcount() != 4 || std::memcmp(head, "\x89PNG", 4) != 0)
      throw std::runtime_error(std::string(kWhat) + ": gnuplot wrote no PNG for '" + png.string() +
                               "' (is its pngcairo terminal available?)");
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove(temporary, ec);
    throw;
  }
  AtomicFile::Commit(temporary, png, kWhat);
}

}  // namespace forcesync::analysis
