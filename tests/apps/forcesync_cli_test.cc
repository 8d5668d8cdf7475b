// The forcesync command-line tool, run as a user runs it: a real process (posix_spawn), real files
// in a temporary directory. Tests whose name contains "Slow" get the ctest label "slow".

#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "diagrams/arm_config.h"
#include "tests/support/test_directory.h"

extern char** environ;

namespace {

namespace fs = std::filesystem;

#ifndef FORCESYNC_BINARY
#error "FORCESYNC_BINARY must name the forcesync executable"
#endif

struct Outcome {
  int status = -1;  ///< exit status, or -1 if the process did not exit normally
  std::string out, err;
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

class ForcesyncCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = scratch_.path();
    io_ = dir_ / ".io";
    fs::create_directory(io_);
  }
  // Some tests take away the directory's permissions; give them back so that it can be removed.
  void TearDown() override {
    std::error_code ec;
    fs::permissions(dir_, fs::perms::owner_all, fs::perm_options::add, ec);
  }

  /// Runs forcesync with `args`, stdout and stderr captured in files outside the output dirs.
  Outcome Run(const std::vector<std::string>& args) {
    std::vector<std::string> argv_s{FORCESYNC_BINARY};
    argv_s.insert(argv_s.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : argv_s) argv.push_back(a.data());
    argv.push_back(nullptr);
    const std::string out_file = (io_ / "stdout").string(), err_file = (io_ / "stderr").string();
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, out_file.c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err_file.c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
    pid_t pid = 0;
    const int spawned = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    Outcome o;
    if (spawned != 0) {
      ADD_FAILURE() << "cannot run " << argv[0];
      return o;
    }
    int status = 0;
    waitpid(pid, &status, 0);
    o.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    o.out = ReadFile(out_file);
    o.err = ReadFile(err_file);
    return o;
  }

  /// Expects exit status 2, exactly one line "forcesync: error: …" on stderr containing every one
  /// of `needles`, and nothing on stdout.
  void ExpectUsageError(const Outcome& o, const std::vector<std::string>& needles) {
    EXPECT_EQ(o.status, 2) << o.err;
    EXPECT_EQ(CountLines(o.err), 1) << o.err;
    EXPECT_EQ(o.err.rfind("forcesync: error: ", 0), 0u) << o.err;
    for (const auto& n : needles)
      EXPECT_NE(o.err.find(n), std::string::npos) << n << " in " << o.err;
    EXPECT_EQ(o.out, "");
  }

  forcesync::test::TestDirectory scratch_{"forcesync_cli_test"};
  fs::path dir_, io_;
};

// --- Help and keys ---------------------------------------------------------------------------

TEST_F(ForcesyncCliTest, HelpExitsZero) {
  for (const std::vector<std::string>& args : {std::vector<std::string>{"--help"},
                                               {"simulate", "--help"},
                                               {"paper", "--help"},
                                               {"keys", "--help"}}) {
    const Outcome o = Run(args);
    EXPECT_EQ(o.status, 0) << args.front();
    EXPECT_NE(o.out.find("Usage"), std::string::npos) << o.out;
  }
  const Outcome sim = Run({"simulate", "--help"});
  for (const char* flag : {"--scenario", "--controller", "--plant", "--integrator", "--duration",
                           "--config", "--set", "--out", "--quiet"})
    EXPECT_NE(sim.out.find(flag), std::string::npos) << flag;
  EXPECT_NE(Run({"--version"}).out.find("forcesync"), std::string::npos);
}

TEST_F(ForcesyncCliTest, KeysListsEveryKeyWithDefaultAndMeaning) {
  const Outcome o = Run({"keys"});
  EXPECT_EQ(o.status, 0);
  const auto keys = forcesync::diagrams::ArmConfig().KeyInfos();
  EXPECT_EQ(CountLines(o.out), static_cast<int>(keys.size()) + 1);  // + the header
  for (const auto& k : keys) {
    std::istringstream lines(o.out);
    std::string line;
    bool found = false;
    while (std::getline(lines, line))
      if (line.rfind(k.key + " ", 0) == 0) {
        found = true;
        EXPECT_NE(line.find(k.value), std::string::npos) << line;
        EXPECT_NE(line.find(k.help), std::string::npos) << line;
      }
    EXPECT_TRUE(found) << k.key;
  }
  EXPECT_EQ(Run({"simulate", "--list-keys"}).out, o.out);
  EXPECT_NE(Run({"keys", "--markdown"}).out.find("| `human.k_h` | 50 |"), std::string::npos);
}

// --- Usage errors: exit 2, one line, nothing written ------------------------------------------

TEST_F(ForcesyncCliTest, UsageErrorsExitTwoWithOneLineAndWriteNothing) {
  WriteFile(dir_ / "file", "not a directory\n");
  WriteFile(dir_ / "bad.yaml", "human:\n  k_h: 60\n  c_h: [1, 2\n");
  WriteFile(dir_ / "unknown.yaml", "human:\n  k_h: 60\n  kh: 61\n");
  WriteFile(dir_ / "value.yaml", "impedance:\n  c_d: fast\n");
  WriteFile(dir_ / "list.yaml", "inner:\n  K: [5, 7.5]\n");
  WriteFile(dir_ / "range.yaml", "human: {k_h: -3}\n");
  const std::string out = (dir_ / "out").string();
  const std::string file = (dir_ / "file").string();
  const std::string sim = "simulate";
  struct Case {
    std::vector<std::string> args;
    std::vector<std::string> needles;
  };
  const std::vector<Case> cases = {
      {{sim, "--set", "human.kh=1", "--out", out}, {"human.kh", "unknown key", "human.k_h"}},
      {{sim, "--set", "human.k_h=abc", "--out", out}, {"human.k_h", "not a number"}},
      {{sim, "--set", "human.k_h=-1", "--out", out}, {"human.k_h", "allowed", "--set"}},
      {{sim, "--set", "human.k_h", "--out", out}, {"KEY=VALUE"}},
      {{sim, "--set", "human.adaptation_rate=1e13", "--out", out},
       {"human.adaptation_rate", "[0, 1e12]", "--set"}},
      {{sim, "--set", "learning.seed=random", "--out", out}, {"random", "impedance"}},
      {{sim, "--scenario", "circle", "--out", out}, {"circle", "point-to-point", "arbitrary"}},
      {{sim, "--controller", "pid", "--out", out}, {"pid", "adaptive", "nn"}},
      {{sim, "--plant", "mujoco", "--out", out}, {"mujoco", "analytic"}},
      {{sim, "--integrator", "euler", "--out", out}, {"euler", "rk4"}},
      {{sim, "--duration", "long", "--out", out}, {"duration", "long"}},
      {{sim, "--duration", "-1", "--out", out}, {"duration", "allowed"}},
      {{sim, "--bogus", "--out", out}, {"--bogus"}},
      {{sim, "--scenario", "periodic"}, {"--out"}},
      {{sim, "--out", file + "/sub"}, {"--out", file + "/sub"}},
      {{sim, "--out", file}, {"--out", "not a directory"}},
      {{sim, "--config", (dir_ / "missing.yaml").string(), "--out", out}, {"missing.yaml"}},
      {{sim, "--config", dir_.string(), "--out", out}, {dir_.string(), "directory"}},
      {{sim, "--config", (dir_ / "bad.yaml").string(), "--out", out},
       {"bad.yaml:", "YAML parse error"}},
      {{sim, "--config", (dir_ / "unknown.yaml").string(), "--out", out},
       {"unknown.yaml:3", "human.kh", "unknown key"}},
      {{sim, "--config", (dir_ / "value.yaml").string(), "--out", out},
       {"value.yaml:2", "impedance.c_d", "not a number"}},
      {{sim, "--config", (dir_ / "list.yaml").string(), "--out", out}, {"list.yaml:2", "inner.K"}},
      {{sim, "--config", (dir_ / "range.yaml").string(), "--out", out},
       {"human.k_h", "allowed", "range.yaml:1"}},
      {{}, {"subcommand"}},
      {{"frobnicate"}, {"frobnicate"}},
      {{"paper", "--set", "scenario=periodic", "--out", out}, {"scenario", "paper"}},
      {{"paper", "--set", "run.controller=nn", "--out", out}, {"run.controller", "paper"}},
      {{"paper", "--set", "inner.K3=1", "--out", out}, {"inner.K3"}},
      {{"paper", "--plant", "analytic"}, {"--out"}},
  };
  for (const Case& c : cases) {
    std::string cmd;
    for (const auto& a : c.args) cmd += " " + a;
    SCOPED_TRACE("forcesync" + cmd);
    ExpectUsageError(Run(c.args), c.needles);
    EXPECT_FALSE(fs::exists(out));
    EXPECT_FALSE(fs::exists(file + "/sub"));
  }
}

TEST_F(ForcesyncCliTest, UsageErrorLeavesAnExistingOutputDirectoryEmpty) {
  fs::create_directory(dir_ / "out");
  ExpectUsageError(Run({"simulate", "--set", "nn.width=0", "--out", (dir_ / "out").string()}),
                   {"nn.width"});
  EXPECT_TRUE(fs::is_empty(dir_ / "out"));
}

// The read-only output directory (run as nobody, so that it holds under root too) is in
// forcesync_hardening_test.cc.

// --- Successful runs ------------------------------------------------------------------------

TEST_F(ForcesyncCliTest, SimulateWritesTrajectorySummaryAndPlots) {
  const fs::path out = dir_ / "run";
  const Outcome o = Run({"simulate", "--scenario", "point-to-point", "--controller", "adaptive",
                         "--duration", "0.3", "--plant", "analytic", "--out", out.string()});
  ASSERT_EQ(o.status, 0) << o.err;
  EXPECT_EQ(o.out, "");
  EXPECT_NE(o.err.find("simulate:"), std::string::npos);  // information on stderr

  const std::string csv = ReadFile(out / "trajectory.csv");
  EXPECT_EQ(csv.rfind("t,x,y,xh,f,x0,xd,q1,q2", 0), 0u) << csv.substr(0, 200);
  const std::string header = csv.substr(0, csv.find('\n'));
  for (const char* column :
       {",e1,", ",e2,", ",xh_hat,", ",ch_hat,", ",k1_hat,", ",k2_hat,", ",upsilon1,"})
    EXPECT_NE(header.find(column), std::string::npos) << column;
  EXPECT_EQ(CountLines(csv), 1 + 301);  // header + t = 0, 1 ms, …, 0.3 s

  const nlohmann::json j = nlohmann::json::parse(ReadFile(out / "summary.json"));
  EXPECT_EQ(j["status"]["outcome"], "reached_end");
  EXPECT_TRUE(j["status"]["ok"].get<bool>());
  EXPECT_EQ(j["scenario"], "point-to-point");
  EXPECT_EQ(j["controller"], "adaptive");
  const auto& m = j["metrics"];
  EXPECT_NEAR(m["f0"].get<double>(), -2.58, 0.05);
  EXPECT_LT(std::abs(m["f_end"].get<double>()), 2.58);
  EXPECT_GT(m["rms_f"].get<double>(), 0.0);
  EXPECT_NEAR(m["peak_abs_f"].get<double>(), 2.577, 0.01);
  EXPECT_TRUE(m["settling_time"].is_null());  // |f| is still ≈ 2 N at 0.3 s
  EXPECT_FALSE(m["settles"].get<bool>());
  EXPECT_EQ(m["rms_per_period"].size(), 1u);
  EXPECT_LT(m["max_joint_error"].get<double>(), 5e-3);
  EXPECT_GT(m["max_abs_estimate"].get<double>(), 0.0);
  EXPECT_GT(m["final_position"].get<double>(), 0.2);
  for (const char* key : {"xh_hat", "ch_hat", "k1_hat", "k2_hat", "upsilon1"})
    EXPECT_TRUE(m["final_values"].contains(key)) << key;

  const auto keys = forcesync::diagrams::ArmConfig().KeyInfos();
  EXPECT_EQ(j["parameters"].size(), keys.size());
  for (const auto& k : keys) EXPECT_TRUE(j["parameters"].contains(k.key)) << k.key;
  EXPECT_EQ(j["parameters"]["arm.backend"], "analytic");  // as --plant named it
  EXPECT_EQ(j["parameters"]["run.duration"].get<double>(), 0.3);
  EXPECT_EQ(j["parameters"]["human.k_h"].get<double>(), 50.0);

  const auto& s = j["statistics"];
  for (const char* key : {"steps", "rhs_evaluations", "events", "discrete_updates"})
    EXPECT_GT(s[key].get<long>(), 0) << key;
  EXPECT_GE(s["integrator_restarts"].get<long>(), 0);
  EXPECT_GE(s["wall_time"].get<double>(), 0.0);
  EXPECT_GT(s["real_time_factor"].get<double>(), 0.0);
  EXPECT_EQ(s["events"].get<long>(), 301);

  for (const char* png :
       {"position.png", "force.png", "estimates.png", "joint_error.png", "inner_parameters.png"}) {
    const std::string data = ReadFile(out / png);
    ASSERT_GT(data.size(), 8u) << png;
    EXPECT_EQ(data.substr(1, 3), "PNG") << png;
  }
  for (const auto& entry : fs::directory_iterator(out))  // no temporary left behind
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();
}

TEST_F(ForcesyncCliTest, QuietImpedanceRunWithoutPlots) {
  const fs::path out = dir_ / "a" / "b";  // parents are created
  const Outcome o =
      Run({"simulate", "--controller", "impedance", "--duration", "0.1", "--plant", "analytic",
           "--integrator", "rk4", "--no-plots", "--quiet", "--out", out.string()});
  ASSERT_EQ(o.status, 0) << o.err;
  EXPECT_EQ(o.err, "");
  const std::string header = ReadFile(out / "trajectory.csv").substr(0, 300);
  EXPECT_EQ(header.find("xh_hat"), std::string::npos);  // the baseline has no estimates
  EXPECT_FALSE(fs::exists(out / "force.png"));
  const nlohmann::json j = nlohmann::json::parse(ReadFile(out / "summary.json"));
  EXPECT_EQ(j["parameters"]["integrator.method"], "rk4");
  EXPECT_EQ(j["parameters"]["run.controller"], "impedance");
}

TEST_F(ForcesyncCliTest, MonitorFlagsWatchTheTheoremsAndCanStopTheRun) {
  const fs::path out = dir_ / "watched";
  const Outcome o = Run({"simulate", "--plant", "analytic", "--duration", "0.5", "--monitor",
                         "lyapunov", "--no-plots", "-q", "--out", out.string()});
  ASSERT_EQ(o.status, 0) << o.err;
  const nlohmann::json j = nlohmann::json::parse(ReadFile(out / "summary.json"));
  const nlohmann::json& l = j["stability"]["lyapunov"];
  EXPECT_EQ(l["theorem"], "Theorem 1");
  EXPECT_EQ(l["inequalities"].size(), 4u);  // two readings, plain and Lemma 2's form
  EXPECT_EQ(j["parameters"]["monitor.lyapunov"], "true");
  EXPECT_EQ(j["parameters"]["monitor.stop"], "false");
  // --monitor-stop turns the monitors on: the paper's learning law on the periodic case breaks
  // the corrected Lemma 2 form within its first periods, which ends the run early (exit 1).
  const fs::path stopped = dir_ / "stopped";
  const Outcome s =
      Run({"simulate", "--plant", "analytic", "--scenario", "periodic", "--controller", "learning",
           "--monitor-stop", "--no-plots", "-q", "--out", stopped.string()});
  EXPECT_EQ(s.status, 1) << s.err;
  const nlohmann::json k = nlohmann::json::parse(ReadFile(stopped / "summary.json"));
  EXPECT_EQ(k["status"]["outcome"], "stopped_by_monitor");
  EXPECT_LT(k["status"]["time"].get<double>(), 20.0);
  ExpectUsageError(Run({"simulate", "--monitor", "energy", "--out", (dir_ / "x").string()}),
                   {"--monitor", "lyapunov"});
  // The same monitors on the wrist (joint space: τ for f, θ for x; docs/stability_analysis.md),
  // Theorem 1 judged once the minimum-jerk move has reached its target (t = 2 s).
  const fs::path wrist = dir_ / "wrist";
  const Outcome w = Run({"simulate", "--rig", "wrist", "--duration", "4", "--monitor-stop",
                         "--no-plots", "-q", "--out", wrist.string()});
  ASSERT_EQ(w.status, 0) << w.err;
  const nlohmann::json jw = nlohmann::json::parse(ReadFile(wrist / "summary.json"));
  EXPECT_EQ(jw["stability"]["lyapunov"]["theorem"], "Theorem 1");
  const nlohmann::json& inequalities = jw["stability"]["lyapunov"]["inequalities"];
  ASSERT_EQ(inequalities.size(), 4u);
  for (const nlohmann::json& in : inequalities) {
    EXPECT_NEAR(in["start_time"].get<double>(), 2.0, 1e-3) << in.dump();
    EXPECT_GT(in["intervals"].get<long>(), 1900) << in.dump();
  }
}

TEST_F(ForcesyncCliTest, PrecedenceDefaultsThenConfigThenFlagsThenSet) {
  WriteFile(dir_ / "run.yaml",
            "# a config\n"
            "run:\n"
            "  scenario: periodic\n"
            "  controller: nn\n"
            "  duration: 0.25\n"
            "human:\n"
            "  k_h: 60\n"
            "  c_h: 2\n"
            "impedance: {c_d: 120}\n"
            "integrator.rtol: 1e-7\n");
  const fs::path out = dir_ / "run";
  const Outcome o =
      Run({"simulate", "--config", (dir_ / "run.yaml").string(), "--scenario", "arbitrary",
           "--duration", "0.3", "--plant", "analytic", "--set", "human.k_h=70", "--set",
           "run.duration=0.2", "--no-plots", "-q", "--out", out.string()});
  ASSERT_EQ(o.status, 0) << o.err;
  const nlohmann::json j = nlohmann::json::parse(ReadFile(out / "summary.json"));
  const auto& p = j["parameters"];
  EXPECT_EQ(p["run.scenario"], "arbitrary");            // flag over YAML
  EXPECT_EQ(p["run.controller"], "nn");                 // YAML over default
  EXPECT_EQ(p["run.duration"].get<double>(), 0.2);      // --set over flag over YAML
  EXPECT_EQ(p["human.k_h"].get<double>(), 70.0);        // --set over YAML
  EXPECT_EQ(p["human.c_h"].get<double>(), 2.0);         // YAML (nested map)
  EXPECT_EQ(p["impedance.c_d"].get<double>(), 120.0);   // YAML (flow map)
  EXPECT_EQ(p["integrator.rtol"].get<double>(), 1e-7);  // YAML (dotted key)
  EXPECT_EQ(p["arm.backend"], "analytic");              // --plant analytic
  EXPECT_EQ(p["human.k1"].get<double>(), 0.4);          // default
  EXPECT_EQ(CountLines(ReadFile(out / "trajectory.csv")), 1 + 201);
}

TEST_F(ForcesyncCliTest, RunThatStopsEarlyKeepsWhatWasLoggedAndExitsOne) {
  // 490 N of human force throws the arm through its workspace: NaN after ≈ 0.12 s (rk4).
  const fs::path out = dir_ / "run";
  const Outcome o = Run({"simulate", "--controller", "impedance", "--plant", "analytic",
                         "--integrator", "rk4", "--duration", "1", "--set", "intention.target=10",
                         "--no-plots", "-q", "--out", out.string()});
  EXPECT_EQ(o.status, 1) << o.err;
  // A warning before the run (the intention is out of the arm's reach), then one error line.
  EXPECT_EQ(CountLines(o.err), 2) << o.err;
  EXPECT_EQ(o.err.rfind("forcesync: warning: known failure:", 0), 0u) << o.err;
  EXPECT_NE(o.err.find("forcesync: error: simulate: the run stopped early"), std::string::npos)
      << o.err;
  const nlohmann::json j = nlohmann::json::parse(ReadFile(out / "summary.json"));
  EXPECT_FALSE(j["status"]["ok"].get<bool>());
  EXPECT_EQ(j["status"]["outcome"], "non_finite");
  EXPECT_FALSE(j["status"]["message"].get<std::string>().empty());
  EXPECT_NE(o.err.find(j["status"]["message"].get<std::string>()), std::string::npos);
  const int rows = CountLines(ReadFile(out / "trajectory.csv")) - 1;
  EXPECT_GT(rows, 10);
  EXPECT_LT(rows, 1001);
  EXPECT_EQ(j["metrics"]["rows"].get<int>(), rows);
}

TEST_F(ForcesyncCliTest, ShortPaperCompletesAndReportsFailedBounds) {
  // Every run is cut to 0.3 s: all complete (exit 0), most bounds fail, and the report says so.
  const fs::path out = dir_ / "paper";
  const Outcome o = Run({"paper", "--plant", "analytic", "--set", "run.duration=0.3", "--quiet",
                         "--out", out.string()});
  ASSERT_EQ(o.status, 0) << o.err;
  EXPECT_NE(o.err.find("forcesync: warning:"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("acceptance bounds fail"), std::string::npos) << o.err;
  for (const char* run :
       {"point-to-point-impedance", "point-to-point-adaptive", "periodic-impedance",
        "periodic-learning", "arbitrary-impedance", "arbitrary-nn"}) {
    EXPECT_TRUE(fs::exists(out / run / "trajectory.csv")) << run;
    const nlohmann::json j = nlohmann::json::parse(ReadFile(out / run / "summary.json"));
    EXPECT_TRUE(j["status"]["ok"].get<bool>()) << run;
  }
  for (const char* fig :
       {"fig04_position_point_to_point.png", "fig05_force_point_to_point.png",
        "fig06_estimates_point_to_point.png", "fig07_joint_error_point_to_point.png",
        "fig08_inner_parameters_point_to_point.png", "fig09_position_periodic.png",
        "fig10_force_periodic.png", "fig11_position_arbitrary.png", "fig12_force_arbitrary.png"})
    EXPECT_TRUE(fs::exists(out / "figures" / fig)) << fig;
  // No whole 4 s period in 0.3 s: the per-iteration figure has no data and is not drawn.
  EXPECT_FALSE(fs::exists(out / "figures" / "fig10b_rms_per_period_periodic.png"));
  const std::string report = ReadFile(out / "report.md");
  EXPECT_NE(report.find("FAIL"), std::string::npos);
  EXPECT_NE(report.find("![Fig. 4"), std::string::npos);
  EXPECT_NE(report.find("`run.duration=0.3`"), std::string::npos);
  EXPECT_NE(report.find("only 0 whole periods"), std::string::npos);
  const nlohmann::json j = nlohmann::json::parse(ReadFile(out / "summary.json"));
  EXPECT_TRUE(j["all_runs_completed"].get<bool>());
  EXPECT_FALSE(j["all_bounds_pass"].get<bool>());
  EXPECT_EQ(j["runs"].size(), 6u);
  EXPECT_EQ(j["acceptance"].size(), 12u);
  // f(0) does not depend on the duration: those two bounds still pass.
  EXPECT_TRUE(j["acceptance"][0]["pass"].get<bool>());
  EXPECT_TRUE(j["acceptance"][1]["pass"].get<bool>());
}

// The whole study on the default path (Simbody, CVODE): ≈ 6–10 s. ctest label "slow".
TEST_F(ForcesyncCliTest, PaperReproducesTheStudySlow) {
  const fs::path out = dir_ / "paper";
  const Outcome o = Run({"paper", "--out", out.string()});
  ASSERT_EQ(o.status, 0) << o.err;
  EXPECT_EQ(o.err.find("warning"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("all 12 acceptance bounds hold"), std::string::npos) << o.err;
  const nlohmann::json j = nlohmann::json::parse(ReadFile(out / "summary.json"));
  EXPECT_TRUE(j["all_runs_completed"].get<bool>());
  EXPECT_TRUE(j["all_bounds_pass"].get<bool>()) << j["acceptance"].dump(2);
  EXPECT_TRUE(fs::exists(out / "figures" / "fig10b_rms_per_period_periodic.png"));
  const std::string report = ReadFile(out / "report.md");
  EXPECT_EQ(report.find("FAIL"), std::string::npos);
  EXPECT_NE(report.find("All 12 acceptance bounds hold"), std::string::npos);
}

}  // namespace

namespace {

// --- The wrist rig (Section 5.2 in simulation) --------------------------------------------------

TEST_F(ForcesyncCliTest, SimulateRigWristWritesItsTrajectorySummaryAndPlots) {
  const fs::path out = dir_ / "wrist";
  const Outcome o = Run({"simulate", "--rig", "wrist", "--scenario", "point-to-point",
                         "--controller", "adaptive", "--duration", "2", "--out", out.string()});
  ASSERT_EQ(o.status, 0) << o.err;
  const std::string csv = ReadFile(out / "trajectory.csv");
  EXPECT_EQ(csv.rfind("t,theta,thetadot,theta_h,tau,", 0), 0u) << csv.substr(0, 80);
  EXPECT_EQ(CountLines(csv), 2002);  // header + 2 s at 1 kHz
  const nlohmann::json j = nlohmann::json::parse(ReadFile(out / "summary.json"));
  EXPECT_EQ(j["rig"], "wrist");
  EXPECT_EQ(j["controller"], "adaptive");
  EXPECT_GT(j["metrics"]["peak_abs_f"].get<double>(), 0.1);
  EXPECT_EQ(j["parameters"]["adaptive.gamma"].get<double>(), 0.06);
  for (const char* png : {"angle.png", "torque.png", "estimates.png", "drive.png"})
    EXPECT_TRUE(fs::exists(out / png)) << png;
}

TEST_F(ForcesyncCliTest, RigErrorsAreUsageErrors) {
  ExpectUsageError(Run({"simulate", "--rig", "shoulder", "--out", (dir_ / "a").string()}),
                   {"--rig", "shoulder", "arm, wrist"});
  ExpectUsageError(
      Run({"simulate", "--rig", "wrist", "--plant", "analytic", "--out", (dir_ / "b").string()}),
      {"--plant", "not for the rig 'wrist'", "arm.backend"});
  ExpectUsageError(
      Run({"simulate", "--rig", "wrist", "--set", "arm.m1=3", "--out", (dir_ / "c").string()}),
      {"arm.m1"});
  EXPECT_FALSE(fs::exists(dir_ / "a"));
  EXPECT_FALSE(fs::exists(dir_ / "c"));
  const Outcome keys = Run({"keys", "--rig", "wrist"});
  EXPECT_EQ(keys.status, 0);
  EXPECT_NE(keys.out.find("drive.mode"), std::string::npos);
  EXPECT_EQ(keys.out.find("arm.m1"), std::string::npos);
}

TEST_F(ForcesyncCliTest, PaperRigWristReproducesTheExperimentSlow) {
  const fs::path out = dir_ / "wrist-paper";
  const Outcome o = Run({"paper", "--rig", "wrist", "--out", out.string()});
  ASSERT_EQ(o.status, 0) << o.err;
  EXPECT_EQ(o.err.find("warning"), std::string::npos) << o.err;
  const nlohmann::json j = nlohmann::json::parse(ReadFile(out / "summary.json"));
  EXPECT_TRUE(j["all_bounds_pass"].get<bool>()) << j["acceptance"].dump(2);
  for (const char* png : {"wrist_point_to_point.png", "wrist_periodic.png", "wrist_arbitrary.png"})
    EXPECT_TRUE(fs::exists(out / "figures" / png)) << png;
  const std::string report = ReadFile(out / "report.md");
  EXPECT_EQ(report.find("FAIL"), std::string::npos);
  EXPECT_TRUE(fs::exists(out / "periodic-learning" / "trajectory.csv"));
}

}  // namespace
