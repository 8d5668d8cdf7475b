// Sweeps run for real (the closed-form arm with rk4, 2 s runs, so that the whole file takes a few
// seconds): the table does not depend on the thread count or on how the work was split and
// resumed, a diverging run is a row, and the directory rules hold.

#include "study/sweep_study.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "study/stability_map.h"
#include "study/sweep_directory.h"
#include "study/usage_error.h"
#include "tests/study/sweep_test_keys.h"
#include "tests/support/test_directory.h"

namespace forcesync::study {
namespace {

namespace fs = std::filesystem;
namespace k = test_keys;
using ::testing::HasSubstr;

class SweepStudyTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = scratch_.path();
    sweep_file_ = (dir_ / "sweep.yaml").string();
    // 3 gains × 3 Monte Carlo humans; γ = 5 diverges within the 2 s.
    Write(sweep_file_,
          std::string("name: test\nbase:\n  ") + k::kDuration +
              ": 2\n  arm.backend: closed-form\n  " + k::kIntegrator +
              ": rk4\n  integrator.fixed_step: 0.001\n  " + k::kLogPeriod +
              ": 0.01\ngrid:\n  adaptive.gamma: [0.01, 0.1, 5]\n"
              "monte_carlo:\n  runs: 3\n  seed: 5\n  parameters:\n"
              "    human.k_h: {uniform: [20, 200]}\n    human.k1: {uniform: [0, 0.5]}\n");
  }
  static void Write(const std::string& path, const std::string& text) {
    std::ofstream(path, std::ios::binary) << text;
  }
  static std::string Read(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }
  SweepRequest Request(const std::string& out, int threads) const {
    SweepRequest r;
    r.sweep_file = sweep_file_;
    r.out = dir_ / out;
    r.threads = threads;
    r.plots = false;
    return r;
  }
  forcesync::test::TestDirectory scratch_{"sweep_study_test"};
  fs::path dir_;
  std::string sweep_file_;
  MpiSession mpi_;  // one rank: no launcher in the environment
};

TEST_F(SweepStudyTest, OneAndTwoThreadsGiveTheSameTableAndADivergingRunIsARow) {
  std::vector<long> progress_done;
  const SweepOutcome one = ExecuteSweep(Request("one", 1), mpi_);
  const SweepOutcome two = ExecuteSweep(
      Request("two", 2), mpi_, [&](const SweepProgress& p) { progress_done.push_back(p.done); });
  ASSERT_TRUE(one.complete);
  ASSERT_TRUE(two.complete);
  EXPECT_EQ(one.total, 9);
  EXPECT_EQ(two.run.threads, 2);
  EXPECT_EQ(progress_done.size(), 9u);
  EXPECT_EQ(progress_done.back(), 9);
  const std::string csv = Read(dir_ / "one" / "results.csv");
  EXPECT_EQ(csv, Read(dir_ / "two" / "results.csv"));
  EXPECT_EQ(Read(dir_ / "one" / "results.json"), Read(dir_ / "two" / "results.json"));
  // γ = 5 (runs 6..8) diverges; γ = 0.01 and 0.1 run to the end.
  EXPECT_EQ(one.verdicts[static_cast<size_t>(Verdict::kDiverged)], 3) << csv;
  EXPECT_EQ(one.verdicts[static_cast<size_t>(Verdict::kFailed)], 0) << csv;
  EXPECT_THAT(csv, HasSubstr("\n8,5,"));
  EXPECT_THAT(csv, HasSubstr(",diverged,non_finite at t = "));
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 10);
}

// docs/stability_analysis.md's verdicts of the 200-run human Monte Carlo, from the example file
// a user runs (15 s each on the default path: ≈ 40 s on two threads).
TEST_F(SweepStudyTest, TheHumanMonteCarloExampleGivesTheDocumentedVerdicts) {
  const char* source = std::getenv("FORCESYNC_SOURCE_DIR");
  ASSERT_NE(source, nullptr) << "run through ctest (it sets FORCESYNC_SOURCE_DIR)";
  SweepRequest r = Request("human", 2);
  r.sweep_file = (fs::path(source) / "examples/sweeps/human_monte_carlo.yaml").string();
  const SweepOutcome o = ExecuteSweep(r, mpi_);
  ASSERT_TRUE(o.complete);
  EXPECT_EQ(o.total, 200);
  EXPECT_EQ(o.verdicts[static_cast<size_t>(Verdict::kConverged)], 155);
  EXPECT_EQ(o.verdicts[static_cast<size_t>(Verdict::kLyapunovBroken)], 45);
  EXPECT_EQ(o.verdicts[static_cast<size_t>(Verdict::kDiverged)], 0);
  EXPECT_EQ(o.verdicts[static_cast<size_t>(Verdict::kFailed)], 0);
}

TEST_F(SweepStudyTest, ShardsAndAnInterruptedRunResumedGiveTheSameTable) {
  ExecuteSweep(Request("whole", 2), mpi_);
  // Shard 1 of 2 on its own: the table is not written yet.
  SweepRequest half = Request("split", 1);
  half.shard = SweepShard{1, 2};
  const SweepOutcome h = ExecuteSweep(half, mpi_);
  EXPECT_FALSE(h.complete);
  EXPECT_EQ(h.present, 4);
  EXPECT_FALSE(fs::exists(dir_ / "split" / "results.csv"));
  // Shard 0's journal as a killed process leaves it: two rows and a torn third.
  SweepRequest other = Request("split", 1);
  other.shard = SweepShard{0, 2};
  other.merge_only = false;
  {
    const SweepOutcome o = ExecuteSweep(other, mpi_);
    ASSERT_TRUE(o.complete);
  }
  const fs::path journal = dir_ / "split" / "journal" / "shard-0-of-2.csv";
  std::string text = Read(journal);
  size_t cut = 0;
  for (int line = 0; line < 3; ++line) cut = text.find('\n', cut) + 1;  // header + 2 rows
  Write(journal.string(), text.substr(0, cut + 20));
  fs::remove(dir_ / "split" / "results.csv");
  // A second start without --resume is refused, naming the flag; with it the rest is run.
  EXPECT_THROW(ExecuteSweep(other, mpi_), UsageError);
  other.resume = true;
  const SweepOutcome resumed = ExecuteSweep(other, mpi_);
  EXPECT_TRUE(resumed.complete);
  EXPECT_EQ(resumed.run.resumed, 2);
  EXPECT_EQ(resumed.run.ran, 3);
  EXPECT_EQ(resumed.journals.torn_lines, 1);
  EXPECT_EQ(Read(dir_ / "split" / "results.csv"), Read(dir_ / "whole" / "results.csv"));
  // --merge rewrites the same table from the journals.
  SweepRequest merge = Request("split", 0);
  merge.merge_only = true;
  EXPECT_TRUE(ExecuteSweep(merge, mpi_).wrote_table);
  EXPECT_EQ(Read(dir_ / "split" / "results.csv"), Read(dir_ / "whole" / "results.csv"));
}

TEST_F(SweepStudyTest, ADirectoryOfAnotherSweepIsRefusedAndBadFilesWriteNothing) {
  ExecuteSweep(Request("a", 2), mpi_);
  Write(sweep_file_, Read(sweep_file_) + "criteria: {converged_rms: 0.5}\n");
  SweepRequest again = Request("a", 2);
  again.resume = true;
  try {
    ExecuteSweep(again, mpi_);
    FAIL();
  } catch (const UsageError& e) {
    EXPECT_THAT(e.what(), HasSubstr("holds another sweep"));
  }
  Write(sweep_file_, "grid:\n  human.k_h: [20, oops]\n");
  try {
    ExecuteSweep(Request("never", 1), mpi_);
    FAIL();
  } catch (const UsageError& e) {
    EXPECT_THAT(e.what(), HasSubstr("sweep.yaml:2: grid: human.k_h: 'oops' is not a number"));
  }
  EXPECT_FALSE(fs::exists(dir_ / "never"));
  SweepRequest merge = Request("nothing", 1);
  merge.merge_only = true;
  EXPECT_THROW(ExecuteSweep(merge, mpi_), UsageError);
}

TEST_F(SweepStudyTest, TheStabilityMapAndTheMeasuredBoundaryOfAnAxis) {
  Write(sweep_file_,
        std::string("base:\n  ") + k::kDuration + ": 4\n  arm.backend: closed-form\n  " +
            k::kIntegrator +
            ": rk4\n  integrator.fixed_step: 0.001\ngrid:\n"
            "  adaptive.gamma: {log: [0.01, 10], count: 4}\n"
            "map: {x: adaptive.gamma, stable: [converged, bounded, lyapunov_broken]}\n");
  SweepRequest r = Request("map", 2);
  r.plots = std::system("gnuplot --version > /dev/null 2>&1") == 0;
  const SweepOutcome o = ExecuteSweep(r, mpi_);
  ASSERT_TRUE(o.complete);
  const SweepPlan plan = SweepPlan::Make(ReadSweepSpec(sweep_file_));
  const SweepDirectory dir = SweepDirectory::Open(r.out, plan, SweepShard{}, true, true);
  const SweepTable table(plan, dir.ReadRows());
  // γ = 0.1 runs to the end but breaks Theorem 1's L2 budget (∫ f² = 0.86 > k_h V1(0) = 0.74:
  // V1(0) = θ̃ᵀθ̃/2γ shrinks with γ); γ = 1 and 10 diverge.
  EXPECT_EQ(table.VerdictOf(*table.Find(1)), Verdict::kLyapunovBroken) << table.CsvText();
  const AxisBoundary b = MeasureAxisBoundary(table, "adaptive.gamma");
  ASSERT_TRUE(b.estimate) << table.CsvText();
  EXPECT_EQ(*b.last_stable, 0.1);
  EXPECT_EQ(*b.first_unstable, 1.0);
  EXPECT_NEAR(*b.estimate, std::sqrt(0.1), 1e-15);
  const std::string data = MakeStabilityMap(table).DataText();
  EXPECT_TRUE(data.find(" 1742928\n") != std::string::npos ||  // converged #1a9850
              data.find(" 16703627\n") != std::string::npos)   // bounded #fee08b
      << data;
  EXPECT_THAT(data, HasSubstr(" 14102567\n"));  // diverged #d73027
  if (r.plots) {
    EXPECT_TRUE(fs::exists(r.out / "stability_map.png"));
  }
}

}  // namespace
}  // namespace forcesync::study
