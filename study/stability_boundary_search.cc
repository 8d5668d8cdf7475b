#include "study/stability_boundary_search.h"

#include <cmath>

#include "study/run_output.h"
#include "study/sweep_row.h"
#include "study/usage_error.h"

namespace forcesync::study {

namespace {

std::unique_ptr<diagrams::RigConfig> ConfigAt(const diagrams::RigConfig& base,
                                              const BoundarySearchOptions& search, double value) {
  std::unique_ptr<diagrams::RigConfig> c = base.Clone();
  try {
    c->SetValue(search.key, NumberText(value));
  } catch (const std::exception& e) {
    throw UsageError(e.what());
  }
  return c;
}

/// `config` about its own operating point, or about `fallback` if its run fails on the way there.
LoopLinearization LinearizeLoopOrAt(const RigDefinition& rig, const diagrams::RigConfig& config,
                                    const LinearizationOptions& options,
                                    const Eigen::VectorXd& fallback) {
  try {
    return LinearizeLoop(rig, config, options);
  } catch (const std::runtime_error&) {
    return LinearizeLoop(rig, config, options, &fallback);
  }
}

}  // namespace

void CheckBoundarySearch(const RigDefinition& rig, const diagrams::RigConfig& base,
                         const LinearizationOptions& linearization,
                         const BoundarySearchOptions& search) {
  if (!(search.low < search.high) || !std::isfinite(search.low) || !std::isfinite(search.high))
    throw UsageError(
        Printf("the bracket [%g, %g] needs finite low < high", search.low, search.high));
  if (search.log && !(search.low > 0))
    throw UsageError(
        Printf("a log bisection needs low > 0 (got %g; --linear bisects linearly)", search.low));
  if (!(search.relative_tolerance > 0 && search.relative_tolerance < 1) ||
      search.max_iterations < 1)
    throw UsageError(
        Printf("the bisection needs a tolerance in (0, 1) (got %g) and at least one "
               "iteration",
               search.relative_tolerance));
  // Both ends as configs of their own: a value the key refuses, or a config that is not valid or
  // not linearisable with it, is named here, before anything runs.
  for (const auto& [end, value] : {std::pair{"low", search.low}, std::pair{"high", search.high}}) {
    try {
      CheckLinearizable(rig, *ConfigAt(base, search, value), linearization);
    } catch (const UsageError& e) {
      throw UsageError(Printf("the bracket's %s end, %s = %g: ", end, search.key.c_str(), value) +
                       e.what());
    }
  }
}

BoundarySearchResult FindStabilityBoundary(const RigDefinition& rig,
                                           const diagrams::RigConfig& base,
                                           const LinearizationOptions& linearization,
                                           const BoundarySearchOptions& search,
                                           const Eigen::VectorXd* operating_state) {
  CheckBoundarySearch(rig, base, linearization, search);
  auto config_at = [&](double value) { return ConfigAt(base, search, value); };

  BoundarySearchResult result;
  result.key = search.key;
  const LoopLinearization reference = LinearizeLoop(rig, base, linearization, operating_state);
  auto evaluate = [&](double value) {
    const std::unique_ptr<diagrams::RigConfig> c = config_at(value);
    LoopLinearization l = search.own_operating_point
                              ? LinearizeLoopOrAt(rig, *c, linearization, reference.map.x0)
                              : LinearizeLoop(rig, *c, linearization, &reference.map.x0);
    if (!l.at_fixed_point && search.settle_off_fixed_point) {
      try {
        l = LinearizeLoop(rig, *c, linearization);  // the value's own operating point
      } catch (const std::runtime_error&) {
        // It diverged on the way: keep the linearisation about the reference point.
      }
    }
    BoundaryStep step{value, l.modes.transversal_radius, l.stable(), l.at_fixed_point};
    result.steps.push_back(step);
    return step;
  };
  BoundaryStep lo = evaluate(search.low), hi = evaluate(search.high);
  if (lo.stable == hi.stable) {
    result.note = std::string("the loop is ") + (lo.stable ? "stable" : "unstable") +
                  " at both ends of the bracket: widen it";
    return result;
  }
  result.found = true;
  result.stable_below = lo.stable;
  for (int i = 0; i < search.max_iterations; ++i) {
    const double width = search.log ? hi.value / lo.value - 1.0
                                    : (hi.value - lo.value) / std::max(std::abs(hi.value), 1e-300);
    if (width < search.relative_tolerance) break;
    const double mid = search.log ? std::sqrt(lo.value * hi.value) : 0.5 * (lo.value + hi.value);
    const BoundaryStep m = evaluate(mid);
    (m.stable == lo.stable ? lo : hi) = m;
  }
  result.stable_value = lo.stable ? lo.value : hi.value;
  result.unstable_value = lo.stable ? hi.value : lo.value;
  result.boundary = search.log ? std::sqrt(lo.value * hi.value) : 0.5 * (lo.value + hi.value);
  // Near |λ| = 1 a loop that has not settled is no evidence of a boundary: its slow modes are
  // the settling's.
  if (!lo.at_fixed_point || !hi.at_fixed_point)
    result.note =
        "the final bracket's linearisations are not at a fixed point of the map (the run had "
        "not settled there): the crossing may be the slow settling's, not an instability; "
        "lengthen --settle, or check it with a sweep";
  return result;
}

nlohmann::json BoundarySearchJson(const BoundarySearchResult& r) {
  nlohmann::json steps = nlohmann::json::array();
  for (const BoundaryStep& s : r.steps)
    steps.push_back({{"value", s.value},
                     {"transversal_radius", s.transversal_radius},
                     {"stable", s.stable},
                     {"at_fixed_point", s.at_fixed_point}});
  nlohmann::json j = {{"key", r.key}, {"found", r.found}, {"steps", steps}, {"note", r.note}};
  if (r.found) {
    j["boundary"] = r.boundary;
    j["stable_value"] = r.stable_value;
    j["unstable_value"] = r.unstable_value;
    j["stable_below"] = r.stable_below;
  }
  return j;
}

}  // namespace forcesync::study
