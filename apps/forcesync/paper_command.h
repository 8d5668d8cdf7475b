#pragma once

#include <string>
#include <vector>

#include "apps/forcesync/command.h"

namespace forcesync::cli {

/// The flags of `forcesync paper` (docs/cli.md). Empty strings: not given.
struct PaperOptions {
  std::string rig = "arm";
  std::string out;
  std::string plant, integrator;
  std::string config_file;
  std::vector<std::string> sets;
  bool quiet = false;
  bool no_plots = false;                  ///< --no-plots
  std::vector<std::string> cases;         ///< each --cases as given (comma-separated); none: all
  int jobs = 1;                           ///< --jobs
  RunCheckFlags checks;                   ///< --max-rows, --max-steps, --strict, --json
  std::vector<std::string> command_line;  ///< argv, recorded in the report and summary.json
};

/// Runs `forcesync paper`: the runs of the study, their files, the figures and report.md.
/// Returns 0 if every run completed (whether or not the acceptance bounds hold), 1 if a run
/// stopped early or the results (the figures included) could not be written, 2 for a usage
/// error, 128 + the signal if SIGINT/SIGTERM stopped it.
int RunPaper(const PaperOptions& options);

/// `forcesync paper`: its flags and RunPaper.
Command AddPaperCommand(CLI::App& app);

}  // namespace forcesync::cli
