// Every capability on every rig (README, "Every rig, every capability"): the same test, through
// the same library functions the commands call, on the arm and on the wrist — the theorems'
// monitors in both readings, the corrected ĉ_h law, every robust variant, the adapting human, a
// recorded intention, the sensor model, and a sweep with Monte Carlo, shards and a resume naming
// the rig in its file. Only the units and the scale of the values differ between the rigs (the
// arm in N and m, the wrist in N m and rad).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "config/config_request.h"
#include "config/value_text.h"
#include "study/loop_run.h"
#include "study/mpi_session.h"
#include "study/rig_definition.h"
#include "study/sweep_study.h"
#include "study/usage_error.h"
#include "tests/support/test_directory.h"

namespace forcesync::rigs {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

/// What differs between the rigs in these tests: the columns' names and the scale of a change.
struct RigFacts {
  std::string force, measured_force, position, intention;
  double force_scale;             ///< a typical |f| [N or N m]
  double position_scale;          ///< a typical move [m or rad]
  std::vector<std::string> fast;  ///< keys that make a run cheap without changing what it shows
};

RigFacts FactsOf(const std::string& rig) {
  if (rig == "arm") return {"f", "f_measured", "x", "xh", 1.0, 0.05, {"arm.backend=analytic"}};
  return {"tau", "tau_measured", "theta", "theta_h", 0.1, 0.2, {}};
}

class EveryRigTest : public ::testing::TestWithParam<std::string> {
 protected:
  const study::RigDefinition& rig() const { return study::RigRegistry::Global().Get(GetParam()); }
  RigFacts facts() const { return FactsOf(GetParam()); }

  std::unique_ptr<diagrams::RigConfig> Config(const std::vector<std::string>& sets) const {
    std::unique_ptr<diagrams::RigConfig> c = rig().NewConfig();
    for (const std::string& s : facts().fast) Set(*c, s);
    for (const std::string& s : sets) Set(*c, s);
    return c;
  }
  static void Set(diagrams::RigConfig& c, const std::string& assignment) {
    const auto [key, value] = config::SplitAssignment(assignment);
    c.SetValue(key, value);
  }
  study::RunResult Run(const std::vector<std::string>& sets) const {
    study::RunResult r = study::RunLoop(rig(), *Config(sets));
    EXPECT_TRUE(r.status.ok()) << r.status.message;
    return r;
  }
  static double MaxAbsDifference(const std::vector<double>& a, const std::vector<double>& b) {
    double worst = 0.0;
    for (size_t i = 0; i < a.size() && i < b.size(); ++i)
      worst = std::max(worst, std::abs(a[i] - b[i]));
    return worst;
  }
};

// Each law with the theorem its registration claims, on the scenario of its theorem: the monitors
// report four inequalities — the paper's and the corrected reading, plain and in Lemma 2's form —
// each judged on the run's tick intervals.
TEST_P(EveryRigTest, MonitorsWatchTheoremsOneToThreeInBothReadings) {
  struct Case {
    const char* law;
    const char* scenario;
    const char* theorem;
  };
  for (const Case& c :
       {Case{"adaptive", "point-to-point", "Theorem 1"}, Case{"learning", "periodic", "Theorem 2"},
        Case{"nn", "arbitrary", "Theorem 3"}}) {
    SCOPED_TRACE(c.law);
    const study::RunResult r =
        Run({std::string("run.controller=") + c.law, std::string("run.scenario=") + c.scenario,
             "monitor.lyapunov=true"});
    ASSERT_TRUE(r.stability.checked);
    EXPECT_EQ(r.stability.theorem, c.theorem);
    ASSERT_EQ(r.stability.inequalities.size(), 4u);
    std::set<std::string> forms;
    for (const auto& in : r.stability.inequalities) {
      forms.insert(in.reading + "/" + in.form);
      EXPECT_GT(in.intervals, 500) << in.name;
      EXPECT_TRUE(std::isfinite(in.worst_margin)) << in.name;
    }
    EXPECT_EQ(forms, (std::set<std::string>{"paper/plain", "paper/lemma2", "corrected/plain",
                                            "corrected/lemma2"}));
    // The L2 budget of each reading and the tracking error are reported too.
    EXPECT_EQ(r.stability.l2_budgets.size(), 2u);
    EXPECT_TRUE(std::isfinite(r.stability.e_l2_squared));
  }
}

// estimator.c_h_law=corrected runs the corrected law dĉ_h/dt = +γ ẋ f (docs/stability_analysis.md)
// and the report says which ran.
TEST_P(EveryRigTest, TheCorrectedCHatLawIsTheOneThatRuns) {
  const study::RunResult paper = Run({"run.controller=adaptive", "monitor.lyapunov=true"});
  const study::RunResult corrected =
      Run({"run.controller=adaptive", "monitor.lyapunov=true", "estimator.c_h_law=corrected"});
  EXPECT_EQ(paper.stability.c_h_law, "paper");
  EXPECT_EQ(corrected.stability.c_h_law, "corrected");
  const std::vector<double> a = paper.Column("ch_hat"), b = corrected.Column("ch_hat");
  ASSERT_FALSE(a.empty());
  // The laws differ in the sign of ĉ_h's rate: the estimates move apart.
  EXPECT_GT(MaxAbsDifference(a, b), 1e-3 * std::max(1e-12, paper.MaxAbsOfColumns({"ch_hat"})));
}

// estimator.gamma_reading=per-tick reads γ as a tick's step: the run is the continuous reading's
// at γ/dt (trajectories and Lyapunov functions equal to rounding), on every law and every rig,
// and the report names the reading.
TEST_P(EveryRigTest, ThePerTickReadingIsTheContinuousReadingAtGammaOverDt) {
  const double dt = Config({})->loop.controller_period;
  for (const char* law : {"adaptive", "nn"}) {
    SCOPED_TRACE(law);
    const std::string key = std::string(law) + ".gamma";
    const double gamma = Config({})->loop.laws.Number(key);
    const std::vector<std::string> common = {std::string("run.controller=") + law, "run.duration=3",
                                             "monitor.lyapunov=true"};
    std::vector<std::string> tick = common, continuous = common;
    tick.push_back("estimator.gamma_reading=per-tick");
    tick.push_back(key + "=" + config::FormatNumber(gamma * dt));
    continuous.push_back(key + "=" + config::FormatNumber(gamma));
    const study::RunResult a = Run(tick), b = Run(continuous);
    EXPECT_EQ(a.stability.gamma_reading, "per-tick");
    EXPECT_EQ(b.stability.gamma_reading, "continuous");
    const std::string f = facts().force;
    EXPECT_LT(MaxAbsDifference(a.Column(f), b.Column(f)), 1e-9 * facts().force_scale);
    ASSERT_EQ(a.stability.inequalities.size(), b.stability.inequalities.size());
    for (size_t i = 0; i < a.stability.inequalities.size(); ++i) {
      const auto& va = a.stability.inequalities[i].v;
      const auto& vb = b.stability.inequalities[i].v;
      ASSERT_EQ(va.size(), vb.size());
      ASSERT_FALSE(va.empty()) << a.stability.inequalities[i].name;
      for (size_t k = 0; k < va.size(); ++k)
        ASSERT_NEAR(va[k], vb[k], 1e-9 * std::max(1.0, std::abs(vb[k])))
            << a.stability.inequalities[i].name << " at sample " << k;
    }
  }
}

// Every robust variant (docs/stability_analysis.md, "Robust variants of the laws") is accepted,
// changes the run, and is reported as a variant (the paper's proofs do not cover it).
TEST_P(EveryRigTest, EveryRobustVariantRunsAndIsReported) {
  const RigFacts f = facts();
  const std::vector<std::string> base = {"run.controller=adaptive", "run.duration=4",
                                         "monitor.lyapunov=true"};
  const study::RunResult plain = Run(base);
  ASSERT_FALSE(plain.stability.robust_variants);
  const double phi = 0.5 * f.force_scale;
  const std::vector<std::string> variants = {
      "robust.boundary_layer=" + config::FormatNumber(phi),
      "robust.dead_zone=" + config::FormatNumber(0.2 * f.force_scale),
      "robust.estimator_sigma=2",
      "robust.c_h_hat_max=1e-6",
      "robust.k1_hat_max=1e-6",
      "robust.k2_hat_max=1e-6"};
  for (const std::string& v : variants) {
    SCOPED_TRACE(v);
    std::vector<std::string> sets = base;
    sets.push_back(v);
    const study::RunResult r = Run(sets);
    EXPECT_TRUE(r.stability.robust_variants);
    EXPECT_GT(MaxAbsDifference(plain.Column("xh_hat"), r.Column("xh_hat")) +
                  MaxAbsDifference(plain.Column("ch_hat"), r.Column("ch_hat")) +
                  MaxAbsDifference(plain.Column("k1_hat"), r.Column("k1_hat")) +
                  MaxAbsDifference(plain.Column("k2_hat"), r.Column("k2_hat")),
              1e-9);
  }
}

// A human who gives in (human.adaptation_rate > 0): the intention moves towards the robot, so the
// robot stops short of where the fixed intention would have taken it.
TEST_P(EveryRigTest, TheAdaptingHumanGivesIn) {
  const RigFacts f = facts();
  const study::RunResult fixed = Run({"run.controller=impedance"});
  const study::RunResult giving = Run({"run.controller=impedance", "human.adaptation_rate=1"});
  const double start = Config({})->StartPosition();
  EXPECT_LT(std::abs(giving.final_position - start),
            std::abs(fixed.final_position - start) - 0.05 * f.position_scale);
}

// intention.csv replaces the scenario's curve: the logged intention is the file's, interpolated.
TEST_P(EveryRigTest, ARecordedIntentionFromCsvIsTheOneTheHumanFollows) {
  const RigFacts f = facts();
  const forcesync::test::TestDirectory dir("every_rig_csv");
  const double start = Config({})->StartPosition(), move = f.position_scale;
  const fs::path csv = dir.path() / "intention.csv";
  {
    std::ofstream out(csv);
    out << "t,x_h\n0," << start << "\n1," << start + move << "\n3," << start + move << "\n";
  }
  const study::RunResult r =
      Run({"run.controller=impedance", "run.duration=3", "intention.csv=" + csv.string()});
  const std::vector<double> t = r.Column("t"), xh = r.Column(f.intention);
  ASSERT_EQ(t.size(), xh.size());
  for (size_t i = 0; i < t.size(); i += 100) {
    const double expected = start + move * std::min(t[i], 1.0);
    EXPECT_NEAR(xh[i], expected, 1e-9 * (1 + std::abs(expected))) << "t = " << t[i];
  }
  // And the robot follows it.
  EXPECT_NEAR(r.final_position, start + move, 0.5 * move);
}

// The force sensor's model: a bias, a delay in ticks and seeded noise on what the controller
// samples (the measured column), the true force left as the human applies it.
TEST_P(EveryRigTest, TheSensorModelBiasesDelaysAndNoisesTheMeasuredForce) {
  const RigFacts f = facts();
  const double bias = 0.1 * f.force_scale, noise = 0.01 * f.force_scale;
  const std::vector<std::string> sensor = {
      "run.controller=impedance", "run.duration=1", "sensor.bias=" + config::FormatNumber(bias),
      "sensor.noise=" + config::FormatNumber(noise), "sensor.delay=3"};
  const study::RunResult a = Run(sensor), b = Run(sensor);
  const std::vector<double> measured = a.Column(f.measured_force), truth = a.Column(f.force);
  ASSERT_GT(measured.size(), 100u);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(measured[static_cast<size_t>(i)], 0.0) << i;  // delayed
  // Reproducible from its seed, and around the delayed true force plus the bias.
  EXPECT_EQ(measured, b.Column(f.measured_force));
  double mean_error = 0.0;
  for (size_t i = 3; i < measured.size(); ++i) mean_error += measured[i] - truth[i - 3] - bias;
  mean_error /= static_cast<double>(measured.size() - 3);
  EXPECT_LT(std::abs(mean_error), noise * 0.2);
  std::vector<std::string> seeded = sensor;
  seeded.push_back("sensor.seed=2");
  EXPECT_NE(measured, Run(seeded).Column(f.measured_force));
}

// One sweep file naming the rig at its top: a grid × a Monte Carlo human, split into two shards,
// one of them killed mid-journal and resumed, merged into the table the whole sweep writes.
TEST_P(EveryRigTest, SweepsMonteCarloShardsAndResumeFromAFileNamingTheRig) {
  const forcesync::test::TestDirectory dir("every_rig_sweep");
  const RigFacts f = facts();
  const std::string k_h = GetParam() == "arm" ? "[20, 200]" : "[1, 4]";
  const fs::path file = dir.path() / "sweep.yaml";
  std::ofstream(file) << "name: every rig\nrig: " << GetParam()
                      << "\nbase:\n  run.duration: 1\n  log.period: 0.01\n"
                      << (f.fast.empty() ? "" : "  arm.backend: analytic\n")
                      << "grid:\n  run.controller: [impedance, adaptive]\n"
                         "monte_carlo:\n  runs: 3\n  seed: 4\n  parameters:\n    human.k_h: "
                         "{uniform: "
                      << k_h << "}\n";
  const study::MpiSession mpi;
  auto request = [&](const std::string& out) {
    study::SweepRequest r;
    r.sweep_file = file.string();
    r.out = dir.path() / out;
    r.threads = 1;
    r.plots = false;
    return r;
  };
  const study::SweepOutcome whole = study::ExecuteSweep(request("whole"), mpi);
  ASSERT_TRUE(whole.complete);
  EXPECT_EQ(whole.total, 6);
  EXPECT_EQ(whole.verdicts[static_cast<size_t>(study::Verdict::kFailed)], 0);
  study::SweepRequest second = request("split");
  second.shard = study::SweepShard{1, 2};
  EXPECT_FALSE(study::ExecuteSweep(second, mpi).complete);  // the other shard is missing
  study::SweepRequest first = request("split");
  first.shard = study::SweepShard{0, 2};
  ASSERT_TRUE(study::ExecuteSweep(first, mpi).complete);
  // Shard 0's journal as a killed process leaves it: its header, one row and a torn second.
  const fs::path journal = dir.path() / "split" / "journal" / "shard-0-of-2.csv";
  std::string text;
  {
    std::ifstream in(journal, std::ios::binary);
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  const size_t cut = text.find('\n', text.find('\n') + 1) + 1;
  std::ofstream(journal, std::ios::binary | std::ios::trunc) << text.substr(0, cut + 10);
  fs::remove(dir.path() / "split" / "results.csv");
  EXPECT_THROW(study::ExecuteSweep(first, mpi), study::UsageError);  // needs --resume
  first.resume = true;
  const study::SweepOutcome resumed = study::ExecuteSweep(first, mpi);
  ASSERT_TRUE(resumed.complete);
  EXPECT_EQ(resumed.run.resumed, 1);
  auto read = [](const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  EXPECT_EQ(read(dir.path() / "split" / "results.csv"), read(dir.path() / "whole" / "results.csv"));
  EXPECT_THAT(read(dir.path() / "whole" / "run_info.json"), HasSubstr("\"" + GetParam() + "\""));
}

INSTANTIATE_TEST_SUITE_P(Rigs, EveryRigTest, ::testing::Values("arm", "wrist"),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           return info.param;
                         });

}  // namespace
}  // namespace forcesync::rigs
