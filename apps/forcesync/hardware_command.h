#pragma once

#include <string>
#include <vector>

#include "apps/forcesync/command.h"

namespace forcesync::cli {

/// The flags of `forcesync hardware` (docs/running_on_the_robot.md). Empty strings: not given.
struct HardwareOptions {
  std::string rig = "wrist";
  std::string config_file;
  std::string scenario, controller, duration;
  std::vector<std::string> sets;
  std::string out;
  bool dry_run = false;
  bool reset_fault = false;
  bool no_plots = false;
  bool quiet = false;
  bool list_keys = false;
  study::LiveRequest live;      ///< --live, --live-allow-non-loopback
  bool live_tune = false;       ///< --live-tune
  std::string monitor;          ///< --monitor lyapunov (key monitor.lyapunov)
  std::string latency_from;     ///< --latency-from FILE|DIR
  bool allow_unstable = false;  ///< --allow-unstable
  std::vector<std::string> command_line;
};

/// Exit statuses of `forcesync hardware` beyond the tool's 0, 1, 2.
/// A start-up check failed, or the configuration is predicted unstable; nothing ran.
inline constexpr int kExitPreflightFailed = 3;
inline constexpr int kExitSafetyFault = 4;  ///< the supervisor latched a fault: quick stop

/// Runs `forcesync hardware`; returns 0 (completed, or the dry run passed), 1 (the run could not
/// be carried out or its results written), 2 (usage: nothing opened or sent), 3 (pre-flight
/// failed, or predicted unstable without --allow-unstable), 4 (safety fault) or 128 + the signal of
/// a controlled stop (Ctrl-C: 130).
int RunHardware(const HardwareOptions& options);
/// `forcesync hardware`: its flags and RunHardware.
Command AddHardwareCommand(CLI::App& app);

}  // namespace forcesync::cli
