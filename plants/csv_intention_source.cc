#include "plants/csv_intention_source.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

namespace forcesync::plants {

using systems::Context;
using systems::Feedthrough;

namespace {

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

/// Parses a whole (trimmed) field as a double; false if it is not exactly one number.
bool ParseNumber(const std::string& field, double* v) {
  const std::string f = Trim(field);
  if (f.empty()) return false;
  char* end = nullptr;
  errno = 0;
  *v = std::strtod(f.c_str(), &end);
  return end == f.c_str() + f.size() && errno != ERANGE;
}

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
  std::ifstream in(path);
  if (!in)
    throw systems::ParameterError(who + " cannot be opened: " + std::strerror(errno) +
                                  " (expected a CSV file with header 't,x_h')");
  std::string line;
  int number = 0;
  bool header = false;
  while (std::getline(in, line)) {
    ++number;
    const std::string where = who + ", line " + std::to_string(number) + ": ";
    if (Trim(line).empty()) continue;
    const auto comma = line.find(',');
    if (!header) {
      if (comma == std::string::npos || Trim(line.substr(0, comma)) != "t" ||
          Trim(line.substr(comma + 1)) != "x_h")
        throw systems::ParameterError(where + "bad header '" + Trim(line) + "'; expected 't,x_h'");
      header = true;
      continue;
    }
    double t = 0.0, x = 0.0;
    if (comma == std::string::npos || !ParseNumber(line.substr(0, comma), &t) ||
        !ParseNumber(line.substr(comma + 1), &x))
      throw systems::ParameterError(where + "'" + Trim(line) +
                                    "' is not a row of two numbers 't,x_h'");
    if (!std::isfinite(t) || !std::isfinite(x))
      throw systems::ParameterError(where + "t = " + Format(t) + ", x_h = " + Format(x) +
                                    " is not allowed; both must be finite");
    if (!t_.empty() && !(t > t_.back()))
      throw systems::ParameterError(where + "t = " + Format(t) +
                                    " is not allowed; t must be strictly increasing, so it must "
                                    "be > " +
                                    Format(t_.back()) + " (the previous row)");
    t_.push_back(t);
    x_.push_back(x);
  }
  if (in.bad()) throw systems::ParameterError(who + " could not be read");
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
