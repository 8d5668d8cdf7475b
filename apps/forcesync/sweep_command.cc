#include "apps/forcesync/sweep_command.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <memory>

#include "apps/forcesync/cli_common.h"
#include "study/mpi_session.h"
#include "study/run_output.h"
#include "study/run_verdict.h"
#include "study/sweep_study.h"

namespace forcesync::cli {
namespace {

struct SweepOptions {
  std::string sweep_file, out, shard, rig;
  std::vector<std::string> sets;
  int threads = 0;
  long max_runs = study::SweepPlan::kDefaultMaxRuns;
  bool resume = false, merge = false, no_plots = false, quiet = false;
  CLI::Option* shard_given = nullptr;  ///< an empty --shard is refused, not ignored
};

std::string Counts(const std::array<long, 5>& v) {
  std::string s;
  for (int i = 0; i < 5; ++i)
    if (v[i] > 0)
      s += (s.empty() ? "" : ", ") + std::to_string(v[i]) + " " +
           std::string(study::VerdictName(static_cast<study::Verdict>(i)));
  return s.empty() ? "none" : s;
}

int RunSweepCommand(const SweepOptions& o, const std::vector<std::string>& command_line) {
  std::unique_ptr<study::MpiSession> mpi;
  try {
    mpi = std::make_unique<study::MpiSession>();
  } catch (const std::exception& e) {
    PrintError(std::string("sweep: ") + e.what());
    return kExitUsage;
  }
  const bool speaks = !o.quiet && mpi->rank() == 0;
  const bool tty = isatty(STDERR_FILENO) == 1;
  double last_line = -1e9;
  bool open_line = false;
  auto info = [&](const std::string& line) {
    if (!speaks) return;
    if (open_line) std::fputc('\n', stderr);
    open_line = false;
    std::fprintf(stderr, "%s\n", line.c_str());
  };
  auto progress = [&](const study::SweepProgress& p) {
    if (!speaks) return;
    const bool last = p.done == p.to_do;
    if (!tty && !last && p.elapsed - last_line < 1.0) return;
    last_line = p.elapsed;
    std::fprintf(stderr, "%ssweep: %ld/%ld runs (%s), %.1f s elapsed, ETA %.0f s%s",
                 tty ? "\r" : "", p.done, p.to_do, Counts(p.verdicts).c_str(), p.elapsed, p.eta,
                 tty ? "\x1b[K" : "\n");
    open_line = tty;
    std::fflush(stderr);
  };
  study::SweepRequest request;
  request.sweep_file = o.sweep_file;
  request.rig = o.rig;
  request.sets = o.sets;
  request.out = o.out;
  request.resume = o.resume;
  request.merge_only = o.merge;
  request.threads = o.threads;
  request.max_runs = o.max_runs;
  request.plots = !o.no_plots;
  request.command_line = command_line;
  study::SweepOutcome outcome;
  try {
    if (o.shard_given->count() > 0) request.shard = study::SweepShard::Parse(o.shard);
    if (o.threads < 0) throw study::UsageError("--threads must be >= 0 (0 = every core)");
    outcome = study::ExecuteSweep(request, *mpi, progress, info,
                                  [](const std::string& w) { PrintWarnings({w}); });
  } catch (const study::PeerRefusal& e) {
    return e.status();
  } catch (const study::UsageError& e) {
    if (open_line) std::fputc('\n', stderr);
    PrintError(std::string("sweep: ") + e.what());
    return kExitUsage;
  } catch (const std::exception& e) {
    if (open_line) std::fputc('\n', stderr);
    PrintError(std::string("sweep: ") + e.what());
    if (mpi->size() > 1) mpi->Abort(kExitRunFailed);
    return kExitRunFailed;
  }
  if (open_line) std::fputc('\n', stderr);
  if (mpi->rank() != 0) return kExitOk;
  if (outcome.wrote_table) {
    std::string files;
    for (const std::string& f : outcome.files) files += (files.empty() ? "" : ",") + f;
    info(study::Printf("sweep: %ld runs: %s; %ld run here in %.2f s; wrote %s/{%s}", outcome.total,
                       Counts(outcome.verdicts).c_str(), outcome.run.ran, outcome.run.wall_time,
                       o.out.c_str(), files.c_str()));
  }
  return kExitOk;
}

}  // namespace

Command AddSweepCommand(CLI::App& app) {
  auto o = std::make_shared<SweepOptions>();
  Command c;
  CLI::App* sweep = c.app = app.add_subcommand(
      "sweep",
      "Run a grid and/or Monte Carlo sweep of the loop (SWEEP.yaml) on every core, shardable and "
      "under mpirun; write DIR/results.csv, results.json and stability_map.png");
  sweep
      ->add_option("--config", o->sweep_file,
                   "The sweep file: base config, grid, monte_carlo, criteria, map "
                   "(docs/stability_analysis.md)")
      ->type_name("SWEEP.yaml")
      ->required();
  sweep
      ->add_option("--rig", o->rig,
                   RigFlagHelp() +
                       " A sweep file's top-level 'rig:' names it too (they must "
                       "agree)")
      ->type_name("NAME");
  sweep->add_option("-o,--out", o->out, "Output directory (created if missing); required")
      ->type_name("DIR")
      ->required();
  sweep->add_option("--set", o->sets, "Set a base config key over the file's base; repeatable")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false);
  sweep
      ->add_option("--threads", o->threads,
                   "Worker threads (default 0: every core, shared among the MPI ranks of a node); "
                   "capped with a warning at the runs to do and 4 per hardware core")
      ->type_name("N");
  sweep
      ->add_option("--max-runs", o->max_runs,
                   "Most runs a sweep may have (default 1e6, at most 1e8): every run is drawn and "
                   "checked before the first starts")
      ->type_name("N");
  o->shard_given =
      sweep
          ->add_option("--shard", o->shard,
                       "Run only the runs with index = i mod N (e.g. one SLURM array task each)")
          ->type_name("i/N");
  sweep->add_flag("--resume", o->resume,
                  "Continue a sweep that DIR holds: run only what its journals lack");
  sweep->add_flag("--merge", o->merge,
                  "Run nothing: collect DIR's journals (e.g. of finished shards) into the table");
  sweep->add_flag("--no-plots", o->no_plots, "Write no stability map (no gnuplot needed)");
  sweep->add_flag("-q,--quiet", o->quiet, "No progress or information on stderr (errors still)");
  c.run = [o](const std::vector<std::string>& command_line) {
    return RunSweepCommand(*o, command_line);
  };
  return c;
}

}  // namespace forcesync::cli
