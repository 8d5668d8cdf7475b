// Ctrl-C in every phase of `forcesync hardware`, both as a user runs them: the real hardware
// process against a real `forcesync emulate` (cannelloni on 127.0.0.1, the Net F/T on
// 127.0.0.1), SIGINT sent in the phase under test — found from the emulator's JSON-lines log (what
// the drive was last asked) or the hardware process's stderr — with the emulator's fault flags
// (or the rig's own keys) making the phase last seconds. Each run must end with exit status 130
// soon after the signal, the phase named in summary.json (preflight.json for --dry-run), a stop
// recorded and no fault invented; the controlled stop only where the drive was enabled.
//
// "Soon": the rig looks at the stop request at every wake-up of its waits (at least every 10 ms)
// and every tick; the process then writes its files and exits. The bound asserted is 2 s after
// the signal — generous, for a shared 2-core machine — against phases made to last 2.8 s or more,
// so that a run that waited the phase out fails; the measured time is printed.

#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "tests/support/emulate_process.h"
#include "tests/support/test_directory.h"

namespace {

namespace fs = std::filesystem;
using forcesync::test::EmulateProcess;
using forcesync::test::ForcesyncProcess;
using forcesync::test::ReadJsonFile;
using forcesync::test::ReadWholeFile;
using nlohmann::json;
using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

// The bound on the time from the signal to the process's exit (see the file comment).
constexpr auto kExitBound = std::chrono::seconds(2);

/// Reads a growing text file (a log) line by line from where it stopped last time.
class FileTail {
 public:
  explicit FileTail(fs::path path) : path_(std::move(path)) {}
  /// True once a line containing every one of `parts` has appeared (looks at new lines only).
  bool Seen(const std::vector<std::string>& parts) {
    std::ifstream in(path_, std::ios::binary);
    in.seekg(offset_);
    std::string line;
    while (std::getline(in, line)) {
      if (in.eof()) break;  // a line still being written: read it again next time
      offset_ += static_cast<std::streamoff>(line.size() + 1);
      bool all = true;
      for (const std::string& p : parts) all = all && line.find(p) != std::string::npos;
      if (all) return true;
    }
    return false;
  }

 private:
  fs::path path_;
  std::streamoff offset_ = 0;
};

class HardwareStop : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = scratch_.path(); }

  // `forcesync emulate` on cannelloni and UDP loopback, with `extra` (fault flags, keys).
  void StartEmulator(std::vector<std::string> extra) {
    master_port_ = forcesync::test::FreeUdpPort();
    std::vector<std::string> args{
        "--rig",      "wrist",
        "--can",      "cannelloni:127.0.0.1:" + std::to_string(master_port_) + "?local=0",
        "--netft",    "127.0.0.1:0",
        "--log",      (dir_ / "emulate.jsonl").string(),
        "--duration", "120"};
    args.insert(args.end(), extra.begin(), extra.end());
    emulator_ = std::make_unique<EmulateProcess>(FORCESYNC_BINARY, dir_, args);
    ASSERT_TRUE(emulator_->WaitReady()) << emulator_->Stderr();
    log_ = std::make_unique<FileTail>(emulator_->log_path());
  }

  // `forcesync hardware` on the shipped emulator rig file, pointed at the emulator.
  void StartHardware(std::vector<std::string> extra) {
    std::vector<std::string> args{
        "--config",
        std::string(FORCESYNC_SOURCE_DIR) + "/examples/rigs/emulated_wrist.yaml",
        "--scenario",
        "point-to-point",
        "--controller",
        "impedance",
        "--no-plots",
        "--out",
        (dir_ / "hw").string(),
        "--set",
        "can.uri=cannelloni:" + emulator_->cannelloni() + "?local=" + std::to_string(master_port_),
        "--set",
        "netft.port=" + std::to_string(emulator_->netft_port())};
    args.insert(args.end(), extra.begin(), extra.end());
    hardware_ = std::make_unique<ForcesyncProcess>(FORCESYNC_BINARY, "hardware", args,
                                                   dir_ / "hardware.stderr");
  }

  // Waits (20 s at most) for `ready`, polled every 10 ms.
  void WaitFor(const std::function<bool()>& ready, const std::string& what) {
    const auto until = Clock::now() + std::chrono::seconds(20);
    while (!ready()) {
      ASSERT_LT(Clock::now(), until) << "never saw " << what << "\n" << hardware_->Stderr();
      std::this_thread::sleep_for(milliseconds(10));
    }
  }
  // The emulator's log has a line of `kind` (and, if given, `detail` in it).
  bool Logged(const std::string& kind, const std::string& detail = "") {
    std::vector<std::string> parts{"\"kind\":\"" + kind + "\""};
    if (!detail.empty()) parts.push_back(detail);
    return log_->Seen(parts);
  }
  bool Enabled() { return Logged("402-state", "operation enabled"); }

  // SIGINT to the hardware process; its exit status; the time from the signal to its end.
  int Interrupt() {
    const auto sent = Clock::now();
    const int status = hardware_->Stop(SIGINT);
    after_signal_ = Clock::now() - sent;
    std::cout << "[ figures  ] " << ::testing::UnitTest::GetInstance()->current_test_info()->name()
              << ": exit " << status << " "
              << std::chrono::duration_cast<milliseconds>(after_signal_).count()
              << " ms after SIGINT\n";
    return status;
  }

  // What every stopped run must show: 130 soon, the stop in `phase`, no fault.
  json ExpectStoppedIn(const std::string& phase, const std::string& file = "summary.json") {
    EXPECT_LT(after_signal_, kExitBound) << "the run did not end soon after the signal";
    const json j = ReadJsonFile(dir_ / "hw" / file);
    const json& r = file == "summary.json" ? j["hardware"] : j;
    EXPECT_TRUE(r["stop"].is_object()) << r.dump(1).substr(0, 2000);
    EXPECT_EQ(r["stop"].value("phase", ""), phase) << r.dump(1).substr(0, 2000);
    EXPECT_EQ(r["stop"].value("signal", 0), SIGINT);
    EXPECT_EQ(r.value("phase", ""), phase);
    if (file == "summary.json") {
      EXPECT_EQ(r["outcome"], "operator_stop") << r["message"];
      EXPECT_TRUE(r["fault"].is_null()) << r["fault"].dump();  // no invented cause
      EXPECT_NE(hardware_->Stderr().find("in phase \"" + phase + "\""), std::string::npos)
          << hardware_->Stderr();
    }
    return r;
  }
  // After the emulator stopped: was the drive ever enabled?
  bool EverEnabled() const {
    for (const json& l : emulator_->Log("epos2", "402-state"))
      if (l.value("detail", "").find("operation enabled") != std::string::npos) return true;
    return false;
  }
  void StopEmulator() { EXPECT_EQ(emulator_->Stop(SIGTERM), 0) << emulator_->Stderr(); }

  forcesync::test::TestDirectory scratch_{"forcesync_hw_stop"};
  fs::path dir_;
  int master_port_ = 0;
  std::unique_ptr<EmulateProcess> emulator_;
  std::unique_ptr<ForcesyncProcess> hardware_;
  std::unique_ptr<FileTail> log_;
  Clock::duration after_signal_{};
};

// Nothing answers as node 1 (the emulated drive is node 5): the boot wait (its timeout raised to
// 20 s) is where the signal comes, 1 s after the run began (its first stderr line, after the
// rig file was checked; the last error's read before the reset times out after 50 ms).
TEST_F(HardwareStop, InTheBootWait) {
  StartEmulator({"--node-id", "5"});
  StartHardware({"--set", "epos2.boot_timeout=20", "--set", "can.sdo_timeout=0.05"});
  WaitFor([&] { return hardware_->Stderr().find("Ctrl-C stops") != std::string::npos; },
          "the run's start");
  std::this_thread::sleep_for(milliseconds(1000));
  EXPECT_EQ(Interrupt(), 130) << hardware_->Stderr();
  const json r = ExpectStoppedIn("boot wait");
  EXPECT_NE(r["stop"].value("action", "").find("nothing was enabled"), std::string::npos);
  StopEmulator();
}

// Every SDO answer 100 ms late (can-latency): the configuration's ~33 transfers take 3.3 s; the
// signal comes when the drive is asked to write its mode of operation (the second write).
TEST_F(HardwareStop, InTheSdoConfiguration) {
  StartEmulator({"--fault", "can-latency@0:100"});
  StartHardware({});
  WaitFor([&] { return Logged("sdo-download", "\"object\":\"0x6060:00\""); }, "the mode's write");
  EXPECT_EQ(Interrupt(), 130) << hardware_->Stderr();
  ExpectStoppedIn("SDO configuration");
  StopEmulator();
  EXPECT_FALSE(EverEnabled());
  // The configuration written so far goes back to the drive's own values: NMT reset
  // communication, so the drive does not fault when our heartbeat stops.
  EXPECT_TRUE(Logged("nmt", "reset communication")) << "no reset after the stop";
  EXPECT_TRUE(emulator_->Log("epos2", "master-heartbeat-lost").empty());
}

// The tare before the enable (the rig file's tare.when = disabled) made 10 s long; the signal
// comes 0.5 s after the joint's position was read (the pre-flight's last step).
TEST_F(HardwareStop, InTheTare) {
  StartEmulator({});
  StartHardware({"--set", "tare.duration=10"});
  WaitFor([&] { return Logged("sdo-upload", "\"object\":\"0x6064:00\""); }, "the joint's read");
  std::this_thread::sleep_for(milliseconds(500));
  EXPECT_EQ(Interrupt(), 130) << hardware_->Stderr();
  const json r = ExpectStoppedIn("tare");
  EXPECT_NE(r["stop"].value("action", "").find("nothing was enabled"), std::string::npos);
  StopEmulator();
  EXPECT_FALSE(EverEnabled());
}

// The controller starts at 0.3 rad, the emulated joint at 0: an approach of 2.8 s (minimum jerk,
// 0.2 rad/s at most); the signal comes 0.3 s after the drive was enabled. The drive was enabled:
// the controlled stop follows (ramp, disable).
TEST_F(HardwareStop, InTheApproach) {
  StartEmulator({});
  StartHardware({"--set", "intention.start=0.3"});
  WaitFor([&] { return Enabled(); }, "the enable");
  std::this_thread::sleep_for(milliseconds(300));
  EXPECT_EQ(Interrupt(), 130) << hardware_->Stderr();
  const json r = ExpectStoppedIn("approach");
  EXPECT_EQ(r["final_drive_state"], "switch on disabled");
  EXPECT_FALSE(r["quick_stop"]["sent"].get<bool>());
  std::vector<std::string> ends;
  for (const json& p : r["phases"])
    ends.push_back(p["name"].get<std::string>() + ":" + p["end"].get<std::string>());
  EXPECT_EQ(std::vector<std::string>(ends.end() - 3, ends.end()),
            (std::vector<std::string>{"approach:stopped", "stop ramp:done", "stop:done"}));
  StopEmulator();
}

// In the control loop (12 s of point-to-point), 1 s after the enable.
TEST_F(HardwareStop, InTheControlLoop) {
  StartEmulator({});
  StartHardware({});
  WaitFor([&] { return Enabled(); }, "the enable");
  std::this_thread::sleep_for(milliseconds(1000));
  EXPECT_EQ(Interrupt(), 130) << hardware_->Stderr();
  const json r = ExpectStoppedIn("control");
  EXPECT_EQ(r["final_drive_state"], "switch on disabled");
  EXPECT_FALSE(r["quick_stop"]["sent"].get<bool>());
  StopEmulator();
}

// A 1 s run whose stop ramp is made 10 s long: the signal comes 2.5 s after the enable, in the
// ramp. The ramp is the controlled stop already; a request there cuts it short with the drive's
// quick stop (not a fault: no cause, outcome operator_stop).
TEST_F(HardwareStop, InTheStopRamp) {
  StartEmulator({});
  StartHardware({"--duration", "1", "--set", "stop.ramp=10"});
  WaitFor([&] { return Enabled(); }, "the enable");
  std::this_thread::sleep_for(milliseconds(2500));
  EXPECT_EQ(Interrupt(), 130) << hardware_->Stderr();
  const json r = ExpectStoppedIn("stop ramp");
  EXPECT_TRUE(r["quick_stop"]["sent"].get<bool>());
  EXPECT_NE(r["stop"].value("action", "").find("quick stop"), std::string::npos);
  EXPECT_EQ(r["final_drive_state"], "switch on disabled");  // quick stop option code 2
  StopEmulator();
}

// --dry-run, stopped in its SDO configuration (100 ms per SDO answer): exit 130, a complete
// preflight.json naming the phase and the stop, the message on stderr.
TEST_F(HardwareStop, InADryRun) {
  StartEmulator({"--fault", "can-latency@0:100"});
  StartHardware({"--dry-run"});
  WaitFor([&] { return Logged("sdo-download", "\"object\":\"0x6060:00\""); }, "the mode's write");
  EXPECT_EQ(Interrupt(), 130) << hardware_->Stderr();
  const json j = ExpectStoppedIn("SDO configuration", "preflight.json");
  EXPECT_TRUE(j["dry_run"].get<bool>());
  EXPECT_FALSE(j["preflight"]["ok"].get<bool>());
  EXPECT_NE(hardware_->Stderr().find("dry run stopped by the operator in phase \"SDO "
                                     "configuration\""),
            std::string::npos)
      << hardware_->Stderr();
  StopEmulator();
}

}  // namespace
