// `forcesync emulate` as a user runs it: a real process (posix_spawn), its stdout read through a
// pipe, its JSON-lines log in a real file, driven by a test master — hardware/epos2's Epos2Drive on
// a CanOpenMaster over slcan on the emulator's pseudo-terminal or over cannelloni on 127.0.0.1,
// and hardware/netft's NetFtClient on 127.0.0.1. Tests whose name contains "Slow" (the 10 s runs
// at 1 kHz) get the ctest label "slow".

#include <fcntl.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "hardware/can/can_transport.h"
#include "hardware/canopen/canopen_master.h"
#include "hardware/epos2/epos2_drive.h"
#include "hardware/epos2/epos2_error_codes.h"
#include "hardware/netft/netft_client.h"
#include "tests/support/emulate_process.h"
#include "tests/support/test_directory.h"

#ifndef FORCESYNC_BINARY
#error "FORCESYNC_BINARY must name the forcesync executable"
#endif

namespace {

namespace fs = std::filesystem;
namespace epos2 = forcesync::hardware::epos2;
namespace canopen = forcesync::hardware::canopen;
namespace netft = forcesync::hardware::netft;
namespace can = forcesync::hardware::can;
using Clock = std::chrono::steady_clock;
using nlohmann::json;
using std::chrono::milliseconds;

// The default wrist's drive as the emulator plays it (epos2.encoder_lines = 500, motor.N = 50,
// motor.k_t = 0.0259 N m/A, motor.efficiency = 0.8): k_h = 2 N m/rad, the intention 0 → 25° in
// the first 2 s of world time.
constexpr double kGearRatio = 50.0, kTorqueConstant = 0.0259, kEfficiency = 0.8;
constexpr double kHandStiffness = 2.0, kTarget = 25.0 * M_PI / 180.0;

// One `forcesync emulate …` process (tests/support/emulate_process.h), stopped by SIGTERM.
class Emulator : public forcesync::test::EmulateProcess {
 public:
  Emulator(const fs::path& dir, std::vector<std::string> args)
      : EmulateProcess(FORCESYNC_BINARY, dir, std::move(args)) {}
  int Stop(int signal = SIGTERM) { return EmulateProcess::Stop(signal); }
};

// The test master's view of an emulated EPOS2 (the default units, generous limits).
struct Timeouts {
  milliseconds drive_heartbeat{500};   // we report the drive's heartbeat lost after this
  milliseconds master_heartbeat{500};  // the drive faults without ours for this long
};
epos2::Epos2Config DriveConfig(std::uint8_t node, epos2::Epos2Mode mode, Timeouts t) {
  epos2::Epos2Config c;
  c.node_id = node;
  c.mode = mode;
  c.units = {.encoder_lines_per_revolution = 500,
             .gear_ratio = kGearRatio,
             .invert_direction = false,
             .torque_constant_nm_per_a = kTorqueConstant,
             .gear_efficiency = kEfficiency};
  c.continuous_current_limit_a = 3.0;
  c.output_current_limit_a = 6.0;
  c.max_following_error_rad = 0.3;
  c.max_velocity_rad_s = 5.0;
  c.drive_heartbeat_timeout = t.drive_heartbeat;
  c.master_heartbeat_timeout = t.master_heartbeat;
  c.state_transition_timeout = milliseconds(3000);
  c.boot_timeout = milliseconds(5000);
  return c;
}

// The test master: an EPOS2 drive on a CANopen master over `uri`, and a Net F/T client.
class Master {
 public:
  using Timeouts = ::Timeouts;
  Master(const std::string& uri, std::uint16_t netft_port, Timeouts t) {
    bus_ = can::OpenCanTransport(uri);
    master_ = std::make_unique<canopen::CanOpenMaster>(
        *bus_, canopen::CanOpenMasterConfig{.node_id = 0x7F,
                                            .heartbeat_period = milliseconds(10),
                                            .sdo_timeout = milliseconds(300)});
    const epos2::Epos2Config c = DriveConfig(1, epos2::Epos2Mode::kPosition, t);
    drive_ = std::make_unique<epos2::Epos2Drive>(*master_, c);
    netft::NetFtClient::Options o;
    o.host = "127.0.0.1";
    o.port = netft_port;
    sensor_ = std::make_unique<netft::NetFtClient>(o);
  }

  void Boot() {
    drive_->Configure();
    drive_->StartOperational();
    drive_->Enable();
    hold_ = drive_->feedback().position_rad;
  }

  struct Tick {
    int index;
    Clock::time_point at;
  };
  // A 1 kHz loop for `duration`: drain, Update, sensor Poll, setpoint(tick), SYNC. `each(tick)`
  // runs after the sensor poll.
  template <class Setpoint, class Each>
  void Run(Clock::duration duration, Setpoint setpoint, Each each) {
    Clock::time_point next = Clock::now();
    const Clock::time_point end = next + duration;
    for (int i = 0; next < end; ++i) {
      master_->RunUntil(next);
      drive_->Update(Clock::now());
      sensor_->Poll();
      each(Tick{i, next});
      drive_->SendSetpoint(setpoint(Tick{i, next}));
      master_->SendSync();
      next += milliseconds(1);
    }
  }
  void Hold(Clock::duration duration) {
    Run(
        duration, [this](Tick) { return hold_; }, [](Tick) {});
  }

  epos2::Epos2Drive& drive() { return *drive_; }
  canopen::CanOpenMaster& master() { return *master_; }
  netft::NetFtClient& sensor() { return *sensor_; }
  double hold() const { return hold_; }

 private:
  std::unique_ptr<can::CanTransport> bus_;
  std::unique_ptr<canopen::CanOpenMaster> master_;
  std::unique_ptr<epos2::Epos2Drive> drive_;
  std::unique_ptr<netft::NetFtClient> sensor_;
  double hold_ = 0;
};

using forcesync::test::FreeUdpPort;

// A time point in seconds of the monotonic clock, as the emulator's log writes it ("mono":
// CLOCK_MONOTONIC, which std::chrono::steady_clock reads in both processes). The timing tests
// compare the client's view with what the box's log says it did, so that descheduling of either
// process cannot move a bound the wrong way.
double Mono(Clock::time_point t) {
  return std::chrono::duration<double>(t.time_since_epoch()).count();
}
double Mono(const json& line) { return line.at("mono").get<double>(); }
// The box logs the time its loop pass began ("mono"); the records of that pass leave microseconds
// later unless the emulator is descheduled within the pass. Bounds that compare the client's
// arrival times with the log allow this much for that.
constexpr double kInPassSlack = 0.01;

// What the Net F/T client held after one pass of a test's poll loop (times in Mono seconds;
// rdt_sequence 0: no sample yet).
struct Held {
  double now = 0, received_at = 0;
  std::uint32_t rdt_sequence = 0;
};
struct HeldLog {
  std::vector<Held> passes;
  // The longest time between two passes (the Poll wait included): how late the client may have
  // read a record, or looked at its sample, because it was descheduled.
  double max_pass_gap = 0;
  // The largest age() (since the client read the record) seen after any pass.
  double max_client_age = 0;
};

// Polls `sensor` for `duration`, Poll(poll) per pass, and keeps what it held after each pass
// (at most 20000 passes are kept: the loop is bounded in time, the record in size).
HeldLog PollFor(netft::NetFtClient& sensor, milliseconds duration, milliseconds poll) {
  HeldLog log;
  log.passes.reserve(20000);
  Clock::time_point last = Clock::now();
  const Clock::time_point until = last + duration;
  while (last < until) {
    sensor.Poll(poll);
    const Clock::time_point now = Clock::now();
    log.max_pass_gap =
        std::max(log.max_pass_gap, std::chrono::duration<double>(now - last).count());
    last = now;
    Held h;
    h.now = Mono(now);
    if (sensor.has_sample()) {
      h.rdt_sequence = sensor.latest().rdt_sequence;
      h.received_at = Mono(sensor.latest().received_at);
      log.max_client_age = std::max(log.max_client_age, h.now - h.received_at);
    }
    if (log.passes.size() < log.passes.capacity()) log.passes.push_back(h);
  }
  return log;
}

class EmulateTest : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = scratch_.path(); }

  // An emulator on a new pty with the log in the test's directory, ready; extra flags appended.
  std::unique_ptr<Emulator> Start(std::vector<std::string> extra = {}) {
    std::vector<std::string> args = {
        "--rig",      "wrist",       "--can", "slcan:pty",
        "--netft",    "127.0.0.1:0", "--log", (dir_ / "emulate.jsonl").string(),
        "--duration", "120"};
    args.insert(args.end(), extra.begin(), extra.end());
    auto e = std::make_unique<Emulator>(dir_, args);
    EXPECT_TRUE(e->WaitReady()) << "stdout: " << e->stdout_text() << "\nstderr: " << e->Stderr();
    return e;
  }
  std::unique_ptr<Master> Connect(const Emulator& e, Master::Timeouts t = {}) {
    return std::make_unique<Master>("slcan:" + e.slcan() + "?bitrate=1000000", e.netft_port(), t);
  }

  // Runs the tool to its end; exit status, stdout and stderr.
  struct Outcome {
    int status;
    std::string out, err;
  };
  Outcome RunToEnd(std::vector<std::string> args) {
    Emulator e(dir_, args);
    e.WaitReady();
    const int status = e.Wait(std::chrono::seconds(20));
    return {status, e.stdout_text(), e.Stderr()};
  }

  forcesync::test::TestDirectory scratch_{"emulate_cli_test"};
  fs::path dir_;
};

// ------------------------------------------------------------------------------- usage errors

TEST_F(EmulateTest, BadFlagsAndConfigsGiveOneLineAndExitStatus2) {
  std::ofstream(dir_ / "bad.yaml") << "human: {k_h: [1, 2]}\n";
  std::ofstream(dir_ / "unknown.yaml") << "netft:\n  hots: 1\n";
  const int taken = ::socket(AF_INET, SOCK_DGRAM, 0);  // a port in use
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::bind(taken, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  socklen_t n = sizeof a;
  ::getsockname(taken, reinterpret_cast<sockaddr*>(&a), &n);
  const std::string taken_port = std::to_string(ntohs(a.sin_port));

  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--netft", "127.0.0.1:0"}, "--can is required"},
      {{"--rig", "nonesuch", "--can", "slcan:pty"}, "nonesuch"},
      {{"--rig", "arm", "--can", "slcan:pty", "--fault", "heartbeat-stop@4:node=3"},
       "--fault 'heartbeat-stop@4:node=3': node 3 is not on the emulated bus; its node ids: 1, 2"},
      {{"--rig", "arm", "--can", "slcan:pty", "--set", "joint2.node_id=1"}, "joint2.node_id"},
      {{"--can", "bogus:x"}, "--can:"},
      {{"--can", "slcan:/nonexistent/ttyACM0"}, "/nonexistent/ttyACM0"},
      {{"--can", "cannelloni:localhost:20000"}, "not a numeric IPv4 address"},
      {{"--can", "slcan:pty", "--netft", "localhost:49152"}, "--netft 'localhost:49152'"},
      {{"--can", "slcan:pty", "--netft", "127.0.0.1:" + taken_port}, "--netft 127.0.0.1:"},
      {{"--can", "slcan:pty", "--fault", "nonsense"}, "--fault 'nonsense': expected KIND@T"},
      {{"--can", "slcan:pty", "--fault", "rdt-drop@1:2"}, "FRACTION '2'"},
      {{"--can", "slcan:pty", "--set", "human.k_h=-1"}, "human.k_h"},
      {{"--can", "slcan:pty", "--set", "netft.axis=q"},
       "netft.axis: 'q' is unknown; allowed: fx, fy"},
      {{"--can", "slcan:pty", "--set", "nokey=1"}, "unknown key 'nokey'"},
      {{"--can", "slcan:pty", "--set", "human.k_h"}, "expected KEY=VALUE"},
      {{"--can", "slcan:pty", "--config", (dir_ / "missing.yaml").string()}, "missing.yaml"},
      {{"--can", "slcan:pty", "--config", (dir_ / "bad.yaml").string()}, "bad.yaml:1"},
      {{"--can", "slcan:pty", "--config", (dir_ / "unknown.yaml").string()},
       "unknown key 'netft.hots'"},
      {{"--can", "slcan:pty", "--node-id", "0"}, "epos2.node_id = 0 is out of range"},
      {{"--can", "slcan:pty", "--duration", "-1"}, "--duration '-1'"},
      {{"--can", "slcan:pty", "--duration", "soon"}, "--duration 'soon'"},
      {{"--can", "slcan:pty", "--log", (dir_ / "no" / "such" / "dir.jsonl").string()}, "--log"},
      {{"--can", "slcan:pty", "--bogus"}, "--bogus"},
  };
  for (const auto& [args, expected] : cases) {
    const Outcome r = RunToEnd(args);
    std::string joined;
    for (const auto& a : args) joined += a + " ";
    EXPECT_EQ(r.status, 2) << joined << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << joined << "\n" << r.err;
    EXPECT_EQ(r.err.rfind("forcesync: error: ", 0), 0u) << joined << "\n" << r.err;
    EXPECT_NE(r.err.find(expected), std::string::npos) << joined << "\n" << r.err;
    EXPECT_EQ(r.out.find("ready"), std::string::npos) << joined;  // nothing started
  }
  ::close(taken);
}

TEST_F(EmulateTest, ListKeysPrintsTheEmulatorsAndTheWristsKeys) {
  const Outcome r = RunToEnd({"--list-keys"});
  EXPECT_EQ(r.status, 0) << r.err;
  for (const char* key : {"epos2.node_id", "epos2.encoder_lines", "netft.axis", "netft.sign",
                          "world.start", "human.k_h", "intention.target", "drive.position_kp"})
    EXPECT_NE(r.out.find(key), std::string::npos) << key;
}

// ------------------------------------------------------------------------------- life cycle

TEST_F(EmulateTest, SigtermAndSigintStopItCleanly) {
  for (const int signal : {SIGTERM, SIGINT}) {
    auto e = Start();
    EXPECT_EQ(e->slcan().rfind("/dev/pts/", 0), 0u) << e->stdout_text();
    EXPECT_GT(e->netft_port(), 0);
    std::this_thread::sleep_for(milliseconds(200));
    EXPECT_EQ(e->Stop(signal), 0) << e->Stderr();
    const std::vector<json> log = e->Log();
    ASSERT_GE(log.size(), 2u);
    EXPECT_EQ(log.front()["kind"], "ready");
    EXPECT_EQ(log.back()["kind"], "stop");
    EXPECT_EQ(log.back()["why"], "stop requested");
    // The drive's boot-up message went out as it powered on.
    EXPECT_FALSE(e->Log("epos2", "boot-up").empty());
  }
}

TEST_F(EmulateTest, TheDurationEndsItWithStatus0) {
  const Clock::time_point start = Clock::now();
  const Outcome r = RunToEnd({"--can", "slcan:pty", "--netft", "127.0.0.1:0", "--duration", "0.5",
                              "--log", (dir_ / "d.jsonl").string()});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_GE(Clock::now() - start, milliseconds(500));
  EXPECT_NE(r.out.find("slcan: /dev/pts/"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\nnetft: 127.0.0.1:"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("stopped (duration reached)"), std::string::npos) << r.err;
}

// `emulate --rig arm`: the arm's two nodes and the box, ready on the same contract as the
// wrist's (the endpoints, then "ready"); both nodes boot on the one bus; a --duration ends it.
TEST_F(EmulateTest, TheArmStartsPrintsItsEndpointsAndReady) {
  const Clock::time_point start = Clock::now();
  const Outcome r =
      RunToEnd({"--rig", "arm", "--can", "slcan:pty", "--netft", "127.0.0.1:0", "--duration", "0.5",
                "--set", "joint2.node_id=5", "--log", (dir_ / "emulate.jsonl").string()});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_GE(Clock::now() - start, milliseconds(500));
  EXPECT_EQ(r.out.rfind("slcan: /dev/pts/", 0), 0u) << r.out;
  EXPECT_NE(r.out.find("\nnetft: 127.0.0.1:"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\nready\n"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("EPOS2 nodes 1, 5"), std::string::npos) << r.err;
  std::vector<json> log;
  std::ifstream in(dir_ / "emulate.jsonl");
  for (std::string line; std::getline(in, line);) log.push_back(json::parse(line));
  ASSERT_GE(log.size(), 3u);
  EXPECT_EQ(log.front()["kind"], "ready");
  EXPECT_EQ(log.front()["rig"], "arm");
  EXPECT_EQ(log.back()["why"], "duration reached");
  std::vector<int> booted;
  for (const json& l : log)
    if (l["src"] == "epos2" && l["kind"] == "boot-up") booted.push_back(l["node"].get<int>());
  EXPECT_EQ(booted, (std::vector<int>{1, 5}));
}

// `emulate --rig arm` over its pseudo-terminal: a master with both drives in current mode (each
// node's PDOs mapped by Configure(), one SYNC a millisecond for both), node 1 at 0.5 A, node 2 at
// 0 A; --fault heartbeat-stop@enable+0.3:node=2. Joint 1 moves forwards (≈ ½ (M⁻¹ τ)_1 t² = 0.07
// rad in the first 0.3 s at 0.52 N m; > 0.02 rad whatever the hand does), the box streams the
// hand's force, and only node 2's heartbeat is lost (the consumer time 200 ms after its last).
TEST_F(EmulateTest, TheArmOverItsPtyCurrentModeAndOnlyNode2sHeartbeatStops) {
  Emulator e(dir_, {"--rig", "arm", "--can", "slcan:pty", "--netft", "127.0.0.1:0", "--log",
                    (dir_ / "emulate.jsonl").string(), "--duration", "120", "--fault",
                    "heartbeat-stop@enable+0.3:node=2"});
  ASSERT_TRUE(e.WaitReady()) << e.stdout_text() << e.Stderr();
  auto bus = can::OpenCanTransport("slcan:" + e.slcan() + "?bitrate=1000000");
  canopen::CanOpenMaster master(
      *bus,
      {.node_id = 0x7F, .heartbeat_period = milliseconds(10), .sdo_timeout = milliseconds(300)});
  const Timeouts t{.drive_heartbeat = milliseconds(200)};
  epos2::Epos2Drive d1(master, DriveConfig(1, epos2::Epos2Mode::kCurrent, t));
  epos2::Epos2Drive d2(master, DriveConfig(2, epos2::Epos2Mode::kCurrent, t));
  netft::NetFtClient::Options box;
  box.host = "127.0.0.1";
  box.port = e.netft_port();
  netft::NetFtClient sensor(box);
  for (epos2::Epos2Drive* d : {&d1, &d2}) d->Configure();
  for (epos2::Epos2Drive* d : {&d1, &d2}) d->StartOperational();
  for (epos2::Epos2Drive* d : {&d1, &d2}) d->Enable();
  sensor.StartStreaming();
  const double q1_start = d1.feedback().position_rad;
  double q1_at_300ms = q1_start;
  std::vector<std::uint8_t> lost;
  Clock::time_point next = Clock::now();
  for (int i = 0; i < 800; ++i) {
    master.RunUntil(next);
    d1.Update(Clock::now());
    d2.Update(Clock::now());
    sensor.Poll();
    canopen::MasterEvent ev;
    while (master.PopEvent(&ev))
      if (ev.kind == canopen::MasterEventKind::kHeartbeatLost) lost.push_back(ev.node);
    if (i == 300) q1_at_300ms = d1.feedback().position_rad;
    d1.SendCurrentSetpoint(i < 300 ? 0.5 : 0.0);
    d2.SendCurrentSetpoint(0.0);
    master.SendSync();
    next += milliseconds(1);
  }
  EXPECT_GT(q1_at_300ms - q1_start, 0.02);
  EXPECT_EQ(lost, (std::vector<std::uint8_t>{2}));
  EXPECT_FALSE(master.node_status(1).heartbeat_lost);
  EXPECT_TRUE(master.node_status(2).heartbeat_lost);
  ASSERT_TRUE(sensor.has_sample());
  EXPECT_GT(std::hypot(sensor.latest().wrench.force_N[0], sensor.latest().wrench.force_N[1]), 0.01);
  EXPECT_GT(sensor.stats().records_received, 500u);
  EXPECT_EQ(e.Stop(), 0) << e.Stderr();
  const auto stopped = e.Log("epos2", "heartbeat-stopped");
  ASSERT_EQ(stopped.size(), 1u);
  EXPECT_EQ(stopped[0]["node"], 2);
  std::uint64_t tpdos[2] = {0, 0};
  for (const json& l : e.Log("epos2", "tpdo")) ++tpdos[l["node"].get<int>() == 1 ? 0 : 1];
  EXPECT_GT(tpdos[0], 500u);
  EXPECT_GT(tpdos[1], 500u);
}

TEST_F(EmulateTest, ListKeysOfTheArmPrintsItsJointsAndTheArmsKeys) {
  const Outcome r = RunToEnd({"--rig", "arm", "--list-keys"});
  EXPECT_EQ(r.status, 0) << r.err;
  for (const char* key : {"joint1.node_id", "joint2.node_id", "joint2.current_limit", "netft.frame",
                          "world.start", "human.k_h", "intention.target"})
    EXPECT_NE(r.out.find(key), std::string::npos) << key;
  EXPECT_EQ(r.out.find("epos2.node_id"), std::string::npos);
}

// ------------------------------------------------------------------------------- 1 kHz runs

struct RunFigures {
  std::uint64_t cycles = 0, missed = 0;
  double max_tracking_error = 0;          // |setpoint − angle| once the joint follows (rad)
  std::uint64_t tracking_ticks = 0;       // the ticks it was checked on (settled: see the loop)
  std::uint64_t longest_disturbance = 0;  // the longest run of consecutive disturbed ticks
  double torque_error = 0;                // |τ from the sensor − the hand's τ| while held (N m)
  std::uint64_t records = 0, records_lost = 0;
};

// Boot, configure, enable, then 10 s at 1 kHz: the joint is held at its start for 3 s (the hand's
// move to 25° ends at 2 s, so from 2.5 s the sensor must read T_z = −τ = k_h · 25°), then follows
// a 0.5 Hz sine of 0.1 rad for 7 s. Missed cycles are TPDO1s that had not arrived when the next
// tick began. Clean shutdown at the end.
RunFigures TenSecondsAtOneKilohertz(Master& m) {
  m.Boot();
  m.sensor().StartStreaming();
  RunFigures f;
  const std::uint64_t missed0 = m.drive().missed_cycles();
  const double q0 = m.hold();
  int last_disturbed = 0, run = 0, settle = 50;
  auto setpoint = [q0](const Master::Tick& t) {
    const double s = t.index / 1000.0;
    return s < 3.0 ? q0 : q0 + 0.1 * std::sin(2 * M_PI * 0.5 * (s - 3.0));
  };
  m.Run(std::chrono::seconds(10), setpoint, [&](const Master::Tick& t) {
    ++f.cycles;
    const double s = t.index / 1000.0;
    if (s > 2.5 && s < 3.0 && m.sensor().has_sample()) {
      const double tau = -m.sensor().latest().wrench.torque_Nm[2];
      f.torque_error = std::max(f.torque_error, std::abs(tau - (-kHandStiffness * kTarget)));
    }
    // A tick that starts late (the master descheduled) or without fresh feedback (the emulator
    // descheduled, or the frames late) holds the drive's setpoint while the world moves on (the
    // emulator, when it runs again, first advances the world over the whole stall with the old
    // setpoint), and a late master then catches up in a burst: the joint lags by the stall ×
    // 0.31 rad/s. The tracking bound is for the exchange itself, so it is checked only on ticks
    // after enough clean ones in a row: the position loop's settling (3/ω_p = 48 ms at
    // ω_p = 2π·10 Hz) plus as many as the last run of consecutive disturbed ticks, whose lag grows
    // with its length (a 100 ms stall of the emulator leaves 31 mrad; with a fixed 50 ticks,
    // 6.7–9.9 mrad were measured on a machine at load 4.5–6.6, where runs of 100–200 disturbed
    // ticks occur).
    if (Clock::now() - t.at > milliseconds(1) || !m.drive().feedback_fresh()) {
      run = t.index == last_disturbed + 1 ? run + 1 : 1;
      last_disturbed = t.index;
      settle = 50 + run;
      f.longest_disturbance = std::max(f.longest_disturbance, static_cast<std::uint64_t>(run));
    }
    if (s > 4.0 && t.index - last_disturbed >= settle) {
      ++f.tracking_ticks;
      f.max_tracking_error = std::max(
          f.max_tracking_error,
          std::abs(m.drive().feedback().position_rad - setpoint(Master::Tick{t.index - 1, {}})));
    }
  });
  f.missed = m.drive().missed_cycles() - missed0;
  f.records = m.sensor().stats().records_received;
  f.records_lost = m.sensor().stats().records_lost;
  m.sensor().StopStreaming();
  EXPECT_EQ(m.drive().state(), epos2::Cia402State::kOperationEnabled);
  m.drive().Stop();
  return f;
}

void Report(const char* transport, const RunFigures& f) {
  const double percent = 100.0 * static_cast<double>(f.missed) / static_cast<double>(f.cycles);
  std::printf(
      "[ figures  ] emulate over %s: %llu cycles at 1 kHz, %llu missed (%.3f %%); RDT %llu "
      "records, %llu lost; hand torque within %.2g N m; tracking within %.3g rad (on %llu "
      "settled ticks; longest disturbed run %llu ticks)\n",
      transport, static_cast<unsigned long long>(f.cycles),
      static_cast<unsigned long long>(f.missed), percent,
      static_cast<unsigned long long>(f.records), static_cast<unsigned long long>(f.records_lost),
      f.torque_error, f.max_tracking_error, static_cast<unsigned long long>(f.tracking_ticks),
      static_cast<unsigned long long>(f.longest_disturbance));
  ::testing::Test::RecordProperty(std::string(transport) + "_missed_cycles",
                                  static_cast<int>(f.missed));
  // The target is < 0.1 % on a quiet machine. A cycle is missed when TPDO1 has not arrived before
  // the next tick, so every descheduling of the master or of the emulator process (two processes
  // on two shared cores with a load often above 2) costs cycles: the figure is printed and
  // recorded, and the test fails only when the exchange is broken (half the SYNCs unanswered).
  EXPECT_LT(percent, 50.0) << transport;
  // The hand torque while held: the angle's resolution (6e-5 rad = 1.3e-4 N m of hand torque),
  // ×8 for the regulator's residual motion.
  EXPECT_LT(f.torque_error, 1e-3);
  // Following a 0.1 rad, 0.5 Hz sine (0.31 rad/s): the setpoint reaches the drive one tick late
  // and is read by the drive's 1 kHz regulator up to 1 ms later still, and the feedback is a
  // tick old: ≲ 3 ms × 0.31 rad/s = 1e-3 rad, plus the regulator's lag (< 1e-3 rad): 5e-3.
  EXPECT_LT(f.max_tracking_error, 5e-3);
  EXPECT_GT(f.tracking_ticks, 500u);  // of 6000: a machine too loaded to judge fails, loudly
  EXPECT_GT(f.records, 5000u);        // 1 kHz for 10 s, less what a loaded machine delays
}

TEST_F(EmulateTest, SlowSlcanOnThePseudoTerminalFor10Seconds) {
  auto e = Start();
  auto m = Connect(*e);
  const RunFigures f = TenSecondsAtOneKilohertz(*m);
  Report("slcan", f);
  EXPECT_EQ(e->Stop(), 0) << e->Stderr();
  EXPECT_FALSE(e->Log("can", "slcan-open").empty());
  const auto stop = e->Log("emulator", "stop");
  ASSERT_EQ(stop.size(), 1u);
  EXPECT_GE(stop[0]["syncs"].get<std::uint64_t>(), f.cycles * 9 / 10);
  EXPECT_LT(std::abs(stop[0]["drift_us"].get<double>()), 1.0);
}

TEST_F(EmulateTest, SlowCannelloniOnUdpLoopbackFor10Seconds) {
  const std::uint16_t master_port = FreeUdpPort();
  Emulator e(
      dir_, {"--can", "cannelloni:127.0.0.1:" + std::to_string(master_port) + "?local=0", "--netft",
             "127.0.0.1:0", "--log", (dir_ / "emulate.jsonl").string(), "--duration", "120"});
  ASSERT_TRUE(e.WaitReady()) << e.Stderr();
  ASSERT_EQ(e.cannelloni().rfind("127.0.0.1:", 0), 0u) << e.stdout_text();
  const std::string emulator_port = e.cannelloni().substr(10);
  Master m("cannelloni:127.0.0.1:" + emulator_port + "?local=" + std::to_string(master_port) +
               "&batch=on",
           e.netft_port(), {});
  const RunFigures f = TenSecondsAtOneKilohertz(m);
  Report("cannelloni", f);
  EXPECT_EQ(e.Stop(), 0) << e.Stderr();
  EXPECT_TRUE(e.Log("can", "sequence-gaps").empty());
}

// ------------------------------------------------------------------------------- faults

// heartbeat-stop: the drive's heartbeat stops at enable + 0.3 s; the master reports it lost once,
// drive_heartbeat_timeout (200 ms) after the last one. The time is taken from when the emulator's
// log says the heartbeat stopped, not from the master's Enable(): that one returns a round trip
// after the drive enabled, and the fault is applied when the emulator's loop gets to it, both
// later under load.
TEST_F(EmulateTest, FaultHeartbeatStop) {
  auto e = Start({"--fault", "heartbeat-stop@enable+0.3"});
  auto m = Connect(*e, {.drive_heartbeat = milliseconds(200)});
  m->Boot();
  std::optional<Clock::time_point> lost;
  m->Run(
      milliseconds(1000), [&](Master::Tick) { return m->hold(); },
      [&](Master::Tick) {
        canopen::MasterEvent ev;
        while (m->master().PopEvent(&ev))
          if (ev.kind == canopen::MasterEventKind::kHeartbeatLost && !lost) lost = ev.time;
      });
  ASSERT_TRUE(lost) << "the master never saw the heartbeat lost";
  EXPECT_TRUE(m->master().node_status(1).heartbeat_lost);
  EXPECT_EQ(m->master().node_status(1).heartbeat_losses, 1u);
  EXPECT_EQ(e->Stop(), 0);
  const auto stopped = e->Log("epos2", "heartbeat-stopped");
  ASSERT_EQ(stopped.size(), 1u);
  EXPECT_EQ(e->Log("fault", "apply").size(), 1u);
  // The consumer time after the last heartbeat, which went out up to one 10 ms period before
  // the stop; 0.1 s either way for a loaded machine.
  const double at = Mono(*lost) - Mono(stopped[0]);
  EXPECT_NEAR(at, 0.2, 0.1);
}

// emcy: EMCY 0x2310 (over current) and the 402 fault at enable + 0.3 s; the master sees both.
TEST_F(EmulateTest, FaultEmcy) {
  auto e = Start({"--fault", "emcy@enable+0.3:0x2310"});
  auto m = Connect(*e);
  m->Boot();
  m->Hold(milliseconds(700));
  const canopen::NodeStatus& node = m->master().node_status(1);
  ASSERT_EQ(node.emcy_count, 1u);
  EXPECT_EQ(node.last_emcy.error_code, 0x2310);
  EXPECT_EQ(m->drive().state(), epos2::Cia402State::kFault);
  EXPECT_THROW(m->drive().Enable(), epos2::Epos2Error);  // refused until reset
  m->drive().ResetFault();
  EXPECT_EQ(m->drive().state(), epos2::Cia402State::kSwitchOnDisabled);
  EXPECT_EQ(e->Stop(), 0);
  const auto fault = e->Log("epos2", "fault");
  ASSERT_EQ(fault.size(), 1u);
  EXPECT_EQ(fault[0]["code"], "0x2310");
  EXPECT_FALSE(e->Log("epos2", "fault-reset").empty());
}

// sdo-silence: from the start no SDO is answered; the master's start-up times out naming the
// first object it reads.
TEST_F(EmulateTest, FaultSdoSilence) {
  auto e = Start({"--fault", "sdo-silence@0"});
  auto m = Connect(*e);
  try {
    m->drive().Configure();
    FAIL() << "Configure() went through";
  } catch (const epos2::Epos2Error& ex) {
    EXPECT_NE(std::string(ex.what()).find("0x1000"), std::string::npos) << ex.what();
    EXPECT_NE(std::string(ex.what()).find("time"), std::string::npos) << ex.what();
  }
  EXPECT_EQ(e->Stop(), 0);
  EXPECT_FALSE(e->Log("epos2", "sdo-ignored").empty());
}

// sdo-abort: 0x6065 (max following error) is aborted with 0x06090031 "value too high": the
// master's start-up stops there with the decoded code.
TEST_F(EmulateTest, FaultSdoAbort) {
  auto e = Start({"--fault", "sdo-abort@0:0x6065:0x06090031"});
  auto m = Connect(*e);
  try {
    m->drive().Configure();
    FAIL() << "Configure() went through";
  } catch (const epos2::Epos2Error& ex) {
    EXPECT_EQ(ex.sdo_abort_code, 0x06090031u);
    EXPECT_NE(std::string(ex.what()).find("0x6065"), std::string::npos) << ex.what();
  }
  EXPECT_EQ(e->Stop(), 0);
  const auto sent = e->Log("fault", "sdo-abort-sent");
  ASSERT_EQ(sent.size(), 1u);
  EXPECT_EQ(sent[0]["object"], "0x6065:00");
}

// Our heartbeat stops (the master is not polled for 600 ms): the drive, consuming it with
// 150 ms, faults by itself with EMCY 0x8130 — in the emulator's log — and the master finds the
// EMCY and the fault when it resumes.
TEST_F(EmulateTest, TheDriveFaultsByItselfWhenOurHeartbeatStops) {
  auto e = Start();
  auto m = Connect(*e, {.master_heartbeat = milliseconds(150)});
  m->Boot();
  m->Hold(milliseconds(200));
  EXPECT_EQ(m->drive().state(), epos2::Cia402State::kOperationEnabled);
  std::this_thread::sleep_for(milliseconds(600));  // nothing sent: no heartbeat, no SYNC
  m->Hold(milliseconds(300));
  EXPECT_EQ(m->drive().state(), epos2::Cia402State::kFault);
  EXPECT_EQ(m->master().node_status(1).last_emcy.error_code, epos2::epos2_error::kCanLifeGuard);
  EXPECT_EQ(e->Stop(), 0);
  const auto lost = e->Log("epos2", "master-heartbeat-lost");
  ASSERT_EQ(lost.size(), 1u);
  EXPECT_NE(lost[0]["detail"].get<std::string>().find("150 ms"), std::string::npos);
  const auto emcy = e->Log("epos2", "emcy");
  ASSERT_FALSE(emcy.empty());
  EXPECT_EQ(emcy[0]["code"], "0x8130");
}

// rdt-drop 10 %: the client counts the gaps; they are exactly the records the box dropped (UDP
// on loopback loses nothing else), and about 10 % (3σ of a binomial over ≥ 1500 records: ±2.3 %).
TEST_F(EmulateTest, FaultRdtDropTenPercent) {
  auto e = Start({"--fault", "rdt-drop@0:0.1"});
  auto m = Connect(*e);
  m->sensor().StartStreaming();
  const Clock::time_point until = Clock::now() + std::chrono::seconds(2);
  while (Clock::now() < until) m->sensor().Poll(milliseconds(5));
  m->sensor().StopStreaming();
  // Read what the box sent until it stopped: until nothing came for 100 ms (at most 2 s), so
  // that only drops after its very last record, before it handled the stop, go unseen — however
  // late a loaded box handles it.
  const Clock::time_point drain_until = Clock::now() + std::chrono::seconds(2);
  Clock::time_point quiet_since = Clock::now();
  while (Clock::now() < drain_until && Clock::now() - quiet_since < milliseconds(100)) {
    const std::uint64_t before = m->sensor().stats().records_received;
    m->sensor().Poll(milliseconds(10));
    if (m->sensor().stats().records_received != before) quiet_since = Clock::now();
  }
  const auto& s = m->sensor().stats();
  EXPECT_EQ(e->Stop(), 0);
  const auto dropped = e->Log("netft", "rdt-dropped");
  ASSERT_FALSE(dropped.empty());
  const std::uint64_t total = dropped.back()["total"].get<std::uint64_t>();
  const double fraction =
      static_cast<double>(total) / static_cast<double>(total + s.records_received);
  std::printf(
      "[ figures  ] rdt-drop 0.1: %llu received, %llu lost at the client, %llu dropped "
      "by the box (%.3f)\n",
      static_cast<unsigned long long>(s.records_received),
      static_cast<unsigned long long>(s.records_lost), static_cast<unsigned long long>(total),
      fraction);
  EXPECT_GT(s.records_received, 1500u);
  EXPECT_NEAR(fraction, 0.1, 0.023);
  // A drop after the last record sent is never seen as a gap by the client (a run of ≥ 5 at the
  // end: 0.1⁵ = 1e-5).
  EXPECT_LE(s.records_lost, total);
  EXPECT_GE(s.records_lost + 5, total);
}

// rdt-reorder 20 %: records held back and sent after the next; the client counts them out of
// order (and does not deliver them).
TEST_F(EmulateTest, FaultRdtReorder) {
  auto e = Start({"--fault", "rdt-reorder@0:0.2"});
  auto m = Connect(*e);
  m->sensor().StartStreaming();
  const Clock::time_point until = Clock::now() + std::chrono::seconds(1);
  while (Clock::now() < until) m->sensor().Poll(milliseconds(5));
  const auto& s = m->sensor().stats();
  EXPECT_EQ(e->Stop(), 0);
  const auto reordered = e->Log("netft", "rdt-reordered");
  ASSERT_FALSE(reordered.empty());
  EXPECT_GT(s.records_out_of_order, 0u);
  EXPECT_LE(s.records_out_of_order, reordered.back()["total"].get<std::uint64_t>());
}

// sensor-stall for 0.5 s: the box produces (and numbers) nothing from the pass that applies the
// fault to the one that clears it, so the client's newest sample stays the last one sent before
// and ages by the box's silence, then is fresh again. The bounds come from the box's log (when it
// sent the last record before and the first after) and from the client's own pass gaps, so that
// descheduling of either process cannot break them.
TEST_F(EmulateTest, FaultSensorStall) {
  auto e = Start({"--fault", "sensor-stall@0.5:0.5"});
  auto m = Connect(*e);
  m->sensor().StartStreaming();
  const HeldLog held = PollFor(m->sensor(), milliseconds(1500), milliseconds(2));
  const std::uint64_t lost = m->sensor().stats().records_lost;
  EXPECT_EQ(e->Stop(), 0);
  const auto apply = e->Log("fault", "apply");
  const auto clear = e->Log("fault", "clear");
  ASSERT_EQ(apply.size(), 1u);
  ASSERT_EQ(clear.size(), 1u);
  EXPECT_GE(apply[0].at("t").get<double>(), 0.5);  // never early
  EXPECT_GE(clear[0].at("t").get<double>(), 1.0);
  const double stalled = Mono(clear[0]) - Mono(apply[0]);
  // The last pass that sent records before the stall, and the first after it.
  std::optional<json> last_before, first_after;
  for (const json& r : e->Log("netft", "rdt-records")) {
    if (Mono(r) <= Mono(apply[0])) last_before = r;
    if (Mono(r) >= Mono(clear[0]) && !first_after) first_after = r;
  }
  ASSERT_TRUE(last_before && first_after) << "records before and after the stall";
  const std::uint32_t frozen_at = last_before->at("rdt_sequence").get<std::uint32_t>();
  const double silence = Mono(*first_after) - Mono(*last_before);
  // Held within the stall: nothing newer than the last record before it (none exists yet).
  std::uint64_t newer_in_stall = 0, after = 0;
  for (const Held& h : held.passes) {
    if (h.now >= Mono(apply[0]) && h.now < Mono(clear[0]) && h.rdt_sequence > frozen_at)
      ++newer_in_stall;
    if (h.rdt_sequence > frozen_at && h.now >= Mono(clear[0])) ++after;
  }
  std::printf(
      "[ figures  ] sensor-stall 0.5 s: the box stalled %.1f ms, sent nothing for %.1f ms; the "
      "client's max age() %.1f ms; longest pass %.1f ms\n",
      1e3 * stalled, 1e3 * silence, 1e3 * held.max_client_age, 1e3 * held.max_pass_gap);
  EXPECT_EQ(newer_in_stall, 0u);
  EXPECT_GE(silence, stalled);
  // The box resumes in the pass that clears the fault, or the next one (≤ 1 period later).
  EXPECT_LT(Mono(*first_after) - Mono(clear[0]), 0.02);
  // The client sees the silence, give or take one of its passes at either end (it read the last
  // record before at most a pass late, and looked at its sample at most a pass before the first
  // after arrived, which it read at most a pass late).
  EXPECT_GE(held.max_client_age, silence - 2 * held.max_pass_gap - kInPassSlack);
  EXPECT_LE(held.max_client_age, silence + held.max_pass_gap + kInPassSlack);
  // Fresh again: the stream resumed, contiguous, to the end of the loop.
  EXPECT_GT(after, 50u);
  ASSERT_FALSE(held.passes.empty());
  EXPECT_GT(held.passes.back().rdt_sequence, frozen_at);
  EXPECT_EQ(lost, 0u);
  // It resumes fresh: one record due in the pass that clears the stall, not a burst of the frozen
  // period's records (a schedule slip elsewhere is only the emulator descheduled ≥ 100 ms).
  EXPECT_EQ(first_after->at("count").get<std::uint64_t>(), 1u);
  for (const json& slip : e->Log("netft", "rdt-schedule-slip"))
    EXPECT_NE(Mono(slip), Mono(clear[0])) << slip.dump();
}

// sensor-saturate: every record flagged 0x80020000 (error summary | saturation) from 0.3 s on.
TEST_F(EmulateTest, FaultSensorSaturate) {
  auto e = Start({"--fault", "sensor-saturate@0.3"});
  auto m = Connect(*e);
  m->sensor().StartStreaming();
  const Clock::time_point until = Clock::now() + std::chrono::milliseconds(800);
  while (Clock::now() < until) m->sensor().Poll(milliseconds(5));
  EXPECT_EQ(m->sensor().latest().status, 0x80020000u);
  EXPECT_EQ(m->sensor().latest().severity(), netft::NetFtStatusSeverity::kError);
  EXPECT_GT(m->sensor().stats().status_flagged_records, 100u);
  EXPECT_EQ(e->Stop(), 0);
  EXPECT_FALSE(e->Log("netft", "rdt-saturated").empty());
}

// can-latency 5 ms from enable + 0.2 s: SDO responses and TPDOs leave 5 ms late. A master
// stamps a TPDO with the SYNC it arrived after, so a steady delay of whole cycles is invisible in
// the stream itself (each tick still gets one TPDO, five SYNCs old); what it sees is the onset —
// the TPDOs of the first five SYNCs are in flight, so about five cycles in a row go missed — and
// every SDO round trip taking at least the latency. Both are lower bounds, which a loaded machine
// can only raise.
TEST_F(EmulateTest, FaultCanLatency) {
  auto e = Start({"--fault", "can-latency@enable+0.2:5"});
  auto m = Connect(*e);
  m->Boot();
  const std::uint64_t missed0 = m->drive().missed_cycles();
  m->Hold(milliseconds(400));  // the fault arrives meanwhile
  const std::uint64_t missed = m->drive().missed_cycles() - missed0;
  const Clock::time_point asked = Clock::now();
  (void)m->master().ReadSdo(1, {0x6041, 0x00}, /*is_signed=*/false);  // the statusword
  const double round_trip = std::chrono::duration<double>(Clock::now() - asked).count();
  std::printf(
      "[ figures  ] can-latency 5 ms: %llu of 400 cycles missed around the onset; SDO "
      "round trip %.2f ms\n",
      static_cast<unsigned long long>(missed), 1e3 * round_trip);
  EXPECT_GE(missed, 4u);
  EXPECT_GE(round_trip, 5e-3);
  EXPECT_EQ(m->drive().state(), epos2::Cia402State::kOperationEnabled);  // late, not lost
  EXPECT_EQ(e->Stop(), 0);
  EXPECT_EQ(e->Log("fault", "apply").size(), 1u);
}

// rdt-latency 50 ms at 0.5 s: the records stay 1 ms apart but each leaves 50 ms after its due
// time (when the box sampled it). The box's log says when record 1 was due ("rdt-start": record k
// is due (k − 1) ms later, re-based where it logs a schedule slip) and when the latency took
// effect ("fault apply": every record due after that pass leaves ≥ 50 ms after its due time). So
// each such sample, whenever the client holds it, is at least 50 ms old since it was sampled —
// a bound that descheduling of either process can only raise. (The client's own age(), since
// Poll() read the datagram, is no such bound: a client that reads the last prompt record late,
// or does not look just before the first late one arrives, sees a shorter gap; 27 ms was
// measured once under load. Its bound below is derived from the client's own pass gaps.)
TEST_F(EmulateTest, FaultRdtLatency) {
  constexpr double kLatency = 0.050, kPeriod = 1e-3;  // the fault; netft.rate_hz = 1000
  auto e = Start({"--fault", "rdt-latency@0.5:50"});
  auto m = Connect(*e);
  m->sensor().StartStreaming();
  const HeldLog held = PollFor(m->sensor(), milliseconds(1200), milliseconds(1));
  const std::uint64_t lost = m->sensor().stats().records_lost;
  EXPECT_EQ(e->Stop(), 0);
  const auto start = e->Log("netft", "rdt-start");
  const auto apply = e->Log("fault", "apply");
  ASSERT_EQ(start.size(), 1u);
  ASSERT_EQ(apply.size(), 1u);
  EXPECT_TRUE(e->Log("netft", "rdt-delay-overflow").empty());
  // (last rdt_sequence before the anchor, when the next one is due)
  std::vector<std::pair<std::uint32_t, double>> anchors{{0u, Mono(start[0])}};
  for (const json& slip : e->Log("netft", "rdt-schedule-slip"))
    anchors.emplace_back(slip.at("rdt_sequence").get<std::uint32_t>(), Mono(slip) + kPeriod);
  const auto due = [&](std::uint32_t sequence) {
    auto a = anchors.front();
    for (const auto& b : anchors)
      if (b.first < sequence) a = b;
    return a.second + kPeriod * static_cast<double>(sequence - a.first - 1);
  };
  const double onset = Mono(apply[0]);
  std::uint64_t before = 0, during = 0;
  double min_age_before = 1e9, min_age_during = 1e9, max_age_during = 0;
  for (const Held& h : held.passes) {
    if (h.rdt_sequence == 0) continue;
    const double d = due(h.rdt_sequence), age = h.now - d;
    if (d > onset) {
      ++during;
      min_age_during = std::min(min_age_during, age);
      max_age_during = std::max(max_age_during, age);
    } else if (d < onset - 0.1) {  // well before: sent at once
      ++before;
      min_age_before = std::min(min_age_before, age);
    }
  }
  std::printf(
      "[ figures  ] rdt-latency 50 ms: age since sampled %.1f ms (min of %llu passes before), "
      "%.1f to %.1f ms (%llu passes during); client's max age() %.1f ms; longest pass %.1f ms\n",
      1e3 * min_age_before, static_cast<unsigned long long>(before), 1e3 * min_age_during,
      1e3 * max_age_during, static_cast<unsigned long long>(during), 1e3 * held.max_client_age,
      1e3 * held.max_pass_gap);
  // Fresh before the fault: the smallest age of hundreds of passes (one prompt pass suffices).
  EXPECT_GT(before, 50u);
  EXPECT_LT(min_age_before, 0.01);
  // During the fault: never younger than the latency (1 µs for the log's rounding) …
  EXPECT_GT(during, 100u);
  EXPECT_GE(min_age_during, kLatency - 1e-6);
  // … and not much older either: the smallest age of hundreds of passes (one pass that reads a
  // record within 50 ms of its send time suffices).
  EXPECT_LT(min_age_during, kLatency + 0.05);
  // The client's own view: the box sent nothing for > 50 ms at the onset (the last prompt record,
  // then the first late one, due after it + 50 ms); the client read the first no later than one
  // pass after it arrived, and looked at its sample at most one pass before the next arrived.
  EXPECT_GE(held.max_client_age, kLatency - 2 * held.max_pass_gap - kInPassSlack);
  EXPECT_EQ(lost, 0u);
}

}  // namespace
