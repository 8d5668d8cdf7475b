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
  // The operating point of the bracket's stable end (own-point search): where a value whose own
  // run does not settle is linearised.
  Eigen::VectorXd stable_point = reference.map.x0;
  double stable_point_value = 0.0;
  auto evaluate = [&](double value) {
    const std::unique_ptr<diagrams::RigConfig> c = config_at(value);
    std::string about = search.own_operating_point ? "own" : "base";
    LoopLinearization l = search.own_operating_point
                              ? LinearizeLoopOrAt(rig, *c, linearization, stable_point)
                              : LinearizeLoop(rig, *c, linearization, &reference.map.x0);
    if (!l.at_fixed_point && search.settle_off_fixed_point) {
      try {
        // Base-point search: the value's own operating point; own-point search: the stable
        // end's, on the branch of equilibria.
        LoopLinearization other = search.own_operating_point
                                      ? LinearizeLoop(rig, *c, linearization, &stable_point)
                                      : LinearizeLoop(rig, *c, linearization);
        if (other.at_fixed_point || !search.own_operating_point) {
          l = std::move(other);
          about = search.own_operating_point ? "continuation" : "own";
        }
      } catch (const std::runtime_error&) {
        // It diverged on the way: keep the linearisation about the reference point.
      }
    }
    BoundaryStep step{value,      l.modes.transversal_radius,
                      l.stable(), l.at_fixed_point,
                      about,      about == "continuation" ? stable_point_value : 0.0};
    if (step.stable && about == "own") {
      stable_point = l.map.x0;
      stable_point_value = value;
    }
    result.steps.push_back(step);
    return step;
  };
  BoundaryStep lo = evaluate(search.low), hi = evaluate(search.high);
  // An unstable value judged about an older stable point than the stable end's own: judged again
  // about the stable end's (own-point search), so that both ends of the final bracket are about
  // the same point of the branch. If it is stable there, the far end of the bracket is judged
  // there too, and the bracket starts again from the stable end.
  auto rejudge_unstable_end = [&](BoundaryStep& stable, BoundaryStep& unstable,
                                  double far_end) -> bool {
    if (!search.own_operating_point || unstable.about != "continuation" || stable.about != "own" ||
        unstable.about_value == stable.value)
      return true;
    BoundaryStep again = evaluate(unstable.value);
    if (!again.stable) {
      unstable = again;
      return true;
    }
    stable = again;
    unstable = evaluate(far_end);
    return !unstable.stable;
  };
  if (lo.stable != hi.stable) {
    const bool ok = lo.stable ? rejudge_unstable_end(lo, hi, search.high)
                              : rejudge_unstable_end(hi, lo, search.low);
    if (!ok) hi.stable = lo.stable;  // stable at both ends about the branch
  }
  if (lo.stable == hi.stable) {
    result.note = std::string("the loop is ") + (lo.stable ? "stable" : "unstable") +
                  " at both ends of the bracket: widen it";
    return result;
  }
  result.found = true;
  result.stable_below = lo.stable;
  const double far_end = lo.stable ? search.high : search.low;
  for (int i = 0; i < search.max_iterations; ++i) {
    const double width = search.log ? hi.value / lo.value - 1.0
                                    : (hi.value - lo.value) / std::max(std::abs(hi.value), 1e-300);
    if (width < search.relative_tolerance) break;
    const double mid = search.log ? std::sqrt(lo.value * hi.value) : 0.5 * (lo.value + hi.value);
    const BoundaryStep m = evaluate(mid);
    (m.stable == lo.stable ? lo : hi) = m;
    if (m.stable && m.about == "own") {
      BoundaryStep& stable = lo.stable ? lo : hi;
      BoundaryStep& unstable = lo.stable ? hi : lo;
      if (!rejudge_unstable_end(stable, unstable, far_end)) {
        result.found = false;
        result.note =
            "the loop is stable at both ends of the bracket about the branch of equilibria "
            "continued from " +
            NumberText(stable.value) + ": widen it";
        return result;
      }
    }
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
                     {"at_fixed_point", s.at_fixed_point},
                     {"about", s.about},
                     {"about_value", s.about_value}});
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
