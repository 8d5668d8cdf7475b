#include "apps/forcesync/simulate_command.h"

#include <chrono>
#include <iostream>
#include <memory>

#include "apps/forcesync/cli_common.h"
#include "apps/forcesync/progress.h"
#include "study/key_table.h"
#include "study/rig_definition.h"
#include "study/run_output.h"
#include "study/simulation_run.h"
#include "study/stop_signal.h"

namespace forcesync::cli {

Command AddSimulateCommand(CLI::App& app) {
  auto sim = std::make_shared<SimulateOptions>();
  Command c;
  CLI::App* simulate = c.app = app.add_subcommand(
      "simulate",
      "Run one case of the study and write DIR/trajectory.csv, DIR/summary.json and PNG plots");
  simulate->add_option("--rig", sim->rig, RigFlagHelp())->type_name("NAME");
  simulate
      ->add_option("--scenario", sim->scenario,
                   "point-to-point (default) | periodic | arbitrary (key run.scenario)")
      ->type_name("NAME");
  simulate->add_option("--controller", sim->controller, ControllerFlagHelp())->type_name("NAME");
  simulate
      ->add_option("--duration", sim->duration,
                   "Simulated time [s]; 0 = the scenario's (key run.duration)")
      ->type_name("S");
  AddCommonRunFlags(simulate, &sim->plant, &sim->integrator, &sim->config_file, &sim->sets,
                    &sim->out, &sim->quiet);
  AddRunCheckFlags(simulate, &sim->checks);
  AddMonitorFlag(simulate, &sim->monitor, "lyapunov: watch Theorems 1-3 and Lemma 2 along the run");
  simulate->add_flag("--monitor-stop", sim->monitor_stop,
                     "End the run at the first tick interval that breaks the corrected Lemma 2 "
                     "inequality (key monitor.stop; turns the monitors on)");
  simulate->add_flag("--no-plots", sim->no_plots, "Write no PNG plots (no gnuplot needed)");
  AddLiveFlags(simulate, &sim->live, LiveFlagSet::kSimulate);
  simulate->add_flag("--list-keys", sim->list_keys,
                     "Print every config key with its default and meaning, and exit");
  simulate->footer(
      "Config precedence (later wins): defaults < --config YAML < explicit flags (--scenario, "
      "--controller, --plant, --integrator, --duration) < --set, each in the order given. "
      "Exit status: 0 done; 1 the run stopped early or an output could not be written "
      "(summary.json says which); 2 a usage error (nothing written); 130/143 interrupted by "
      "SIGINT/SIGTERM (what was logged is written).");
  c.run = [sim](const std::vector<std::string>& command_line) {
    sim->command_line = command_line;
    return RunSimulate(*sim);
  };
  return c;
}

namespace {

study::SimulationRequest Request(const SimulateOptions& o) {
  study::SimulationRequest request;
  request.config.config_file = o.config_file;
  if (!o.scenario.empty())
    request.config.flags.push_back({"--scenario", "run.scenario", o.scenario});
  if (!o.controller.empty())
    request.config.flags.push_back({"--controller", "run.controller", o.controller});
  if (!o.plant.empty()) request.config.flags.push_back({"--plant", "arm.backend", o.plant});
  if (!o.integrator.empty())
    request.config.flags.push_back({"--integrator", "integrator.method", o.integrator});
  if (!o.duration.empty())
    request.config.flags.push_back({"--duration", "run.duration", o.duration});
  if (!o.monitor.empty() || o.monitor_stop)
    request.config.flags.push_back(
        {o.monitor.empty() ? "--monitor-stop" : "--monitor", "monitor.lyapunov", "true"});
  if (o.monitor_stop) request.config.flags.push_back({"--monitor-stop", "monitor.stop", "true"});
  request.config.sets = o.sets;
  request.out = o.out;
  request.plots = !o.no_plots;
  request.command_line = o.command_line;
  request.limits.max_rows = o.checks.max_rows;
  request.limits.max_steps = o.checks.max_steps;
  request.strict = o.checks.strict;
  request.live = o.live;
  return request;
}

double Since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

/// The exit status and the last lines of a run.
int Finish(const SimulateOptions& o, const study::StopSignal& stop, const study::RunResult& result,
           const study::SimulationOutputs& outputs, const std::string& out) {
  if (o.checks.json) std::cout << study::SummaryMetricsJson(outputs.summary).dump(2) << std::endl;
  const systems::SimulationStatus& s = result.status;
  if (s.outcome == systems::SimulationStatus::Outcome::kInterrupted || stop.requested()) {
    PrintError(study::Printf("simulate: interrupted by signal %d at t = %g s; wrote what was "
                             "logged to '",
                             stop.signal_number(), s.time) +
               out + "' (summary.json: status " + std::string(study::OutcomeName(s.outcome)) + ")");
    return stop.ExitStatus() != 0 ? stop.ExitStatus() : 130;
  }
  if (!s.ok()) {
    PrintError(study::Printf("simulate: the run stopped early at t = %g s (%s): ", s.time,
                             std::string(study::OutcomeName(s.outcome)).c_str()) +
               s.message + "; wrote what was logged to '" + out + "'");
    return kExitRunFailed;
  }
  if (!outputs.complete()) {
    PrintError("simulate: the run completed, but " +
               (outputs.trajectory_error.empty()
                    ? "the plots could not be drawn: " + outputs.plot_error
                    : "trajectory.csv could not be written: " + outputs.trajectory_error) +
               "; summary.json in '" + out + "' records it" +
               (outputs.plot_error.empty() ? "" : " (--no-plots skips the plots)"));
    return kExitRunFailed;
  }
  return kExitOk;
}

}  // namespace

int RunSimulate(const SimulateOptions& o) {
  // Before anything can be written: a signal from here on stops the run, never a write.
  study::StopSignal stop;
  const study::RigDefinition* rig = nullptr;
  try {
    rig = &study::RigRegistry::Global().Get(o.rig);
  } catch (const study::UsageError& e) {
    PrintError(std::string("simulate: ") + e.what());
    return kExitUsage;
  }
  if (o.list_keys) {
    study::PrintKeys(std::cout, study::KeysFormat::kText, *rig);
    return kExitOk;
  }
  const auto start = std::chrono::steady_clock::now();
  study::SimulationPlan plan;
  try {
    plan = study::PlanSimulation(*rig, Request(o));
  } catch (const study::UsageError& e) {
    PrintError(std::string("simulate: ") + e.what());
    return kExitUsage;
  }
  PrintWarnings(plan.warnings);
  const diagrams::RigConfig& config = *plan.resolved.config;
  Progress progress(o.quiet);
  progress.Info(
      study::Printf("simulate: %s, %s, %g s, integrator %s", std::string(rig->name()).c_str(),
                    study::RunLabel(config).c_str(), config.EffectiveDuration(),
                    std::string(systems::IntegratorKindName(config.loop.integrator)).c_str()));
  const study::RunResult result = study::RunSimulation(
      plan, progress.Callback("simulate: "), stop.flag(), [&progress](const std::string& message) {
        progress.EndLine();
        PrintLive(message);
      });
  progress.EndLine();
  study::SimulationOutputs outputs;
  try {
    outputs = study::WriteSimulation(plan, result, Since(start));
  } catch (const std::exception& e) {
    PrintError(std::string("simulate: writing the results failed: ") + e.what());
    return kExitRunFailed;
  }
  const int status = Finish(o, stop, result, outputs, plan.out.path().string());
  if (status != kExitOk) return status;
  const auto& f = result.force;
  const std::string unit = config.units().force;
  progress.Info(study::Printf(
      "simulate: f(0) = %.4g %s, f(end) = %.4g %s, RMS %.4g %s, peak %.4g %s, settling (|f| < "
      "%g %s) %s; wall %.3g s (%.3g x real time)",
      f.initial_value, unit.c_str(), f.final_value, unit.c_str(), f.rms, unit.c_str(), f.peak_abs,
      unit.c_str(), f.threshold, unit.c_str(),
      f.settles ? study::Printf("%.4g s", f.time_below).c_str() : "never", result.stats.wall_time,
      result.stats.wall_time > 0 ? config.EffectiveDuration() / result.stats.wall_time : 0.0));
  progress.Info("simulate: wrote " + plan.out.path().string() + "/{trajectory.csv,summary.json" +
                (result.live.tuned ? ",parameter_changes.csv" : "") + (o.no_plots ? "" : ",*.png") +
                "}");
  return kExitOk;
}

}  // namespace forcesync::cli
