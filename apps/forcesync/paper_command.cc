#include "apps/forcesync/paper_command.h"

#include <chrono>
#include <filesystem>

#include "analysis/json_summary.h"
#include "apps/forcesync/cli_common.h"
#include "apps/forcesync/paper_study.h"
#include "apps/forcesync/progress.h"
#include "apps/forcesync/run_config.h"
#include "apps/forcesync/run_output.h"
#include "diagrams/paper_loop.h"

namespace forcesync::cli {
namespace {

namespace fs = std::filesystem;
using diagrams::Controller;
using diagrams::Scenario;

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

/// The six configs of the study over `base`; validated and built once, so that a bad value is a
/// usage error before anything runs.
std::vector<StudyRun> PlanRuns(const ResolvedConfig& base) {
  const std::pair<Scenario, Controller> cases[] = {
      {Scenario::kPointToPoint, Controller::kImpedance},
      {Scenario::kPointToPoint, Controller::kAdaptive},
      {Scenario::kPeriodic, Controller::kImpedance},
      {Scenario::kPeriodic, Controller::kLearning},
      {Scenario::kArbitrary, Controller::kImpedance},
      {Scenario::kArbitrary, Controller::kNn}};
  std::vector<StudyRun> runs;
  for (const auto& [scenario, controller] : cases) {
    StudyRun run;
    run.config = base.config;
    run.config.scenario = scenario;
    run.config.controller = controller;
    run.name = std::string(diagrams::ToString(scenario)) + "-" +
               std::string(diagrams::ToString(controller));
    ValidateConfig(run.config, base.origin);
    try {
      diagrams::BuildPaperLoop(run.config);
    } catch (const std::exception& e) {
      throw UsageError(run.name + ": " + e.what());
    }
    runs.push_back(std::move(run));
  }
  return runs;
}

}  // namespace

int RunPaper(const PaperOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  Study study;
  fs::path out;
  std::vector<std::string> changed;
  try {
    if (o.out.empty()) throw UsageError("paper: --out DIR is required");
    ConfigRequest request;
    request.config_file = o.config_file;
    if (!o.plant.empty())
      request.flags.push_back({"--plant", "arm.backend", PlantBackend(o.plant)});
    if (!o.integrator.empty())
      request.flags.push_back({"--integrator", "integrator", o.integrator});
    request.sets = o.sets;
    request.forbidden_keys = {"scenario", "controller"};
    request.forbidden_reason = "paper runs every scenario with both of its controllers";
    const ResolvedConfig base = ResolveConfig(request);
    changed = ChangedKeys(base.config);
    study.runs = PlanRuns(base);
    out = o.out;
    PrepareOutputDirectory(out);
  } catch (const UsageError& e) {
    PrintError(e.what());
    return kExitUsage;
  }

  Progress progress(o.quiet);
  progress.Info("paper: " + std::to_string(study.runs.size()) + " runs into " + out.string() +
                (changed.empty() ? "" : " (changed keys:" + [&] {
                  std::string s;
                  for (const auto& c : changed) s += " " + c;
                  return s;
                }() + ")"));
  const int n = static_cast<int>(study.runs.size());
  bool all_ok = true;
  for (int i = 0; i < n; ++i) {
    StudyRun& run = study.runs[i];
    const std::string prefix =
        Printf("paper: [%d/%d] %s: ", i + 1, n, RunLabel(run.config).c_str());
    const auto run_start = std::chrono::steady_clock::now();
    try {
      run.result = diagrams::RunPaperCase(run.config, progress.Callback(prefix));
      run.ran = true;
    } catch (const std::exception& e) {
      run.error = e.what();
    }
    run.total_wall_time = Seconds(run_start);
    progress.EndLine();
    if (!run.ran) {
      all_ok = false;
      PrintError(prefix + "the run could not be carried out: " + run.error);
      continue;
    }
    const auto& r = run.result;
    if (!r.status.ok()) {
      all_ok = false;
      PrintError(prefix +
                 Printf("stopped early at t = %g s (%s): ", r.status.time,
                        std::string(OutcomeName(r.status.outcome)).c_str()) +
                 r.status.message);
    } else {
      progress.Info(prefix + Printf("done, %.3g s wall; f(end) = %.4g N, RMS %.4g N, peak %.4g N",
                                    run.total_wall_time, r.force.final_value, r.force.rms,
                                    r.force.peak_abs));
    }
  }

  try {
    for (const StudyRun& run : study.runs) {
      if (!run.ran) continue;
      const fs::path dir = out / run.name;
      fs::create_directories(dir);
      WriteTrajectoryCsv(run.result, dir / "trajectory.csv");
      nlohmann::json summary = RunSummaryJson(run.result, run.total_wall_time, o.command_line);
      summary["files"] = nlohmann::json::array({"trajectory.csv", "summary.json"});
      analysis::JsonSummary::WriteTo(summary, dir / "summary.json");
    }
    progress.Info("paper: drawing the figures");
    const fs::path figures_dir = out / "figures";
    fs::create_directories(figures_dir);
    const std::vector<StudyFigure> figures = WriteStudyFigures(study, figures_dir);
    const std::vector<BoundCheck> checks = EvaluateBounds(study);
    ReportContext context{o.command_line, changed, Seconds(start)};
    WriteStudyReport(study, checks, figures, context, out);
    analysis::JsonSummary::WriteTo(StudySummaryJson(study, checks, context), out / "summary.json");

    int failed = 0;
    std::string failed_names;
    for (const BoundCheck& c : checks)
      if (!c.pass) {
        ++failed;
        failed_names += (failed_names.empty() ? "" : "; ") + c.name;
      }
    const std::string report = (out / "report.md").string();
    if (failed == 0) {
      progress.Info(Printf("paper: all %zu acceptance bounds hold; %.1f s wall; report: %s",
                           checks.size(), Seconds(start), report.c_str()));
    } else {
      // Printed even with --quiet: the study did not reproduce.
      std::fprintf(stderr, "forcesync: warning: %d of %zu acceptance bounds fail: %s; report: %s\n",
                   failed, checks.size(), failed_names.c_str(), report.c_str());
    }
  } catch (const std::exception& e) {
    PrintError(std::string("paper: writing the results failed: ") + e.what());
    return kExitRunFailed;
  }
  return all_ok ? kExitOk : kExitRunFailed;
}

}  // namespace forcesync::cli
