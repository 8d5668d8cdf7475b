#include "systems/framework/framework_error.h"

#include <cxxabi.h>

#include <cmath>
#include <cstdlib>
#include <memory>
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

std::string TypeName(std::type_index type) {
  int status = 0;
  std::unique_ptr<char, void (*)(void*)> readable(
      abi::__cxa_demangle(type.name(), nullptr, nullptr, &status), std::free);
  return status == 0 && readable ? std::string(readable.get()) : std::string(type.name());
}

std::string TypeName(const std::type_info& type) { return TypeName(std::type_index(type)); }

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
