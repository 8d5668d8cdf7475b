// study::CompareWithSimulation on trajectories written here: a hardware run that is the
// simulation shifted in time within the measured timing differences agrees, one shifted beyond
// them or offset does not, a run cut short does not, and bad files are named.

#include "study/simulation_comparison.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>

#include "tests/support/test_directory.h"

namespace forcesync::study {
namespace {

namespace fs = std::filesystem;

constexpr double kPeriod = 1e-3;
constexpr double kAngleCount = 2 * M_PI / (4 * 500 * 50);  // one encoder count [rad]
constexpr double kTorqueCount = 1e-6;                      // one Net F/T count [N m]

// θ(t) = 0.2 sin(t) rad, τ(t) = 0.5 cos(2t) N m: max rates 0.2 rad/s and 1 N m/s.
double Angle(double t) { return 0.2 * std::sin(t); }
double Torque(double t) { return 0.5 * std::cos(2 * t); }

class SimulationComparisonTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = scratch_.path();
    fs::create_directories(dir_ / "hw");
    fs::create_directories(dir_ / "sim");
    WriteTrajectory(
        dir_ / "sim", 2001, kPeriod, [](double t) { return Angle(t); },
        [](double t) { return Torque(t); });
  }

  static void WriteTrajectory(const fs::path& d, int rows, double period,
                              const std::function<double(double)>& theta,
                              const std::function<double(double)>& tau) {
    std::ofstream out(d / "trajectory.csv");
    out << "t,theta,thetadot,tau\n";
    char line[128];
    for (int i = 0; i < rows; ++i) {
      const double t = i * period;
      std::snprintf(line, sizeof line, "%.17g,%.17g,0,%.17g\n", t, theta(t), tau(t));
      out << line;
    }
  }
  // A hardware summary whose timing adds up to δ = 1 + 3 + 1 = 5 ms (+ the emulator's stall).
  void WriteSummary(double feedback_age = 0.003, double sensor_age = 0.002,
                    double command_max_us = 1000.0) {
    std::ofstream(dir_ / "hw/summary.json")
        << "{\"hardware\": {\"counters\": {\"max_drive_feedback_age\": " << feedback_age
        << ", \"max_sensor_age\": " << sensor_age
        << "}, \"latency\": {\"command\": {\"max\": " << command_max_us
        << "}}, \"control_start_mono\": 100.004}}\n";
  }
  SimulationComparison Compare(const fs::path& emulator_log = {}, double window = 0.0,
                               double gain = 2.0) {
    return CompareWithSimulation(dir_ / "hw", dir_ / "sim", emulator_log, kAngleCount, kTorqueCount,
                                 window, gain);
  }
  forcesync::test::TestDirectory scratch_{"simulation_comparison"};
  fs::path dir_;
};

TEST_F(SimulationComparisonTest, TheTimingDifferencesAddUpFromTheSummary) {
  WriteSummary();
  WriteTrajectory(dir_ / "hw", 2001, kPeriod, Angle, Torque);
  const SimulationComparison c = Compare();
  EXPECT_DOUBLE_EQ(c.timing.period_s, kPeriod);
  EXPECT_DOUBLE_EQ(c.timing.max_sample_age_s, 0.003);  // the larger of the two ages
  EXPECT_DOUBLE_EQ(c.timing.max_command_latency_s, 0.001);
  EXPECT_DOUBLE_EQ(c.timing.emulator_stall_s, 0.0);
  EXPECT_NEAR(c.timing.Total(), 0.005, 1e-15);
  // max|θ̇| = 0.2 rad/s and max|τ̇| = 1 N m/s (differenced at 1 ms: within 1e-6 of them).
  EXPECT_NEAR(c.position.max_rate, 0.2, 1e-6);
  EXPECT_NEAR(c.force.max_rate, 1.0, 1e-6);
  EXPECT_NEAR(c.position.tolerance, 2 * (c.position.max_rate * 0.005 + kAngleCount), 1e-15);
  EXPECT_NEAR(c.force.tolerance, 2 * (c.force.max_rate * 0.005 + kTorqueCount), 1e-15);
  EXPECT_EQ(c.position.max_error, 0.0);
  EXPECT_EQ(c.ticks_compared, 2001);
  EXPECT_TRUE(c.pass()) << c.Describe();
}

// With the run's timing in the simulation (timing.angle_delay=1, timing.from=latency.csv) the
// period and each latency up to a tick leave δ; a latency beyond the tick (a missed deadline)
// stays in it by its excess, since the model clamps it to the tick.
TEST_F(SimulationComparisonTest, TheModelledTimingLeavesDeltaButALatencyBeyondTheTick) {
  WriteSummary();  // sample age 3 ms, command latency 1 ms = the period
  WriteTrajectory(dir_ / "hw", 2001, kPeriod, Angle, Torque);
  const SimulationComparison modelled = CompareWithSimulation(
      dir_ / "hw", dir_ / "sim", {}, kAngleCount, kTorqueCount, 0.0, 2.0, true);
  EXPECT_TRUE(modelled.timing.modelled);
  EXPECT_NEAR(modelled.timing.Total(), 0.003, 1e-15);
  EXPECT_NEAR(modelled.position.tolerance, 2 * (modelled.position.max_rate * 0.003 + kAngleCount),
              1e-15);
  EXPECT_NE(modelled.Describe().find("modelled"), std::string::npos) << modelled.Describe();
  EXPECT_EQ(modelled.ToJson()["timing"]["modelled"], true);
  WriteSummary(0.003, 0.002, 3500.0);  // a tick 2.5 ms late
  EXPECT_NEAR(CompareWithSimulation(dir_ / "hw", dir_ / "sim", {}, kAngleCount, kTorqueCount, 0.0,
                                    2.0, true)
                  .timing.Total(),
              0.003 + 0.0025, 1e-15);
}

TEST_F(SimulationComparisonTest, AHardwareRunLateByLessThanDeltaAgrees) {
  WriteSummary();
  const double late = 0.004;  // < δ = 5 ms
  WriteTrajectory(
      dir_ / "hw", 2001, kPeriod, [&](double t) { return Angle(t - late); },
      [&](double t) { return Torque(t - late); });
  const SimulationComparison c = Compare();
  EXPECT_TRUE(c.pass()) << c.Describe();
  EXPECT_GT(c.position.max_error, 0.9 * 0.2 * late);  // the shift is seen, not lost
  EXPECT_LE(c.force.max_error, 1.0 * late + 1e-12);
}

TEST_F(SimulationComparisonTest, LateByMoreThanTwiceDeltaOrOffsetDisagrees) {
  WriteSummary();
  const double late = 0.012;  // > 2 δ
  WriteTrajectory(
      dir_ / "hw", 2001, kPeriod, [&](double t) { return Angle(t - late); }, Torque);
  SimulationComparison c = Compare();
  EXPECT_FALSE(c.position.pass()) << c.Describe();
  EXPECT_TRUE(c.force.pass());
  EXPECT_FALSE(c.pass());
  EXPECT_NE(c.Describe().find("DISAGREE"), std::string::npos);
  // The learning law's gain 2(1 + γ k_h)/(γ k_h) = 4.78 (γ = 0.36, k_h = 2) holds 12 ms.
  c = Compare({}, 0.0, 2 * (1 + 0.36 * 2) / (0.36 * 2));
  EXPECT_TRUE(c.position.pass()) << c.Describe();
  EXPECT_NEAR(c.position.tolerance, 4.7778 * (0.2 * 0.005 + kAngleCount), 1e-4);
  EXPECT_THROW(Compare({}, 0.0, 0.5), std::invalid_argument);

  WriteTrajectory(dir_ / "hw", 2001, kPeriod, Angle, [](double t) { return Torque(t) + 0.02; });
  c = Compare();
  EXPECT_FALSE(c.force.pass());
  EXPECT_NEAR(c.force.max_error, 0.02, 1e-12);
}

TEST_F(SimulationComparisonTest, TheEmulatorsStallAndStartOffsetWidenDelta) {
  WriteSummary();
  WriteTrajectory(
      dir_ / "hw", 2001, kPeriod, [](double t) { return Angle(t - 0.012); }, Torque);
  std::ofstream(dir_ / "emulate.jsonl")
      << "{\"src\":\"emulator\",\"kind\":\"ready\"}\n"
      << "{\"src\":\"world\",\"kind\":\"start\",\"mono\":100.003}\n"
      << "{\"src\":\"emulator\",\"kind\":\"stop\",\"longest_pass_gap_us\":2000}\n";
  const SimulationComparison c = Compare(dir_ / "emulate.jsonl");
  EXPECT_DOUBLE_EQ(c.timing.emulator_stall_s, 0.002);
  // The world started 1 ms before the controller's t = 0.
  EXPECT_NEAR(c.timing.start_offset_s, 0.001, 1e-9);
  EXPECT_NEAR(c.timing.Total(), 0.008, 1e-9);
  EXPECT_TRUE(c.pass()) << c.Describe();  // 12 ms ≤ 2 × 8 ms
  EXPECT_EQ(c.ToJson()["timing"]["emulator_stall"], 0.002);
}

// A dither of ±3 counts at the drive's rate (alternating tick by tick) fails sample by sample
// and vanishes in the means over an even number of ticks; an offset stays in the means.
TEST_F(SimulationComparisonTest, TheMeansRemoveTheDitherNotAnOffset) {
  WriteSummary();
  auto dither = [](double t) { return (std::lround(t / kPeriod) % 2 == 0 ? 1 : -1) * 0.03; };
  WriteTrajectory(dir_ / "hw", 2001, kPeriod, Angle,
                  [&](double t) { return Torque(t) + dither(t); });
  SimulationComparison c = Compare({}, 0.0);
  EXPECT_EQ(c.window_ticks, 1);
  EXPECT_FALSE(c.force.pass()) << c.Describe();     // 0.03 > 2 × 1 N m/s × 5 ms
  EXPECT_EQ(Compare({}, 0.0126).window_ticks, 13);  // 12.6 ms at 1 ms, rounded
  c = Compare({}, 0.012);
  EXPECT_EQ(c.window_ticks, 12);
  EXPECT_TRUE(c.force.pass()) << c.Describe();
  EXPECT_NE(c.Describe().find("means over 12 ticks"), std::string::npos);

  WriteTrajectory(dir_ / "hw", 2001, kPeriod, Angle, [](double t) { return Torque(t) + 0.02; });
  EXPECT_FALSE(Compare({}, 0.012).force.pass());
  EXPECT_THROW(Compare({}, -1.0), std::invalid_argument);
}

TEST_F(SimulationComparisonTest, ARunCutShortDoesNotAgree) {
  WriteSummary();
  WriteTrajectory(dir_ / "hw", 1500, kPeriod, Angle, Torque);
  const SimulationComparison c = Compare();
  EXPECT_TRUE(c.position.pass());
  EXPECT_TRUE(c.force.pass());
  EXPECT_EQ(c.ticks_compared, 1500);
  EXPECT_FALSE(c.pass()) << c.Describe();
  EXPECT_NE(c.Describe().find("hardware 1.499 s of 2.000 s"), std::string::npos) << c.Describe();
}

TEST_F(SimulationComparisonTest, ANanInTheHardwareRunIsTheLargestError) {
  WriteSummary();
  WriteTrajectory(
      dir_ / "hw", 2001, kPeriod, [](double t) { return t > 1.0 ? NAN : Angle(t); }, Torque);
  const SimulationComparison c = Compare();
  EXPECT_TRUE(std::isinf(c.position.max_error));
  EXPECT_FALSE(c.pass());
}

void ExpectThrowWith(const std::function<void()>& f, const std::string& text) {
  try {
    f();
    ADD_FAILURE() << "no exception; expected one with: " << text;
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
  }
}

TEST_F(SimulationComparisonTest, BadFilesAreNamedWithWhatIsWrong) {
  // No hardware run at all.
  ExpectThrowWith([&] { Compare(); }, "hw/trajectory.csv: cannot be read");
  // A trajectory without τ.
  std::ofstream(dir_ / "hw/trajectory.csv") << "t,theta\n0,0\n0.001,0\n";
  ExpectThrowWith([&] { Compare(); }, "no column 'tau'");
  // A value that is not a number, on its line.
  std::ofstream(dir_ / "hw/trajectory.csv") << "t,theta,tau\n0,0,0\n0.001,x,0\n";
  ExpectThrowWith([&] { Compare(); }, "trajectory.csv:3: not a number in column 2");
  // Another period.
  WriteTrajectory(dir_ / "hw", 100, 2e-3, Angle, Torque);
  WriteSummary();
  ExpectThrowWith([&] { Compare(); }, "is not the simulation's");
  // A summary without the latency record.
  WriteTrajectory(dir_ / "hw", 100, kPeriod, Angle, Torque);
  std::ofstream(dir_ / "hw/summary.json") << "{\"hardware\": {\"counters\": {}}}\n";
  ExpectThrowWith([&] { Compare(); }, "no entry hardware.counters.max_drive_feedback_age");
  // An emulator log that has not ended.
  WriteSummary();
  std::ofstream(dir_ / "emulate.jsonl") << "{\"src\":\"emulator\",\"kind\":\"ready\"}\n";
  ExpectThrowWith([&] { Compare(dir_ / "emulate.jsonl"); }, "no stop line");
}

// The arm's signals: its tip x [m] and force f [N], by their own columns. Both files also carry
// theta and tau columns that disagree, which a comparison of x and f must not read.
constexpr double kTipCount = 1e-5;    // the tip's move for one count of each joint [m]
constexpr double kForceCount = 1e-6;  // one Net F/T force count [N]

double TipX(double t) { return 0.2 + 0.05 * std::sin(t); }  // max |ẋ| 0.05 m/s
double Force(double t) { return 2.0 * std::cos(2 * t); }    // max |ḟ| 4 N/s

void WriteArmTrajectory(const fs::path& d, int rows, double shift, double theta_offset,
                        bool with_f = true) {
  std::ofstream out(d / "trajectory.csv");
  out << "t,theta,tau,x,xdot" << (with_f ? ",f" : "") << "\n";
  char line[160];
  for (int i = 0; i < rows; ++i) {
    const double t = i * kPeriod;
    std::snprintf(line, sizeof line, "%.17g,%.17g,%.17g,%.17g,0", t, theta_offset + std::sin(t),
                  -theta_offset, TipX(t - shift));
    out << line;
    if (with_f) {
      std::snprintf(line, sizeof line, ",%.17g", Force(t - shift));
      out << line;
    }
    out << "\n";
  }
}

ComparedSignals ArmSignals() {
  ComparedSignals s;
  s.position = "x";
  s.force = "f";
  s.position_unit = "m";
  s.force_unit = "N";
  s.position_resolution = kTipCount;
  s.force_resolution = kForceCount;
  return s;
}

TEST_F(SimulationComparisonTest, TheComparedSignalsColumnsAreReadByTheirNames) {
  WriteSummary();  // δ = 5 ms
  WriteArmTrajectory(dir_ / "sim", 2001, 0.0, 0.0);
  WriteArmTrajectory(dir_ / "hw", 2001, 0.004, 1.0);  // x and f 4 ms late; theta, tau off by 1
  const SimulationComparison c =
      CompareWithSimulation(dir_ / "hw", dir_ / "sim", {}, ArmSignals(), 0.0, 2.0);
  EXPECT_TRUE(c.pass()) << c.Describe();
  EXPECT_EQ(c.signals.position, "x");
  EXPECT_NEAR(c.position.max_rate, 0.05, 1e-6);
  EXPECT_NEAR(c.force.max_rate, 4.0, 1e-5);
  EXPECT_DOUBLE_EQ(c.position.resolution, kTipCount);
  EXPECT_DOUBLE_EQ(c.force.resolution, kForceCount);
  EXPECT_NEAR(c.position.tolerance, 2 * (c.position.max_rate * 0.005 + kTipCount), 1e-15);
  EXPECT_NEAR(c.force.tolerance, 2 * (c.force.max_rate * 0.005 + kForceCount), 1e-15);
  EXPECT_GT(c.position.max_error, 0.9 * 0.05 * 0.004);  // the shift is seen
  EXPECT_GT(c.force.max_error, 0.9 * 4.0 * 0.004);
  // The same files by the wrist's names: theta and tau, which disagree by 1.
  const SimulationComparison wrist = Compare();
  EXPECT_FALSE(wrist.pass());
  EXPECT_NEAR(wrist.position.max_error, 1.0, 1e-9);
}

TEST_F(SimulationComparisonTest, DescribeAndToJsonUseTheSignalsNamesAndUnits) {
  WriteSummary();
  WriteArmTrajectory(dir_ / "sim", 2001, 0.0, 0.0);
  WriteArmTrajectory(dir_ / "hw", 2001, 0.0, 0.0);
  const SimulationComparison c =
      CompareWithSimulation(dir_ / "hw", dir_ / "sim", {}, ArmSignals(), 0.0, 2.0);
  const std::string text = c.Describe();
  for (const char* part :
       {"max |dx| 0 m at", "max|xdot| 0.05 m/s", "max |df| 0 N at", "max|fdot| 4 N/s", ": agree"})
    EXPECT_NE(text.find(part), std::string::npos) << part << " in " << text;
  EXPECT_EQ(text.find("theta"), std::string::npos) << text;
  EXPECT_EQ(text.find("rad"), std::string::npos) << text;
  const nlohmann::json j = c.ToJson();
  ASSERT_TRUE(j.contains("x")) << j.dump();
  ASSERT_TRUE(j.contains("f")) << j.dump();
  EXPECT_FALSE(j.contains("theta"));
  EXPECT_FALSE(j.contains("tau"));
  EXPECT_EQ(j["x"]["resolution"], kTipCount);
  EXPECT_EQ(j["f"]["pass"], true);
  EXPECT_NEAR(j["f"]["max_rate"].get<double>(), 4.0, 1e-5);
}

TEST_F(SimulationComparisonTest, AMissingColumnOfTheComparedSignalsIsNamed) {
  WriteSummary();
  WriteArmTrajectory(dir_ / "sim", 100, 0.0, 0.0);
  WriteArmTrajectory(dir_ / "hw", 100, 0.0, 0.0, /*with_f=*/false);
  ExpectThrowWith(
      [&] { CompareWithSimulation(dir_ / "hw", dir_ / "sim", {}, ArmSignals(), 0.0, 2.0); },
      "no column 'f'");
  ComparedSignals bad = ArmSignals();
  bad.position = "y";
  WriteArmTrajectory(dir_ / "hw", 100, 0.0, 0.0);
  ExpectThrowWith([&] { CompareWithSimulation(dir_ / "hw", dir_ / "sim", {}, bad, 0.0, 2.0); },
                  "no column 'y'");
  bad = ArmSignals();
  bad.force_resolution = -1.0;
  EXPECT_THROW(CompareWithSimulation(dir_ / "hw", dir_ / "sim", {}, bad, 0.0, 2.0),
               std::invalid_argument);
}

}  // namespace
}  // namespace forcesync::study
