#include "study/sweep_runner.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "study/loop_run.h"
#include "study/run_output.h"

namespace forcesync::study {

int SweepRunOptions::ThreadCap(int requested, long runs, int cores) {
  const long cap = std::min<long>({static_cast<long>(std::max(1, requested)), std::max(1L, runs),
                                   static_cast<long>(kThreadsPerCore) * std::max(1, cores)});
  return static_cast<int>(cap);
}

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
  const int cores = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  const int requested = options.threads > 0 ? options.threads : cores;
  const long to_do = static_cast<long>(pending.size());
  const int threads = SweepRunOptions::ThreadCap(requested, to_do, cores);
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
    // Every worker waits at the gate until all have started: a failed start runs nothing.
    std::mutex gate_mutex;
    std::condition_variable gate;
    bool open = false, cancelled = false;
    auto gated = [&] {
      {
        std::unique_lock<std::mutex> lock(gate_mutex);
        gate.wait(lock, [&] { return open || cancelled; });
        if (cancelled) return;
      }
      worker();
    };
    std::vector<std::jthread> pool;
    pool.reserve(static_cast<size_t>(threads));
    try {
      for (int t = 0; t < threads; ++t) pool.emplace_back(gated);
    } catch (const std::exception& e) {  // std::system_error (EAGAIN), or std::bad_alloc
      const size_t started = pool.size();
      {
        std::lock_guard<std::mutex> lock(gate_mutex);
        cancelled = true;
      }
      gate.notify_all();
      pool.clear();  // joins the started workers, which run nothing
      throw std::runtime_error(
          Printf("could not start worker thread %zu of %d (%s); no run was "
                 "started: give fewer --threads (the system's limit of "
                 "threads or memory was reached)",
                 started + 1, threads, e.what()));
    }
    {
      std::lock_guard<std::mutex> lock(gate_mutex);
      open = true;
    }
    gate.notify_all();
  }
  report.wall_time = std::chrono::duration<double>(Clock::now() - start).count();
  if (journal_error) std::rethrow_exception(journal_error);
  return report;
}

}  // namespace forcesync::study
