#pragma once

#include <array>
#include <filesystem>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "study/mpi_session.h"
#include "study/sweep_journal.h"
#include "study/sweep_plan.h"
#include "study/sweep_runner.h"
#include "study/sweep_shard.h"

namespace forcesync::study {

/// What `forcesync sweep` is asked to do.
struct SweepRequest {
  std::string sweep_file;
  /// --rig: the rig of a sweep file without `rig:` (and it must match one that has it); "" = the
  /// file's, or arm.
  std::string rig;
  std::vector<std::string> sets;  ///< "key=value": applied over the file's base
  std::filesystem::path out;
  bool resume = false;
  bool merge_only = false;  ///< only collect the journals into the table (after SLURM shards)
  SweepShard shard;         ///< this process's shard (split further among MPI ranks)
  int threads = 0;          ///< per process; 0 = the node's cores shared among its ranks
  long max_runs = SweepPlan::kDefaultMaxRuns;  ///< --max-runs: the most runs a plan may have
  bool plots = true;
  std::vector<std::string> command_line;
};

/// What a sweep did.
struct SweepOutcome {
  long total = 0;    ///< runs in the plan
  long present = 0;  ///< runs in the table (all journals)
  bool complete = false;
  bool wrote_table = false;        ///< this process wrote results.* (rank 0, complete)
  std::array<long, 5> verdicts{};  ///< over the table, by Verdict
  std::vector<std::string> files;
  SweepRunReport run;
  JournalReadReport journals;
  int rank = 0, ranks = 1;
  SweepShard shard;  ///< the runs this process took
  std::string plan;  ///< fingerprint
};

/// Another rank of an MPI job refused the sweep (and said why): this rank stops with `status`
/// without repeating the message.
class PeerRefusal : public std::runtime_error {
 public:
  PeerRefusal(int status) : std::runtime_error("another rank refused the sweep"), status_(status) {}
  int status() const { return status_; }

 private:
  int status_;
};

/// The whole sweep: reads and plans the sweep file (UsageError, nothing written: every run's
/// config is checked first), opens the output directory (SweepDirectory's rules), runs this
/// process's share of the runs on threads with each row journaled as it finishes, then collects
/// every journal (and, under MPI, every rank's rows on rank 0) into the table and, once every run
/// is in, writes results.csv/json, the stability map and run_info.json. With `merge_only` it only
/// collects and writes; an incomplete sweep is then a std::runtime_error saying how many runs
/// are missing. `progress` gets every finished run; `info` one-line messages; `warn` (on rank 0)
/// the plan's warnings (SweepSpec::warnings: deprecated key spellings), before anything runs.
SweepOutcome ExecuteSweep(const SweepRequest& request, const MpiSession& mpi,
                          const std::function<void(const SweepProgress&)>& progress = {},
                          const std::function<void(const std::string&)>& info = {},
                          const std::function<void(const std::string&)>& warn = {});

}  // namespace forcesync::study
