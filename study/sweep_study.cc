#include "study/sweep_study.h"

#include <fstream>
#include <sstream>
#include <thread>

#include "study/run_output.h"
#include "study/sweep_directory.h"
#include "study/sweep_plan.h"
#include "study/sweep_row.h"
#include "study/sweep_table.h"
#include "study/usage_error.h"

namespace forcesync::study {
namespace {

constexpr int kUsage = 2;

// Runs `step` on this rank and agrees with the others on whether every rank managed: a rank whose
// step threw rethrows its own error, the others throw PeerRefusal.
template <class Step>
void Collectively(const MpiSession& mpi, Step&& step) {
  std::exception_ptr error;
  int status = 0;
  try {
    step();
  } catch (const UsageError&) {
    error = std::current_exception();
    status = kUsage;
  } catch (...) {
    error = std::current_exception();
    status = 1;
  }
  const int agreed = mpi.AgreeMax(status);
  if (error) std::rethrow_exception(error);
  if (agreed != 0) throw PeerRefusal(agreed);
}

std::string ReadWhole(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

SweepOutcome ExecuteSweep(const SweepRequest& request, const MpiSession& mpi,
                          const std::function<void(const SweepProgress&)>& progress,
                          const std::function<void(const std::string&)>& info,
                          const std::function<void(const std::string&)>& warn) {
  auto say = [&](const std::string& line) {
    if (info) info(line);
  };
  SweepOutcome outcome;
  outcome.rank = mpi.rank();
  outcome.ranks = mpi.size();
  outcome.shard = request.shard.Split(mpi.rank(), mpi.size());
  if (request.merge_only && mpi.size() > 1)
    throw UsageError("--merge runs in one process (not under mpirun)");
  if (request.merge_only && request.resume)
    throw UsageError(
        "--merge and --resume together: --merge runs nothing (it collects the journals), --resume "
        "runs what they lack; give one");

  std::optional<SweepPlan> plan;
  Collectively(mpi, [&] {
    plan.emplace(SweepPlan::Make(ReadSweepSpec(request.sweep_file, request.rig), request.sets,
                                 request.max_runs));
  });
  outcome.total = plan->size();
  outcome.plan = plan->fingerprint();
  if (mpi.rank() == 0 && warn)
    for (const std::string& w : plan->spec().warnings) warn(w);

  // Rank 0 first: it writes plan.json, which the other ranks then find.
  std::optional<SweepDirectory> dir;
  auto open = [&] {
    dir.emplace(SweepDirectory::Open(request.out, *plan, outcome.shard, request.resume,
                                     request.merge_only));
  };
  Collectively(mpi, [&] {
    if (mpi.rank() == 0) open();
  });
  Collectively(mpi, [&] {
    if (mpi.rank() != 0) open();
  });

  std::vector<SweepRow> gathered;
  if (!request.merge_only) {
    std::optional<SweepJournal> journal;
    Collectively(mpi, [&] {
      journal.emplace(dir->JournalPath(outcome.shard), plan->fingerprint(),
                      SweepColumns(*plan).size());
    });
    std::set<long> done;
    for (const SweepRow& row : dir->ReadRows()) done.insert(row.index);
    SweepRunOptions options;
    options.shard = outcome.shard;
    const int cores = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
    options.threads =
        request.threads > 0 ? request.threads : std::max(1, cores / std::max(1, mpi.local_size()));
    const long shard_runs = std::max(
        0L, (plan->size() - outcome.shard.index + outcome.shard.count - 1) / outcome.shard.count);
    const int capped = SweepRunOptions::ThreadCap(options.threads, shard_runs, cores);
    if (request.threads > capped && mpi.rank() == 0 && warn)
      warn(
          Printf("--threads %d capped at %d: at most one thread per run of this process (%ld) and "
                 "%d per hardware core (%d cores)",
                 request.threads, capped, shard_runs, SweepRunOptions::kThreadsPerCore, cores));
    options.threads = capped;
    options.progress = progress;
    say(Printf("sweep: plan %s, %ld runs; this process: shard %s, %d thread(s)%s",
               plan->fingerprint().c_str(), plan->size(), outcome.shard.Text().c_str(),
               options.threads,
               mpi.size() > 1 ? Printf(", rank %d of %d", mpi.rank(), mpi.size()).c_str() : ""));
    Collectively(mpi, [&] { outcome.run = RunSweep(*plan, done, &*journal, options); });
    if (outcome.run.resumed > 0)
      say(Printf("sweep: resumed: %ld run(s) of this shard were already done",
                 outcome.run.resumed));
    // Every rank's own journal goes to rank 0 (no shared file system needed for the merge).
    const std::vector<std::string> parts = mpi.Gather(ReadWhole(journal->path()));
    for (const std::string& text : parts)
      SweepJournal::ParseText(text, plan->fingerprint(), SweepColumns(*plan).size(), plan->size(),
                              &gathered, nullptr, VerdictColumn(*plan));
  }
  if (mpi.rank() != 0) return outcome;

  std::vector<SweepRow> rows = dir->ReadRows(&outcome.journals);
  rows.insert(rows.end(), gathered.begin(), gathered.end());
  const SweepTable table(*plan, SweepJournal::Merge(std::move(rows), nullptr));
  outcome.present = static_cast<long>(table.rows().size());
  outcome.complete = table.complete();
  outcome.verdicts = table.VerdictCounts();
  if (outcome.journals.torn_lines > 0)
    say(Printf("sweep: %ld torn journal line(s) ignored (their runs were run again or are missing)",
               outcome.journals.torn_lines));
  if (!outcome.complete) {
    if (request.merge_only)
      throw std::runtime_error(
          Printf("--merge: %ld of %ld runs are in '%s'; %ld are missing (run "
                 "the missing shards, with --resume if they were cut off)",
                 outcome.present, outcome.total, request.out.c_str(), table.missing()));
    say(
        Printf("sweep: %ld of %ld runs are in '%s'; the table is written when every shard is done "
               "(or run 'forcesync sweep --merge')",
               outcome.present, outcome.total, request.out.c_str()));
    return outcome;
  }
  nlohmann::json run_info = {
      {"plan", plan->fingerprint()},
      {"rig", std::string(plan->rig().name())},
      {"runs", plan->size()},
      {"ran_here", outcome.run.ran},
      {"resumed_here", outcome.run.resumed},
      {"threads", outcome.run.threads},
      {"ranks", mpi.size()},
      {"shard", request.shard.Text()},
      {"wall_time", outcome.run.wall_time},
      {"run_time", outcome.run.run_time},
      {"parallel_efficiency_estimate",
       outcome.run.wall_time > 0 && outcome.run.threads > 0
           ? outcome.run.run_time / outcome.run.wall_time / outcome.run.threads
           : 0.0},
      {"command_line", request.command_line}};
  outcome.files = dir->WriteOutputs(table, request.plots, run_info);
  outcome.wrote_table = true;
  return outcome;
}

}  // namespace forcesync::study
