#pragma once

#include <array>
#include <functional>
#include <set>

#include "study/sweep_journal.h"
#include "study/sweep_plan.h"
#include "study/sweep_shard.h"

namespace forcesync::study {

/// Where a running sweep stands, for progress output (SweepRunOptions::progress).
struct SweepProgress {
  long done = 0;     ///< runs finished by this process so far
  long to_do = 0;    ///< runs this process has to do in all (its shard, minus resumed)
  long resumed = 0;  ///< runs of its shard found done in the journals
  std::array<long, 5> verdicts{};  ///< of the runs finished here, by Verdict
  double elapsed = 0.0;            ///< [s] wall time since the start
  double eta = 0.0;      ///< [s] estimated wall time to go: elapsed / done · (to_do − done)
  long last_index = -1;  ///< the run that just finished
  Verdict last_verdict = Verdict::kFailed;
};

struct SweepRunOptions {
  /// Worker threads; 0 = std::thread::hardware_concurrency(). Capped at SweepRunOptions::
  /// ThreadCap: more threads than runs, or than kThreadsPerCore per hardware core, only cost
  /// memory (a stack and a diagram each) and can fail to start.
  int threads = 0;
  /// The cap of worker threads per hardware core.
  static constexpr int kThreadsPerCore = 4;
  /// min(requested, runs, kThreadsPerCore × cores), at least 1 (cores ≥ 1).
  static int ThreadCap(int requested, long runs, int cores);
  /// The runs of this process.
  SweepShard shard;
  /// Called after every finished run, from the worker that finished it, one call at a time.
  std::function<void(const SweepProgress&)> progress;
};

/// What a RunSweep call did.
struct SweepRunReport {
  long ran = 0;
  long resumed = 0;
  int threads = 1;
  double wall_time = 0.0;  ///< [s]
  double run_time = 0.0;   ///< [s] sum of the runs' own wall times (≈ CPU time of the work)
  std::array<long, 5> verdicts{};
};

/// Runs the runs of `options.shard` that are not in `done` on a pool of worker threads (each run
/// builds its own diagram: diagrams are not shared between threads), appending each row to
/// `journal` as it finishes. Workers take the pending runs in index order from a shared counter;
/// a run's result does not depend on which worker runs it or when. A run that throws becomes a
/// "failed" row; a run that diverges is a row like any other: the sweep never stops for a run.
/// Every worker is started before any run begins: a thread that cannot be started (the system's
/// limit of threads or memory) is a std::runtime_error naming how many started, with nothing run
/// and nothing journaled. Otherwise throws only if the journal cannot be written.
SweepRunReport RunSweep(const SweepPlan& plan, const std::set<long>& done, SweepJournal* journal,
                        const SweepRunOptions& options);

}  // namespace forcesync::study
