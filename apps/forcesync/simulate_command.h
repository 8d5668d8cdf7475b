#pragma once

#include <string>
#include <vector>

#include "apps/forcesync/command.h"

namespace forcesync::cli {

/// The flags of `forcesync simulate` (docs/cli.md). Empty strings: not given.
struct SimulateOptions {
  std::string rig = "arm";
  std::string scenario, controller, plant, integrator, duration;
  std::string config_file;
  std::vector<std::string> sets;
  std::string out;
  bool quiet = false;
  bool no_plots = false;
  bool list_keys = false;
  std::string monitor;        ///< --monitor lyapunov (key monitor.lyapunov)
  bool monitor_stop = false;  ///< --monitor-stop (key monitor.stop; implies the monitors)
  RunCheckFlags checks;       ///< --max-rows, --max-steps, --strict, --json
  study::LiveRequest
      live;  ///< --live, --live-allow-non-loopback, --live-speed, --live-wait, --set-at
  std::vector<std::string> command_line;  ///< argv, recorded in summary.json
};

/// Runs `forcesync simulate`; returns the exit status (0, 1, 2, or 128 + the signal that
/// interrupted it) after printing any error.
int RunSimulate(const SimulateOptions& options);

/// `forcesync simulate`: its flags and RunSimulate.
Command AddSimulateCommand(CLI::App& app);

}  // namespace forcesync::cli
