#include "study/simulation_run.h"

#include <algorithm>
#include <new>

#include "analysis/json_summary.h"
#include "study/loop_run.h"
#include "study/run_output.h"
#include "study/usage_error.h"

namespace forcesync::study {

CheckedRun CheckRun(const RigDefinition& rig, diagrams::RigConfig& config,
                    const std::map<std::string, std::string>& origin,
                    const ResourceLimits& limits) {
  CheckedRun checked;
  ValidateConfig(config, origin);
  checked.budget = rig.BudgetOf(config);
  checked.budget.Check(limits, origin);
  checked.unused = UnusedKeys(config, origin);
  checked.instabilities = rig.KnownInstabilities(config);
  // The budget's bound on integrator steps between events, so that tolerances the problem cannot
  // meet end the run (integrator failure) instead of running for hours.
  config.loop.settings.max_steps =
      std::min(config.loop.settings.max_steps, checked.budget.max_steps_between_events);
  try {
    rig.BuildLoop(config);  // refuses what Validate() cannot see
  } catch (const std::bad_alloc&) {
    throw UsageError(
        "building the loop ran out of memory (the config asks for more than this machine has)");
  } catch (const UsageError&) {
    throw;
  } catch (const std::exception& e) {
    throw UsageError(config::WithOrigins(e.what(), origin));
  }
  return checked;
}

SimulationPlan PlanSimulation(const RigDefinition& rig, const SimulationRequest& request) {
  if (request.out.empty()) throw UsageError("--out DIR is required");
  SimulationPlan plan;
  plan.rig = &rig;
  plan.resolved = ResolveConfig(rig, request.config);
  const CheckedRun checked =
      CheckRun(rig, *plan.resolved.config, plan.resolved.origin, request.limits);
  plan.budget = checked.budget;
  plan.warnings = plan.resolved.warnings;
  if (request.strict && !checked.unused.empty())
    throw UsageError(checked.unused.front() + " (--strict makes an unused key an error)");
  plan.warnings.insert(plan.warnings.end(), checked.unused.begin(), checked.unused.end());
  plan.instabilities = checked.instabilities;
  for (const KnownInstability& k : plan.instabilities)
    plan.warnings.push_back(k.message + " (" + k.reference + ")");
  CheckLiveRequest(request.live);
  if (!request.live.set_at.empty()) {
    const diagrams::RigConfig& config = *plan.resolved.config;
    const diagrams::ClosedLoop loop = rig.BuildLoop(config);
    std::unique_ptr<systems::Context> context = loop.diagram->CreateDefaultContext();
    CheckSetAt(request.live.set_at, context.get(), config.loop.controller_period,
               config.EffectiveDuration());
  }
  plan.live = request.live;
  plan.out = OutputDirectory::Prepare(request.out);
  plan.plots = request.plots;
  plan.command_line = request.command_line;
  return plan;
}

RunResult RunSimulation(const SimulationPlan& plan, const diagrams::ProgressCallback& progress,
                        const std::atomic<bool>* stop,
                        const std::function<void(const std::string&)>& live_started) {
  LoopRunOptions options;
  options.progress = progress;
  options.stop = stop;
  options.live = &plan.live;
  options.live_started = live_started;
  return RunLoopCatching(*plan.rig, *plan.resolved.config, options);
}

SimulationOutputs WriteSimulation(SimulationPlan& plan, const RunResult& result,
                                  double total_wall_time) {
  SimulationOutputs o;
  OutputDirectory& dir = plan.out;
  if (result.trajectory) {
    try {
      WriteLoggerCsv(*result.trajectory, dir.path() / "trajectory.csv");
      dir.Wrote("trajectory.csv");
    } catch (const std::exception& e) {
      o.trajectory_error = e.what();
    }
  } else {
    o.trajectory_error = "nothing was logged";
  }
  if (result.live.tuned) {
    try {
      WriteParameterChangesCsv(result.live.changes, dir.path() / "parameter_changes.csv");
      dir.Wrote("parameter_changes.csv");
    } catch (const std::exception& e) {
      if (o.trajectory_error.empty()) o.trajectory_error = e.what();
    }
  }
  if (plan.plots && result.trajectory) {
    try {
      for (const std::string& png : plan.rig->WriteRunPlots(result, dir.path())) dir.Wrote(png);
    } catch (const std::exception& e) {
      o.plot_error = e.what();
    }
  }
  nlohmann::json j = RunSummaryJson(*plan.rig, result, total_wall_time, plan.command_line);
  j["warnings"] = plan.warnings;
  nlohmann::json instabilities = nlohmann::json::array();
  for (const KnownInstability& k : plan.instabilities) instabilities.push_back(k.ToJson());
  j["known_instabilities"] = instabilities;
  j["estimate"] = {{"rows", plan.budget.rows},
                   {"memory_bytes", plan.budget.memory_bytes},
                   {"csv_bytes_at_most", plan.budget.csv_bytes},
                   {"simulator_steps", std::max(plan.budget.ticks, plan.budget.integrator_steps)}};
  j["trajectory"] = {{"written", o.trajectory_error.empty()}, {"error", o.trajectory_error}};
  j["plots"] = {{"requested", plan.plots},
                {"written", plan.plots && o.plot_error.empty()},
                {"error", o.plot_error}};
  dir.Wrote("summary.json");
  // Stale files go before the new summary is committed: a summary never lists a file that is
  // not this run's, and a previous run's files are never left unlisted.
  o.removed = dir.RemoveStale();
  j["files"] = dir.written();
  j["removed_stale_files"] = o.removed;
  analysis::JsonSummary::WriteTo(j, dir.path() / "summary.json");
  o.files = dir.written();
  o.summary = std::move(j);
  return o;
}

nlohmann::json SummaryMetricsJson(const nlohmann::json& summary) {
  nlohmann::json j = nlohmann::json::object();
  for (const char* key : {"rig", "scenario", "controller", "duration", "status", "metrics",
                          "warnings", "known_instabilities", "plots", "files"})
    if (summary.contains(key)) j[key] = summary[key];
  return j;
}

}  // namespace forcesync::study
