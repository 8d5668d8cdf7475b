#include "config/interval.h"

#include <cmath>

#include "config/value_text.h"

namespace forcesync::config {

bool Interval::Contains(double v) const {
  if (allow_zero && v == 0.0) return true;
  if (std::isnan(v)) return false;
  if (std::isinf(v)) return v > 0 && allow_inf_hi;
  const bool above = lo_closed ? v >= lo : v > lo;
  const bool below = hi_closed ? v <= hi : v < hi;
  return above && below;
}

std::string Interval::Text() const {
  if (!text.empty()) return text;
  const bool lo_inf = std::isinf(lo), hi_inf = std::isinf(hi);
  std::string s;
  if (lo_inf && hi_inf)
    s = "finite";
  else if (hi_inf && !allow_inf_hi)
    s = std::string(lo_closed ? ">= " : "> ") + FormatShort(lo);
  else if (lo_inf)
    s = std::string(hi_closed ? "<= " : "< ") + FormatShort(hi);
  else {
    // Appended piece by piece: GCC 12's -Wrestrict misfires on the chain of operator+.
    s = lo_closed ? "[" : "(";
    s += FormatShort(lo);
    s += ", ";
    s += hi_inf ? std::string("inf") : FormatShort(hi);
    s += hi_closed || hi_inf ? "]" : ")";
  }
  if (!unit.empty()) s += " " + unit;
  if (allow_zero) s = "0 or " + s;
  return s;
}

Interval Positive(std::string unit) {
  Interval i;
  i.lo = 0.0;
  i.unit = std::move(unit);
  return i;
}

Interval NonNegative(std::string unit) {
  Interval i = Positive(std::move(unit));
  i.lo_closed = true;
  return i;
}

Interval AnyFinite(std::string unit) {
  Interval i;
  i.unit = std::move(unit);
  return i;
}

Interval Closed(double lo, double hi, std::string unit) {
  Interval i;
  i.lo = lo;
  i.hi = hi;
  i.lo_closed = i.hi_closed = true;
  i.unit = std::move(unit);
  return i;
}

Interval OpenClosed(double lo, double hi, std::string unit) {
  Interval i = Closed(lo, hi, std::move(unit));
  i.lo_closed = false;
  return i;
}

Interval Open(double lo, double hi, std::string unit) {
  Interval i = Closed(lo, hi, std::move(unit));
  i.lo_closed = i.hi_closed = false;
  return i;
}

Interval PositiveOrInfinite(std::string unit) {
  Interval i = Positive(std::move(unit));
  i.allow_inf_hi = true;
  return i;
}

}  // namespace forcesync::config
