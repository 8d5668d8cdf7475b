#include "apps/forcesync/hardware_command.h"

#include <iostream>
#include <memory>

#include "apps/forcesync/cli_common.h"
#include "apps/forcesync/progress.h"
#include "hardware/safety/safety_fault.h"
#include "study/hardware_run.h"
#include "study/rig_definition.h"
#include "study/run_output.h"
#include "study/stability_json.h"

namespace forcesync::cli {

Command AddHardwareCommand(CLI::App& app) {
  auto o = std::make_shared<HardwareOptions>();
  Command c;
  CLI::App* hw = c.app = app.add_subcommand(
      "hardware",
      "Run a rig's controller on its robot (the wrist: one EPOS2 + the Net F/T at the joint; the "
      "arm: two EPOS2 on one bus + the Net F/T at the hand; or the rig emulator) in real time and "
      "write DIR/trajectory.csv, DIR/summary.json, DIR/latency.csv and PNG plots");
  hw->add_option("--rig", o->rig,
                 RigFlagHelp() + " (default here: wrist; wrist and arm have a robot)")
      ->type_name("NAME");
  hw->add_option("--config", o->config_file,
                 "The rig YAML: the robot's keys (CAN bus, EPOS2, Net F/T, sensor mounting, "
                 "limits) and the controller keys of 'simulate --rig NAME' (examples/rigs/); "
                 "required")
      ->type_name("RIG.yaml");
  hw->add_option("--scenario", o->scenario,
                 "point-to-point | periodic | arbitrary (key run.scenario)")
      ->type_name("NAME");
  hw->add_option("--controller", o->controller, ControllerFlagHelp())->type_name("NAME");
  hw->add_option("--duration", o->duration,
                 "Controller time [s]; 0 = the scenario's (key run.duration)")
      ->type_name("S");
  hw->add_option("--set", o->sets, "Set one rig or controller key; repeatable; wins over all")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false);
  hw->add_option("-o,--out", o->out, "Output directory (created if missing); required")
      ->type_name("DIR");
  hw->add_flag("--dry-run", o->dry_run,
               "Run the pre-flight check only (drive found and configured, sensor streaming, "
               "limits set, joint inside its limits) and print the predicted stability margin; "
               "enables nothing; writes DIR/preflight.json");
  AddMonitorFlag(hw, &o->monitor,
                 "lyapunov: watch Theorems 1-3 and Lemma 2 on the run's ticks, f measured, V "
                 "against the model's human");
  hw->add_option("--latency-from", o->latency_from,
                 "Predict the stability margin at the p99 command latency of a previous run's "
                 "latency.csv (or its output directory) instead of the rig file's timing")
      ->type_name("FILE|DIR");
  hw->add_flag("--allow-unstable", o->allow_unstable,
               "Run (or pass the dry run) although the linearised loop is predicted unstable "
               "(otherwise exit 3 before anything is opened)");
  hw->add_flag("--reset-fault", o->reset_fault,
               "Reset the drive if the pre-flight check finds it in fault (an explicit act: find "
               "the cause first)");
  hw->add_flag("--no-plots", o->no_plots, "Write no PNG plots (no gnuplot needed)");
  AddLiveFlags(hw, &o->live, LiveFlagSet::kHardware, &o->live_tune);
  hw->add_flag("-q,--quiet", o->quiet, "No information on stderr (errors still)");
  hw->add_flag("--list-keys", o->list_keys, "Print every rig key with its default, and exit");
  hw->footer(
      "Exit status: 0 completed (or the dry run passed), 1 the run failed or its results could "
      "not be written, 2 usage error (nothing opened or sent on the bus), 3 pre-flight check "
      "failed or the configuration is predicted unstable (without --allow-unstable), 4 safety "
      "fault (quick stop sent), 130 stopped by Ctrl-C (controlled stop). "
      "Precedence: defaults < --config < --scenario/--controller/--duration < --set.");
  c.run = [o](const std::vector<std::string>& command_line) {
    o->command_line = command_line;
    return RunHardware(*o);
  };
  return c;
}

namespace {

void PrintKeys(const study::HardwareSetup& setup) {
  for (const config::KeyInfo& k : setup.KeyInfos())
    std::cout << k.key << std::string(k.key.size() < 32 ? 32 - k.key.size() : 1, ' ')
              << (k.required ? std::string("(required)") : k.value) << "  " << k.help << '\n';
}

}  // namespace

int RunHardware(const HardwareOptions& o) {
  const study::RigDefinition* rig = nullptr;
  try {
    rig = &study::RigRegistry::Global().Get(o.rig);
    if (o.list_keys) {
      if (rig->hardware() == nullptr)
        throw study::UsageError("--rig " + o.rig + ": this rig has no robot (no hardware keys)");
      PrintKeys(*rig->hardware()->NewSetup());
      return kExitOk;
    }
  } catch (const study::UsageError& e) {
    PrintError(std::string("hardware: ") + e.what());
    return kExitUsage;
  }
  study::HardwareRequest request;
  request.config_file = o.config_file;
  if (!o.scenario.empty()) request.flags.push_back({"--scenario", "run.scenario", o.scenario});
  if (!o.controller.empty())
    request.flags.push_back({"--controller", "run.controller", o.controller});
  if (!o.duration.empty()) request.flags.push_back({"--duration", "run.duration", o.duration});
  if (!o.monitor.empty()) request.flags.push_back({"--monitor", "monitor.lyapunov", "true"});
  request.latency_from = o.latency_from;
  request.allow_unstable = o.allow_unstable;
  request.sets = o.sets;
  request.out = o.out;
  request.dry_run = o.dry_run;
  request.reset_fault = o.reset_fault;
  request.plots = !o.no_plots;
  request.command_line = o.command_line;
  request.live = o.live;
  request.live_tune = o.live_tune;

  study::HardwarePlan plan;
  try {
    plan = study::PlanHardwareRun(*rig, request);
  } catch (const study::UsageError& e) {
    PrintError(std::string("hardware: ") + e.what());
    return kExitUsage;
  } catch (const std::exception& e) {
    PrintError(std::string("hardware: ") + e.what());
    return kExitUsage;
  }
  Progress progress(o.quiet);
  const diagrams::RigConfig& config = *plan.controller.config;
  for (const std::string& key : plan.unused_world_keys)
    progress.Info("hardware: note: " + key +
                  " describes the simulated world; the robot does not use it");
  for (const std::string& line : study::StabilityMarginLines(plan.margin))
    progress.Info("hardware: " + line);
  const std::string refusal = plan.margin.Refuses() ? plan.margin.Refusal() : "";
  if (plan.margin.Refuses() && plan.allow_unstable)
    progress.Info("hardware: --allow-unstable: going on although " + refusal);

  if (plan.dry_run) {
    progress.Info("hardware: dry run: pre-flight check of the " + plan.setup->Describe());
    std::string error;
    const hardware::rig::PreflightReport report = study::DryRunHardware(plan, &error);
    for (const auto& item : report.items)
      progress.Info(std::string("hardware: ") + (item.ok ? "ok     " : "FAILED ") + item.name +
                    ": " + item.detail);
    try {
      study::WritePreflight(plan, report, error);
    } catch (const std::exception& e) {
      PrintError(std::string("hardware: writing the results failed: ") + e.what());
      return kExitRunFailed;
    }
    if (!error.empty()) {
      PrintError("hardware: " + error);
      return kExitRunFailed;
    }
    if (report.stop.requested) {
      PrintError("hardware: dry run stopped by the operator in phase \"" + report.stop.phase +
                 "\": " + report.stop.action + "; wrote " + plan.out.string() + "/preflight.json");
      return 128 + 2;  // SIGINT's convention, also for SIGTERM
    }
    if (!report.ok()) {
      PrintError("hardware: pre-flight check failed: " + report.FirstFailure());
      return kExitPreflightFailed;
    }
    if (plan.Refused()) {
      PrintError("hardware: pre-flight check passed, but " + refusal +
                 "; --allow-unstable runs it anyway; wrote " + plan.out.string() +
                 "/preflight.json");
      return kExitPreflightFailed;
    }
    progress.Info("hardware: pre-flight check passed; wrote " + plan.out.string() +
                  "/preflight.json");
    return kExitOk;
  }

  if (plan.Refused()) {
    PrintError("hardware: refused before anything was opened: " + refusal +
               "; --allow-unstable runs it anyway");
    return kExitPreflightFailed;
  }
  progress.Info(study::Printf(
      "hardware: %s, %s, %g s at %g Hz; %s; Ctrl-C stops (ramp to hold, disable)",
      std::string(rig->name()).c_str(), study::RunLabel(config).c_str(), config.EffectiveDuration(),
      1.0 / config.loop.controller_period, plan.setup->Describe().c_str()));
  study::HardwareRunResult result;
  try {
    result = study::RunHardware(plan, PrintLive);
  } catch (const std::exception& e) {
    PrintError(std::string("hardware: the run could not be carried out: ") + e.what());
    return kExitRunFailed;
  }
  const hardware::rig::RigRunReport& r = result.report;
  if (!r.privileges.complete())
    progress.Info("hardware: real-time privileges refused: " + r.privileges.Refused());
  try {
    study::WriteHardwareRun(plan, result);
  } catch (const std::exception& e) {
    PrintError(std::string("hardware: writing the results failed: ") + e.what());
    return kExitRunFailed;
  }
  for (const std::string& line : study::StabilityLines(result.run.stability))
    progress.Info("hardware: " + line);
  const auto& l = r.latency;
  if (l.ticks > 0)
    progress.Info(study::Printf(
        "hardware: %ld ticks; wake-up jitter p50 %.1f us, p99 %.1f us, max %.1f us; compute p99 "
        "%.1f us; command sent p99 %.1f us; %ld missed deadlines (%.3f %%), %ld overruns",
        l.ticks, l.wake_up.p50_us, l.wake_up.p99_us, l.wake_up.max_us, l.compute.p99_us,
        l.command.p99_us, l.missed_deadlines, 100.0 * l.miss_rate, l.overruns));
  using hardware::rig::RigRunOutcome;
  switch (r.outcome) {
    case RigRunOutcome::kCompleted: {
      const auto& m = result.run.force;
      const std::string unit = config.units().force;
      progress.Info(
          study::Printf("hardware: %s; f(0) = %.4g %s, f(end) = %.4g %s, RMS %.4g %s, peak %.4g %s",
                        r.message.c_str(), m.initial_value, unit.c_str(), m.final_value,
                        unit.c_str(), m.rms, unit.c_str(), m.peak_abs, unit.c_str()));
      progress.Info("hardware: wrote " + plan.out.string() +
                    "/{trajectory.csv,latency.csv,summary.json" + (plan.plots ? ",*.png" : "") +
                    "}");
      return kExitOk;
    }
    case RigRunOutcome::kOperatorStop:
      PrintError("hardware: " + r.message + "; wrote what was logged to '" + plan.out.string() +
                 "'");
      return 128 + 2;  // SIGINT's convention, also for SIGTERM's controlled stop
    case RigRunOutcome::kFault:
      PrintError("hardware: " + r.message + "; quick stop sent in tick " +
                 std::to_string(r.quick_stop_tick) + "; drive " + r.final_drive_state +
                 "; wrote what was logged to '" + plan.out.string() + "'");
      return kExitSafetyFault;
    case RigRunOutcome::kPreflightFailed:
      PrintError("hardware: " + r.message);
      return kExitPreflightFailed;
    case RigRunOutcome::kError:
      PrintError("hardware: " + r.message);
      return kExitRunFailed;
  }
  return kExitRunFailed;
}

}  // namespace forcesync::cli
