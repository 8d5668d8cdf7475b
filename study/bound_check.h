#pragma once

#include <cstdio>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace forcesync::study {

/// One acceptance bound of a study (docs/equations.md §8, docs/controller_recipe.md §8,
/// docs/wrist_experiment.md), evaluated on the runs: a failed or missing run fails its bounds.
struct BoundCheck {
  std::string name;
  std::string bound;
  std::string measured;
  bool pass = false;
  /// Not evaluated: a run it needs was left out by --cases (measured says so). Not a failure.
  bool skipped = false;
};

/// The `error` of a study run that --cases left out.
inline constexpr const char* kNotInCases = "not in --cases";

/// The check `name` over `runs` (a study's run type: name, ran, error, result.status): skipped if
/// one of them was left out by --cases, failed with the reason if one is missing, could not run or
/// stopped early, and otherwise judged by `judge` (which fills measured and pass).
template <class Run>
BoundCheck JudgeOverRuns(std::string name, std::string bound, const std::vector<const Run*>& runs,
                         const std::function<void(BoundCheck&)>& judge) {
  BoundCheck c{std::move(name), std::move(bound), "", false};
  std::string bad, omitted;
  for (const Run* r : runs) {
    if (r != nullptr && !r->ran && r->error == kNotInCases) {
      omitted += (omitted.empty() ? "" : ", ") + r->name;
      continue;
    }
    std::string why;
    if (r == nullptr) {
      why = "run missing";
    } else if (!r->ran) {
      why = r->name + " could not run";
    } else if (!r->result.status.ok()) {
      char t[32];
      std::snprintf(t, sizeof t, "%.4g", r->result.status.time);
      why = r->name + " stopped at t = " + t + " s";
    }
    if (!why.empty()) bad += (bad.empty() ? "" : "; ") + why;
  }
  if (!omitted.empty()) {
    c.skipped = true;
    c.measured = "skipped: " + omitted + " not in --cases";
  } else if (bad.empty()) {
    judge(c);
  } else {
    c.measured = bad;
  }
  return c;
}

/// A study's bounds as they are judged: `add(name, bound, runs, judge)` appends JudgeOverRuns of
/// them to `checks`.
template <class Run>
struct BoundCollector {
  std::vector<BoundCheck> checks;
  void operator()(std::string name, std::string bound, const std::vector<const Run*>& runs,
                  const std::function<void(BoundCheck&)>& judge) {
    checks.push_back(JudgeOverRuns(std::move(name), std::move(bound), runs, judge));
  }
};

}  // namespace forcesync::study
