// `forcesync hardware` against `forcesync emulate`, both as a user runs them (two real processes,
// the CAN bus on the emulator's pseudo-terminal (slcan) or on UDP loopback (cannelloni), the
// Net F/T box on UDP loopback), at 1 kHz for each case's full length of each rig with a robot
// (the wrist: one EPOS2; the arm: two EPOS2 on one bus in current mode, the Net F/T at the hand),
// compared tick by tick with `forcesync simulate` of the same rig and configuration (study::
// CompareWithSimulation: the tolerance follows from the timing each run measured). And: the
// drive faults by itself when our heartbeat stops (the hardware process held by SIGSTOP), in the
// emulator's log, and the run ends in a fault with its data kept.
//
// Each test keeps 1 kHz deadlines against the wall clock: ctest runs them alone (RUN_SERIAL,
// label "slow"; tests/apps/CMakeLists.txt).

#include <gtest/gtest.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "study/simulation_comparison.h"
#include "tests/support/emulate_process.h"
#include "tests/support/test_directory.h"

namespace {

namespace fs = std::filesystem;
using namespace forcesync;
using forcesync::test::EmulateProcess;
using forcesync::test::ForcesyncProcess;
using forcesync::test::FreeUdpPort;
using forcesync::test::ReadJsonFile;
using forcesync::test::ReadWholeFile;
using nlohmann::json;

// examples/rigs/emulated_wrist.yaml's measurements: one encoder count (500 lines, ×4, gear 50)
// and one Net F/T torque count (counts_per_torque 1e6, the lever arm 0 about z).
constexpr double kAngleCount = 2 * M_PI / (4 * 500 * 50);
constexpr double kTorqueCount = 1e-6;
// The wrist's impedance model's time constant M_d/C_d = 0.01/0.8 s: the means the comparison
// holds the two runs to (study/simulation_comparison.h).
constexpr double kWindow = 0.01 / 0.8;

// A rig with a robot, as these tests run it: its emulator and rig file, the signals compared and
// one count of each, the comparison's window and the learning law's γ k_h (both runs' defaults).
struct RigUnderTest {
  std::string name, rig_file;
  study::ComparedSignals signals;
  double window_s = 0.0;
  double gamma_k_h = 0.0;
  /// The rig file's controller keys that differ from the defaults, for `simulate` to run the
  /// same configuration ("--set", "key=value", …).
  std::vector<std::string> controller_sets = {};
  /// The periodic case is long enough that a second run costs the suite more than it is worth
  /// (the wrist's 75.6 s; the arm's is 20 s).
  bool periodic_runs_once = false;
};

RigUnderTest Wrist() {
  RigUnderTest r{"wrist", "examples/rigs/emulated_wrist.yaml", {}, kWindow, 0.36 * 2.0};
  r.periodic_runs_once = true;
  r.signals.position_resolution = kAngleCount;
  r.signals.force_resolution = kTorqueCount;
  return r;
}

// The arm of examples/rigs/emulated_arm.yaml: x moves by at most (|∂x/∂q1| + |∂x/∂q2|) · one
// count ≤ (l1 + 2 l2) · 2π/(4·500·50) for one count of each joint (l1 = l2 = 0.2 m); one Net F/T
// force count (counts_per_force 1e6); M_d/C_d = 1.5/150 s; γ k_h = 0.01 · 50 N/m.
RigUnderTest Arm() {
  RigUnderTest r{"arm", "examples/rigs/emulated_arm.yaml", {}, 1.5 / 150.0, 0.01 * 50.0};
  r.signals = {"x", "f", "m", "N", (0.2 + 2 * 0.2) * kAngleCount, 1e-6};
  // The robust combination emulated_arm.yaml runs (docs/stability_analysis.md's chosen one).
  r.controller_sets = {"--set", "robust.boundary_layer=0.05", "--set", "robust.inner_sigma=0.1"};
  return r;
}

// The loop's gain on a timing difference (study/simulation_comparison.h): 2, and for the
// learning law 2/(1 − ρ), ρ = 1/(1 + γ k_h) its contraction per period (the wrist: γ = 0.36,
// k_h = 2 N m/rad, G = 4.78; the arm: γ = 0.01, k_h = 50 N/m, G = 6).
double LoopGain(const RigUnderTest& rig, const std::string& controller) {
  return controller == "learning" ? 2.0 * (1.0 + rig.gamma_k_h) / rig.gamma_k_h : 2.0;
}

class HardwareAgainstEmulate : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = scratch_.path(); }

  // The emulator for `scenario` (its simulated human follows the scenario's intention) on
  // `transport`, ready, with the `--set can.uri=…` and `--set netft.port=…` that reach it.
  struct Emulated {
    std::unique_ptr<EmulateProcess> process;
    std::vector<std::string> endpoints;
  };
  Emulated StartEmulator(const fs::path& dir, const std::string& transport,
                         const std::string& scenario, std::vector<std::string> extra = {}) {
    fs::create_directories(dir);
    const int master_port = FreeUdpPort();
    const std::string can =
        transport == "slcan" ? std::string("slcan:pty")
                             : "cannelloni:127.0.0.1:" + std::to_string(master_port) + "?local=0";
    std::vector<std::string> args{"--rig",      rig_.name,
                                  "--can",      can,
                                  "--netft",    "127.0.0.1:0",
                                  "--log",      (dir / "emulate.jsonl").string(),
                                  "--set",      "run.scenario=" + scenario,
                                  "--duration", "400"};
    args.insert(args.end(), extra.begin(), extra.end());
    Emulated e;
    e.process = std::make_unique<EmulateProcess>(FORCESYNC_BINARY, dir, args);
    EXPECT_TRUE(e.process->WaitReady()) << e.process->Stderr();
    const std::string uri = transport == "slcan"
                                ? "slcan:" + e.process->slcan() + "?bitrate=1000000"
                                : "cannelloni:" + e.process->cannelloni() +
                                      "?local=" + std::to_string(master_port) + "&batch=on";
    e.endpoints = {"--set", "can.uri=" + uri, "--set",
                   "netft.port=" + std::to_string(e.process->netft_port())};
    return e;
  }

  std::vector<std::string> HardwareArgs(const fs::path& out, const std::string& scenario,
                                        const std::string& controller,
                                        const std::vector<std::string>& endpoints) {
    std::vector<std::string> args{"hardware",
                                  "--rig",
                                  rig_.name,
                                  "--config",
                                  std::string(FORCESYNC_SOURCE_DIR) + "/" + rig_.rig_file,
                                  "--scenario",
                                  scenario,
                                  "--controller",
                                  controller,
                                  "--no-plots",
                                  "--out",
                                  out.string()};
    args.insert(args.end(), endpoints.begin(), endpoints.end());
    return args;
  }

  // One case at full length against a fresh emulator (its world starts at rest, as simulate's),
  // then simulate of the same configuration, compared. The tolerance grows with δ, which a stall
  // of the shared host makes large: a run that the scheduler ended with a timing fault (deadline
  // misses, a stale sample) is run again, once; so is a run of a short case (12–12.6 s) with
  // δ > kTightDelta (the 75.6 s periodic case is not: its second run would cost the suite more
  // than it is worth). The completed run with the smallest δ is judged (said in the output when
  // it is not a tight one). So is a run that a safety limit ended (the joint's speed, say) after
  // the host had stalled the loop for kHostStall or more — as many missed deadlines in a row, or
  // the drive's feedback that old (seen once: a 25 ms stall of the emulator at the end of a dwell
  // left the controller 25 ms behind the world, its catch-up set the drive ringing at its current
  // limit, and the joint passed 3 rad/s; the simulation of the same instant moves at 0.5 rad/s),
  // or after the host had held the loop back on more than kHostMissRate of its ticks (seen once:
  // from 4.2 s on every 4th tick woke 1.7 ms late and sent its command 2.7 ms after its deadline,
  // 12.6 % of the deadlines missed — a host busy at 250 Hz, against 0.1–0.4 % in the runs that
  // complete — and the wrist's learning loop, each of those commands two ticks late, rang up at
  // ≈ 10 Hz until the joint passed 3 rad/s in the second period; docs/running_on_the_robot.md §8).
  // Any other fault fails at once.
  static constexpr double kTightDelta = 0.040;   // [s]
  static constexpr double kHostStall = 0.010;    // [s], ten controller periods
  static constexpr double kHostMissRate = 0.02;  // of the control ticks
  static constexpr int kRuns = 2;

  /// A description of the stall that the run records, if it lasted kHostStall or more, or of the
  /// host's hold on the loop if it missed more than kHostMissRate of its deadlines ("" if not).
  static std::string HostStall(const json& hw) {
    const auto number = [&hw](const char* section, const char* key) {
      const auto s = hw.find(section);
      if (s == hw.end() || !s->is_object()) return 0.0;
      const auto v = s->find(key);
      return v != s->end() && v->is_number() ? v->get<double>() : 0.0;
    };
    const double misses = number("latency", "max_consecutive_misses");
    const double feedback_age = number("counters", "max_drive_feedback_age");
    const double miss_rate = number("latency", "miss_rate");
    if (miss_rate > kHostMissRate && misses * 1e-3 < kHostStall && feedback_age < kHostStall)
      return std::to_string(static_cast<int>(std::lround(100 * miss_rate))) +
             " % of the deadlines missed";
    if (misses * 1e-3 < kHostStall && feedback_age < kHostStall) return "";
    return std::to_string(static_cast<int>(misses)) +
           " deadlines missed in a row, drive feedback " +
           std::to_string(static_cast<int>(std::lround(1e3 * feedback_age))) + " ms old";
  }
  // A simulation of the case (`extra`: more simulate arguments) into `dir`/out.
  void Simulate(const fs::path& dir, const std::string& scenario, const std::string& controller,
                std::vector<std::string> extra = {}) {
    fs::create_directories(dir);
    std::vector<std::string> args{
        "simulate",     "--rig",    rig_.name,    "--scenario", scenario,
        "--controller", controller, "--no-plots", "--out",      (dir / "out").string()};
    args.insert(args.end(), rig_.controller_sets.begin(), rig_.controller_sets.end());
    args.insert(args.end(), extra.begin(), extra.end());
    const test::ProcessOutcome s = test::RunToEnd(FORCESYNC_BINARY, args, dir);
    ASSERT_EQ(s.status, 0) << s.err;
  }

  struct Judged {
    study::SimulationComparison comparison;
    json hardware;
    fs::path run;  ///< the attempt's directory: hw/ (the hardware run), emulate.jsonl
    fs::path emulator_log;
  };

  // The hardware run of a case compared with `sim`/out (see below for the attempts); the
  // comparison is printed and recorded, not yet judged.
  std::optional<Judged> RunCase(const std::string& transport, const std::string& scenario,
                                const std::string& controller, const fs::path& sim) {
    std::optional<Judged> best;
    for (int attempt = 1; attempt <= kRuns; ++attempt) {
      const fs::path run = dir_ / ("attempt" + std::to_string(attempt));
      Emulated e = StartEmulator(run, transport, scenario);
      const test::ProcessOutcome h = test::RunToEnd(
          FORCESYNC_BINARY, HardwareArgs(run / "hw", scenario, controller, e.endpoints), run);
      EXPECT_EQ(e.process->Stop(SIGTERM), 0) << e.process->Stderr();
      EXPECT_TRUE(fs::exists(run / "hw/summary.json")) << h.err;
      if (!fs::exists(run / "hw/summary.json")) return best;
      const json summary = ReadJsonFile(run / "hw/summary.json");
      const json& hw = summary["hardware"];
      if (h.status != 0) {
        const std::string cause = hw["fault"].is_object() ? hw["fault"].value("cause", "") : "";
        const bool timing = cause == "deadline-misses" || cause == "sensor-stale" ||
                            cause == "drive-feedback-stale" || cause == "drive-heartbeat-lost";
        const std::string stall = HostStall(hw);
        std::cout << "[ attempt  ] " << attempt << ": " << transport << " " << scenario
                  << " ended in " << hw["outcome"] << " (" << cause << "): " << hw["message"]
                  << (stall.empty() ? "" : " after a stall of the host (" + stall + ")") << "\n";
        EXPECT_TRUE(timing || !stall.empty()) << h.err;
        if (!(timing || !stall.empty())) return best;
        continue;
      }
      EXPECT_EQ(hw["outcome"], "completed") << hw["message"];
      const study::SimulationComparison c =
          study::CompareWithSimulation(run / "hw", sim / "out", e.process->log_path(), rig_.signals,
                                       rig_.window_s, LoopGain(rig_, controller));
      std::cout << "[ attempt  ] " << attempt << ": delta " << 1e3 * c.timing.Total() << " ms\n";
      if (!best || c.timing.Total() < best->comparison.timing.Total())
        best = Judged{c, hw, run, e.process->log_path()};
      if (c.timing.Total() <= kTightDelta || (scenario == "periodic" && rig_.periodic_runs_once))
        break;
    }
    if (!best) {
      ADD_FAILURE() << "every run ended in a timing fault or after a stall of the host: the "
                       "host is too loaded to judge";
      return best;
    }
    const study::SimulationComparison& c = best->comparison;
    const json& l = best->hardware["latency"];
    if (c.timing.Total() > kTightDelta)
      std::cout << "[ warning  ] no run with delta <= " << 1e3 * kTightDelta
                << " ms: the host held the processes back; judged with delta "
                << 1e3 * c.timing.Total() << " ms\n";
    std::cout << "[ figures  ] " << rig_.name << " " << transport << " " << scenario << " / "
              << controller << ": " << c.Describe() << "; wake-up jitter p50 "
              << l["wake_up"]["p50"] << " us, p99 " << l["wake_up"]["p99"] << " us, max "
              << l["wake_up"]["max"] << " us; missed deadlines " << l["missed_deadlines"] << " of "
              << l["ticks"] << " (rate " << l["miss_rate"] << ")\n";
    const std::string key = rig_.name + "_" + transport + "_" + scenario;
    ::testing::Test::RecordProperty(key + "_delta_ms", std::to_string(1e3 * c.timing.Total()));
    ::testing::Test::RecordProperty(key + "_max_d" + rig_.signals.position,
                                    std::to_string(c.position.max_error));
    ::testing::Test::RecordProperty(key + "_max_d" + rig_.signals.force,
                                    std::to_string(c.force.max_error));
    ::testing::Test::RecordProperty(key + "_position_inside_tolerance_x",
                                    std::to_string(c.position.tolerance / c.position.max_error));
    ::testing::Test::RecordProperty(key + "_force_inside_tolerance_x",
                                    std::to_string(c.force.tolerance / c.force.max_error));
    ::testing::Test::RecordProperty(key + "_wake_up_p99_us", l["wake_up"]["p99"].dump());
    ::testing::Test::RecordProperty(key + "_miss_rate", l["miss_rate"].dump());
    EXPECT_EQ(c.ticks_compared, l["ticks"].get<long>());
    return best;
  }

  // One case at full length against a fresh emulator, then judged against simulate of the same
  // configuration.
  void RunCaseAndCompare(const std::string& transport, const std::string& scenario,
                         const std::string& controller) {
    const fs::path sim = dir_ / "sim";
    Simulate(sim, scenario, controller);
    const std::optional<Judged> best = RunCase(transport, scenario, controller, sim);
    ASSERT_TRUE(best);
    EXPECT_TRUE(best->comparison.pass()) << best->comparison.Describe();
  }

  forcesync::test::TestDirectory scratch_{"forcesync_hw_emulate"};
  fs::path dir_;
  RigUnderTest rig_ = Wrist();
};

// The paper's three cases (EQUATIONS §7 / docs/wrist_experiment.md), each with its proposed
// law: point-to-point 12 s, periodic 6 × 12.6 s, arbitrary 12.6 s.
TEST_F(HardwareAgainstEmulate, SlowSlcanPointToPointAdaptive) {
  RunCaseAndCompare("slcan", "point-to-point", "adaptive");
}
TEST_F(HardwareAgainstEmulate, SlowSlcanPeriodicLearning) {
  RunCaseAndCompare("slcan", "periodic", "learning");
}
TEST_F(HardwareAgainstEmulate, SlowSlcanArbitraryNn) {
  RunCaseAndCompare("slcan", "arbitrary", "nn");
}
TEST_F(HardwareAgainstEmulate, SlowCannelloniPointToPointAdaptive) {
  RunCaseAndCompare("cannelloni", "point-to-point", "adaptive");
}
TEST_F(HardwareAgainstEmulate, SlowCannelloniPeriodicLearning) {
  RunCaseAndCompare("cannelloni", "periodic", "learning");
}
TEST_F(HardwareAgainstEmulate, SlowCannelloniArbitraryNn) {
  RunCaseAndCompare("cannelloni", "arbitrary", "nn");
}

// The arm's three cases (Section 5.1, docs/controller_recipe.md): point-to-point 15 s, periodic
// 20 s, arbitrary 4 s, each with its proposed law, on two EPOS2 in current mode (the inner loop's
// joint torques as motor currents) with the Net F/T at the hand.
TEST_F(HardwareAgainstEmulate, SlowArmSlcanPointToPointAdaptive) {
  rig_ = Arm();
  RunCaseAndCompare("slcan", "point-to-point", "adaptive");
}
TEST_F(HardwareAgainstEmulate, SlowArmSlcanPeriodicLearning) {
  rig_ = Arm();
  RunCaseAndCompare("slcan", "periodic", "learning");
}
TEST_F(HardwareAgainstEmulate, SlowArmSlcanArbitraryNn) {
  rig_ = Arm();
  RunCaseAndCompare("slcan", "arbitrary", "nn");
}
TEST_F(HardwareAgainstEmulate, SlowArmCannelloniPointToPointAdaptive) {
  rig_ = Arm();
  RunCaseAndCompare("cannelloni", "point-to-point", "adaptive");
}
TEST_F(HardwareAgainstEmulate, SlowArmCannelloniPeriodicLearning) {
  rig_ = Arm();
  RunCaseAndCompare("cannelloni", "periodic", "learning");
}
TEST_F(HardwareAgainstEmulate, SlowArmCannelloniArbitraryNn) {
  rig_ = Arm();
  RunCaseAndCompare("cannelloni", "arbitrary", "nn");
}

// Our heartbeat stops: the hardware process is held (SIGSTOP) for 1.5 s in its control phase,
// so it sends nothing — no heartbeat, no SYNC, no setpoint, no quick stop. The drive consumes
// our heartbeat with epos2.master_heartbeat_timeout = 0.5 s (the rig file) and must fault by
// itself: EMCY 0x8130 (CAN life guard / heartbeat error) and the 402 fault, in the emulator's
// log. Resumed, the run finds the drive in fault, ends in a fault with its cause, exit status
// non-zero, its trajectory so far kept.
// The robot's timing in the model (issue 16): the simulation of the same case run with the
// hardware run's own timing — the angle a tick old (timing.angle_delay=1) and each tick's command
// latency from its latency.csv (timing.from) — agrees with the hardware run within the tolerance
// of the timing it does not model (δ without the period and the latencies within the tick:
// HardwareTimingDifferences::modelled); the factors by which it is inside are printed and recorded.
TEST_F(HardwareAgainstEmulate, SlowCannelloniTheRunsOwnTimingInTheModelTightensTheComparison) {
  const fs::path sim = dir_ / "sim";
  Simulate(sim, "point-to-point", "adaptive");
  const std::optional<Judged> best = RunCase("cannelloni", "point-to-point", "adaptive", sim);
  ASSERT_TRUE(best);
  const study::SimulationComparison& plain = best->comparison;
  EXPECT_TRUE(plain.pass()) << plain.Describe();
  const fs::path timed = dir_ / "timed";
  Simulate(timed, "point-to-point", "adaptive",
           {"--set", "timing.angle_delay=1", "--set",
            "timing.from=" + (best->run / "hw/latency.csv").string()});
  const study::SimulationComparison model =
      study::CompareWithSimulation(best->run / "hw", timed / "out", best->emulator_log,
                                   rig_.signals, rig_.window_s, LoopGain(rig_, "adaptive"), true);
  std::cout << "[ figures  ] with the run's timing in the model: " << model.Describe() << "\n";
  std::printf(
      "[ figures  ] delta %.2f -> %.2f ms (x%.2f tighter); max |dtheta| %.3g -> %.3g rad "
      "(x%.2f), tolerance %.3g -> %.3g rad; max |dtau| %.3g -> %.3g N m (x%.2f), tolerance "
      "%.3g -> %.3g N m\n",
      1e3 * plain.timing.Total(), 1e3 * model.timing.Total(),
      plain.timing.Total() / model.timing.Total(), plain.position.max_error,
      model.position.max_error, plain.position.max_error / model.position.max_error,
      plain.position.tolerance, model.position.tolerance, plain.force.max_error,
      model.force.max_error, plain.force.max_error / model.force.max_error, plain.force.tolerance,
      model.force.tolerance);
  ::testing::Test::RecordProperty("modelled_delta_ms", std::to_string(1e3 * model.timing.Total()));
  ::testing::Test::RecordProperty("modelled_max_dtheta", std::to_string(model.position.max_error));
  ::testing::Test::RecordProperty("modelled_max_dtau", std::to_string(model.force.max_error));
  ::testing::Test::RecordProperty(
      "modelled_theta_inside_tolerance_x",
      std::to_string(model.position.tolerance / model.position.max_error));
  ::testing::Test::RecordProperty("modelled_tau_inside_tolerance_x",
                                  std::to_string(model.force.tolerance / model.force.max_error));
  std::printf(
      "[ figures  ] with the run's timing: max |dtheta| %.3g of its tolerance, max |dtau| "
      "%.3g of its tolerance\n",
      model.position.max_error / model.position.tolerance,
      model.force.max_error / model.force.tolerance);
  EXPECT_LT(model.timing.Total(), plain.timing.Total());
  EXPECT_TRUE(model.pass()) << model.Describe();
  // Whether θ itself gets closer is not asserted: with a δ of ~10 ms both runs differ by about
  // one encoder count (6.3e-5 rad), the comparison's floor (docs/running_on_the_robot.md §8).
}

TEST_F(HardwareAgainstEmulate, TheDriveFaultsByItselfWhenOurHeartbeatStops) {
  const fs::path run = dir_ / "run";
  Emulated e = StartEmulator(run, "slcan", "point-to-point");
  std::vector<std::string> args =
      HardwareArgs(run / "hw", "point-to-point", "impedance", e.endpoints);
  args.erase(args.begin());  // "hardware", the subcommand
  ForcesyncProcess hardware(FORCESYNC_BINARY, "hardware", args, run / "hardware.stderr");
  // Wait for the drive to be enabled (the emulator's log), then for the control phase.
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  bool enabled = false;
  while (!enabled && std::chrono::steady_clock::now() < until) {
    for (const json& l : e.process->Log("epos2", "402-state"))
      if (l.value("detail", "").find("operation enabled") != std::string::npos) enabled = true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ASSERT_TRUE(enabled) << hardware.Stderr();
  std::this_thread::sleep_for(std::chrono::seconds(2));
  hardware.Signal(SIGSTOP);
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  hardware.Signal(SIGCONT);
  const int status = hardware.Wait(std::chrono::seconds(30));
  EXPECT_EQ(e.process->Stop(SIGTERM), 0) << e.process->Stderr();

  // The drive, by itself.
  const auto lost = e.process->Log("epos2", "master-heartbeat-lost");
  ASSERT_EQ(lost.size(), 1u) << ReadWholeFile(e.process->log_path()).substr(0, 4000);
  EXPECT_NE(lost[0]["detail"].get<std::string>().find("500 ms"), std::string::npos)
      << lost[0].dump();
  const auto emcy = e.process->Log("epos2", "emcy");
  ASSERT_FALSE(emcy.empty());
  EXPECT_EQ(emcy[0]["code"], "0x8130");
  bool faulted = false;
  for (const json& l : e.process->Log("epos2", "402-state"))
    if (l.value("detail", "").rfind("fault", 0) == 0 && l["mono"] >= lost[0]["mono"])
      faulted = true;
  EXPECT_TRUE(faulted) << "no 402 fault after the heartbeat was lost";

  // Our side: a fault with its cause, the data so far kept.
  EXPECT_NE(status, 0) << hardware.Stderr();
  ASSERT_TRUE(fs::exists(run / "hw/summary.json")) << hardware.Stderr();
  const json summary = ReadJsonFile(run / "hw/summary.json");
  const json& hw = summary["hardware"];
  EXPECT_EQ(hw["outcome"], "fault") << hw.dump(1).substr(0, 2000);
  ASSERT_TRUE(hw["fault"].is_object());
  const std::string cause = hw["fault"].value("cause", "");
  // What the resumed loop sees first: the drive's EMCY or state, or that its own deadlines (and
  // so the drive's answers) were missed for 1.5 s — each a documented cause.
  EXPECT_TRUE(cause == "drive-emcy" || cause == "drive-state" || cause == "deadline-misses" ||
              cause == "drive-feedback-stale" || cause == "drive-heartbeat-lost" ||
              cause == "sensor-stale")
      << cause;
  std::cout << "[ figures  ] after 1.5 s without our heartbeat: the drive lost it "
            << lost[0]["detail"] << ", sent EMCY " << emcy[0]["code"]
            << "; forcesync hardware ended with status " << status << ", cause " << cause << "\n";
  const std::string csv = ReadWholeFile(run / "hw/trajectory.csv");
  EXPECT_GT(std::count(csv.begin(), csv.end(), '\n'), 1000) << "the data so far is not kept";
}

}  // namespace
