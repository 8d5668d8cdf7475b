#include "systems/framework/framework_error.h"

#include <cmath>
#include <sstream>

namespace forcesync::systems {
namespace {
std::string Format(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}
}  // namespace

void CheckParameterRange(const std::string& what, double value, double lower, double upper) {
  if (std::isfinite(value) && value >= lower && value <= upper) return;
  throw ParameterError(what + " = " + Format(value) + " is out of range; allowed [" +
                       Format(lower) + ", " + Format(upper) + "]");
}

void CheckPositive(const std::string& what, double value) {
  if (std::isfinite(value) && value > 0) return;
  throw ParameterError(what + " = " + Format(value) + " is not allowed; it must be > 0");
}

void CheckNonNegative(const std::string& what, double value) {
  if (std::isfinite(value) && value >= 0) return;
  throw ParameterError(what + " = " + Format(value) + " is not allowed; it must be >= 0");
}

}  // namespace forcesync::systems
