#include "apps/forcesync/paper_command.h"

#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>

#include "apps/forcesync/cli_common.h"
#include "apps/forcesync/progress.h"
#include "study/config_loader.h"
#include "study/rig_definition.h"
#include "study/rig_study.h"
#include "study/run_output.h"
#include "study/stop_signal.h"

namespace forcesync::cli {
namespace {

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

std::string Prefix(int index, int count, const std::string& name) {
  return study::Printf("paper: [%d/%d] %s: ", index + 1, count, name.c_str());
}

study::ConfigRequest Request(const PaperOptions& o) {
  study::ConfigRequest request;
  request.config_file = o.config_file;
  if (!o.plant.empty()) request.flags.push_back({"--plant", "arm.backend", o.plant});
  if (!o.integrator.empty())
    request.flags.push_back({"--integrator", "integrator.method", o.integrator});
  request.sets = o.sets;
  request.forbidden_keys = {"run.scenario", "run.controller"};
  request.forbidden_reason = "paper runs every scenario with the controllers it compares";
  return request;
}

study::StudyOptions Options(const PaperOptions& o) {
  study::StudyOptions options;
  for (const std::string& list : o.cases)
    for (std::string& name : study::StudyOptions::ParseCases(list))
      options.cases.push_back(std::move(name));
  options.limits.max_rows = o.checks.max_rows;
  options.limits.max_steps = o.checks.max_steps;
  options.strict = o.checks.strict;
  return options;
}

/// The exit status of a study, after its last lines: 128 + the signal if one stopped it, 1 if a
/// run did not complete or the figures could not be drawn, else 0 (failed bounds included).
int Finish(const PaperOptions& o, const study::StopSignal& stop, bool all_ok,
           const study::StudyOutputs& outputs) {
  if (o.checks.json) {
    nlohmann::json j = nlohmann::json::object();
    for (const char* key : {"rig", "runs", "acceptance", "all_runs_completed", "all_bounds_pass",
                            "warnings", "plots", "files"})
      if (outputs.summary.contains(key)) j[key] = outputs.summary[key];
    std::cout << j.dump(2) << std::endl;
  }
  const std::string report = o.out + "/report.md";
  if (outputs.failed_checks > 0) {
    std::string names;
    for (const study::BoundCheck& c : outputs.checks)
      if (!c.pass && !c.skipped) names += (names.empty() ? "" : "; ") + c.name;
    // Printed even with --quiet: the study did not reproduce.
    std::fprintf(stderr, "forcesync: warning: %d of %zu acceptance bounds fail: %s; report: %s\n",
                 outputs.failed_checks, outputs.checks.size(), names.c_str(), report.c_str());
  }
  if (stop.requested()) {
    PrintError(study::Printf("paper: interrupted by signal %d; wrote what the runs logged, the "
                             "report and summary.json to '",
                             stop.signal_number()) +
               o.out + "'");
    return stop.ExitStatus();
  }
  if (!outputs.plot_error.empty()) {
    PrintError("paper: the figures could not be drawn: " + outputs.plot_error +
               "; report.md and summary.json record it (--no-plots skips the figures)");
    return kExitRunFailed;
  }
  if (!all_ok) {
    PrintError("paper: not every run completed (see report.md: " + report + ")");
    return kExitRunFailed;
  }
  return kExitOk;
}

void OnFinished(Progress& progress, int i, int n, const study::StudyRun& run,
                const std::string& done) {
  progress.EndLine();
  const std::string prefix = Prefix(i, n, run.name);
  if (!run.ran) {
    PrintError(prefix + "the run could not be carried out: " + run.error);
    return;
  }
  const auto& s = run.result.status;
  if (!s.ok()) {
    PrintError(prefix +
               study::Printf("stopped early at t = %g s (%s): ", s.time,
                             std::string(study::OutcomeName(s.outcome)).c_str()) +
               s.message);
    return;
  }
  progress.Info(prefix + done);
}

}  // namespace

Command AddPaperCommand(CLI::App& app) {
  auto paper = std::make_shared<PaperOptions>();
  Command c;
  c.app = app.add_subcommand(
      "paper",
      "Reproduce the study: every case with both methods, DIR/<scenario>-<controller>/, "
      "DIR/figures/*.png, DIR/report.md and DIR/summary.json");
  c.app->add_option("--rig", paper->rig, RigFlagHelp())->type_name("NAME");
  AddCommonRunFlags(c.app, &paper->plant, &paper->integrator, &paper->config_file, &paper->sets,
                    &paper->out, &paper->quiet);
  AddRunCheckFlags(c.app, &paper->checks);
  c.app
      ->add_option("--cases", paper->cases,
                   "Only these cases (comma-separated; repeatable): a scenario (point-to-point, "
                   "periodic, arbitrary: both of its runs) or a run name (periodic-learning, …); "
                   "the bounds of the others are skipped")
      ->type_name("LIST")
      ->allow_extra_args(false);
  c.app
      ->add_option("--jobs", paper->jobs,
                   "Runs in parallel (each builds its own diagram; the results and the report "
                   "are the same whatever N); default 1")
      ->type_name("N")
      ->check(CLI::Range(1, 64));
  c.app->add_flag("--no-plots", paper->no_plots, "Draw no figures (no gnuplot needed)");
  c.app->footer(
      "The runs of the rig's study (the arm's: point-to-point impedance vs adaptive (15 s), "
      "periodic impedance vs learning (20 s), arbitrary impedance vs nn (4 s)). --config and "
      "--set apply to every run (the keys "
      "run.scenario and run.controller are refused); defaults < --config < --plant/--integrator "
      "< --set. Exit status 0 when every run completed, even if an acceptance bound fails (the "
      "report and a warning on stderr say so); 1 a run did not complete or the figures could "
      "not be drawn; 2 a usage error; 130/143 interrupted by SIGINT/SIGTERM.");
  c.run = [paper](const std::vector<std::string>& command_line) {
    paper->command_line = command_line;
    return RunPaper(*paper);
  };
  return c;
}

int RunPaper(const PaperOptions& o) {
  study::StopSignal stop;  // before anything can be written
  const auto start = std::chrono::steady_clock::now();
  const study::RigDefinition* rig = nullptr;
  study::Study plan;
  std::vector<std::string> changed;
  study::OutputDirectory dir;
  try {
    rig = &study::RigRegistry::Global().Get(o.rig);
    if (o.out.empty()) throw study::UsageError("paper: --out DIR is required");
    const study::ResolvedConfig base = study::ResolveConfig(*rig, Request(o));
    changed = base.config->ChangedKeys();
    plan = study::PlanStudy(*rig, base, Options(o));
    dir = study::OutputDirectory::Prepare(o.out);
  } catch (const study::UsageError& e) {
    PrintError(std::string(e.what()).rfind("paper:", 0) == 0 ? e.what()
                                                             : "paper: " + std::string(e.what()));
    return kExitUsage;
  }
  PrintWarnings(plan.warnings);
  Progress progress(o.quiet);
  std::string changed_text;
  for (const auto& c : changed) changed_text += " " + c;
  progress.Info("paper: " + std::string(rig->name()) + ", " + std::to_string(plan.runs.size()) +
                " runs into " + o.out +
                (o.jobs > 1 ? ", " + std::to_string(o.jobs) + " at a time" : "") +
                (changed.empty() ? "" : " (changed keys:" + changed_text + ")"));
  study::StudyCallbacks callbacks;
  callbacks.progress = [&](int i, int n, const study::StudyRun& run) {
    return progress.Callback(Prefix(i, n, run.name));
  };
  const std::string unit = plan.runs.empty() ? "N" : plan.runs.front().config->units().force;
  callbacks.finished = [&](int i, int n, const study::StudyRun& run) {
    const auto& f = run.result.force;
    OnFinished(progress, i, n, run,
               study::Printf("done, %.3g s wall; f(end) = %.4g %s, RMS %.4g %s, peak %.4g %s",
                             run.total_wall_time, f.final_value, unit.c_str(), f.rms, unit.c_str(),
                             f.peak_abs, unit.c_str()));
  };
  const bool all_ok = study::RunStudy(&plan, callbacks, o.jobs, stop.flag());

  study::StudyOutputs outputs;
  try {
    progress.Info(o.no_plots ? "paper: writing the runs and the report"
                             : "paper: writing the runs, the figures and the report");
    const study::ReportContext context{o.command_line, changed, Seconds(start), o.jobs, ""};
    outputs = study::WriteStudy(plan, dir, context, !o.no_plots);
  } catch (const std::exception& e) {
    PrintError(std::string("paper: writing the results failed: ") + e.what());
    return kExitRunFailed;
  }
  if (outputs.failed_checks == 0) {
    int judged = 0;
    for (const study::BoundCheck& c : outputs.checks) judged += c.skipped ? 0 : 1;
    progress.Info(study::Printf("paper: all %d acceptance bounds hold; %.1f s wall; report: %s",
                                judged, Seconds(start), (o.out + "/report.md").c_str()));
  }
  return Finish(o, stop, all_ok, outputs);
}

}  // namespace forcesync::cli
