#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "study/config_loader.h"
#include "study/loop_linearization.h"
#include "study/output_directory.h"
#include "study/run_budget.h"
#include "study/stability_boundary_search.h"

namespace forcesync::study {

/// What `forcesync linearize` is asked to do, as given.
struct LinearizationRequest {
  ConfigRequest config;
  std::string integrator;  ///< --integrator: "" or rk4 (the linearisation integrates with rk4)
  std::string about = "auto";
  double settle = 0.0;  ///< --settle [s]: 0 = the config's duration
  int max_states = 400;
  int modes = 8;  ///< how many modes are printed
  /// --boundary KEY (given, possibly empty) with its bracket --from, --to (given or not).
  std::optional<std::string> boundary;
  std::optional<double> from, to;
  double tolerance = 1e-3;
  bool linear = false;     ///< bisect linearly (default: geometrically)
  bool own_point = false;  ///< each value about its own operating point (--own-point)
  ResourceLimits limits;   ///< --max-rows, --max-steps: the run to the operating point's cost
  std::filesystem::path out;
};

/// A linearize request checked as a whole before anything runs: the config (valid, linearisable:
/// no sensor noise, at most max_states states, the run to the operating point within the budget
/// of a run of that length), the search's key and both ends of its bracket, the warnings (the
/// config's, the keys the run does not use, the --boundary key among them), and last the output
/// directory (created only when everything else holds).
struct LinearizationPlan {
  const RigDefinition* rig = nullptr;
  std::unique_ptr<diagrams::RigConfig> config;
  LinearizationOptions options;
  std::optional<BoundarySearchOptions> search;
  std::vector<std::string> warnings;
  OutputDirectory out;
};

/// Throws UsageError, one sentence naming the flag or key, the value and what is allowed:
/// --integrator other than rk4, a bad --about, --settle < 0 or a settle time over run.duration's
/// budget (RunBudget: 1e6 s, --max-rows, --max-steps), --max-states < 1, --modes < 0, --boundary
/// "" or a key that is not numeric, --from/--to without --boundary or --boundary without both, a
/// bracket CheckBoundarySearch refuses, and what CheckLinearizable refuses (sensor noise, the
/// learning law's states over --max-states).
LinearizationPlan PlanLinearization(const RigDefinition& rig, const LinearizationRequest& request);

}  // namespace forcesync::study
