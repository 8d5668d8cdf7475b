// forcesync: the command-line tool (docs/cli.md).
//
//   forcesync simulate --scenario S --controller C [--plant …] [--config F] [--set k=v]… --out DIR
//   forcesync paper --out DIR [--plant …] [--integrator …] [--set k=v]… [--cases L] [--jobs N]
//   forcesync keys [--markdown] [--rig NAME]

#include <CLI/CLI.hpp>
#include <iostream>
#include <new>
#include <string>
#include <vector>

#include "apps/forcesync/cli_common.h"
#include "apps/forcesync/command.h"
#include "rigs/builtin_rigs.h"

#ifndef FORCESYNC_VERSION
#define FORCESYNC_VERSION "unknown"
#endif

int main(int argc, char** argv) {
  using forcesync::cli::kExitRunFailed;
  using forcesync::cli::kExitUsage;
  using forcesync::cli::PrintError;
  std::vector<std::string> command_line(argv, argv + argc);
  forcesync::rigs::RegisterBuiltInRigs();  // the arm and the wrist, before any --rig is read

  CLI::App app(
      "forcesync: force-tracking control for motion synchronisation in human-robot "
      "collaboration (Li & Ge). Simulates the paper's closed loop and reproduces its study.\n"
      "Exit status: 0 success, 1 a run stopped early or its results could not be written, "
      "2 a usage error (nothing written).",
      "forcesync");
  app.set_version_flag("--version", std::string("forcesync ") + FORCESYNC_VERSION);
  app.require_subcommand(1);
  app.footer("Run 'forcesync COMMAND --help' for a command's flags; docs/cli.md for details.");

  const std::vector<forcesync::cli::Command> commands = forcesync::cli::AddCommands(app);

  // CLI11 reports an unknown first word only as "A subcommand is required": name it instead.
  const auto is_command = [&](const std::string& word) {
    for (const CLI::App* sub : app.get_subcommands({}))
      if (sub->check_name(word)) return true;
    return false;
  };
  if (argc > 1 && argv[1][0] != '-' && !is_command(argv[1])) {
    std::string names;
    for (const forcesync::cli::Command& c : commands)
      names += (names.empty() ? "" : ", ") + c.app->get_name();
    PrintError(std::string("unknown command '") + argv[1] + "'; commands: " + names +
               " (see 'forcesync --help')");
    return kExitUsage;
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::string where = "forcesync";
    for (const CLI::App* sub : app.get_subcommands()) where += " " + sub->get_name();
    PrintError(std::string(e.what()) + " (see '" + where + " --help')");
    return kExitUsage;
  }

  try {
    for (const forcesync::cli::Command& command : commands)
      if (command.app->parsed()) return command.run(command_line);
  } catch (const forcesync::study::UsageError& e) {
    PrintError(e.what());
    return kExitUsage;
  } catch (const std::bad_alloc&) {
    // Never reported as anything else: what was written so far stays.
    PrintError("out of memory (an allocation failed)");
    return kExitRunFailed;
  } catch (const std::exception& e) {
    PrintError(e.what());
    return kExitRunFailed;
  }
  return kExitUsage;
}
