#include "hardware/safety/workspace_limits.h"

#include <cmath>

#include "hardware/safety/limit_problems.h"

namespace forcesync::hardware::safety {

std::vector<std::string> Problems(const WorkspaceLimits& l, const std::string& prefix) {
  return Problems(l, prefix, prefix);
}

std::vector<std::string> Problems(const WorkspaceLimits& l, const std::string& prefix,
                                  const std::string& interaction_prefix) {
  std::vector<std::string> out;
  auto edges = [&](const char* low_name, double low, const char* high_name, double high) {
    bool both = true;
    for (const auto& [name, v] : {std::pair{low_name, low}, std::pair{high_name, high}}) {
      if (std::isnan(v)) {
        out.push_back(prefix + name +
                      " is missing: the supervisor needs the region the hand may move in [m]");
        both = false;
      } else if (!std::isfinite(v)) {
        out.push_back(prefix + name + " = " + LimitText(v) +
                      " is not allowed: it must be finite [m]");
        both = false;
      }
    }
    if (both && !(low < high))
      out.push_back(prefix + low_name + " = " + LimitText(low) + " m is not below " + prefix +
                    high_name + " = " + LimitText(high) + " m; it must be");
  };
  edges("x_min", l.x_min_m, "x_max", l.x_max_m);
  edges("y_min", l.y_min_m, "y_max", l.y_max_m);
  AddPositiveLimitProblem(&out, interaction_prefix + "contact_force", l.contact_force_n, "N");
  AddPositiveLimitProblem(&out, interaction_prefix + "sensor_age", l.sensor_age_s, "s");
  AddAtLeastOneProblem(&out, interaction_prefix + "deadline_misses", l.deadline_misses);
  return out;
}

}  // namespace forcesync::hardware::safety
