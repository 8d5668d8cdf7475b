#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "study/loop_linearization.h"

namespace forcesync::study {

/// Settings of FindStabilityBoundary.
struct BoundarySearchOptions {
  std::string key;  ///< a numeric config key: shaper.omega, the controller period, adaptive.gamma,
                    ///< inner.K1, …
  double low = 0.0, high = 0.0;  ///< the bracket, low < high
  /// Bisect in log(value) (geometric midpoints; for positive parameters, the default) or linearly.
  bool log = true;
  /// Stop when high/low − 1 (log) or (high − low)/|high| (linear) is below this.
  double relative_tolerance = 1e-3;
  int max_iterations = 80;
  /// Linearise each value about the operating point its own run reaches (`linearize
  /// --own-point`), not about the base config's. The default (false) asks how far the base's
  /// operating point is from instability, and lets an unstable value be linearised where its run
  /// would not settle; it assumes the point does not depend on the key. That fails where the loop
  /// has a set of equilibria along which its stability varies: with a boundary layer
  /// (robust.boundary_layer) the rest position's gain on f at rest is (k̂1 |x| + k̂2 |ẋ|)/φ, and
  /// where k̂1, k̂2 end depends on the gains (docs/stability_analysis.md, "Linearisation
  /// against the sweep"). A value whose own run does not reach a fixed point (it diverged, or
  /// ended in a limit cycle or at the drive's current limit, where a linearisation sees a zero
  /// gain and calls it stable) is linearised about the operating point of the bracket's stable
  /// end instead — a continuation along the branch of equilibria, which at f = 0 is a fixed
  /// point for every value of a gain — so that the search finds where that branch loses
  /// stability, not where the runs from the scenario's start stop reaching it.
  bool own_operating_point = false;
  /// Where a value's linearisation (about the reference point) is not at a fixed point, search
  /// the value's own operating point by running it (the default). Off, every value is linearised
  /// about the reference point only: one run in all, for a search that must take seconds (the
  /// hardware run's predicted margin, study::PredictStabilityMargin).
  bool settle_off_fixed_point = true;
};

/// One linearisation of the search.
struct BoundaryStep {
  double value = 0.0;
  double transversal_radius = 0.0;
  bool stable = false;
  bool at_fixed_point = false;
  /// The operating point it was linearised about: "base" (the base config's), "own" (its own
  /// run's end) or "continuation" (the bracket's stable end's, its own run not at a fixed point).
  std::string about;
  /// For "continuation": the value whose run's end it was linearised about.
  double about_value = 0.0;
};

/// The predicted edge of stability along one parameter: where the transversal spectral radius of
/// the linearised loop crosses 1 inside [low, high].
struct BoundarySearchResult {
  std::string key;
  bool found = false;        ///< the bracket's ends differ in stability
  bool stable_below = true;  ///< stable at `low` (then `boundary` is the largest stable value)
  double stable_value = 0.0, unstable_value = 0.0;  ///< the final bracket
  double boundary = 0.0;                            ///< its midpoint
  std::vector<BoundaryStep> steps;
  std::string note;
};

/// Linearises `base` once to find the operating point (which must therefore be stable: it is
/// found by running the loop), then linearises the loop with `key` set to each value the
/// bisection visits about that same operating point (when the point is no longer within the
/// fixed-point tolerance at a value, the value's own operating point is searched by running
/// it). Throws UsageError for a bad key, bracket or tolerance, and what LinearizeLoop throws.
/// The refusals of FindStabilityBoundary that need no run: a bracket that is not finite low <
/// high (low > 0 for a log bisection), a tolerance outside (0, 1), and either end a value the key
/// refuses or a config that CheckLinearizable refuses. Throws UsageError.
void CheckBoundarySearch(const RigDefinition& rig, const diagrams::RigConfig& base,
                         const LinearizationOptions& linearization,
                         const BoundarySearchOptions& search);

/// With `operating_state` (an earlier linearisation's map.x0 of a loop with the same state
/// layout), the reference point is that state instead of the end of base's own run.
BoundarySearchResult FindStabilityBoundary(const RigDefinition& rig,
                                           const diagrams::RigConfig& base,
                                           const LinearizationOptions& linearization,
                                           const BoundarySearchOptions& search,
                                           const Eigen::VectorXd* operating_state = nullptr);

nlohmann::json BoundarySearchJson(const BoundarySearchResult& result);

}  // namespace forcesync::study
