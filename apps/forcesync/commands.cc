#include <iostream>

#include "apps/forcesync/cli_common.h"
#include "apps/forcesync/command.h"
#include "apps/forcesync/emulate_command.h"
#include "apps/forcesync/hardware_command.h"
#include "apps/forcesync/keys_command.h"
#include "apps/forcesync/linearize_command.h"
#include "apps/forcesync/paper_command.h"
#include "apps/forcesync/simulate_command.h"
#include "apps/forcesync/sweep_command.h"

namespace forcesync::cli {

void AddCommonRunFlags(CLI::App* app, std::string* plant, std::string* integrator,
                       std::string* config_file, std::vector<std::string>* sets, std::string* out,
                       bool* quiet) {
  app->add_option("--plant", *plant,
                  "The arm's model: simbody (default) | analytic (the closed-form model; key "
                  "arm.backend, --rig arm)")
      ->type_name("simbody|analytic");
  app->add_option("--integrator", *integrator,
                  "cvode-adams | cvode-bdf | dopri5 | rk4 (key integrator.method; the rig's "
                  "default)")
      ->type_name("NAME");
  app->add_option("--config", *config_file,
                  "YAML file of config keys; nested maps flatten to dotted keys "
                  "(human: {k_h: 60} is human.k_h)")
      ->type_name("FILE.yaml");
  app->add_option("--set", *sets,
                  "Set one config key (see 'forcesync keys'); repeatable; wins over everything")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false);
  app->add_option("-o,--out", *out, "Output directory (created if missing); required")
      ->type_name("DIR");
  app->add_flag("-q,--quiet", *quiet, "No progress or information on stderr (errors still)");
}

void AddLiveFlags(CLI::App* app, study::LiveRequest* request, LiveFlagSet which, bool* tune) {
  app->add_option("--live", request->address,
                  "Serve the run live on [HOST:]PORT (Foxglove WebSocket and a page at "
                  "http://HOST:PORT/; HOST default 127.0.0.1, PORT 0 = any free port; the start "
                  "message on stderr says which; docs/live.md)")
      ->type_name("[HOST:]PORT");
  app->add_flag("--live-allow-non-loopback", request->allow_non_loopback,
                "Allow --live on an address that is not loopback (the run's signals, and with "
                "tuning its parameters, are then open to the network)");
  if (which == LiveFlagSet::kSimulate) {
    app->add_option("--live-speed", request->speed,
                    "With --live: run time per wall time (default 1: real time; 0: as fast as "
                    "possible)")
        ->type_name("S");
    app->add_option("--live-wait", request->wait_clients,
                    "With --live: start the run once N clients are connected (at most 30 s)")
        ->type_name("N");
    app->add_option("--set-at", request->set_at,
                    "Change a parameter during the run: T:NAME=VALUE, T the run time [s], NAME as "
                    "the run lists it (controller/inner.K1; summary.json's parameter_changes); "
                    "repeatable")
        ->type_name("T:NAME=VALUE")
        ->allow_extra_args(false);
  }
  if (which == LiveFlagSet::kHardware && tune != nullptr) {
    app->add_flag("--live-tune", *tune,
                  "With --live: let a live client set the controller's parameters (at the next "
                  "tick, bumpless, recorded); the safety limits are never parameters");
  }
}

void AddResourceLimitFlags(CLI::App* app, RunCheckFlags* flags) {
  app->add_option("--max-rows", flags->max_rows,
                  "Most trajectory rows the run may log (run.duration / log.period + 1; the log "
                  "is held in memory and written as CSV); default 1e6")
      ->type_name("N")
      ->check(CLI::PositiveNumber);
  app->add_option("--max-steps", flags->max_steps,
                  "Most simulator steps (controller ticks, integrator steps) the run may take; "
                  "default 2e8")
      ->type_name("N")
      ->check(CLI::PositiveNumber);
}

void AddRunCheckFlags(CLI::App* app, RunCheckFlags* flags) {
  AddResourceLimitFlags(app, flags);
  app->add_flag("--strict", flags->strict,
                "A key the run does not use (another controller's gain, …) is an error, not a "
                "warning");
  app->add_flag("--json", flags->json, "Print the summary's status and metrics as JSON on stdout");
}

void AddMonitorFlag(CLI::App* app, std::string* monitor, const std::string& help) {
  app->add_option("--monitor", *monitor, help + " (key monitor.lyapunov)")
      ->type_name("lyapunov")
      ->check(CLI::IsMember({"lyapunov"}));
}

void PrintWarnings(const std::vector<std::string>& warnings) {
  for (const std::string& w : warnings) std::cerr << "forcesync: warning: " << OneLine(w) << '\n';
  std::cerr.flush();
}

std::vector<Command> AddCommands(CLI::App& app) {
  // One line per command; a new command adds its line here.
  std::vector<Command> commands;
  commands.push_back(AddSimulateCommand(app));
  commands.push_back(AddPaperCommand(app));
  commands.push_back(AddKeysCommand(app));
  commands.push_back(AddSweepCommand(app));
  commands.push_back(AddLinearizeCommand(app));
  commands.push_back(AddHardwareCommand(app));
  commands.push_back(AddEmulateCommand(app));
  return commands;
}

}  // namespace forcesync::cli
