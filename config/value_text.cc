#include "config/value_text.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace forcesync::config {

std::string FormatNumber(double v) {
  if (std::isnan(v)) return "";
  std::ostringstream s;
  s.precision(12);
  s << v;
  return s.str();
}

std::string FormatShort(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", v);
  std::string s = buffer;
  // "1e-06" → "1e-6", "1e+06" → "1e6".
  const size_t e = s.find('e');
  if (e != std::string::npos) {
    std::string mantissa = s.substr(0, e), exponent = s.substr(e + 1);
    const bool negative = !exponent.empty() && exponent[0] == '-';
    if (!exponent.empty() && (exponent[0] == '-' || exponent[0] == '+')) exponent.erase(0, 1);
    while (exponent.size() > 1 && exponent[0] == '0') exponent.erase(0, 1);
    s = mantissa + "e" + (negative ? "-" : "") + exponent;
  }
  return s;
}

double ParseNumber(std::string_view key, std::string_view text) {
  double v = 0.0;
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(begin, end, v);
  if (text.empty() || ec != std::errc() || ptr != end)
    throw std::invalid_argument(std::string(key) + ": '" + std::string(text) + "' is not a number");
  return v;
}

double ParseFiniteNumber(std::string_view key, std::string_view text) {
  const double v = ParseNumber(key, text);
  if (!std::isfinite(v))
    throw std::invalid_argument(std::string(key) + ": '" + std::string(text) +
                                "' is not a finite number");
  return v;
}

std::optional<double> NumberIn(std::string_view text) {
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || ec != std::errc() || ptr != text.data() + text.size() || !std::isfinite(v))
    return std::nullopt;
  return v;
}

std::int64_t ParseWhole(std::string_view key, std::string_view text, std::int64_t lo,
                        std::int64_t hi) {
  std::int64_t v = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  const std::string range =
      "; allowed: a whole number from " + std::to_string(lo) + " to " + std::to_string(hi);
  if (text.empty() || ec != std::errc() || ptr != text.data() + text.size()) {
    // "1e9" and "5.0" are whole numbers written as numbers; "1.5" and "x" are not.
    double d = 0.0;
    const auto [dptr, dec] = std::from_chars(text.data(), text.data() + text.size(), d);
    if (text.empty() || dec != std::errc() || dptr != text.data() + text.size() ||
        !std::isfinite(d) || d != std::floor(d))
      throw std::invalid_argument(std::string(key) + ": '" + std::string(text) +
                                  "' is not a whole number" + range);
    // A whole number all the same ("1e9"): too large or too small, never "not whole".
    if (d < static_cast<double>(lo) || d > static_cast<double>(hi))
      throw std::invalid_argument(std::string(key) + " = " + std::string(text) +
                                  " is out of range" +
                                  (d > static_cast<double>(hi) ? " (too large)" : "") + range);
    v = static_cast<std::int64_t>(d);
  }
  if (v < lo || v > hi)
    throw std::invalid_argument(std::string(key) + " = " + std::string(text) + " is out of range" +
                                (v > hi ? " (too large)" : "") + range);
  return v;
}

bool ParseBool(std::string_view key, std::string_view text) {
  if (text == "true" || text == "yes" || text == "on" || text == "1") return true;
  if (text == "false" || text == "no" || text == "off" || text == "0") return false;
  throw std::invalid_argument(std::string(key) + ": '" + std::string(text) +
                              "' is not a boolean; allowed: true | false (also yes | no, on | "
                              "off, 1 | 0)");
}

std::string_view BoolText(bool value) { return value ? "true" : "false"; }

std::chrono::milliseconds ParseMilliseconds(std::string_view key, std::string_view text,
                                            std::int64_t lo_ms, std::int64_t hi_ms) {
  const double s = ParseNumber(key, text);
  const double ms = s * 1000.0;
  if (!std::isfinite(ms) || std::abs(ms - std::round(ms)) > 1e-6 ||
      std::round(ms) < static_cast<double>(lo_ms) || std::round(ms) > static_cast<double>(hi_ms))
    throw std::invalid_argument(std::string(key) + " = " + std::string(text) +
                                " s is out of range; allowed: a whole number of milliseconds "
                                "from " +
                                FormatNumber(static_cast<double>(lo_ms) / 1000.0) + " to " +
                                FormatNumber(static_cast<double>(hi_ms) / 1000.0) + " s");
  return std::chrono::milliseconds(static_cast<std::int64_t>(std::round(ms)));
}

std::string ChoicesText(std::span<const std::string_view> names) {
  std::string s;
  for (std::string_view n : names) s += (s.empty() ? "" : " | ") + std::string(n);
  return s;
}

std::size_t ParseChoice(std::string_view key, std::string_view text,
                        std::span<const std::string_view> names) {
  for (std::size_t i = 0; i < names.size(); ++i)
    if (text == names[i]) return i;
  std::string allowed;
  for (std::string_view n : names) allowed += (allowed.empty() ? "" : ", ") + std::string(n);
  throw std::invalid_argument(std::string(key) + ": '" + std::string(text) +
                              "' is unknown; allowed: " + allowed);
}

void Require(bool ok, std::string_view key, double value, const std::string& allowed) {
  if (!ok) {
    const std::string shown = std::isnan(value) ? std::string("nan") : FormatNumber(value);
    throw std::invalid_argument(std::string(key) + " = " + shown +
                                " is out of range; allowed: " + allowed);
  }
}

}  // namespace forcesync::config
