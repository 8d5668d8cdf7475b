#include "systems/primitives/signal_traits.h"

#include <cmath>
#include <sstream>

#include "systems/framework/framework_error.h"

namespace forcesync::primitives::internal {

std::string BlockLabel(std::string_view kind, const std::string& name) {
  return std::string(kind) + " '" + name + "'";
}

std::string FormatNumber(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

// Built with append(): GCC 12 reports a false -Wrestrict on `"[" + std::to_string(i)` (PR 105651).
std::string Indexed(std::string_view base, int i) {
  std::string label(base);
  label.append("[").append(std::to_string(i)).append("]");
  return label;
}

std::string Numbered(std::string_view base, int i) {
  std::string label(base);
  label.append(std::to_string(i));
  return label;
}

std::string ComponentLabel(std::string_view parameter, int i, int size) {
  return size > 1 ? Indexed(parameter, i) : std::string(parameter);
}

std::vector<std::string> ComponentLabels(std::string_view base, int size) {
  std::vector<std::string> names;
  names.reserve(size);
  for (int i = 0; i < size; ++i) names.push_back(ComponentLabel(base, i, size));
  return names;
}

void CheckFiniteComponent(const std::string& block, std::string_view parameter, int i, int size,
                          double value) {
  if (std::isfinite(value)) return;
  ThrowParameterError(block + ": " + ComponentLabel(parameter, i, size) + " = " +
                      FormatNumber(value) + " is not allowed; it must be finite");
}

void ThrowParameterError(const std::string& message) { throw systems::ParameterError(message); }

}  // namespace forcesync::primitives::internal
