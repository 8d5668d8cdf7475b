#pragma once

#include <string_view>

namespace forcesync::diagrams {

/// The three cases of the paper's study, in simulation (Section 5.1, the arm) and in the experiment
/// (Section 5.2, the wrist); each rig says what its intention does in each.
enum class Scenario {
  kPointToPoint,  ///< the intention moves to a target and stays (the arm: x_h = 0.25 m, 15 s)
  kPeriodic,      ///< the intention repeats with a known period T (the arm: 0.2 + 0.1 sin(πt/2))
  kArbitrary,     ///< one period of the same curve: non-periodic for the controller
};

std::string_view ToString(Scenario s);
/// Parses "point-to-point|periodic|arbitrary"; throws std::invalid_argument naming the value and
/// the allowed ones.
Scenario ParseScenario(std::string_view name);

}  // namespace forcesync::diagrams
