#pragma once

#include <limits>
#include <string>

namespace forcesync::config {

/// The allowed values of a numeric key: an interval with open or closed ends (an infinite end is
/// open: NaN and ±inf are refused, unless `allow_inf_hi` admits +inf) and the unit shown after
/// it. Text() is what `forcesync keys` and a refusal print ("> 0", ">= 0 s", "(0, 1)",
/// "[1e-6, 0.1] s", "finite m": the unit, if any, last), or `text` if set.
struct Interval {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_closed = false;
  bool hi_closed = false;
  bool allow_inf_hi = false;  ///< +inf is allowed (e.g. "no largest step", "off")
  bool allow_zero = false;    ///< 0 is allowed besides the interval (a "0 = automatic" sentinel)
  std::string unit = {};
  std::string text = {};  ///< overrides the generated text

  bool Contains(double v) const;
  std::string Text() const;
};

/// (0, inf), ">= 0", any finite value, [lo, hi], (lo, hi], (lo, hi), with an optional unit.
Interval Positive(std::string unit = "");
Interval NonNegative(std::string unit = "");
Interval AnyFinite(std::string unit = "");
Interval Closed(double lo, double hi, std::string unit = "");
Interval OpenClosed(double lo, double hi, std::string unit = "");
Interval Open(double lo, double hi, std::string unit = "");
/// (0, inf] with inf meaning "off" (a projection bound, a limit).
Interval PositiveOrInfinite(std::string unit = "");

}  // namespace forcesync::config
