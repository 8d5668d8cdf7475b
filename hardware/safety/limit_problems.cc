#include "hardware/safety/limit_problems.h"

#include <cmath>
#include <cstdio>

namespace forcesync::hardware::safety {

std::string LimitText(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", v);
  return buffer;
}

void AddPositiveLimitProblem(std::vector<std::string>* out, const std::string& name, double v,
                             const char* unit) {
  if (std::isnan(v)) {
    out->push_back(name + " is missing: the supervisor needs it [" + unit + ", > 0]");
  } else if (!std::isfinite(v) || v <= 0) {
    out->push_back(name + " = " + LimitText(v) + " is not allowed: it must be finite and > 0 [" +
                   unit + "]");
  }
}

void AddAtLeastOneProblem(std::vector<std::string>* out, const std::string& name, int v) {
  if (v < 1)
    out->push_back(name + " = " + std::to_string(v) +
                   " is not allowed: it must be a whole number >= 1");
}

}  // namespace forcesync::hardware::safety
