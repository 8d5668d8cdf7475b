// The forcesync tool tried as a careless or hostile user would (issue 8): every row of the
// issue's table, and what the hardening added (resource limits, atomic and complete outputs,
// signals, whole-config checks, --json, --cases/--jobs, the docs), each run as a real process on
// real files. Every usage error must be one line, exit status 2 and write nothing; a run that can
// only fail while it runs exits 1 with a complete summary and the log so far. Each of those is
// measured (wait4's rusage: CPU time and peak resident memory of the process) against the
// acceptance bounds of 2 s of CPU and 200 MB: CPU time, not wall time, because the machine is
// shared (wall time is only bounded generously, as a hang check).

#include <fcntl.h>
#include <grp.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "study/sweep_journal.h"
#include "tests/support/emulate_process.h"
#include "tests/support/test_directory.h"

extern char** environ;

namespace {

namespace fs = std::filesystem;

#ifndef FORCESYNC_BINARY
#error "FORCESYNC_BINARY must name the forcesync executable"
#endif
#ifndef FORCESYNC_SOURCE_DIR
#error "FORCESYNC_SOURCE_DIR must name the source tree (for docs/cli.md)"
#endif

constexpr double kMaxCpuSeconds = 2.0;  // the acceptance bounds, per process
constexpr long kMaxRssKb = 200 * 1024;

struct Outcome {
  int status = -1;  ///< exit status; -1 if killed by a signal (then `signal`)
  int signal = 0;
  std::string out, err;
  double cpu_seconds = 0;  ///< user + system time of the process
  long max_rss_kb = 0;     ///< peak resident set
  double wall_seconds = 0;
};

// RunOptions is filled with designated initializers naming only what a test changes.
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"

struct RunOptions {
  /// Replaces PATH in the child's environment ("" = keep).
  std::string path;
  /// RLIMIT_DATA of the child [bytes] (0 = none): its heap, not its mapped libraries.
  rlim_t data_limit = 0;
  /// Run as nobody (uid/gid 65534), as CI runs these tests as root.
  bool as_nobody = false;
  /// Called with the child's pid while it runs (e.g. to signal it).
  std::function<void(pid_t)> while_running;
  /// RLIMIT_NPROC of the child (0 = none), set after the switch to nobody (root is not bound by
  /// it): the threads it may start, counting every process of nobody's.
  rlim_t nproc_limit = 0;
  /// SIGKILL the child after this long [s] (0 = never): a read that blocks fails the test
  /// instead of hanging it.
  double kill_after = 60.0;
};

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void WriteFile(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

int CountLines(const std::string& text) {
  return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

/// Every file under `dir` (relative paths).
std::set<std::string> FilesUnder(const fs::path& dir) {
  std::set<std::string> files;
  std::error_code ec;
  if (!fs::exists(dir, ec)) return files;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) files.insert(fs::relative(e.path(), dir).string());
  return files;
}

/// A sweep journal's line for `body` (the row's CSV) with a checksum that holds.
std::string SweepJournalLine(const std::string& body) {
  char hex[16];
  std::snprintf(hex, sizeof hex, "%08x", forcesync::study::SweepJournal::Crc32(body));
  return body + "," + hex;
}

class ForcesyncHardeningTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = scratch_.path();
    io_ = dir_ / ".io";
    fs::create_directory(io_);
  }
  // Some tests take away permissions inside the directory; give them back so that it can be
  // removed.
  void TearDown() override {
    std::error_code ec;
    for (const auto& e : fs::recursive_directory_iterator(dir_, ec))
      fs::permissions(e.path(), fs::perms::owner_all, fs::perm_options::add, ec);
  }

  /// Runs forcesync with `args` in a forked child (so that limits and a lower uid can be set
  /// there), stdout and stderr in files outside the output directories.
  Outcome Run(const std::vector<std::string>& args, const RunOptions& options = {}) {
    std::vector<std::string> argv_s{FORCESYNC_BINARY};
    argv_s.insert(argv_s.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : argv_s) argv.push_back(a.data());
    argv.push_back(nullptr);
    std::vector<std::string> env_s;
    for (char** e = environ; *e != nullptr; ++e)
      if (options.path.empty() || std::strncmp(*e, "PATH=", 5) != 0) env_s.push_back(*e);
    if (!options.path.empty()) env_s.push_back("PATH=" + options.path);
    std::vector<char*> env;
    for (auto& e : env_s) env.push_back(e.data());
    env.push_back(nullptr);
    const fs::path out_file = io_ / "stdout", err_file = io_ / "stderr";
    const int out_fd = ::open(out_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    const int err_fd = ::open(err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    const auto start = std::chrono::steady_clock::now();
    const pid_t pid = ::fork();
    if (pid == 0) {
      // Only async-signal-safe calls from here to execve.
      ::dup2(out_fd, STDOUT_FILENO);
      ::dup2(err_fd, STDERR_FILENO);
      if (options.data_limit > 0) {
        const struct rlimit limit { options.data_limit, options.data_limit };
        ::setrlimit(RLIMIT_DATA, &limit);
      }
      if (options.as_nobody) {
        const gid_t nogroup = 65534;
        if (::setgroups(1, &nogroup) != 0 || ::setgid(65534) != 0 || ::setuid(65534) != 0)
          ::_exit(126);
      }
      if (options.nproc_limit > 0) {
        const struct rlimit limit { options.nproc_limit, options.nproc_limit };
        ::setrlimit(RLIMIT_NPROC, &limit);
      }
      ::execve(argv[0], argv.data(), env.data());
      ::_exit(127);
    }
    ::close(out_fd);
    ::close(err_fd);
    Outcome o;
    if (pid < 0) {
      ADD_FAILURE() << "fork failed";
      return o;
    }
    std::atomic<bool> ended{false};
    std::thread watchdog([&] {
      const auto deadline = start + std::chrono::duration<double>(options.kill_after);
      while (options.kill_after > 0 && !ended) {
        if (std::chrono::steady_clock::now() > deadline) {
          ::kill(pid, SIGKILL);
          return;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
    });
    if (options.while_running) options.while_running(pid);
    int status = 0;
    struct rusage usage {};
    ::wait4(pid, &status, 0, &usage);
    ended = true;
    watchdog.join();
    o.wall_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (WIFEXITED(status)) o.status = WEXITSTATUS(status);
    if (WIFSIGNALED(status)) o.signal = WTERMSIG(status);
    o.cpu_seconds = usage.ru_utime.tv_sec + usage.ru_utime.tv_usec * 1e-6 + usage.ru_stime.tv_sec +
                    usage.ru_stime.tv_usec * 1e-6;
    o.max_rss_kb = usage.ru_maxrss;
    o.out = ReadFile(out_file);
    o.err = ReadFile(err_file);
    return o;
  }

  /// The acceptance bounds of the issue, measured.
  static void ExpectWithinBounds(const Outcome& o) {
    EXPECT_LE(o.cpu_seconds, kMaxCpuSeconds) << o.err;
    EXPECT_LE(o.max_rss_kb, kMaxRssKb) << o.err;
    EXPECT_LE(o.wall_seconds, 60.0) << "hang? " << o.err;  // generous: the machine is shared
  }

  /// Exit status 2, exactly one "forcesync: error: …" line containing every needle (other lines
  /// only warnings), nothing on stdout, within the bounds.
  static void ExpectUsageError(const Outcome& o, const std::vector<std::string>& needles) {
    EXPECT_EQ(o.status, 2) << o.err;
    int errors = 0;
    for (const std::string& line : Lines(o.err)) {
      if (line.rfind("forcesync: error: ", 0) == 0) {
        ++errors;
        for (const auto& n : needles)
          EXPECT_NE(line.find(n), std::string::npos) << "'" << n << "' in " << line;
      } else {
        EXPECT_EQ(line.rfind("forcesync: warning: ", 0), 0u) << line;
      }
    }
    EXPECT_EQ(errors, 1) << o.err;
    EXPECT_EQ(o.out, "");
    ExpectWithinBounds(o);
  }

  /// A run that failed while it ran: exit 1, a complete summary (status not ok, the files it
  /// lists exist, its row count that of the CSV), within the bounds.
  nlohmann::json ExpectRunFailure(const Outcome& o, const fs::path& out) {
    EXPECT_EQ(o.status, 1) << o.err;
    ExpectWithinBounds(o);
    EXPECT_TRUE(fs::exists(out / "summary.json")) << o.err;
    if (!fs::exists(out / "summary.json")) return {};
    const nlohmann::json j = nlohmann::json::parse(ReadFile(out / "summary.json"));
    ExpectCompleteSummary(j, out);
    return j;
  }

  static void ExpectCompleteSummary(const nlohmann::json& j, const fs::path& out) {
    for (const char* key : {"status", "metrics", "parameters", "statistics", "files", "warnings",
                            "plots", "trajectory", "known_instabilities"})
      EXPECT_TRUE(j.contains(key)) << key;
    std::set<std::string> listed;
    for (const auto& f : j["files"]) {
      listed.insert(f.get<std::string>());
      EXPECT_TRUE(fs::exists(out / f.get<std::string>())) << f;
    }
    if (listed.count("trajectory.csv")) {
      EXPECT_EQ(CountLines(ReadFile(out / "trajectory.csv")) - 1, j["metrics"]["rows"].get<int>());
    }
    for (const std::string& f : FilesUnder(out))
      EXPECT_EQ(f.find(".tmp"), std::string::npos) << "temporary left behind: " << f;
  }

  forcesync::test::TestDirectory scratch_{"forcesync_hardening"};
  fs::path dir_, io_;
};

// --- The table, row by row -------------------------------------------------------------

// An alias bomb: every level names the one below twice; 30 levels expand to 2^30 nodes.
std::string AliasBomb(int levels) {
  std::string yaml = "l0: &l0 {a: 1, b: 1}\n";
  for (int i = 1; i < levels; ++i) {
    const std::string me = std::to_string(i), prev = std::to_string(i - 1);
    yaml.append("l").append(me).append(": &l").append(me).append(" {a: *l").append(prev);
    yaml.append(", b: *l").append(prev).append("}\n");
  }
  return yaml;
}

TEST_F(ForcesyncHardeningTest, AliasBombsAreRefusedBeforeAnythingIsExpanded) {
  for (int levels : {30, 21}) {
    SCOPED_TRACE(levels);
    const std::string yaml = AliasBomb(levels);
    EXPECT_LT(yaml.size(), 900u);
    WriteFile(dir_ / "bomb.yaml", yaml);
    const Outcome o = Run(
        {"simulate", "--config", (dir_ / "bomb.yaml").string(), "--out", (dir_ / "out").string()});
    ExpectUsageError(o, {"bomb.yaml:", "aliases expand the document beyond"});
    EXPECT_FALSE(fs::exists(dir_ / "out"));
  }
  // An alias inside the node it names is a cycle.
  WriteFile(dir_ / "cycle.yaml", "human: &h {k_h: 60, again: *h}\n");
  ExpectUsageError(Run({"simulate", "--config", (dir_ / "cycle.yaml").string(), "--out",
                        (dir_ / "out").string()}),
                   {"cycle.yaml:1", "alias cycle"});
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

TEST_F(ForcesyncHardeningTest, ALogPeriodThatWouldFillTheDiskIsRefusedNamingTheLimitAndFlag) {
  const std::string out = (dir_ / "out").string();
  // The spelling (deprecated, so a warning line comes first) and the new one.
  for (const char* set : {"log_period=1e-9", "log.period=1e-9"}) {
    SCOPED_TRACE(set);
    const Outcome o = Run({"simulate", "--duration", "0.05", "--set", set, "--out", out});
    ExpectUsageError(
        o, {"log.period = 1e-09 s", "5e+07 rows", "the limit is 1e+06 rows", "--max-rows", "GB"});
    EXPECT_FALSE(fs::exists(out));
  }
  // Raising the limit lets a long, finely logged run through the check.
  ExpectUsageError(Run({"simulate", "--duration", "2000", "--out", out}), {"--max-rows"});
  const Outcome raised = Run({"simulate", "--duration", "2000", "--max-rows", "3e6", "--set",
                              "run.controller=bogus", "--out", out});
  ExpectUsageError(raised, {"run.controller", "bogus"});  // past the row limit, to the next check
}

TEST_F(ForcesyncHardeningTest, ADurationDerivedFromOmegaIsBoundedLikeAGivenOne) {
  const std::string out = (dir_ / "out").string();
  ExpectUsageError(
      Run({"simulate", "--scenario", "arbitrary", "--set", "intention.omega=1e-9", "--out", out}),
      {"run.duration = 6283185307", "2 pi/intention.omega", "intention.omega = 1e-09",
       "--set intention.omega=1e-9", "limit of 1000000 s"});
  // 1e6 s at the default log period: 1e9 rows (≈ 200 GB of CSV).
  ExpectUsageError(Run({"simulate", "--duration", "1e6", "--out", out}),
                   {"1e+09 rows", "--max-rows"});
  // …and at a coarse log period, 1e9 controller ticks.
  ExpectUsageError(Run({"simulate", "--duration", "1e6", "--set", "log.period=100", "--out", out}),
                   {"1e+09 simulator steps", "controller.period", "--max-steps"});
  // The wrist's periodic run lasts 6 intention.period.
  ExpectUsageError(Run({"simulate", "--rig", "wrist", "--scenario", "periodic", "--set",
                        "intention.period=1e9", "--set", "intention.stroke=0.6", "--out", out}),
                   {"run.duration = 6000000000", "intention.period"});
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(ForcesyncHardeningTest, TickAndStepRatesThatWouldHangAreRefusedValues) {
  const std::string out = (dir_ / "out").string();
  struct Case {
    std::vector<std::string> args;
    std::vector<std::string> needles;
  };
  const std::vector<Case> cases = {
      {{"--set", "controller_period=1e-9"}, {"controller.period = 1e-09", "[1e-6, 0.1] s"}},
      {{"--set", "controller.period=1e-300"}, {"controller.period = 1e-300", "[1e-6, 0.1] s"}},
      {{"--duration", "1e-310"}, {"run.duration = 1e-310", "0 or [1e-6, 1e6] s"}},
      {{"--integrator", "rk4", "--set", "integrator.fixed_step=1e-300"},
       {"integrator.fixed_step = 1e-300", ">= 1e-7 s"}},
      {{"--set", "integrator.max_step=1e-12"}, {"integrator.max_step = 1e-12", "[1e-7, inf] s"}},
      {{"--set", "integrator.rtol=1e-300"}, {"integrator.rtol = 1e-300", "[1e-12, 1)"}},
      {{"--rig", "wrist", "--set", "drive.current_period=1e-12"},
       {"drive.current_period = 1e-12", "[1e-6, controller.period = 0.001] s"}},
  };
  for (const Case& c : cases) {
    std::vector<std::string> args{"simulate"};
    args.insert(args.end(), c.args.begin(), c.args.end());
    args.insert(args.end(), {"--out", out});
    SCOPED_TRACE(c.args.back());
    ExpectUsageError(Run(args), c.needles);
    EXPECT_FALSE(fs::exists(out));
  }
  // The smallest allowed duration runs (no "tstop is behind current t" from CVODE).
  const Outcome tiny = Run({"simulate", "--duration", "1e-6", "--no-plots", "-q", "--out", out});
  EXPECT_EQ(tiny.status, 0) << tiny.err;
}

TEST_F(ForcesyncHardeningTest, WithoutGnuplotTheSummaryIsStillWrittenAndRecordsThePlotFailure) {
  const fs::path out = dir_ / "run";
  const Outcome o = Run({"simulate", "--plant", "analytic", "--duration", "0.2", "--set",
                         "plots.renderer=gnuplot", "-q", "--out", out.string()},
                        {.path = "/nonexistent"});
  const nlohmann::json j = ExpectRunFailure(o, out);
  EXPECT_NE(o.err.find("plots could not be drawn"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("--no-plots"), std::string::npos) << o.err;
  EXPECT_TRUE(j["status"]["ok"].get<bool>());  // the run itself completed
  EXPECT_FALSE(j["plots"]["written"].get<bool>());
  EXPECT_NE(j["plots"]["error"].get<std::string>().find("gnuplot is not installed"),
            std::string::npos);
  EXPECT_EQ(j["files"], nlohmann::json({"trajectory.csv", "summary.json"}));

  // paper: report.md and summary.json whatever the figures do; --no-plots needs no gnuplot.
  const fs::path paper = dir_ / "paper";
  const Outcome p = Run({"paper", "--plant", "analytic", "--set", "run.duration=0.2", "--set",
                         "plots.renderer=gnuplot", "-q", "--out", paper.string()},
                        {.path = "/nonexistent"});
  EXPECT_EQ(p.status, 1) << p.err;
  ExpectWithinBounds(p);
  EXPECT_NE(p.err.find("figures could not be drawn"), std::string::npos) << p.err;
  EXPECT_NE(ReadFile(paper / "report.md").find("The figures could not be drawn"),
            std::string::npos);
  const nlohmann::json s = nlohmann::json::parse(ReadFile(paper / "summary.json"));
  EXPECT_FALSE(s["plots"]["written"].get<bool>());
  EXPECT_FALSE(fs::exists(paper / "figures" / "fig04_position_point_to_point.png"));
  const Outcome np = Run({"paper", "--plant", "analytic", "--set", "run.duration=0.2", "--no-plots",
                          "-q", "--out", (dir_ / "paper2").string()},
                         {.path = "/nonexistent"});
  EXPECT_EQ(np.status, 0) << np.err;
}

TEST_F(ForcesyncHardeningTest, ARunIntoAnExistingDirectoryRemovesOnlyOurStaleFiles) {
  const fs::path out = dir_ / "run";
  ASSERT_EQ(Run({"simulate", "--controller", "adaptive", "--plant", "analytic", "--duration", "0.1",
                 "-q", "--out", out.string()})
                .status,
            0);
  ASSERT_TRUE(fs::exists(out / "estimates.png"));
  WriteFile(out / "notes.txt", "mine\n");                         // not ours: stays
  WriteFile(out / "trajectory.csv.tmp", "half a file\n");         // forcesync 0.1's temporary
  WriteFile(out / "force.png.tmp.999999999.3", "half a file\n");  // a writer that is gone
  const Outcome o = Run({"simulate", "--controller", "impedance", "--plant", "analytic",
                         "--duration", "0.1", "-q", "--out", out.string()});
  ASSERT_EQ(o.status, 0) << o.err;
  EXPECT_FALSE(fs::exists(out / "estimates.png"));  // the impedance run has no estimates
  EXPECT_TRUE(fs::exists(out / "notes.txt"));
  const nlohmann::json j = nlohmann::json::parse(ReadFile(out / "summary.json"));
  std::set<std::string> listed;
  for (const auto& f : j["files"]) listed.insert(f.get<std::string>());
  std::set<std::string> present = FilesUnder(out);
  present.erase("notes.txt");
  EXPECT_EQ(listed, present);
  std::set<std::string> removed;
  for (const auto& f : j["removed_stale_files"]) removed.insert(f.get<std::string>());
  EXPECT_EQ(removed, (std::set<std::string>{"estimates.png", "trajectory.csv.tmp",
                                            "force.png.tmp.999999999.3"}));
  // paper into the same directory: simulate's top-level files are stale, notes.txt stays.
  const Outcome p = Run({"paper", "--plant", "analytic", "--set", "run.duration=0.1", "--cases",
                         "arbitrary", "--no-plots", "-q", "--out", out.string()});
  ASSERT_EQ(p.status, 0) << p.err;
  EXPECT_FALSE(fs::exists(out / "trajectory.csv"));
  EXPECT_FALSE(fs::exists(out / "force.png"));
  EXPECT_TRUE(fs::exists(out / "notes.txt"));
  EXPECT_TRUE(fs::exists(out / "arbitrary-nn" / "trajectory.csv"));
  // …and a smaller --cases removes the previous run's directories it does not rewrite.
  const Outcome q = Run({"paper", "--plant", "analytic", "--set", "run.duration=0.1", "--cases",
                         "arbitrary-impedance", "--no-plots", "-q", "--out", out.string()});
  ASSERT_EQ(q.status, 0) << q.err;
  EXPECT_FALSE(fs::exists(out / "arbitrary-nn"));
  EXPECT_TRUE(fs::exists(out / "arbitrary-impedance" / "summary.json"));
}

TEST_F(ForcesyncHardeningTest, ControlCharactersInTheOutputPathAreRefused) {
  for (const std::string& bad : {std::string("out\nput"), std::string("out\rput")}) {
    const fs::path out = dir_ / bad;
    ExpectUsageError(Run({"simulate", "--no-plots", "--out", out.string()}),
                     {"--out", "control character"});
    EXPECT_FALSE(fs::exists(out));
  }
  // Spaces, quotes, unicode and $(…) are fine.
  const fs::path odd = dir_ / "a b 'c' \"d\" ü $(touch x)";
  const Outcome o =
      Run({"simulate", "--plant", "analytic", "--duration", "0.05", "-q", "--out", odd.string()});
  EXPECT_EQ(o.status, 0) << o.err;
  EXPECT_TRUE(fs::exists(odd / "force.png"));
  EXPECT_FALSE(fs::exists("x"));
}

// SIGTERM (or SIGINT) at any moment: the run stops at the next tick, what was logged is written,
// the summary says "interrupted", the exit status is 128 + the signal, and no temporary remains.
TEST_F(ForcesyncHardeningTest, ASignalAtAnyMomentLeavesCompleteFilesAndNoTemporary) {
  int interrupted = 0;
  for (int signal_number : {SIGTERM, SIGINT}) {
    for (int delay_ms : {0, 30, 150, 400, 800}) {
      SCOPED_TRACE(std::to_string(signal_number) + " after " + std::to_string(delay_ms) + " ms");
      const fs::path out =
          dir_ / ("run-" + std::to_string(signal_number) + "-" + std::to_string(delay_ms));
      // ≈ 1.5 s of work: 300 s of the analytic arm with rk4, 60 k rows.
      const Outcome o =
          Run({"simulate", "--controller", "impedance", "--plant", "analytic", "--integrator",
               "rk4", "--duration", "300", "--set", "log.period=0.005", "--out", out.string()},
              {.while_running = [&](pid_t pid) {
                std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
                ::kill(pid, signal_number);
              }});
      for (const std::string& f : FilesUnder(out))
        EXPECT_EQ(f.find(".tmp"), std::string::npos) << "temporary left behind: " << f;
      if (o.signal != 0) {
        // Before the handler was installed (the first milliseconds): nothing was written yet.
        EXPECT_EQ(o.signal, signal_number);
        EXPECT_TRUE(FilesUnder(out).empty());
        continue;
      }
      EXPECT_EQ(o.status, 128 + signal_number) << o.err;
      if (!fs::exists(out / "summary.json")) {
        EXPECT_TRUE(FilesUnder(out).empty()) << "files without a summary";
        continue;
      }
      const nlohmann::json j = nlohmann::json::parse(ReadFile(out / "summary.json"));
      ExpectCompleteSummary(j, out);
      if (j["status"]["outcome"] == "interrupted") {
        ++interrupted;
        EXPECT_LT(j["status"]["time"].get<double>(), 300.0);
        EXPECT_NE(o.err.find("forcesync: error: simulate: interrupted by signal"),
                  std::string::npos)
            << o.err;
      }
    }
  }
  EXPECT_GE(interrupted, 4);  // most delays land inside the run
}

TEST_F(ForcesyncHardeningTest, ASingularStartPoseIsRefusedBeforeTheRun) {
  const std::string out = (dir_ / "out").string();
  ExpectUsageError(Run({"simulate", "--set", "arm.q2=0", "--out", out}),
                   {"arm.q2 = 0", "singular", "--set arm.q2=0"});
  ExpectUsageError(Run({"simulate", "--set", "arm.q2=-1", "--out", out}),
                   {"arm.q2 = -1", "elbow-up"});
  ExpectUsageError(
      Run({"simulate", "--set", "ik.kind=integrated", "--set", "arm.q2=3.14159265", "--out", out}),
      {"arm.q2", "singular"});
  // A start q1 that the closed-form IK returns 2 pi away.
  ExpectUsageError(Run({"simulate", "--set", "arm.q1=5.23598775598", "--out", out}),
                   {"arm.q1", "2 pi away"});
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(ForcesyncHardeningTest, DuplicateKeysAndExtraDocumentsAreRefusedWithTheirLines) {
  const std::string out = (dir_ / "out").string();
  struct Case {
    std::string yaml;
    std::vector<std::string> needles;
  };
  const std::vector<Case> cases = {
      {"human:\n  k_h: 60\n  k_h: 70\n", {"x.yaml:3", "human.k_h", "twice", "first at line 2"}},
      {"human.k_h: 60\nhuman:\n  k_h: 70\n", {"x.yaml:3", "human.k_h", "first at line 1"}},
      {"controller_period: 0.002\ncontroller.period: 0.001\n",
       {"x.yaml:2", "controller.period", "given twice", "first at line 1 as 'controller_period'"}},
      {"human: {k_h: 60}\n---\nhuman: {k_h: 70}\n", {"x.yaml:2", "second YAML document"}},
      {"human: {k_h: 60}\n---\n", {"x.yaml:2", "second YAML document"}},
      {"base: &b {k_h: 60}\nhuman: *b\nhuman: {c_h: 1}\n", {"x.yaml:3", "twice"}},
      {"<<: {k_h: 1}\n", {"x.yaml:1", "merge keys"}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.yaml);
    WriteFile(dir_ / "x.yaml", c.yaml);
    ExpectUsageError(Run({"simulate", "--config", (dir_ / "x.yaml").string(), "--out", out}),
                     c.needles);
    EXPECT_FALSE(fs::exists(out));
  }
}

TEST_F(ForcesyncHardeningTest, ParseErrorsAndDeepNestingNameLineColumnAndReason) {
  const std::string out = (dir_ / "out").string();
  std::string deep;
  for (int i = 0; i < 5000; ++i) deep += "{a: ";
  WriteFile(dir_ / "deep.yaml", deep + "1" + std::string(5000, '}') + "\n");
  ExpectUsageError(Run({"simulate", "--config", (dir_ / "deep.yaml").string(), "--out", out}),
                   {"deep.yaml:1:", "maps nested deeper than 16 levels"});
  std::string block;
  for (int i = 0; i < 40; ++i) block += std::string(2 * i, ' ') + "a:\n";
  WriteFile(dir_ / "block.yaml", block + std::string(80, ' ') + "b: 1\n");
  ExpectUsageError(Run({"simulate", "--config", (dir_ / "block.yaml").string(), "--out", out}),
                   {"block.yaml:17:", "nested deeper"});
  WriteFile(dir_ / "bad.yaml", "human:\n  k_h: [60\n");
  ExpectUsageError(Run({"simulate", "--config", (dir_ / "bad.yaml").string(), "--out", out}),
                   {"bad.yaml:3:1: YAML parse error: "});
  WriteFile(dir_ / "tab.yaml", "human:\n\tk_h: 60\n");
  const Outcome tab = Run({"simulate", "--config", (dir_ / "tab.yaml").string(), "--out", out});
  ExpectUsageError(tab, {"tab.yaml:2:", "YAML parse error"});
  // A huge file is refused by its size, an endless one after at most the limit.
  WriteFile(dir_ / "huge.yaml", "# " + std::string(2u << 20, 'x') + "\n");
  ExpectUsageError(Run({"simulate", "--config", (dir_ / "huge.yaml").string(), "--out", out}),
                   {"huge.yaml", "larger than 1048576 bytes"});
  ExpectUsageError(Run({"simulate", "--config", "/dev/zero", "--out", out}),
                   {"/dev/zero", "character device", "must be a regular file"});
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(ForcesyncHardeningTest, ALongLearningRunIsWarnedAboutAndItsCvodeFailureKeepsTheLog) {
  // The row: 60 s of learning at the defaults (Simbody, CVODE Adams) stops at t ≈ 44.9 s
  // with an integrator failure (the issue saw CV_CONV_FAILURE). It is warned about before the run
  // and recorded in summary.json; the integrator failure ends the run with a complete summary and
  // the log so far (exit 1).
  const fs::path out = dir_ / "learning";
  const Outcome o = Run({"simulate", "--scenario", "periodic", "--controller", "learning",
                         "--duration", "60", "--no-plots", "--out", out.string()});
  const std::vector<std::string> lines = Lines(o.err);
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines.front().rfind("forcesync: warning: known instability: run.duration = 60 s", 0),
            0u)
      << o.err;
  const nlohmann::json j = ExpectRunFailure(o, out);
  EXPECT_EQ(j["status"]["outcome"], "integrator_failure");
  // Which of CVODE's failures ends it (CV_CONV_FAILURE, CV_TOO_MUCH_WORK as the step limit
  // between two events, …) depends on the build's floating point; the message names the
  // integrator and the time, whichever it is.
  const std::string message = j["status"]["message"].get<std::string>();
  EXPECT_EQ(message.rfind("cvode-adams: ", 0), 0u) << j["status"];
  EXPECT_NE(message.find(" t = 44."), std::string::npos) << j["status"];
  EXPECT_NE(o.err.find("(integrator_failure): " + message), std::string::npos) << o.err;
  EXPECT_NEAR(j["status"]["time"].get<double>(), 44.9, 1.0);
  ASSERT_EQ(j["known_instabilities"].size(), 1u);
  EXPECT_EQ(j["known_instabilities"][0]["id"], "arm-learning-long-run");
  EXPECT_EQ(j["warnings"].size(), 1u);
  EXPECT_GT(j["metrics"]["rows"].get<int>(), 44000);
  // The paper's 20 s window is outside the documented region: no warning.
  const Outcome ok =
      Run({"simulate", "--scenario", "periodic", "--controller", "learning", "--plant", "analytic",
           "--duration", "2", "--no-plots", "-q", "--out", (dir_ / "short").string()});
  EXPECT_EQ(ok.status, 0);
  EXPECT_EQ(ok.err, "");
}

// --- The rest of the issue ----------------------------------------------------------------------

TEST_F(ForcesyncHardeningTest, ABlockErrorKeepsTheLogAndNamesTheBlock) {
  // The limb pulls the arm towards x_h = 0.5 m, beyond its 0.4 m reach: the closed-form IK
  // throws at the workspace boundary (a block error), after a warning before the run.
  const fs::path out = dir_ / "ik";
  const Outcome o =
      Run({"simulate", "--controller", "impedance", "--plant", "analytic", "--duration", "5",
           "--set", "intention.target=0.5", "--no-plots", "--out", out.string()});
  EXPECT_NE(o.err.find("forcesync: warning: known failure: the intention reaches |x| = 0.5 m"),
            std::string::npos)
      << o.err;
  const nlohmann::json j = ExpectRunFailure(o, out);
  EXPECT_EQ(j["status"]["outcome"], "block_error") << j["status"];
  EXPECT_NE(j["status"]["message"].get<std::string>().find("ik"), std::string::npos) << j["status"];
  EXPECT_GT(j["metrics"]["rows"].get<int>(), 10);
}

TEST_F(ForcesyncHardeningTest, OutOfMemoryIsReportedAsSuchAndKeepsTheLog) {
  // A heap limit far below what the log needs, with the row limit raised past it. Reported as
  // out of memory (never a block error), exit 1, the rows logged before kept in a complete
  // summary. The Simulator reserves a log of fewer than 5e7 rows when the run starts (so that
  // logging allocates nothing while it runs): 4e6 rows (768 MB) fail at t = 0, nothing logged.
  const fs::path at_start = dir_ / "oom-at-start";
  const Outcome first =
      Run({"simulate", "--controller", "impedance", "--plant", "analytic", "--integrator", "rk4",
           "--duration", "2000", "--max-rows", "1e9", "--set", "log.period=0.0005", "--no-plots",
           "-q", "--out", at_start.string()},
          {.data_limit = 64u << 20});
  const nlohmann::json j0 = ExpectRunFailure(first, at_start);
  EXPECT_EQ(j0["status"]["outcome"], "out_of_memory") << first.err;
  EXPECT_EQ(j0["status"]["time"], 0.0);
  EXPECT_EQ(j0["metrics"]["rows"].get<int>(), 0);
  EXPECT_EQ(first.err.find("block_error"), std::string::npos) << first.err;
  // A longer log (6.7e7 rows) grows as it is recorded: the growth fails during the run (at
  // 2^18 rows of 24 doubles under 64 MB), and what was logged is written.
  const fs::path out = dir_ / "oom";
  const Outcome o =
      Run({"simulate", "--controller", "impedance", "--plant", "analytic", "--integrator", "rk4",
           "--duration", "2000", "--max-rows", "1e9", "--max-steps", "1e10", "--set",
           "log.period=3e-5", "--no-plots", "-q", "--out", out.string()},
          {.data_limit = 64u << 20});
  const nlohmann::json j = ExpectRunFailure(o, out);
  EXPECT_EQ(j["status"]["outcome"], "out_of_memory") << o.err;
  EXPECT_GT(j["status"]["time"].get<double>(), 0.03);
  EXPECT_NE(o.err.find("(out_of_memory): out of memory at t = "), std::string::npos) << o.err;
  EXPECT_EQ(o.err.find("block_error"), std::string::npos) << o.err;
  EXPECT_GT(j["metrics"]["rows"].get<int>(), 1000);
}

TEST_F(ForcesyncHardeningTest, AReadOnlyOutputDirectoryIsAUsageErrorEvenForRoot) {
  // CI runs as root, which may write anywhere: the tool runs as nobody here instead.
  fs::permissions(dir_, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                            fs::perms::others_read | fs::perms::others_exec);
  fs::create_directory(dir_ / "ro");
  fs::permissions(dir_ / "ro", fs::perms::owner_read | fs::perms::owner_exec |
                                   fs::perms::group_read | fs::perms::group_exec |
                                   fs::perms::others_read | fs::perms::others_exec);
  const RunOptions nobody{.as_nobody = true};
  ExpectUsageError(Run({"simulate", "--out", (dir_ / "ro").string()}, nobody),
                   {"--out", "ro", "not writable"});
  ExpectUsageError(Run({"simulate", "--out", (dir_ / "ro" / "new").string()}, nobody),
                   {"--out", "new", "cannot create"});
  EXPECT_TRUE(fs::is_empty(dir_ / "ro"));
  // The same user can write where it may.
  if (geteuid() == 0) {
    fs::create_directory(dir_ / "open");
    ::chown((dir_ / "open").c_str(), 65534, 65534);
    const Outcome ok = Run({"simulate", "--plant", "analytic", "--duration", "0.05", "--no-plots",
                            "-q", "--out", (dir_ / "open").string()},
                           nobody);
    EXPECT_EQ(ok.status, 0) << ok.err;
  }
}

TEST_F(ForcesyncHardeningTest, APaperRunWithAFailingCaseExitsOneWithTheReport) {
  // The learning law diverges within the 20 s window at shaper.omega = 50 rad/s (controller
  // recipe §9): the periodic-learning run stops early, the report and summary say so.
  const fs::path out = dir_ / "paper";
  const Outcome o = Run({"paper", "--plant", "analytic", "--cases", "periodic", "--set",
                         "shaper.omega=50", "--no-plots", "-q", "--out", out.string()});
  EXPECT_EQ(o.status, 1) << o.err;
  EXPECT_NE(o.err.find("known instability: shaper.omega = 50"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("periodic-learning"), std::string::npos) << o.err;
  const nlohmann::json j = nlohmann::json::parse(ReadFile(out / "summary.json"));
  EXPECT_FALSE(j["all_runs_completed"].get<bool>());
  ASSERT_EQ(j["runs"].size(), 2u);
  EXPECT_TRUE(j["runs"][0]["status"]["ok"].get<bool>());   // periodic-impedance
  EXPECT_FALSE(j["runs"][1]["status"]["ok"].get<bool>());  // periodic-learning
  const std::string report = ReadFile(out / "report.md");
  EXPECT_NE(report.find("1 of 2 runs did not complete"), std::string::npos) << report;
  EXPECT_TRUE(fs::exists(out / "periodic-learning" / "trajectory.csv"));
  int skipped = 0;
  for (const auto& c : j["acceptance"]) skipped += c["skipped"].get<bool>() ? 1 : 0;
  EXPECT_EQ(skipped, 9);  // the point-to-point and arbitrary bounds: not in --cases
}

TEST_F(ForcesyncHardeningTest, PaperJobsGiveTheSameReportAndRuns) {
  auto paper = [&](const std::string& jobs, const fs::path& out) {
    return Run({"paper", "--plant", "analytic", "--integrator", "rk4", "--set", "run.duration=1",
                "--cases", "point-to-point,arbitrary", "--jobs", jobs, "--no-plots", "-q", "--out",
                out.string()});
  };
  const fs::path one = dir_ / "one", three = dir_ / "three";
  ASSERT_EQ(paper("1", one).status, 0);
  ASSERT_EQ(paper("3", three).status, 0);
  // Everything above "How this was made" (the command line and wall times) is identical.
  auto deterministic = [](const std::string& report) {
    return report.substr(0, report.find("## How this was made"));
  };
  const std::string report = ReadFile(one / "report.md");
  ASSERT_NE(report.find("## How this was made"), std::string::npos);
  EXPECT_EQ(deterministic(report), deterministic(ReadFile(three / "report.md")));
  for (const char* run : {"point-to-point-impedance", "point-to-point-adaptive",
                          "arbitrary-impedance", "arbitrary-nn"})
    EXPECT_EQ(ReadFile(one / run / "trajectory.csv"), ReadFile(three / run / "trajectory.csv"))
        << run;
  EXPECT_FALSE(fs::exists(one / "periodic-learning"));
  ExpectUsageError(Run({"paper", "--cases", "circle", "--out", (dir_ / "x").string()}),
                   {"--cases", "circle", "periodic-learning"});
}

TEST_F(ForcesyncHardeningTest, JsonPrintsTheSummarysMetrics) {
  const fs::path out = dir_ / "run";
  const Outcome o = Run({"simulate", "--plant", "analytic", "--duration", "0.2", "--no-plots",
                         "--json", "-q", "--out", out.string()});
  ASSERT_EQ(o.status, 0) << o.err;
  const nlohmann::json printed = nlohmann::json::parse(o.out);
  const nlohmann::json summary = nlohmann::json::parse(ReadFile(out / "summary.json"));
  EXPECT_EQ(printed["metrics"], summary["metrics"]);
  EXPECT_EQ(printed["status"], summary["status"]);
  EXPECT_EQ(printed["rig"], "arm");
  const Outcome p =
      Run({"paper", "--plant", "analytic", "--set", "run.duration=0.2", "--cases", "point-to-point",
           "--no-plots", "--json", "-q", "--out", (dir_ / "paper").string()});
  ASSERT_EQ(p.status, 0) << p.err;
  const nlohmann::json study = nlohmann::json::parse(p.out);
  EXPECT_EQ(study["runs"].size(), 2u);
  EXPECT_TRUE(study["runs"][1].contains("metrics"));
}

TEST_F(ForcesyncHardeningTest, DeprecatedKeysWarnOnceAndUnusedKeysWarnOrFailWithStrict) {
  const fs::path out = dir_ / "run";
  WriteFile(dir_ / "old.yaml", "integrator: rk4\nscenario: periodic\n");
  const Outcome o = Run({"simulate", "--config", (dir_ / "old.yaml").string(), "--plant",
                         "analytic", "--set", "duration=0.1", "--set", "controller_period=0.002",
                         "--no-plots", "-q", "--out", out.string()});
  ASSERT_EQ(o.status, 0) << o.err;
  const std::vector<std::string> lines = Lines(o.err);
  ASSERT_EQ(lines.size(), 4u) << o.err;
  EXPECT_NE(lines[0].find("old.yaml:1: key 'integrator' is deprecated: use 'integrator.method'"),
            std::string::npos);
  EXPECT_NE(lines[2].find("--set duration=0.1: key 'duration' is deprecated: use 'run.duration'"),
            std::string::npos);
  const nlohmann::json j = nlohmann::json::parse(ReadFile(out / "summary.json"));
  EXPECT_EQ(j["warnings"].size(), 4u);
  EXPECT_EQ(j["parameters"]["integrator.method"], "rk4");
  EXPECT_EQ(j["parameters"]["controller.period"].get<double>(), 0.002);
  EXPECT_EQ(j["parameters"]["run.scenario"], "periodic");
  EXPECT_EQ(j["parameters"]["arm.backend"], "analytic");  // --plant analytic, as given
  EXPECT_FALSE(j["parameters"].contains("controller_period"));

  const Outcome unused =
      Run({"simulate", "--controller", "impedance", "--plant", "analytic", "--duration", "0.1",
           "--set", "estimator.gamma=0.02", "--no-plots", "-q", "--out", (dir_ / "u").string()});
  ASSERT_EQ(unused.status, 0) << unused.err;
  EXPECT_NE(unused.err.find("forcesync: warning: --set estimator.gamma=0.02: key "
                            "'estimator.gamma' is not used by this run (controller impedance"),
            std::string::npos)
      << unused.err;
  ExpectUsageError(Run({"simulate", "--controller", "impedance", "--set", "estimator.gamma=0.02",
                        "--strict", "--out", (dir_ / "s").string()}),
                   {"estimator.gamma", "--strict"});
  ExpectUsageError(Run({"simulate", "--set", "integrator.fixed_step=1e-5", "--strict", "--out",
                        (dir_ / "s").string()}),
                   {"integrator.fixed_step", "rk4"});
  EXPECT_FALSE(fs::exists(dir_ / "s"));
}

TEST_F(ForcesyncHardeningTest, TheLearningPeriodMustMatchTheIntentionNamingWhoSetWhat) {
  const std::string out = (dir_ / "out").string();
  ExpectUsageError(
      Run({"simulate", "--scenario", "periodic", "--controller", "learning", "--set",
           "learning.period=3", "--out", out}),
      {"learning.period = 3", "2 pi/intention.omega = 4 s", "(set by --set learning.period=3)"});
  ExpectUsageError(Run({"simulate", "--scenario", "periodic", "--controller", "learning", "--set",
                        "intention.omega=1", "--out", out}),
                   {"learning.period = 6.28318530718", "whole number of controller periods",
                    "intention.omega = 1 rad/s", "intention.omega set by --set intention.omega=1",
                    "learning.period = 6.283 explicitly"});
  // A whole multiple of the intention's period is fine.
  const Outcome twice =
      Run({"simulate", "--scenario", "periodic", "--controller", "learning", "--plant", "analytic",
           "--duration", "0.1", "--set", "learning.period=8", "--no-plots", "-q", "--out", out});
  EXPECT_EQ(twice.status, 0) << twice.err;
}

TEST_F(ForcesyncHardeningTest, TheMeasurementModelIsKeysOnBothRigs) {
  auto run = [&](const std::string& rig, const std::vector<std::string>& sets,
                 const std::string& name) {
    std::vector<std::string> args{"simulate",   "--rig", rig,     "--duration",          "0.3",
                                  "--no-plots", "-q",    "--out", (dir_ / name).string()};
    if (rig == "arm") args.insert(args.end(), {"--plant", "analytic"});
    for (const std::string& s : sets) args.insert(args.end(), {"--set", s});
    const Outcome o = Run(args);
    EXPECT_EQ(o.status, 0) << o.err;
    return ReadFile(dir_ / name / "trajectory.csv");
  };
  for (const std::string rig : {"arm", "wrist"}) {
    SCOPED_TRACE(rig);
    const std::string column = rig == "arm" ? "f_measured" : "tau_measured";
    const std::string a = run(rig, {"sensor.noise=0.05", "sensor.seed=3"}, rig + "a");
    const std::string b = run(rig, {"sensor.noise=0.05", "sensor.seed=3"}, rig + "b");
    const std::string c = run(rig, {"sensor.noise=0.05", "sensor.seed=4"}, rig + "c");
    EXPECT_NE(a.substr(0, a.find('\n')).find(column), std::string::npos);
    EXPECT_EQ(a, b);  // seeded: the same noise
    EXPECT_NE(a, c);
    const std::string ideal = run(rig, {}, rig + "i");
    const std::string delayed = run(rig, {"sensor.delay=5"}, rig + "d");
    const std::string biased = run(rig, {"sensor.bias=0.01"}, rig + "e");
    EXPECT_NE(delayed, ideal);
    EXPECT_NE(biased, ideal);
  }
}

TEST_F(ForcesyncHardeningTest, DocsCliMdIsTheKeysMarkdownOfBothRigs) {
  const std::string doc = ReadFile(fs::path(FORCESYNC_SOURCE_DIR) / "docs" / "cli.md");
  for (const std::string rig : {"arm", "wrist"}) {
    SCOPED_TRACE(rig);
    const std::string begin = "<!-- generated: forcesync keys --markdown --rig " + rig + " -->\n";
    const std::string end = "<!-- end generated -->";
    const size_t a = doc.find(begin);
    ASSERT_NE(a, std::string::npos) << "docs/cli.md has no block for --rig " << rig;
    const size_t b = doc.find(end, a);
    ASSERT_NE(b, std::string::npos);
    const Outcome keys = Run({"keys", "--markdown", "--rig", rig});
    ASSERT_EQ(keys.status, 0);
    EXPECT_EQ(doc.substr(a + begin.size(), b - a - begin.size()), keys.out)
        << "docs/cli.md is stale: run scripts/update_cli_docs.sh";
  }
}

TEST_F(ForcesyncHardeningTest, KeysShowRangeControllersAndRigs) {
  const Outcome o = Run({"keys"});
  ASSERT_EQ(o.status, 0);
  const std::vector<std::string> lines = Lines(o.out);
  ASSERT_FALSE(lines.empty());
  for (const char* column : {"KEY", "DEFAULT", "ALLOWED", "USED BY", "RIGS", "MEANING"})
    EXPECT_NE(lines[0].find(column), std::string::npos) << column;
  auto line_of = [&](const std::string& key) {
    for (const std::string& l : lines)
      if (l.rfind(key + " ", 0) == 0) return l;
    return std::string();
  };
  EXPECT_NE(line_of("learning.seed").find("learning"), std::string::npos);
  EXPECT_NE(line_of("controller.period").find("[1e-6, 0.1] s"), std::string::npos);
  EXPECT_NE(line_of("controller.period").find("arm, wrist"), std::string::npos);
  EXPECT_NE(line_of("estimator.c_h_law").find("adaptive, learning, nn"), std::string::npos);
  EXPECT_NE(line_of("adaptive.gamma").find("  adaptive  "), std::string::npos);
  EXPECT_EQ(line_of("estimator.gamma"), "");  // deprecated: one gain per law now
  EXPECT_NE(line_of("integrator.fixed_step").find("all; rk4"), std::string::npos);
  EXPECT_NE(line_of("arm.m1").find("  arm  "), std::string::npos);
  EXPECT_EQ(line_of("controller_period"), "");  // deprecated spellings are not listed
}

// --- The second round (issue 19) -----------------------------------------------------------------

/// A small sweep file: three 0.05 s runs of the analytic arm (`extra` appended, e.g. a section).
std::string SmallSweep(const std::string& grid = "  inner.K2: [5, 6, 7]\n") {
  return "name: small\nbase: {run.duration: 0.05, arm.backend: analytic}\ngrid:\n" + grid;
}

// Item 1: a sweep file is read by the reader every config file is read by, with its limits.
TEST_F(ForcesyncHardeningTest, Round2SweepFilesHaveTheLimitsOfEveryConfigFile) {
  struct Case {
    std::string yaml;
    std::vector<std::string> needles;
  };
  std::string deep;
  for (int i = 0; i < 5000; ++i) deep += "{a: ";
  const std::vector<Case> cases = {
      {"name: t\nbase: &b {x: *b}\ngrid:\n  inner.K2: [5]\n", {"x.yaml:2:", "alias cycle"}},
      {"name: t\nbase: {human: &h {k_h: *h}}\ngrid:\n  inner.K2: [5]\n",
       {"x.yaml:2:", "alias cycle"}},
      {SmallSweep() + "---\nname: other\n", {"x.yaml:5:", "a second YAML document"}},
      {SmallSweep() + "---\n", {"x.yaml:5:", "a second YAML document"}},
      {AliasBomb(30) + SmallSweep(), {"x.yaml:", "aliases expand the document beyond"}},
      {"name: t\nbase: " + deep + "1" + std::string(5000, '}') + "\ngrid:\n  inner.K2: [5]\n",
       {"x.yaml:2:", "nested deeper than 16 levels"}},
      {"# " + std::string(2u << 20, 'x') + "\n" + SmallSweep(), {"larger than 1048576 bytes"}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.yaml.substr(0, 80));
    WriteFile(dir_ / "x.yaml", c.yaml);
    const Outcome o =
        Run({"sweep", "--config", (dir_ / "x.yaml").string(), "--out", (dir_ / "out").string()});
    EXPECT_EQ(o.signal, 0) << "killed by signal " << o.signal;
    ExpectUsageError(o, c.needles);
    EXPECT_FALSE(fs::exists(dir_ / "out"));
  }
}

// Item 2: what is not a regular file is refused at once by every command that reads a file.
TEST_F(ForcesyncHardeningTest, Round2WhatIsNotARegularFileIsRefusedByEveryCommand) {
  const fs::path fifo = dir_ / "fifo.yaml";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::string out = (dir_ / "out").string();
  const std::vector<std::vector<std::string>> commands = {
      {"sweep"}, {"simulate"}, {"linearize"}, {"paper"}, {"hardware", "--dry-run"}};
  for (const auto& command : commands) {
    for (const auto& [file, kind] :
         {std::pair<std::string, std::string>{"/dev/zero", "a character device"},
          {fifo.string(), "a FIFO"},
          {dir_.string(), "a directory"}}) {
      SCOPED_TRACE(command[0] + " --config " + file);
      std::vector<std::string> args = command;
      args.insert(args.end(), {"--config", file, "--out", out});
      const Outcome o = Run(args, {.kill_after = 10});
      ExpectUsageError(o, {file, "it is " + kind, "a config file must be a regular file"});
      EXPECT_LT(o.wall_seconds, 5.0);
      EXPECT_FALSE(fs::exists(out));
    }
  }
}

// Item 3: too many --threads are capped with a warning; a thread that cannot start runs nothing.
TEST_F(ForcesyncHardeningTest, Round2ThreadsAreCappedAndAFailedStartRunsNothing) {
  WriteFile(dir_ / "s.yaml", SmallSweep());
  const fs::path out = dir_ / "capped";
  const Outcome o = Run({"sweep", "--config", (dir_ / "s.yaml").string(), "--threads", "50000",
                         "--no-plots", "--out", out.string()});
  ASSERT_EQ(o.status, 0) << o.err;
  ExpectWithinBounds(o);
  EXPECT_NE(o.err.find("forcesync: warning: --threads 50000 capped at 3: at most one thread per "
                       "run of this process (3) and 4 per hardware core"),
            std::string::npos)
      << o.err;
  EXPECT_NE(o.err.find("3 thread(s)"), std::string::npos) << o.err;
  EXPECT_TRUE(fs::exists(out / "results.csv"));
  const nlohmann::json info = nlohmann::json::parse(ReadFile(out / "run_info.json"));
  EXPECT_EQ(info["threads"], 3);

  // As nobody with room for one more thread (RLIMIT_NPROC 2; root is not bound by it): the second
  // worker cannot start. Nothing runs, the journal holds only its header, no table, exit 1.
  fs::permissions(dir_, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                            fs::perms::others_read | fs::perms::others_exec);
  fs::create_directory(dir_ / "nobody");
  ::chown((dir_ / "nobody").c_str(), 65534, 65534);
  fs::copy_file(dir_ / "s.yaml", dir_ / "nobody" / "s.yaml");
  ::chown((dir_ / "nobody" / "s.yaml").c_str(), 65534, 65534);
  if (::geteuid() != 0) GTEST_SKIP() << "needs root to run as nobody with RLIMIT_NPROC";
  const fs::path failed = dir_ / "nobody" / "out";
  const Outcome f = Run({"sweep", "--config", (dir_ / "nobody" / "s.yaml").string(), "--threads",
                         "3", "--no-plots", "--out", failed.string()},
                        {.as_nobody = true, .nproc_limit = 2});
  EXPECT_EQ(f.status, 1) << f.err;
  ExpectWithinBounds(f);
  EXPECT_NE(f.err.find("forcesync: error: sweep: could not start worker thread"), std::string::npos)
      << f.err;
  EXPECT_NE(f.err.find("no run was started: give fewer --threads"), std::string::npos) << f.err;
  const std::string journal = ReadFile(failed / "journal" / "shard-0-of-1.csv");
  EXPECT_EQ(CountLines(journal), 1) << journal;  // the header only
  EXPECT_FALSE(fs::exists(failed / "results.csv"));
}

// Item 5: linearize checks every argument before any work and creates nothing on a refusal.
TEST_F(ForcesyncHardeningTest, Round2LinearizeChecksEveryArgumentBeforeAnyWork) {
  const fs::path out = dir_ / "lin";
  struct Case {
    std::vector<std::string> args;
    std::vector<std::string> needles;
  };
  const std::vector<Case> cases = {
      {{"--boundary", "nope.key", "--from", "1", "--to", "2"},
       {"--boundary nope.key", "not a numeric key"}},
      {{"--boundary", "run.scenario", "--from", "1", "--to", "2"}, {"not a numeric key"}},
      {{"--set", "run.scenario=arbitrary", "--set", "run.controller=nn", "--boundary", "inner.K9",
        "--from", "1", "--to", "10"},
       {"--boundary inner.K9", "not a numeric key"}},
      {{"--boundary", "inner.K2", "--from", "10", "--to", "1"}, {"[10, 1]", "low < high"}},
      {{"--boundary", "inner.K2", "--from", "-1", "--to", "10"}, {"log bisection needs low > 0"}},
      {{"--boundary", "inner.K2", "--linear", "--from", "-1", "--to", "10"},
       {"the bracket's low end", "inner.K2 = -1"}},
      {{"--boundary", "inner.K2", "--from", "1"}, {"needs the bracket --from LO --to HI"}},
      {{"--from", "1", "--to", "2"}, {"--from without --boundary KEY"}},
      {{"--to", "2"}, {"--to without --boundary KEY"}},
      {{"--boundary", ""}, {"--boundary \"\"", "give a numeric key"}},
      {{"--settle", "-1"}, {"--settle -1", ">= 0 s"}},
      {{"--settle", "1e300"}, {"run.duration = 1e+300", "[1e-6, 1e6] s", "--settle 1e+300"}},
      {{"--settle", "5000"}, {"5e+06 rows", "--max-rows"}},
      {{"--max-states", "0"}, {"--max-states 0", ">= 1"}},
      {{"--set", "run.scenario=periodic", "--set", "run.controller=learning"},
       {"4016 dynamic states", "over the limit of 400", "--max-states"}},
      {{"--set", "sensor.noise=0.1"}, {"sensor noise", "sensor.noise = 0"}},
      {{"--integrator", "dopri5"}, {"--integrator", "rk4"}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.args[0] + " " + c.args.back());
    std::vector<std::string> args{"linearize"};
    args.insert(args.end(), c.args.begin(), c.args.end());
    args.insert(args.end(), {"--out", out.string()});
    const Outcome o = Run(args);
    ExpectUsageError(o, c.needles);
    EXPECT_LT(o.cpu_seconds, 1.0) << "work done before the refusal?";
    EXPECT_FALSE(fs::exists(out));
  }
}

// Item 6: a hardware run and a dry run keep the output directory's rule of simulate.
TEST_F(ForcesyncHardeningTest, Round2HardwareRunsRemoveTheStaleFilesOfTheRunBefore) {
  const int master_port = forcesync::test::FreeUdpPort();
  forcesync::test::EmulateProcess emulator(
      FORCESYNC_BINARY, dir_,
      {"--rig", "wrist", "--can",
       "cannelloni:127.0.0.1:" + std::to_string(master_port) + "?local=0", "--netft", "127.0.0.1:0",
       "--log", (dir_ / "emulate.jsonl").string(), "--duration", "60"});
  ASSERT_TRUE(emulator.WaitReady()) << emulator.Stderr();
  auto hardware = [&](std::vector<std::string> extra) {
    std::vector<std::string> args{
        "hardware",
        "--config",
        std::string(FORCESYNC_SOURCE_DIR) + "/examples/rigs/emulated_wrist.yaml",
        "--out",
        (dir_ / "hw").string(),
        "--set",
        "can.uri=cannelloni:" + emulator.cannelloni() + "?local=" + std::to_string(master_port),
        "--set",
        "netft.port=" + std::to_string(emulator.netft_port()),
        "-q"};
    args.insert(args.end(), extra.begin(), extra.end());
    return Run(args);
  };
  // An earlier plotted run's directory: its summary lists the plots and the latencies.
  fs::create_directory(dir_ / "hw");
  const std::vector<std::string> plots{"angle.png", "torque.png", "drive.png", "estimates.png",
                                       "latency.png"};
  nlohmann::json earlier = {{"tool", "forcesync"}, {"world", "hardware"}};
  earlier["files"] = {"trajectory.csv", "latency.csv", "summary.json"};
  for (const std::string& p : plots) {
    WriteFile(dir_ / "hw" / p, "an old plot\n");
    earlier["files"].push_back(p);
  }
  WriteFile(dir_ / "hw" / "summary.json", earlier.dump());
  WriteFile(dir_ / "hw" / "notes.txt", "mine\n");
  const Outcome run =
      hardware({"--scenario", "point-to-point", "--controller", "impedance", "--duration", "0.3",
                "--no-plots", "--set", "limits.deadline_misses=100000"});
  ASSERT_TRUE(fs::exists(dir_ / "hw" / "summary.json")) << run.err;
  // Completed, or (on a loaded machine) a failed pre-flight or run: the directory's rule is the
  // same for each, which is what this test is about.
  EXPECT_TRUE(run.status == 0 || run.status == 1 || run.status == 3) << run.err;
  ExpectWithinBounds(run);
  const nlohmann::json j = nlohmann::json::parse(ReadFile(dir_ / "hw" / "summary.json"));
  std::set<std::string> removed;
  for (const auto& f : j["removed_stale_files"]) removed.insert(f.get<std::string>());
  EXPECT_EQ(removed, std::set<std::string>(plots.begin(), plots.end()));
  for (const std::string& p : plots) EXPECT_FALSE(fs::exists(dir_ / "hw" / p)) << p;
  EXPECT_EQ(FilesUnder(dir_ / "hw"),
            (std::set<std::string>{"trajectory.csv", "latency.csv", "summary.json", "notes.txt"}));

  // A dry run into that run's directory: its trajectory, latencies and summary go.
  const Outcome dry = hardware({"--dry-run"});
  EXPECT_TRUE(dry.status == 0 || dry.status == 3) << dry.err;
  ExpectWithinBounds(dry);
  EXPECT_EQ(FilesUnder(dir_ / "hw"), (std::set<std::string>{"preflight.json", "notes.txt"}));
  const nlohmann::json p = nlohmann::json::parse(ReadFile(dir_ / "hw" / "preflight.json"));
  EXPECT_EQ(p["files"], nlohmann::json({"preflight.json"}));
  removed.clear();
  for (const auto& f : p["removed_stale_files"]) removed.insert(f.get<std::string>());
  EXPECT_EQ(removed, (std::set<std::string>{"trajectory.csv", "latency.csv", "summary.json"}));
}

// Item 9: the smaller ones.
TEST_F(ForcesyncHardeningTest, Round2RangesFollowOneRule) {
  const std::string out = (dir_ / "out").string();
  struct Case {
    std::string range;
    std::vector<std::string> needles;
  };
  const std::vector<Case> cases = {
      {"{lin: [10, 5], count: 3}", {"x.yaml:4:", "a range needs low < high (got 10, 5)", "a list"}},
      {"{log: [10, 5], count: 3}", {"x.yaml:4:", "a range needs low < high (got 10, 5)"}},
      {"{lin: [5, 5], count: 3}", {"x.yaml:4:", "an empty range", "a list: [5]"}},
      {"{lin: [5, 5], count: 1}", {"x.yaml:4:", "count = 1 is out of range", "from 2 to"}},
      {"{lin: [1, 5], count: 1}", {"x.yaml:4:", "count = 1 is out of range"}},
      {"{lin: [1, 5], count: 1e9}",
       {"x.yaml:4:", "count = 1e9 is out of range (too large)", "from 2 to 1000000"}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.range);
    WriteFile(dir_ / "x.yaml", SmallSweep("  inner.K2: " + c.range + "\n"));
    ExpectUsageError(Run({"sweep", "--config", (dir_ / "x.yaml").string(), "--out", out}),
                     c.needles);
    EXPECT_FALSE(fs::exists(out));
  }
  // An ascending range of two or more values runs.
  WriteFile(dir_ / "ok.yaml", SmallSweep("  inner.K2: {lin: [5, 6], count: 2}\n"));
  const Outcome ok = Run({"sweep", "--config", (dir_ / "ok.yaml").string(), "--no-plots", "-q",
                          "--out", (dir_ / "ok").string()});
  EXPECT_EQ(ok.status, 0) << ok.err;
}

TEST_F(ForcesyncHardeningTest, Round2EmptyFlagsContradictionsAndBlameAreRefusedAsSuch) {
  WriteFile(dir_ / "s.yaml", SmallSweep());
  const std::string sweep = (dir_ / "s.yaml").string(), out = (dir_ / "out").string();
  ExpectUsageError(Run({"sweep", "--config", sweep, "--shard", "", "--out", out}),
                   {"--shard ''", "expected i/N"});
  ExpectUsageError(Run({"sweep", "--config", sweep, "--merge", "--resume", "--out", out}),
                   {"--merge and --resume together", "give one"});
  // An out-of-range --set is blamed on the --set, not on a line of the sweep file.
  const Outcome set =
      Run({"sweep", "--config", sweep, "--set", "controller.period=5", "--out", out});
  ExpectUsageError(set, {"--set controller.period=5: ", "controller.period = 5 is out of range"});
  EXPECT_EQ(set.err.find("s.yaml:"), std::string::npos) << set.err;
  // 1e7 Monte Carlo runs: refused before any is drawn, naming the limit and the flag.
  WriteFile(dir_ / "mc.yaml",
            "name: mc\nbase: {run.duration: 0.05}\nmonte_carlo:\n  runs: 10000000\n  parameters:\n"
            "    human.k_h: {uniform: [20, 200]}\n");
  ExpectUsageError(Run({"sweep", "--config", (dir_ / "mc.yaml").string(), "--out", out}),
                   {"mc.yaml:3:", "10000000 runs", "over the limit of 1000000 runs", "--max-runs"});
  const Outcome raised = Run(
      {"sweep", "--config", (dir_ / "mc.yaml").string(), "--max-runs", "200000000", "--out", out});
  ExpectUsageError(raised, {"--max-runs 200000000 is out of range", "1 to 100000000"});
  // paper --cases with an empty name.
  for (const std::string cases : {",", "", "periodic,,arbitrary", "periodic,"}) {
    SCOPED_TRACE("--cases '" + cases + "'");
    ExpectUsageError(Run({"paper", "--cases", cases, "--out", out}),
                     {"--cases '" + cases + "'", "an empty case name"});
  }
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(ForcesyncHardeningTest, Round2JournalLinesThatCannotBeTrustedAreRunAgain) {
  WriteFile(dir_ / "s.yaml", SmallSweep());
  const std::string sweep = (dir_ / "s.yaml").string();
  for (const std::string damage : {"no final newline", "unknown verdict"}) {
    SCOPED_TRACE(damage);
    const fs::path out = dir_ / (damage == "unknown verdict" ? "forged" : "cut");
    ASSERT_EQ(Run({"sweep", "--config", sweep, "--no-plots", "-q", "--out", out.string()}).status,
              0);
    const std::string table = ReadFile(out / "results.csv");
    const fs::path journal = out / "journal" / "shard-0-of-1.csv";
    std::vector<std::string> lines = Lines(ReadFile(journal));
    ASSERT_EQ(lines.size(), 4u);
    std::string text;
    if (damage == "no final newline") {
      for (size_t i = 0; i < lines.size(); ++i)
        text += lines[i] + (i + 1 < lines.size() ? "\n" : "");
    } else {
      // A line whose checksum holds but whose verdict no version of forcesync writes.
      std::string body = lines[3].substr(0, lines[3].rfind(','));
      const size_t v = body.find(",bounded,");
      ASSERT_NE(v, std::string::npos) << body;
      body.replace(v, 9, ",wobbly,");
      lines[3] = SweepJournalLine(body);
      for (const std::string& l : lines) text += l + "\n";
    }
    WriteFile(journal, text);
    fs::remove(out / "results.csv");
    const Outcome o =
        Run({"sweep", "--config", sweep, "--resume", "--no-plots", "--out", out.string()});
    EXPECT_EQ(o.status, 0) << o.err;
    ExpectWithinBounds(o);
    EXPECT_NE(o.err.find("resumed: 2 run(s)"), std::string::npos) << o.err;
    EXPECT_NE(o.err.find("1 torn journal line(s) ignored"), std::string::npos) << o.err;
    EXPECT_NE(o.err.find("1 run here"), std::string::npos) << o.err;
    EXPECT_EQ(ReadFile(out / "results.csv"), table);
  }
}

TEST_F(ForcesyncHardeningTest, Round2LinearizeSaysWhatItFoundOrDidNot) {
  // The adaptive controller does not read learning.period: searching it is warned about.
  const Outcome unused =
      Run({"linearize", "--plant", "analytic", "--set", "run.controller=adaptive", "--boundary",
           "learning.period", "--from", "1", "--to", "2", "-q", "--out", (dir_ / "u").string()},
          {.kill_after = 100});
  EXPECT_NE(unused.err.find("forcesync: warning: --boundary learning.period: key "
                            "'learning.period' is not used by this run (controller adaptive"),
            std::string::npos)
      << unused.err;
  // Stable at both ends: a warning (even with -q) that no boundary lies in the bracket, exit 0,
  // and boundary.found false in linearization.json.
  const fs::path out = dir_ / "both";
  const Outcome o = Run({"linearize", "--plant", "analytic", "--boundary", "inner.K2", "--from",
                         "5", "--to", "6", "-q", "--out", out.string()});
  EXPECT_EQ(o.status, 0) << o.err;
  ExpectWithinBounds(o);
  EXPECT_NE(o.err.find("forcesync: warning: linearize: no stability boundary of inner.K2 lies in "
                       "[5, 6]: the loop is stable at both ends"),
            std::string::npos)
      << o.err;
  const nlohmann::json j = nlohmann::json::parse(ReadFile(out / "linearization.json"));
  EXPECT_FALSE(j["boundary"]["found"].get<bool>());
}

}  // namespace
