#pragma once

#include <string>
#include <vector>

namespace forcesync::hardware::safety {

// The sentences the limits' Problems() functions share (SafetyLimits, WorkspaceLimits).

/// `v` as a limit's value is written in a problem ("%.6g").
std::string LimitText(double v);

/// Appends a problem if `v`, the limit `name` [unit], is not finite and > 0; a limit not set
/// (NaN) is "missing".
void AddPositiveLimitProblem(std::vector<std::string>* out, const std::string& name, double v,
                             const char* unit);

/// Appends a problem if `v`, the count `name`, is below 1.
void AddAtLeastOneProblem(std::vector<std::string>* out, const std::string& name, int v);

}  // namespace forcesync::hardware::safety
