// `forcesync hardware`, run as a user runs it (a real process), against a drive and a sensor this
// test plays on loopback: the EPOS2 node emulator behind a cannelloni (UDP) endpoint on
// 127.0.0.1 and the Net F/T box emulator on 127.0.0.1, each on its own thread. The rig file is
// the shipped examples/rigs/emulated_wrist.yaml with the endpoints set by --set, as a user of the
// rig emulator does. Also: a malformed rig file is refused with one line and exit status 2
// before anything is sent on the CAN bus, and the controller a hardware run ticks is the one
// `simulate --rig wrist` ticks. Against `forcesync emulate` (a real emulator process): the
// stability monitors on the run's ticks (`--monitor lyapunov`, V against the model's human) and
// the predicted stability margin of a dry run, which refuses a configuration predicted unstable
// (exit 3) unless --allow-unstable.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <typeinfo>
#include <vector>

#include "diagrams/wrist_controller.h"
#include "emulation/devices/epos2_node_emulator.h"
#include "emulation/devices/ideal_joint_physics.h"
#include "emulation/devices/netft_box_emulator.h"
#include "hardware/can/can_transport.h"
#include "hardware/can/virtual_can_bus.h"
#include "hardware/rig/joint_rig.h"
#include "rigs/wrist_rig.h"
#include "study/config_loader.h"
#include "study/hardware_run.h"
#include "systems/framework/diagram.h"
#include "tests/support/emulate_process.h"
#include "tests/support/no_sockets.h"
#include "tests/support/test_directory.h"

namespace {

namespace fs = std::filesystem;
using namespace forcesync;
using Clock = std::chrono::steady_clock;

struct Outcome {
  int status = -1;
  std::string out, err;
};

using test::ReadWholeFile;

int CountLines(const std::string& text) {
  return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

/// A UDP socket bound on 127.0.0.1 (any free port): where the rig file's CAN bus or sensor points
/// when the test wants to see whether anything was sent there.
class UdpListener {
 public:
  UdpListener() {
    fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    a.sin_port = 0;
    EXPECT_EQ(::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
    socklen_t n = sizeof a;
    ::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &n);
    port_ = ntohs(a.sin_port);
  }
  ~UdpListener() { ::close(fd_); }
  int port() const { return port_; }
  /// Datagrams waiting (none were sent if 0).
  int Pending() const {
    int count = 0;
    char buffer[2048];
    while (::recv(fd_, buffer, sizeof buffer, MSG_DONTWAIT) >= 0) ++count;
    return count;
  }

 private:
  int fd_ = -1;
  int port_ = 0;
};

class HardwareCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = scratch_.path();
    rig_file_ = fs::path(FORCESYNC_SOURCE_DIR) / "examples/rigs/emulated_wrist.yaml";
  }

  Outcome Run(const std::vector<std::string>& args) {
    const test::ProcessOutcome p = test::RunToEnd(FORCESYNC_BINARY, args, dir_);
    return {p.status, p.out, p.err};
  }

  /// The shipped rig file with `edit` applied line by line (a regex and its replacement).
  fs::path EditedRigFile(const std::string& name, const std::string& pattern,
                         const std::string& replacement) {
    std::string text = ReadWholeFile(rig_file_);
    const std::string edited = std::regex_replace(text, std::regex(pattern), replacement);
    EXPECT_NE(edited, text) << "the edit " << pattern << " matched nothing";
    const fs::path p = dir_ / name;
    std::ofstream(p) << edited;
    return p;
  }

  forcesync::test::TestDirectory scratch_{"forcesync_hw_test"};
  fs::path dir_;
  fs::path rig_file_;
};

// ----------------------------------------------------------------- a malformed rig file

struct Malformed {
  const char* name;
  const char* pattern;  // applied to examples/rigs/emulated_wrist.yaml
  const char* replacement;
  const char* expected;  // in the one line of stderr
};

class MalformedRigFile : public HardwareCommand, public ::testing::WithParamInterface<Malformed> {};

TEST_P(MalformedRigFile, IsOneLineAndStatus2BeforeAnythingIsSentOnTheBus) {
  const Malformed& m = GetParam();
  // The CAN bus (cannelloni) and the sensor both point at sockets this test reads: nothing may
  // arrive on the CAN bus; the sensor may be probed only when the mistake is its address.
  UdpListener can_bus, sensor;
  const fs::path file = EditedRigFile(std::string(m.name) + ".yaml", m.pattern, m.replacement);
  const Outcome o =
      Run({"hardware", "--config", file.string(), "--scenario", "point-to-point", "--controller",
           "adaptive", "--out", (dir_ / "out").string(), "--no-plots", "--set",
           "can.uri=cannelloni:127.0.0.1:" + std::to_string(can_bus.port()), "--set",
           std::string("netft.port=") + (std::string(m.name) == "unreachable_sensor"
                                             ? std::to_string(forcesync::test::FreeUdpPort())
                                             : std::to_string(sensor.port()))});
  EXPECT_EQ(o.status, 2) << o.err;
  EXPECT_EQ(CountLines(o.err), 1) << o.err;
  EXPECT_NE(o.err.find(m.expected), std::string::npos) << o.err;
  EXPECT_EQ(o.err.rfind("forcesync: error: hardware: ", 0), 0u) << o.err;
  EXPECT_EQ(can_bus.Pending(), 0) << "a frame went out on the CAN bus";
  EXPECT_FALSE(fs::exists(dir_ / "out")) << "nothing is half-written";
}

INSTANTIATE_TEST_SUITE_P(
    HardwareCommand, MalformedRigFile,
    ::testing::Values(
        Malformed{"unknown_key", "  velocity: 3\\.0", "  velocity: 3.0\n  velocty_max: 3.0",
                  "velocty_max"},
        Malformed{"missing_limit", "  current: 8\\.0[^\n]*\n", "", "limits.current is missing"},
        Malformed{"wrong_sign", "  velocity: 3\\.0", "  velocity: -3.0",
                  "limits.velocity = -3 is not allowed: it must be finite and > 0"},
        Malformed{"wrong_sign_braking", "  braking_deceleration: 30", "  braking_deceleration: -30",
                  "limits.braking_deceleration = -30 is not allowed"},
        Malformed{"unreachable_sensor", "  start_timeout: 1\\.0", "  start_timeout: 0.3",
                  "netft.address: no record from the Net F/T at 127.0.0.1:"}),
    [](const auto& info) { return std::string(info.param.name); });

// What cannot be the drive or the box is refused when the rig file is checked: status 2, one
// line, nothing written — and the process runs where socket(2) kills it, so nothing was even
// tried towards the address (a test must not send off this machine's loopback).
struct NotADevice {
  const char* name;
  const char* set;
  const char* expected;
};

class NotADeviceInTheRigFile : public HardwareCommand,
                               public ::testing::WithParamInterface<NotADevice> {};

TEST_P(NotADeviceInTheRigFile, IsRefusedWithStatus2BeforeAnySocketAndWritesNothing) {
  const NotADevice& d = GetParam();
  const test::ProcessOutcome o = test::RunToEndWithoutSockets(
      FORCESYNC_BINARY,
      {"hardware", "--config", rig_file_.string(), "--dry-run", "--out", (dir_ / "out").string(),
       "--set", "can.uri=cannelloni:127.0.0.1:20000", "--set", d.set},
      dir_);
  EXPECT_NE(o.status, 1000 + SIGSYS) << "a socket was made before the refusal";
  EXPECT_EQ(o.status, 2) << o.err;
  EXPECT_EQ(CountLines(o.err), 1) << o.err;
  EXPECT_NE(o.err.find(d.expected), std::string::npos) << o.err;
  EXPECT_NE(o.err.find(std::string("set by --set ") + d.set), std::string::npos) << o.err;
  EXPECT_FALSE(fs::exists(dir_ / "out")) << "nothing is half-written";
}

INSTANTIATE_TEST_SUITE_P(
    HardwareCommand, NotADeviceInTheRigFile,
    ::testing::Values(
        // examples/rigs/emulated_wrist.yaml's master is node 127.
        NotADevice{"drive_with_the_masters_node_id", "epos2.node_id=127",
                   "epos2.node_id = 127 is not allowed: it is can.master_node_id"},
        NotADevice{"multicast_sensor", "netft.address=224.0.0.1",
                   "netft.address = 224.0.0.1 is not allowed: a multicast address"},
        NotADevice{"unspecified_sensor", "netft.address=0.0.0.0",
                   "netft.address = 0.0.0.0 is not allowed: an unspecified address"},
        NotADevice{"broadcast_sensor", "netft.address=255.255.255.255",
                   "netft.address = 255.255.255.255 is not allowed: the broadcast address"}),
    [](const auto& info) { return std::string(info.param.name); });

// A latency file for the predicted margin that cannot be read is refused before any socket.
TEST_F(HardwareCommand, ABadLatencyFileIsRefusedWithStatus2BeforeAnySocket) {
  const fs::path bad = dir_ / "latency.csv";
  std::ofstream(bad) << "tick,wake_up_us,compute_us\n0,1,2\n";
  for (const fs::path& file : {dir_ / "no_such_latency.csv", bad}) {
    SCOPED_TRACE(file.string());
    const test::ProcessOutcome o = test::RunToEndWithoutSockets(
        FORCESYNC_BINARY,
        {"hardware", "--config", rig_file_.string(), "--dry-run", "--out", (dir_ / "out").string(),
         "--set", "can.uri=cannelloni:127.0.0.1:20000", "--latency-from", file.string()},
        dir_);
    EXPECT_NE(o.status, 1000 + SIGSYS) << "a socket was made before the refusal";
    EXPECT_EQ(o.status, 2) << o.err;
    EXPECT_EQ(CountLines(o.err), 1) << o.err;
    EXPECT_NE(o.err.find("--latency-from"), std::string::npos) << o.err;
    EXPECT_NE(o.err.find(file.string()), std::string::npos) << o.err;
    EXPECT_FALSE(fs::exists(dir_ / "out")) << "nothing is half-written";
  }
}

TEST_F(HardwareCommand, MonitorStopIsRefusedOnHardware) {
  const test::ProcessOutcome o = test::RunToEndWithoutSockets(
      FORCESYNC_BINARY,
      {"hardware", "--config", rig_file_.string(), "--out", (dir_ / "out").string(), "--set",
       "can.uri=cannelloni:127.0.0.1:20000", "--monitor", "lyapunov", "--set", "monitor.stop=true"},
      dir_);
  EXPECT_EQ(o.status, 2) << o.err;
  EXPECT_EQ(CountLines(o.err), 1) << o.err;
  EXPECT_NE(o.err.find("monitor.stop = true is not allowed on hardware"), std::string::npos)
      << o.err;
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

TEST_F(HardwareCommand, AMissingUsbCanAdapterIsOneLineAndStatus2) {
  const Outcome o =
      Run({"hardware", "--config", rig_file_.string(), "--out", (dir_ / "out").string(),
           "--no-plots", "--set", "can.uri=slcan:/dev/forcesync_no_such_adapter", "--set",
           "netft.port=" + std::to_string(forcesync::test::FreeUdpPort()), "--set",
           "netft.start_timeout=0.2"});
  EXPECT_EQ(o.status, 2) << o.err;
  EXPECT_EQ(CountLines(o.err), 1) << o.err;
  EXPECT_NE(o.err.find("can.uri: /dev/forcesync_no_such_adapter: No such file or directory (is "
                       "the USB-CAN adapter plugged in?) (set by --set can.uri="),
            std::string::npos)
      << o.err;
}

// The wrist's rig file is not the arm's: every key the arm's robot needs is named, nothing written.
// (A rig without hardware is refused naming the rigs that have one: ThirdRigTest.)
TEST_F(HardwareCommand, TheWristsRigFileForTheArmIsRefusedNamingTheArmsKeys) {
  const fs::path out = dir_ / "out";
  const Outcome o = Run({"hardware", "--rig", "arm", "--config", rig_file_.string(), "--out",
                         out.string(), "--no-plots"});
  EXPECT_EQ(o.status, 2) << o.err;
  EXPECT_NE(o.err.find("unknown key 'drive.mode'"), std::string::npos) << o.err;
  EXPECT_FALSE(fs::exists(out));
}

// ----------------------------------------------------------------- against emulators

/// The drive (IdealJointPhysics behind the EPOS2 node emulator) on a cannelloni endpoint and the
/// Net F/T box, both on 127.0.0.1, with the shipped emulator rig file's units.
class HardwareCommandOnLoopback : public HardwareCommand {
 protected:
  void SetUp() override {
    HardwareCommand::SetUp();
    can_port_ = forcesync::test::FreeUdpPort();
    master_port_ = forcesync::test::FreeUdpPort();
    drive_end_ =
        hardware::can::OpenCanTransport("cannelloni:127.0.0.1:" + std::to_string(master_port_) +
                                        "?local=" + std::to_string(can_port_));
    emulation::devices::Epos2EmulatorConfig ec;
    ec.node_id = 1;
    ec.units = {.encoder_lines_per_revolution = 500,
                .gear_ratio = 50,
                .invert_direction = false,
                .torque_constant_nm_per_a = 0.0259,
                .gear_efficiency = 0.8};
    emulator_ = std::make_unique<emulation::devices::Epos2NodeEmulator>(*drive_end_, ec, physics_);
    thread_ = std::jthread([this](std::stop_token st) { emulator_->Run(st); });
    emulation::devices::NetFtBoxEmulator::Options bo;
    bo.port = 0;
    box_ = std::make_unique<emulation::devices::NetFtBoxEmulator>(
        bo, [](Clock::time_point) { return hardware::netft::NetFtWrench{}; });
    box_thread_ = std::jthread([this] { box_->Run(); });
  }
  void TearDown() override {
    box_->RequestStop();
    box_thread_.join();
    thread_.request_stop();
    thread_.join();
  }
  std::vector<std::string> Endpoints() const {
    return {"--set",
            "can.uri=cannelloni:127.0.0.1:" + std::to_string(can_port_) +
                "?local=" + std::to_string(master_port_),
            "--set", "netft.port=" + std::to_string(box_->port())};
  }

  int can_port_ = 0, master_port_ = 0;
  emulation::devices::IdealJointPhysics physics_{{.time_constant_s = 0.004,
                                                  .inertia_kg_m2 = 0.01,
                                                  .torque_per_amp_nm = 0.0259 * 50 * 0.8,
                                                  .initial_position_rad = 0.0}};
  std::unique_ptr<hardware::can::CanTransport> drive_end_;
  std::unique_ptr<emulation::devices::Epos2NodeEmulator> emulator_;
  std::jthread thread_;
  std::unique_ptr<emulation::devices::NetFtBoxEmulator> box_;
  std::jthread box_thread_;
};

TEST_F(HardwareCommandOnLoopback, ADryRunChecksEverythingAndEnablesNothing) {
  std::vector<std::string> args{"hardware",  "--config", rig_file_.string(),
                                "--dry-run", "--out",    (dir_ / "dry").string()};
  for (const std::string& a : Endpoints()) args.push_back(a);
  const Outcome o = Run(args);
  ASSERT_EQ(o.status, 0) << o.err;
  const nlohmann::json j = nlohmann::json::parse(ReadWholeFile(dir_ / "dry/preflight.json"));
  EXPECT_TRUE(j["dry_run"].get<bool>());
  EXPECT_TRUE(j["preflight"]["ok"].get<bool>()) << j.dump(2);
  std::vector<std::string> names;
  for (const auto& item : j["preflight"]["items"]) names.push_back(item["name"]);
  EXPECT_EQ(names,
            (std::vector<std::string>{"limits set", "drive found and configured",
                                      "drive operational", "drive not in fault", "sensor streaming",
                                      "joint inside its limits", "start angle reachable"}));
  EXPECT_NE(o.err.find("pre-flight check passed"), std::string::npos) << o.err;
  EXPECT_NE(emulator_->Snapshot().state, hardware::epos2::Cia402State::kOperationEnabled);
}

TEST_F(HardwareCommandOnLoopback, ARunWritesTheTrajectoryTheSummaryAndTheLatencies) {
  std::vector<std::string> args{"hardware",   "--config",       rig_file_.string(),
                                "--scenario", "point-to-point", "--controller",
                                "impedance",  "--duration",     "2",
                                "--no-plots", "--out",          (dir_ / "run").string()};
  for (const std::string& a : Endpoints()) args.push_back(a);
  // Deadline misses end a run in tests/hardware/rig; here a burst of the shared host's load must
  // not end the run this test is about (the outputs).
  args.insert(args.end(), {"--set", "limits.deadline_misses=100000"});
  const Outcome o = Run(args);
  ASSERT_TRUE(fs::exists(dir_ / "run/summary.json")) << o.err;
  const nlohmann::json j = nlohmann::json::parse(ReadWholeFile(dir_ / "run/summary.json"));
  ASSERT_EQ(o.status, 0) << o.err << j["hardware"]["latency"].dump() << "\n"
                         << j["hardware"]["events"].dump(1);
  EXPECT_EQ(j["world"], "hardware");
  const nlohmann::json& hw = j["hardware"];
  EXPECT_EQ(hw["outcome"], "completed") << hw["message"];
  EXPECT_EQ(hw["latency"]["ticks"].get<long>(), 2001);
  EXPECT_TRUE(hw["latency"]["wake_up"]["p99"].is_number());
  EXPECT_EQ(hw["final_drive_state"], "switch on disabled");
  const std::string csv = ReadWholeFile(dir_ / "run/trajectory.csv");
  EXPECT_EQ(csv.rfind("t,theta,thetadot", 0), 0u) << csv.substr(0, 200);
  EXPECT_GE(CountLines(csv), 2);
  EXPECT_EQ(CountLines(ReadWholeFile(dir_ / "run/latency.csv")), 1 + 2001);
  // The figures, for the record (not asserted: this machine is shared).
  const nlohmann::json& l = hw["latency"];
  std::cout << "[ figures  ] 2001 ticks at 1 kHz: wake-up jitter p50 " << l["wake_up"]["p50"]
            << " us, p99 " << l["wake_up"]["p99"] << " us, max " << l["wake_up"]["max"]
            << " us; compute p99 " << l["compute"]["p99"] << " us; missed deadlines "
            << l["missed_deadlines"] << " (rate " << l["miss_rate"]
            << "); privileges refused: " << hw["privileges"]["refused"] << "\n";
  EXPECT_NE(o.err.find("wake-up jitter p50"), std::string::npos) << o.err;
}

// A run predicted unstable is refused before anything is opened: nothing on the CAN bus.
TEST_F(HardwareCommandOnLoopback, ARunPredictedUnstableIsRefusedBeforeAnythingIsOpened) {
  UdpListener can_bus;
  const Outcome o =
      Run({"hardware", "--config", rig_file_.string(), "--controller", "adaptive", "--duration",
           "2", "--no-plots", "--out", (dir_ / "run").string(), "--set",
           "can.uri=cannelloni:127.0.0.1:" + std::to_string(can_bus.port()), "--set",
           "netft.port=" + std::to_string(box_->port()), "--set", "adaptive.gamma=1e9"});
  EXPECT_EQ(o.status, 3) << o.err;
  EXPECT_NE(o.err.find("refused before anything was opened: the configuration is predicted "
                       "unstable"),
            std::string::npos)
      << o.err;
  EXPECT_NE(o.err.find("adaptive.gamma = 1e+09 is above its predicted boundary"), std::string::npos)
      << o.err;
  EXPECT_EQ(can_bus.Pending(), 0) << "a frame went out on the CAN bus";
  EXPECT_FALSE(fs::exists(dir_ / "run")) << "nothing is written";
}

// ----------------------------------------------------------------- against forcesync emulate

/// `forcesync emulate --rig wrist` (a real process) on cannelloni and UDP loopback.
class HardwareCommandWithEmulate : public HardwareCommand {
 protected:
  void StartEmulator() {
    master_port_ = forcesync::test::FreeUdpPort();
    const fs::path dir = dir_ / ("emulator" + std::to_string(++emulators_));
    fs::create_directories(dir);
    emulator_ = std::make_unique<test::EmulateProcess>(
        FORCESYNC_BINARY, dir,
        std::vector<std::string>{
            "--rig", "wrist", "--can",
            "cannelloni:127.0.0.1:" + std::to_string(master_port_) + "?local=0", "--netft",
            "127.0.0.1:0", "--log", (dir / "emulate.jsonl").string(), "--set",
            "run.scenario=point-to-point", "--duration", "120"});
    ASSERT_TRUE(emulator_->WaitReady()) << emulator_->Stderr();
  }
  std::vector<std::string> Args(std::vector<std::string> args) const {
    args.insert(args.begin(), {"hardware", "--config", rig_file_.string()});
    for (const std::string& a :
         {std::string("--set"),
          "can.uri=cannelloni:" + emulator_->cannelloni() +
              "?local=" + std::to_string(master_port_) + "&batch=on",
          std::string("--set"), "netft.port=" + std::to_string(emulator_->netft_port())})
      args.push_back(a);
    return args;
  }

  int master_port_ = 0, emulators_ = 0;
  std::unique_ptr<test::EmulateProcess> emulator_;
};

TEST_F(HardwareCommandWithEmulate, MonitorLyapunovWritesTheMonitorsWithTheirBasis) {
  // A burst of the shared host's load may end a run in a timing fault: once more, then judged.
  nlohmann::json summary;
  Outcome o;
  for (int attempt = 1; attempt <= 2; ++attempt) {
    StartEmulator();
    o = Run(Args({"--controller", "adaptive", "--duration", "4", "--monitor", "lyapunov",
                  "--no-plots", "--out", (dir_ / ("run" + std::to_string(attempt))).string(),
                  "--set", "limits.deadline_misses=100000"}));
    emulator_->Stop(SIGTERM);
    const fs::path file = dir_ / ("run" + std::to_string(attempt)) / "summary.json";
    ASSERT_TRUE(fs::exists(file)) << o.err;
    summary = nlohmann::json::parse(ReadWholeFile(file));
    if (o.status == 0) break;
    std::cout << "[ attempt  ] " << attempt << " ended with " << o.status << ": "
              << summary["hardware"]["message"] << "\n";
  }
  ASSERT_EQ(o.status, 0) << o.err;
  ASSERT_TRUE(summary["stability"].contains("lyapunov")) << summary["stability"].dump(1);
  const nlohmann::json& l = summary["stability"]["lyapunov"];
  EXPECT_EQ(l["theorem"], "Theorem 1");
  EXPECT_EQ(l["measured_basis"], "measured");
  EXPECT_EQ(l["model_basis"], "model");
  EXPECT_EQ(l["signals"], "ticks");
  EXPECT_NE(l["basis_note"].get<std::string>().find("model's intention"), std::string::npos);
  EXPECT_EQ(l["ticks"].get<long>(), 4001);
  ASSERT_EQ(l["inequalities"].size(), 4u);
  for (const auto& in : l["inequalities"]) {
    EXPECT_EQ(in["basis"], "model") << in["name"];
    EXPECT_GT(in["intervals"].get<long>(), 1000) << in["name"];  // judged from t = 2 s
    EXPECT_TRUE(in["V_initial"].is_number()) << in["name"];
  }
  for (const auto& b : l["l2_budget"]) {
    EXPECT_EQ(b["basis"], "model");
    const double f2 = b["int_f_squared"].get<double>();
    EXPECT_TRUE(std::isfinite(f2) && f2 > 0) << f2;
  }
  for (const char* measured : {"lemma2_error", "states", "force_convergence", "estimates"})
    EXPECT_EQ(l[measured]["basis"], "measured") << measured;
  EXPECT_TRUE(l["states"]["bounded"].get<bool>()) << l["states"].dump();
  EXPECT_GT(l["lemma2_error"]["int_e_squared"].get<double>(), 0.0);
  EXPECT_NE(l["estimates"]["final"][0].get<double>(), 0.0);  // x̂_h adapted
  EXPECT_NE(o.err.find("Lyapunov monitors: Theorem 1"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("corrected reading, Lemma 2 form [model]"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("states [measured]"), std::string::npos) << o.err;
  std::cout << "[ figures  ] corrected Lemma 2 form: " << l["inequalities"][3]["violations"]
            << " of " << l["inequalities"][3]["intervals"] << " intervals broken; int f^2 "
            << l["l2_budget"][1]["int_f_squared"] << " <= " << l["l2_budget"][1]["bound"] << "\n";
}

TEST_F(HardwareCommandWithEmulate,
       ADryRunPrintsTheMarginAndRefusesAConfigurationPredictedUnstable) {
  StartEmulator();
  // Stable: the margin printed and in preflight.json, exit 0.
  const Outcome stable =
      Run(Args({"--dry-run", "--controller", "adaptive", "--out", (dir_ / "stable").string()}));
  ASSERT_EQ(stable.status, 0) << stable.err;
  EXPECT_NE(stable.err.find("predicted stability margin at the rig file's timing: stable"),
            std::string::npos)
      << stable.err;
  EXPECT_NE(stable.err.find("adaptive.gamma = 0.06: below:"), std::string::npos) << stable.err;
  EXPECT_NE(stable.err.find("drive.latency = 0:"), std::string::npos) << stable.err;
  const nlohmann::json j = nlohmann::json::parse(ReadWholeFile(dir_ / "stable/preflight.json"));
  const nlohmann::json& m = j["stability_margin"];
  EXPECT_TRUE(m["predicted"].get<bool>());
  EXPECT_TRUE(m["stable"].get<bool>());
  EXPECT_FALSE(m["refused"].get<bool>());
  EXPECT_EQ(m["timing"], "rig file");
  std::vector<std::string> keys;
  for (const auto& p : m["parameters"]) keys.push_back(p["key"]);
  EXPECT_EQ(keys, (std::vector<std::string>{"adaptive.gamma", "controller.period", "impedance.c_d",
                                            "drive.latency"}));
  EXPECT_TRUE(j["preflight"]["ok"].get<bool>());

  // γ far above its boundary: the pre-flight check still runs, then exit 3 naming γ and the
  // boundary.
  const Outcome unstable = Run(Args({"--dry-run", "--controller", "adaptive", "--out",
                                     (dir_ / "unstable").string(), "--set", "adaptive.gamma=1e9"}));
  EXPECT_EQ(unstable.status, 3) << unstable.err;
  EXPECT_NE(unstable.err.find("pre-flight check passed, but the configuration is predicted "
                              "unstable"),
            std::string::npos)
      << unstable.err;
  EXPECT_NE(unstable.err.find("adaptive.gamma = 1e+09 is above its predicted boundary"),
            std::string::npos)
      << unstable.err;
  const nlohmann::json u = nlohmann::json::parse(ReadWholeFile(dir_ / "unstable/preflight.json"));
  EXPECT_TRUE(u["stability_margin"]["refused"].get<bool>());
  EXPECT_TRUE(u["preflight"]["ok"].get<bool>());

  // --allow-unstable lets it pass.
  const Outcome allowed =
      Run(Args({"--dry-run", "--controller", "adaptive", "--out", (dir_ / "allowed").string(),
                "--set", "adaptive.gamma=1e9", "--allow-unstable"}));
  EXPECT_EQ(allowed.status, 0) << allowed.err;
  EXPECT_NE(allowed.err.find("--allow-unstable: going on although"), std::string::npos)
      << allowed.err;

  // At a previous run's measured latency (a latency.csv of 200 us per tick).
  const fs::path latency = dir_ / "previous" / "latency.csv";
  fs::create_directories(latency.parent_path());
  {
    std::ofstream out(latency);
    out << "tick,wake_up_us,compute_us,command_us\n";
    for (int k = 0; k < 50; ++k) out << k << ",10,20,200\n";
  }
  const Outcome measured =
      Run(Args({"--dry-run", "--controller", "adaptive", "--out", (dir_ / "measured").string(),
                "--latency-from", latency.parent_path().string()}));
  ASSERT_EQ(measured.status, 0) << measured.err;
  const nlohmann::json mm =
      nlohmann::json::parse(ReadWholeFile(dir_ / "measured/preflight.json"))["stability_margin"];
  EXPECT_EQ(mm["timing"], "measured");
  EXPECT_DOUBLE_EQ(mm["measured_latency"]["p99"].get<double>(), 200e-6);
  EXPECT_NE(measured.err.find("drive.latency = 0.0002:"), std::string::npos) << measured.err;
  emulator_->Stop(SIGTERM);
}

// ----------------------------------------------------------------- one controller, two worlds

// Every system of the tree, its C++ type, its ports with their types: a signature that two
// diagrams share only if they are built from the same blocks, named and wired alike.
void Describe(const systems::System& s, const std::string& indent, std::string* out) {
  *out += indent + s.name() + " : " + typeid(s).name() + "\n";
  for (int i = 0; i < s.num_input_ports(); ++i)
    *out +=
        indent + "  in  " + s.input_port(i).name() + " : " + s.input_port(i).type().name() + "\n";
  for (int i = 0; i < s.num_output_ports(); ++i)
    *out +=
        indent + "  out " + s.output_port(i).name() + " : " + s.output_port(i).type().name() + "\n";
  if (!s.is_diagram()) return;
  const auto& d = static_cast<const systems::Diagram&>(s);
  for (int i = 0; i < d.num_subsystems(); ++i) Describe(d.subsystem(i), indent + "    ", out);
}

TEST_F(HardwareCommandOnLoopback, TheControllerIsTheOneSimulateRunsOnlyTheWorldDiffers) {
  for (const char* controller : {"impedance", "adaptive", "learning", "nn"}) {
    SCOPED_TRACE(controller);
    study::HardwareRequest request;
    request.config_file = rig_file_.string();
    request.flags = {{"--scenario", "run.scenario", "periodic"},
                     {"--controller", "run.controller", controller}};
    request.sets = {"can.uri=cannelloni:127.0.0.1:" + std::to_string(can_port_) +
                        "?local=" + std::to_string(master_port_),
                    "netft.port=" + std::to_string(box_->port())};
    request.out = dir_ / (std::string("plan_") + controller);
    const rigs::WristRig wrist;
    study::HardwarePlan plan = study::PlanHardwareRun(wrist, request);
    hardware::can::VirtualCanBus bus;  // the world is built, never run: no drive on it
    plan.setup->Open(bus.Connect("master"));
    const diagrams::ClosedLoop on_robot = study::BuildHardwareLoop(plan);
    // `simulate --rig wrist` with the same controller keys (study/simulation_run.cc).
    const diagrams::ClosedLoop simulated = wrist.BuildLoop(*plan.controller.config);

    std::string a, b;
    Describe(*on_robot.controller, "", &a);
    Describe(*simulated.controller, "", &b);
    EXPECT_EQ(a, b);  // the same blocks, types, names and ports
    EXPECT_EQ(typeid(*on_robot.diagram), typeid(*simulated.diagram));
    // The worlds differ, behind the same boundary: the ports the controller is closed with.
    std::string wa, wb;
    Describe(*on_robot.world, "", &wa);
    Describe(*simulated.world, "", &wb);
    EXPECT_NE(wa, wb);
    for (const char* port : {"angle", "angular_velocity", "external_torque"})
      EXPECT_EQ(on_robot.world->GetOutputPortBase(port).type(),
                simulated.world->GetOutputPortBase(port).type())
          << port;
    EXPECT_EQ(on_robot.world->GetInputPortBase("drive_setpoint").type(),
              simulated.world->GetInputPortBase("drive_setpoint").type());
    // And the controllers compute the same: the same parameters, so the same first command.
    auto ca = on_robot.diagram->CreateDefaultContext();
    auto cb = simulated.diagram->CreateDefaultContext();
    const auto setpoint = [](const diagrams::ClosedLoop& loop) {
      return loop.controller->GetOutputPort<double>(diagrams::joint_ports::kDriveSetpoint);
    };
    EXPECT_EQ(ca->GetOutput(setpoint(on_robot)), cb->GetOutput(setpoint(simulated)));
    plan.setup->Close();
  }
}

}  // namespace
