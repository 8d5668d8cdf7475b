#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

#include "study/live_run.h"

namespace forcesync::cli {

/// A subcommand of the forcesync tool: its CLI11 definition (flags bound to the options it owns)
/// and what runs it once the command line is parsed. Each command's file provides one
/// `Command Add<Name>Command(CLI::App& app)`; main.cc lists them (commands.cc), nothing else.
struct Command {
  CLI::App* app = nullptr;
  /// Runs the command with the whole argv (recorded in summaries); returns the exit status.
  std::function<int(const std::vector<std::string>& command_line)> run;
};

/// Adds the flags that every run command shares (--plant, --integrator, --config, --set, --out,
/// --quiet) to `app`, bound to the given strings.
void AddCommonRunFlags(CLI::App* app, std::string* plant, std::string* integrator,
                       std::string* config_file, std::vector<std::string>* sets, std::string* out,
                       bool* quiet);

/// The flags of the run commands (simulate, paper) that bound and check a run before it starts
/// and choose what it prints (docs/cli.md, "Resource limits").
struct RunCheckFlags {
  double max_rows = 1e6;   ///< --max-rows (study::ResourceLimits::max_rows)
  double max_steps = 2e8;  ///< --max-steps (study::ResourceLimits::max_steps)
  bool strict = false;     ///< --strict: a key the run does not use is an error
  bool json = false;       ///< --json: the summary's status and metrics on stdout
};
/// Adds --max-rows and --max-steps to `app`, bound to `flags`.
void AddResourceLimitFlags(CLI::App* app, RunCheckFlags* flags);
/// Adds --max-rows, --max-steps, --strict and --json to `app`, bound to `flags`.
void AddRunCheckFlags(CLI::App* app, RunCheckFlags* flags);
/// Adds --monitor lyapunov (the key monitor.lyapunov) to `app`, bound to `monitor`; `help` says
/// what the monitors watch on the command's run.
void AddMonitorFlag(CLI::App* app, std::string* monitor, const std::string& help);
/// Prints each warning as one line "forcesync: warning: …" on stderr (even with --quiet).
void PrintWarnings(const std::vector<std::string>& warnings);

/// Which live flags a command has (docs/live.md): all take --live and --live-allow-non-loopback;
/// simulate also --live-speed, --live-wait and --set-at (setting on); hardware --live-tune
/// (setting off without it).
enum class LiveFlagSet { kSimulate, kHardware, kEmulate };
/// Adds the live flags of `which` to `app`, bound to `request` (and --live-tune of kHardware to
/// `tune`).
void AddLiveFlags(CLI::App* app, study::LiveRequest* request, LiveFlagSet which,
                  bool* tune = nullptr);

/// Every command of the tool, added to `app` in the order `forcesync --help` lists them.
std::vector<Command> AddCommands(CLI::App& app);

}  // namespace forcesync::cli
