#include "apps/forcesync/simulate_command.h"

#include <chrono>
#include <filesystem>
#include <iostream>

#include "analysis/json_summary.h"
#include "apps/forcesync/cli_common.h"
#include "apps/forcesync/keys_command.h"
#include "apps/forcesync/progress.h"
#include "apps/forcesync/run_config.h"
#include "apps/forcesync/run_output.h"
#include "diagrams/paper_case.h"
#include "diagrams/paper_loop.h"

namespace forcesync::cli {
namespace {

namespace fs = std::filesystem;

ResolvedConfig Resolve(const SimulateOptions& o) {
  ConfigRequest request;
  request.config_file = o.config_file;
  if (!o.scenario.empty()) request.flags.push_back({"--scenario", "scenario", o.scenario});
  if (!o.controller.empty()) request.flags.push_back({"--controller", "controller", o.controller});
  if (!o.plant.empty()) request.flags.push_back({"--plant", "arm.backend", PlantBackend(o.plant)});
  if (!o.integrator.empty()) request.flags.push_back({"--integrator", "integrator", o.integrator});
  if (!o.duration.empty()) request.flags.push_back({"--duration", "duration", o.duration});
  request.sets = o.sets;
  ResolvedConfig resolved = ResolveConfig(request);
  ValidateConfig(resolved.config, resolved.origin);
  try {
    diagrams::BuildPaperLoop(resolved.config);  // refuses what Validate() cannot see
  } catch (const std::exception& e) {
    throw UsageError(e.what());
  }
  return resolved;
}

}  // namespace

int RunSimulate(const SimulateOptions& o) {
  if (o.list_keys) {
    PrintKeys(std::cout, KeysFormat::kText);
    return kExitOk;
  }
  const auto start = std::chrono::steady_clock::now();
  ResolvedConfig resolved;
  fs::path out;
  try {
    if (o.out.empty()) throw UsageError("simulate: --out DIR is required");
    resolved = Resolve(o);
    out = o.out;
    PrepareOutputDirectory(out);
  } catch (const UsageError& e) {
    PrintError(e.what());
    return kExitUsage;
  }
  const diagrams::PaperLoopConfig& config = resolved.config;
  Progress progress(o.quiet);
  progress.Info(Printf("simulate: %s, %g s, arm %s, integrator %s", RunLabel(config).c_str(),
                       config.EffectiveDuration(),
                       std::string(plants::ToString(config.arm.backend)).c_str(),
                       std::string(systems::IntegratorKindName(config.integrator)).c_str()));
  diagrams::PaperCaseResult result;
  try {
    result = diagrams::RunPaperCase(config, progress.Callback("simulate: "));
  } catch (const std::exception& e) {
    progress.EndLine();
    PrintError(std::string("simulate: the run could not be carried out: ") + e.what());
    return kExitRunFailed;
  }
  progress.EndLine();
  try {
    WriteTrajectoryCsv(result, out / "trajectory.csv");
    std::vector<std::string> plots;
    if (!o.no_plots) plots = WriteRunPlots(result, out);
    const double total =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    nlohmann::json summary = RunSummaryJson(result, total, o.command_line);
    summary["files"] = nlohmann::json::array({"trajectory.csv", "summary.json"});
    for (const auto& p : plots) summary["files"].push_back(p);
    analysis::JsonSummary::WriteTo(summary, out / "summary.json");
  } catch (const std::exception& e) {
    PrintError(std::string("simulate: writing the results failed: ") + e.what());
    return kExitRunFailed;
  }
  if (!result.status.ok()) {
    PrintError(Printf("simulate: the run stopped early at t = %g s (%s): ", result.status.time,
                      std::string(OutcomeName(result.status.outcome)).c_str()) +
               result.status.message + "; wrote what was logged to '" + out.string() + "'");
    return kExitRunFailed;
  }
  const auto& f = result.force;
  progress.Info(Printf(
      "simulate: f(0) = %.4g N, f(end) = %.4g N, RMS %.4g N, peak %.4g N, "
      "settling (|f| < 0.1 N) %s; wall %.3g s (%.3g x real time)",
      f.initial_value, f.final_value, f.rms, f.peak_abs,
      f.settles ? Printf("%.4g s", f.time_below).c_str() : "never", result.stats.wall_time,
      result.stats.wall_time > 0 ? config.EffectiveDuration() / result.stats.wall_time : 0.0));
  progress.Info("simulate: wrote " + out.string() + "/{trajectory.csv,summary.json" +
                (o.no_plots ? "" : ",*.png") + "}");
  return kExitOk;
}

}  // namespace forcesync::cli
