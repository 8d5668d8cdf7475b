#include "diagrams/scenario.h"

#include <stdexcept>
#include <string>

namespace forcesync::diagrams {

std::string_view ToString(Scenario s) {
  switch (s) {
    case Scenario::kPointToPoint:
      return "point-to-point";
    case Scenario::kPeriodic:
      return "periodic";
    case Scenario::kArbitrary:
      return "arbitrary";
  }
  return "?";
}

Scenario ParseScenario(std::string_view name) {
  for (Scenario s : {Scenario::kPointToPoint, Scenario::kPeriodic, Scenario::kArbitrary})
    if (ToString(s) == name) return s;
  throw std::invalid_argument("scenario '" + std::string(name) +
                              "' is unknown; allowed: point-to-point, periodic, arbitrary");
}

}  // namespace forcesync::diagrams
