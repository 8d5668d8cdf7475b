#include "plants/csv_intention_source.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>

#include "config/csv_rows.h"

namespace forcesync::plants {

using systems::Context;
using systems::Feedthrough;

namespace {

std::string Format(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

}  // namespace

CsvIntentionSource::CsvIntentionSource(std::string name, const std::string& path)
    : LeafSystem(std::move(name)) {
  const std::string who = "CsvIntentionSource '" + this->name() + "': file '" + path + "'";
  std::optional<config::CsvRows> rows;
  try {
    rows.emplace(path);
  } catch (const std::invalid_argument& e) {
    throw systems::ParameterError(who + " cannot be opened: " + e.what() +
                                  " (expected a CSV file with header 't,x_h')");
  }
  bool header = false;
  for (;;) {
    try {
      if (!rows->Next()) break;
    } catch (const std::invalid_argument& e) {
      throw systems::ParameterError(who + " " + e.what());
    }
    const std::string where = who + ", line " + std::to_string(rows->line()) + ": ";
    const std::vector<std::string_view>& f = rows->fields();
    const std::string line(rows->text());
    if (!header) {
      if (f.size() != 2 || f[0] != "t" || f[1] != "x_h")
        throw systems::ParameterError(where + "bad header '" + line + "'; expected 't,x_h'");
      header = true;
      continue;
    }
    const std::optional<double> t = f.size() == 2 ? config::AnyNumberIn(f[0]) : std::nullopt;
    const std::optional<double> x = f.size() == 2 ? config::AnyNumberIn(f[1]) : std::nullopt;
    if (!t || !x)
      throw systems::ParameterError(where + "'" + line + "' is not a row of two numbers 't,x_h'");
    if (!std::isfinite(*t) || !std::isfinite(*x))
      throw systems::ParameterError(where + "t = " + Format(*t) + ", x_h = " + Format(*x) +
                                    " is not allowed; both must be finite");
    if (!t_.empty() && !(*t > t_.back()))
      throw systems::ParameterError(where + "t = " + Format(*t) +
                                    " is not allowed; t must be strictly increasing, so it must "
                                    "be > " +
                                    Format(t_.back()) + " (the previous row)");
    t_.push_back(*t);
    x_.push_back(*x);
  }
  if (!header) throw systems::ParameterError(who + " is empty; expected the header 't,x_h'");
  if (t_.empty())
    throw systems::ParameterError(who + " has a header but no rows; at least one row 't,x_h'");
  y_ = DeclareOutputPort<double>(
      "x_h", [this](const Context& c, double* y) { *y = ValueAt(c.time()); }, Feedthrough::None());
}

double CsvIntentionSource::ValueAt(double t) const {
  const auto next = std::upper_bound(t_.begin(), t_.end(), t);
  if (next == t_.begin()) return x_.front();
  if (next == t_.end()) return x_.back();
  const auto i = static_cast<size_t>(next - t_.begin()) - 1;
  const double s = (t - t_[i]) / (t_[i + 1] - t_[i]);
  return x_[i] + s * (x_[i + 1] - x_[i]);
}

}  // namespace forcesync::plants
