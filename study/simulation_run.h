#pragma once

#include <atomic>
#include <filesystem>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "diagrams/progress_callback.h"
#include "study/config_loader.h"
#include "study/known_instabilities.h"
#include "study/live_run.h"
#include "study/output_directory.h"
#include "study/rig_definition.h"
#include "study/run_budget.h"
#include "study/run_result.h"

namespace forcesync::study {

/// One run of a rig's loop as `forcesync simulate` makes it: where its config comes from, what it
/// may cost, how strictly it is checked and where its files go.
struct SimulationRequest {
  ConfigRequest config;
  std::filesystem::path out;              ///< the output directory
  bool plots = true;                      ///< write the PNG plots
  std::vector<std::string> command_line;  ///< recorded in summary.json
  ResourceLimits limits;                  ///< --max-rows, --max-steps
  bool strict = false;                    ///< --strict: an unused key is an error, not a warning
  LiveRequest live;                       ///< --live, --set-at and the flags that go with them
};

/// A request checked as a whole, for any rig: the resolved config (validated, its cost estimated
/// and within the limits, built once), the warnings to print before the run (deprecated keys,
/// unused keys, known instabilities — one line each), and the prepared output directory.
struct SimulationPlan {
  const RigDefinition* rig = nullptr;
  ResolvedConfig resolved;
  RunBudget budget;
  std::vector<std::string> warnings;
  std::vector<KnownInstability> instabilities;
  OutputDirectory out;
  bool plots = true;
  std::vector<std::string> command_line;
  LiveRequest live;  ///< checked: the address allowed, every --set-at known and in range
};

/// Checks a config of `rig` before it runs, in this order, so that a UsageError (naming the key,
/// the value, where it was set and what is allowed) leaves nothing written: every value and the
/// config as a whole (ValidateConfig), the run's cost (RunBudget::Check), unused keys (an error
/// with `strict`), the known instabilities, the loop built once (what Validate() cannot see). Sets
/// the integrator's step limit between events from the budget. What `simulate`, `paper` and
/// `sweep` check every run with.
struct CheckedRun {
  RunBudget budget;
  std::vector<std::string> unused;
  std::vector<KnownInstability> instabilities;
};
CheckedRun CheckRun(const RigDefinition& rig, diagrams::RigConfig& config,
                    const std::map<std::string, std::string>& origin, const ResourceLimits& limits);

/// Plans `simulate`: resolves the request over the rig's defaults (its YAML file first: size,
/// kind, depth, aliases and duplicates), CheckRun, --strict, the live part (CheckLiveRequest, and
/// every --set-at against the loop's parameters: CheckSetAt), and last the output directory
/// (OutputDirectory::Prepare).
SimulationPlan PlanSimulation(const RigDefinition& rig, const SimulationRequest& request);

/// RunLoopCatching of the plan's config (with its live part): never throws; `stop` ends the run
/// at the next tick; `live_started` is given the live server's start message.
RunResult RunSimulation(const SimulationPlan& plan, const diagrams::ProgressCallback& progress = {},
                        const std::atomic<bool>* stop = nullptr,
                        const std::function<void(const std::string&)>& live_started = {});

/// What WriteSimulation wrote into the output directory.
struct SimulationOutputs {
  std::vector<std::string> files;    ///< names relative to it, summary.json included
  std::vector<std::string> removed;  ///< stale files of a previous run it removed
  std::string trajectory_error;      ///< why trajectory.csv could not be written ("" = written)
  std::string plot_error;            ///< why the plots could not be drawn ("" = drawn or off)
  nlohmann::json summary;            ///< what summary.json holds
  /// Everything was written (summary.json always is, unless this throws).
  bool complete() const { return trajectory_error.empty() && plot_error.empty(); }
};

/// Writes trajectory.csv, parameter_changes.csv (a run with --live or --set-at: every change
/// applied, "t,name,old,new"), the PNG plots (if planned) and summary.json of a finished (or
/// stopped) run, each atomically, then removes the previous run's stale files and commits
/// summary.json last. summary.json is written whatever happened to the CSV or the plots: their
/// failure is recorded in it ("trajectory": {"written", "error"}, "plots": {"requested", "written",
/// "error"}) and in the returned outputs. Throws std::runtime_error only if summary.json itself
/// cannot be written.
SimulationOutputs WriteSimulation(SimulationPlan& plan, const RunResult& result,
                                  double total_wall_time);

/// What `--json` prints: {"rig", "status", "metrics", "warnings", "files"} of a run's summary.
nlohmann::json SummaryMetricsJson(const nlohmann::json& summary);

}  // namespace forcesync::study
