#include "study/sweep_runner.h"

#include <atomic>
#include <chrono>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "study/loop_run.h"

namespace forcesync::study {

SweepRunReport RunSweep(const SweepPlan& plan, const std::set<long>& done, SweepJournal* journal,
                        const SweepRunOptions& options) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  std::vector<long> pending;
  SweepRunReport report;
  for (long i = options.shard.index; i < plan.size(); i += options.shard.count) {
    if (done.count(i))
      ++report.resumed;
    else
      pending.push_back(i);
  }
  int threads =
      options.threads > 0 ? options.threads : static_cast<int>(std::thread::hardware_concurrency());
  threads =
      std::max(1, std::min<int>(threads, std::max<long>(1, static_cast<long>(pending.size()))));
  report.threads = threads;

  std::atomic<size_t> next{0};
  std::mutex mutex;  // guards progress, report and the first journal error
  std::exception_ptr journal_error;
  SweepProgress progress;
  progress.to_do = static_cast<long>(pending.size());
  progress.resumed = report.resumed;

  auto worker = [&] {
    for (;;) {
      const size_t k = next.fetch_add(1);
      if (k >= pending.size()) return;
      {
        std::lock_guard<std::mutex> lock(mutex);
        if (journal_error) return;
      }
      const long index = pending[k];
      const auto run_start = Clock::now();
      SweepRow row;
      try {
        const RunResult result = RunLoop(plan.rig(), *plan.Config(index));
        row = MakeSweepRow(plan, index, result);
      } catch (const std::exception& e) {
        row = MakeFailedRow(plan, index, e.what());
      }
      const double run_seconds = std::chrono::duration<double>(Clock::now() - run_start).count();
      try {
        journal->Append(row);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!journal_error) journal_error = std::current_exception();
        return;
      }
      const Verdict verdict = ParseVerdict(row.fields[VerdictColumn(plan)]);
      std::lock_guard<std::mutex> lock(mutex);
      ++report.ran;
      report.run_time += run_seconds;
      ++report.verdicts[static_cast<size_t>(verdict)];
      ++progress.done;
      ++progress.verdicts[static_cast<size_t>(verdict)];
      progress.elapsed = std::chrono::duration<double>(Clock::now() - start).count();
      progress.eta = progress.elapsed / static_cast<double>(progress.done) *
                     static_cast<double>(progress.to_do - progress.done);
      progress.last_index = index;
      progress.last_verdict = verdict;
      if (options.progress) options.progress(progress);
    }
  };
  if (threads == 1) {
    worker();
  } else {
    std::vector<std::jthread> pool;
    for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
  }
  report.wall_time = std::chrono::duration<double>(Clock::now() - start).count();
  if (journal_error) std::rethrow_exception(journal_error);
  return report;
}

}  // namespace forcesync::study
