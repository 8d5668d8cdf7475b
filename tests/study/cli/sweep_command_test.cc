// `forcesync sweep` and `forcesync linearize` run as a user runs them: a real process
// (posix_spawn), real files in a temporary directory; and `mpirun -np 2 forcesync sweep` against
// the single-process table, byte for byte.

#include <fcntl.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "tests/study/sweep_test_keys.h"
#include "tests/support/test_directory.h"

extern char** environ;

namespace {

namespace fs = std::filesystem;
namespace k = forcesync::study::test_keys;
using ::testing::HasSubstr;

struct Outcome {
  int status = -1;
  std::string err;
};

std::string Read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

class SweepCommandTest : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = scratch_.path(); }

  // Runs `program args…` with stdout to /dev/null and stderr captured.
  Outcome Run(const std::string& program, std::vector<std::string> args) const {
    const fs::path err = dir_ / "stderr.txt";
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err.c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
    std::vector<char*> argv;
    std::string p = program;
    argv.push_back(p.data());
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    pid_t pid = 0;
    Outcome o;
    if (posix_spawnp(&pid, p.c_str(), &actions, nullptr, argv.data(), environ) != 0) return o;
    posix_spawn_file_actions_destroy(&actions);
    int status = 0;
    waitpid(pid, &status, 0);
    o.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    o.err = Read(err);
    return o;
  }
  Outcome Forcesync(std::vector<std::string> args) const {
    return Run(FORCESYNC_BINARY, std::move(args));
  }

  std::string WriteSweep(const std::string& name, const std::string& text) const {
    const std::string path = (dir_ / name).string();
    std::ofstream(path) << text;
    return path;
  }
  // Six short runs of the default path (Simbody arm, CVODE): 2 gains × 3 Monte Carlo humans.
  /// Two gains × three Monte Carlo humans of `rig`, 1 s each (the human's ranges in the rig's
  /// units: the arm's N/m and N s/m, the wrist's N m/rad and N m s/rad).
  std::string SmallSweep(const std::string& rig = "arm") const {
    const bool arm = rig == "arm";
    return WriteSweep(rig + "_small.yaml", "rig: " + rig + "\nbase:\n  " + k::kDuration +
                                               ": 1\n  " + k::kLogPeriod +
                                               ": 0.01\ngrid:\n  adaptive.gamma: [0.01, 0.05]\n"
                                               "monte_carlo:\n  runs: 3\n  seed: 3\n  parameters:\n"
                                               "    human.k_h: {uniform: " +
                                               (arm ? "[20, 200]" : "[1, 4]") +
                                               "}\n"
                                               "    human.c_h: {uniform: " +
                                               (arm ? "[0.5, 5]" : "[0.05, 0.2]") + "}\n");
  }
  forcesync::test::TestDirectory scratch_{"sweep_cli_test"};
  fs::path dir_;
};

TEST_F(SweepCommandTest, BadSweepFilesAndFlagsExitTwoWithOneLineAndWriteNothing) {
  struct Case {
    std::string text, expected;
    std::vector<std::string> extra;
  };
  const std::vector<Case> cases = {
      {"grid:\n  human.kh: [1, 2]\n", "bad.yaml:2: grid: unknown config key 'human.kh'", {}},
      {"grid:\n  human.k_h: {lin: [5, 5], count: 4}\n",
       "bad.yaml:2: grid: key 'human.k_h': an empty range",
       {}},
      {"grid:\n  human.k_h: [20, abc]\n", "bad.yaml:2: grid: human.k_h: 'abc' is not a number", {}},
      {"grid:\n  human.k_h: [20, 50]\n",
       "--shard '2/2': i = 2 is outside 0..1",
       {"--shard", "2/2"}},
      {"grid:\n  human.k_h: [20, 50]\n", "--shard 'x': expected i/N", {"--shard", "x"}},
  };
  for (const Case& c : cases) {
    const std::string file = WriteSweep("bad.yaml", c.text);
    std::vector<std::string> args = {"sweep", "--config", file, "--out", (dir_ / "out").string()};
    args.insert(args.end(), c.extra.begin(), c.extra.end());
    const Outcome o = Forcesync(args);
    EXPECT_EQ(o.status, 2) << c.text << o.err;
    EXPECT_THAT(o.err, HasSubstr(c.expected)) << o.err;
    EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << o.err;
    EXPECT_FALSE(fs::exists(dir_ / "out")) << c.text;
  }
  const Outcome missing = Forcesync({"sweep", "--out", (dir_ / "out").string()});
  EXPECT_EQ(missing.status, 2);
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

TEST_F(SweepCommandTest, ASweepWritesItsTableOnceAndResumesOnlyWhenAsked) {
  const std::string file = SmallSweep();
  const std::string out = (dir_ / "out").string();
  const Outcome first = Forcesync({"sweep", "--config", file, "--out", out, "--no-plots"});
  ASSERT_EQ(first.status, 0) << first.err;
  EXPECT_THAT(first.err, HasSubstr("sweep: 6/6 runs"));
  EXPECT_THAT(first.err, HasSubstr("ETA"));
  const std::string csv = Read(dir_ / "out" / "results.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 7);
  const nlohmann::json json = nlohmann::json::parse(Read(dir_ / "out" / "results.json"));
  EXPECT_EQ(json["rows"].size(), 6u);
  EXPECT_EQ(json["sweep"]["monte_carlo"]["seed"], 3);
  EXPECT_TRUE(json["rows"][0].contains("interaction_work"));
  const Outcome again = Forcesync({"sweep", "--config", file, "--out", out, "--no-plots"});
  EXPECT_EQ(again.status, 2);
  EXPECT_THAT(again.err, HasSubstr("--resume"));
  const Outcome resumed =
      Forcesync({"sweep", "--config", file, "--out", out, "--no-plots", "--resume"});
  EXPECT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_EQ(Read(dir_ / "out" / "results.csv"), csv);
}

TEST_F(SweepCommandTest, TwoShardsInOneDirectoryMakeTheSingleProcessTable) {
  const std::string file = SmallSweep();
  ASSERT_EQ(
      Forcesync({"sweep", "--config", file, "--out", (dir_ / "one").string(), "--no-plots", "-q"})
          .status,
      0);
  const std::string split = (dir_ / "split").string();
  const Outcome a =
      Forcesync({"sweep", "--config", file, "--out", split, "--shard", "0/2", "--no-plots"});
  ASSERT_EQ(a.status, 0) << a.err;
  EXPECT_THAT(a.err, HasSubstr("3 of 6 runs"));
  EXPECT_FALSE(fs::exists(dir_ / "split" / "results.csv"));
  const Outcome merge_early = Forcesync({"sweep", "--config", file, "--out", split, "--merge"});
  EXPECT_EQ(merge_early.status, 1);
  EXPECT_THAT(merge_early.err, HasSubstr("3 are missing"));
  ASSERT_EQ(
      Forcesync({"sweep", "--config", file, "--out", split, "--shard", "1/2", "--no-plots", "-q"})
          .status,
      0);
  EXPECT_EQ(Read(dir_ / "split" / "results.csv"), Read(dir_ / "one" / "results.csv"));
  EXPECT_EQ(Read(dir_ / "split" / "results.json"), Read(dir_ / "one" / "results.json"));
}

TEST_F(SweepCommandTest, LinearizeWritesItsModesAndPredictsABoundary) {
  const std::string out = (dir_ / "lin").string();
  const Outcome o = Forcesync({"linearize", "--plant", "analytic", "--out", out, "--boundary",
                               "inner.K2", "--from", "10", "--to", "200", "--tolerance", "0.01"});
  ASSERT_EQ(o.status, 0) << o.err;
  EXPECT_THAT(o.err, HasSubstr("equilibrium at t0 = 15 s"));
  EXPECT_THAT(o.err, HasSubstr("predicted boundary inner.K2 = 7"));
  const nlohmann::json j = nlohmann::json::parse(Read(dir_ / "lin" / "linearization.json"));
  EXPECT_TRUE(j["stable"].get<bool>());
  EXPECT_TRUE(j["boundary"]["found"].get<bool>());
  EXPECT_GT(j["modes"].size(), 3u);
  const Outcome bad = Forcesync({"linearize", "--out", out, "--about", "orbit"});
  EXPECT_EQ(bad.status, 2);
  EXPECT_THAT(bad.err, HasSubstr("--about 'orbit' is unknown"));
  const Outcome learning = Forcesync({"linearize", "--out", (dir_ / "l2").string(), "--set",
                                      std::string(k::kScenario) + "=periodic", "--set",
                                      std::string(k::kController) + "=learning"});
  EXPECT_EQ(learning.status, 2);
  EXPECT_THAT(learning.err, HasSubstr("dynamic states"));
}

TEST_F(SweepCommandTest, AnOldKeySpellingRunsUnderItsNewNameWithAWarningEvenWhenQuiet) {
  const std::string file =
      WriteSweep("old.yaml",
                 "base:\n  duration: 1\n  arm.backend: closed-form\n  integrator.method: rk4\n"
                 "grid:\n  controller_period: [0.001, 0.002]\n");
  const Outcome o = Forcesync({"sweep", "--config", file, "--out", (dir_ / "old").string(),
                               "--no-plots", "-q", "--set", "log_period=0.01"});
  ASSERT_EQ(o.status, 0) << o.err;
  EXPECT_THAT(o.err, HasSubstr("warning: " + file +
                               ":2: key 'duration' is deprecated: use 'run.duration'"));
  EXPECT_THAT(o.err, HasSubstr(":6: key 'controller_period' is deprecated"));
  EXPECT_THAT(o.err, HasSubstr("--set log_period=0.01: key 'log_period' is deprecated"));
  EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 3) << o.err;
  EXPECT_EQ(Read(dir_ / "old" / "results.csv").rfind("index,controller.period,verdict,", 0), 0u);
  const Outcome lin = Forcesync({"linearize", "--plant", "analytic", "-q", "--out",
                                 (dir_ / "lin").string(), "--set", "controller_period=0.001"});
  ASSERT_EQ(lin.status, 0) << lin.err;
  EXPECT_THAT(lin.err, HasSubstr("key 'controller_period' is deprecated"));
}

// One sweep file, two rigs: only its top-level `rig:` differs (the keys are the same on every
// rig); the table's rows are the rig's, in the rig's units, and `--rig` must agree with the file.
TEST_F(SweepCommandTest, OneSweepFileRunsOnEitherRigByItsTopLevelRig) {
  const std::string body =
      "base:\n  run.duration: 1\n  log.period: 0.01\n  run.controller: adaptive\n"
      "grid:\n  adaptive.gamma: [0.01, 0.05]\n  controller.period: [0.001, 0.002]\n";
  for (const std::string rig : {"arm", "wrist"}) {
    SCOPED_TRACE(rig);
    const std::string file = WriteSweep(rig + "_same.yaml", "rig: " + rig + "\n" + body);
    const fs::path out = dir_ / (rig + "_same");
    const Outcome o = Forcesync({"sweep", "--config", file, "--out", out.string(), "--no-plots",
                                 "-q", "--set", "arm.backend=analytic"});
    if (rig == "wrist") {  // the arm's key is not the wrist's: refused, naming it
      EXPECT_EQ(o.status, 2);
      EXPECT_THAT(o.err, HasSubstr("arm.backend"));
      ASSERT_EQ(
          Forcesync({"sweep", "--config", file, "--out", out.string(), "--no-plots", "-q"}).status,
          0);
    } else {
      ASSERT_EQ(o.status, 0) << o.err;
    }
    const nlohmann::json j = nlohmann::json::parse(Read(out / "results.json"));
    EXPECT_EQ(j["rows"].size(), 4u);
    EXPECT_THAT(Read(out / "run_info.json"), HasSubstr("\"" + rig + "\""));
    const std::string csv = Read(out / "results.csv");
    EXPECT_THAT(csv, HasSubstr(rig == "arm" ? "max_joint_error" : "max_tracking_error"));
    const Outcome other =
        Forcesync({"sweep", "--config", file, "--rig", rig == "arm" ? "wrist" : "arm", "--out",
                   (dir_ / (rig + "_disagree")).string(), "--no-plots"});
    EXPECT_EQ(other.status, 2) << other.err;
    EXPECT_FALSE(fs::exists(dir_ / (rig + "_disagree")));
  }
}

// `linearize --rig wrist`: damping control's equilibrium, and the impedance.c_d boundary that the
// wrist's sweep measures between 0.0500 and 0.0525 (tests/rigs/wrist_linearization_test.cc).
TEST_F(SweepCommandTest, LinearizeRigWristPredictsTheDampingBoundary) {
  const std::string out = (dir_ / "lin_wrist").string();
  const Outcome o =
      Forcesync({"linearize", "--rig", "wrist", "--set", "run.controller=impedance", "--out", out,
                 "--boundary", "impedance.c_d", "--from", "0.001", "--to", "0.8"});
  ASSERT_EQ(o.status, 0) << o.err;
  const nlohmann::json j = nlohmann::json::parse(Read(dir_ / "lin_wrist" / "linearization.json"));
  EXPECT_TRUE(j["stable"].get<bool>());
  ASSERT_TRUE(j["boundary"]["found"].get<bool>()) << j["boundary"].dump();
  const double boundary = j["boundary"]["boundary"].get<double>();
  EXPECT_GT(boundary, 0.0500);
  EXPECT_LT(boundary, 0.0525);
}

// Issue 9: `mpirun -np 2 forcesync sweep …` splits the runs and rank 0 merges the table, equal
// byte for byte to the single-process one.
// On either rig (the sweep file names it).
TEST_F(SweepCommandTest, MpiTwoRanksGiveTheSingleProcessTable) {
#ifndef FORCESYNC_MPIEXEC
  GTEST_SKIP() << "built without MPI";
#else
  for (const std::string rig : {"arm", "wrist"}) {
    SCOPED_TRACE(rig);
    const std::string file = SmallSweep(rig);
    const fs::path one = dir_ / (rig + "_one"), split = dir_ / (rig + "_mpi");
    ASSERT_EQ(Forcesync({"sweep", "--config", file, "--out", one.string(), "--threads", "1",
                         "--no-plots", "-q"})
                  .status,
              0);
    const Outcome mpi = Run(FORCESYNC_MPIEXEC,
                            {"--allow-run-as-root", "--oversubscribe", "-np", "2", FORCESYNC_BINARY,
                             "sweep", "--config", file, "--out", split.string(), "--no-plots"});
    ASSERT_EQ(mpi.status, 0) << mpi.err;
    EXPECT_THAT(mpi.err, HasSubstr("rank 0 of 2"));
    EXPECT_TRUE(fs::exists(split / "journal" / "shard-0-of-2.csv"));
    EXPECT_TRUE(fs::exists(split / "journal" / "shard-1-of-2.csv"));
    EXPECT_EQ(Read(split / "results.csv"), Read(one / "results.csv"));
    EXPECT_EQ(Read(split / "results.json"), Read(one / "results.json"));
    EXPECT_THAT(Read(one / "run_info.json"), HasSubstr("\"" + rig + "\""));
  }
#endif
}

}  // namespace
