// The rig emulator as a library, in one process: a master (hardware/epos2's Epos2Drive on a
// CanOpenMaster) on an in-process VirtualCanBus and a Net F/T client on a real UDP socket
// (127.0.0.1) drive it while RigEmulator::Run() serves in a thread of its own.

#include "emulation/rig_emulator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "emulation/arm_emulator_config.h"
#include "emulation/simulated_arm_physics.h"
#include "hardware/can/virtual_can_bus.h"
#include "hardware/canopen/canopen_master.h"
#include "hardware/epos2/epos2_drive.h"
#include "hardware/epos2/epos2_error_codes.h"
#include "hardware/netft/netft_client.h"
#include "study/usage_error.h"

namespace forcesync::emulation {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;
namespace epos2 = hardware::epos2;

// The master's view of the emulated drive: the units of the default wrist (encoder 500 lines,
// motor.N = 50, k_t = 0.0259 N m/A, efficiency 0.8), position mode, generous timeouts (this is a
// shared machine).
epos2::Epos2Config MasterConfig(std::uint8_t node = 1) {
  const diagrams::WristConfig wrist;
  epos2::Epos2Config c;
  c.node_id = node;
  c.mode = epos2::Epos2Mode::kPosition;
  c.units = {.encoder_lines_per_revolution = 500,
             .gear_ratio = wrist.motor.gear_ratio,
             .invert_direction = false,
             .torque_constant_nm_per_a = wrist.motor.torque_constant,
             .gear_efficiency = wrist.motor.efficiency};
  c.continuous_current_limit_a = 3.0;
  c.output_current_limit_a = 6.0;
  c.max_following_error_rad = 0.2;
  c.max_velocity_rad_s = 5.0;
  c.drive_heartbeat_timeout = milliseconds(500);
  c.master_heartbeat_timeout = milliseconds(500);
  c.state_transition_timeout = milliseconds(3000);
  c.boot_timeout = milliseconds(5000);
  return c;
}

class MemoryStream {
 public:
  MemoryStream() : stream_(open_memstream(&data_, &size_)) {}
  ~MemoryStream() {
    std::fclose(stream_);
    std::free(data_);
  }
  std::FILE* get() { return stream_; }
  std::vector<nlohmann::json> Lines() {
    std::fflush(stream_);
    std::vector<nlohmann::json> lines;
    std::istringstream in(std::string(data_, size_));
    for (std::string line; std::getline(in, line);) lines.push_back(nlohmann::json::parse(line));
    return lines;
  }

 private:
  char* data_ = nullptr;
  std::size_t size_ = 0;
  std::FILE* stream_;
};

// One emulator on a virtual bus with its log in memory, running in a thread; a master on the
// bus; a Net F/T client.
class Rig {
 public:
  // The wrist's emulator, of `wrist`'s config.
  explicit Rig(RigEmulatorOptions options, const RigEmulatorConfig& wrist = {})
      : Rig(std::move(options), WristEmulatedRig(wrist)) {}
  // Any rig's emulator (the arm's).
  Rig(RigEmulatorOptions options, EmulatedRig rig) : log_(stream_.get(), Clock::now()) {
    options.netft = "127.0.0.1:0";
    emulator_ = std::make_unique<RigEmulator>(options, std::move(rig), bus_.Connect("epos2"), log_);
    StartMaster();
  }
  void StartMaster() {
    master_end_ = bus_.Connect("master");
    master_ = std::make_unique<hardware::canopen::CanOpenMaster>(
        *master_end_, hardware::canopen::CanOpenMasterConfig{.node_id = 0x7F,
                                                             .heartbeat_period = milliseconds(10),
                                                             .sdo_timeout = milliseconds(1000)});
    thread_ = std::thread([this] { outcome_ = emulator_->Run(); });
  }
  ~Rig() { Stop(); }

  std::unique_ptr<epos2::Epos2Drive> Drive(std::uint8_t node = 1) {
    return std::make_unique<epos2::Epos2Drive>(*master_, MasterConfig(node));
  }
  std::unique_ptr<hardware::netft::NetFtClient> Sensor() {
    const std::string endpoint = emulator_->netft_endpoint();
    hardware::netft::NetFtClient::Options o;
    o.host = "127.0.0.1";
    o.port = static_cast<std::uint16_t>(std::stoi(endpoint.substr(endpoint.rfind(':') + 1)));
    return std::make_unique<hardware::netft::NetFtClient>(o);
  }
  // 1 kHz ticks for `duration` with several drives: SYNC, each drive's setpoint by
  // `setpoint(index, drive)`; the sensor polled.
  template <class Setpoint>
  void RunTicksOf(const std::vector<epos2::Epos2Drive*>& drives, Clock::duration duration,
                  Setpoint setpoint, hardware::netft::NetFtClient* sensor = nullptr) {
    Clock::time_point next = Clock::now();
    const Clock::time_point end = next + duration;
    while (next < end) {
      master_->RunUntil(next);
      for (std::size_t i = 0; i < drives.size(); ++i) {
        drives[i]->Update(Clock::now());
        setpoint(i, *drives[i]);
      }
      if (sensor) sensor->Poll();
      master_->SendSync();
      next += milliseconds(1);
    }
  }
  // 1 kHz ticks for `duration`: SYNC, setpoint by `setpoint(drive)`; the sensor polled.
  template <class Setpoint>
  void RunTicks(epos2::Epos2Drive& drive, Clock::duration duration, Setpoint setpoint,
                hardware::netft::NetFtClient* sensor = nullptr) {
    Clock::time_point next = Clock::now();
    const Clock::time_point end = next + duration;
    while (next < end) {
      master_->RunUntil(next);
      drive.Update(Clock::now());
      if (sensor) sensor->Poll();
      drive.SendSetpoint(setpoint(drive));
      master_->SendSync();
      next += milliseconds(1);
    }
  }
  void Idle(Clock::duration d) { master_->RunUntil(Clock::now() + d); }
  hardware::canopen::CanOpenMaster& master() { return *master_; }

  RigEmulatorOutcome Stop() {
    if (thread_.joinable()) {
      emulator_->RequestStop();
      thread_.join();
    }
    return outcome_;
  }
  std::vector<nlohmann::json> Log() {
    Stop();
    return stream_.Lines();
  }
  RigEmulator& emulator() { return *emulator_; }

 private:
  MemoryStream stream_;
  EmulatorEventLog log_;
  hardware::can::VirtualCanBus bus_;
  std::unique_ptr<RigEmulator> emulator_;
  std::unique_ptr<hardware::can::CanTransport> master_end_;
  std::unique_ptr<hardware::canopen::CanOpenMaster> master_;
  std::thread thread_;
  RigEmulatorOutcome outcome_;
};

std::vector<nlohmann::json> Select(const std::vector<nlohmann::json>& lines, const char* src,
                                   const char* kind) {
  std::vector<nlohmann::json> out;
  for (const auto& l : lines)
    if (l["src"] == src && l["kind"] == kind) out.push_back(l);
  return out;
}

// The drive holds the joint at its start angle while the hand moves its intention to 25°: once
// the move is over (2 s of world time) the hand pulls with τ = k_h (θ − θ_h) = −k_h · 25° (δ = 0
// at θ = 0), the motor holds against it with i = τ / (η N k_t), and the sensor reads T_z = −τ
// (NetFtAxisMapping's default). The drive's integral action leaves no steady position error; the
// angle's resolution (15 915 qc/rad: 6e-5 rad, 1.3e-4 N m of hand torque) and the current's
// (1 mA) set the tolerances, with a factor of about 8.
TEST(RigEmulatorTest, TheMasterHoldsTheJointAndTheSensorReadsTheHandsTorque) {
  Rig rig(RigEmulatorOptions{});
  auto drive = rig.Drive();
  drive->Configure();
  drive->StartOperational();
  drive->Enable();
  auto sensor = rig.Sensor();
  sensor->StartStreaming();
  const double hold = drive->feedback().position_rad;
  rig.RunTicks(
      *drive, milliseconds(2600), [hold](auto&) { return hold; }, sensor.get());
  const diagrams::WristConfig wrist;
  const double tau = -wrist.loop.human.k_h * wrist.target_angle;
  ASSERT_TRUE(sensor->has_sample());
  EXPECT_NEAR(sensor->latest().wrench.torque_Nm[2], -tau, 1e-3);
  EXPECT_EQ(sensor->latest().wrench.force_N, (std::array<double, 3>{0, 0, 0}));
  EXPECT_NEAR(drive->feedback().position_rad, hold, 1e-3);
  EXPECT_NEAR(drive->feedback().current_a, tau / wrist.motor.JointTorquePerAmpere(), 0.01);
  EXPECT_EQ(drive->state(), epos2::Cia402State::kOperationEnabled);
  drive->Stop();
  sensor->StopStreaming();

  const RigEmulatorOutcome outcome = rig.Stop();
  EXPECT_EQ(outcome.kind, RigEmulatorOutcome::Kind::kStopped);
  const RigEmulatorStats& s = rig.emulator().stats();
  EXPECT_GT(s.drive.syncs, 2000u);
  EXPECT_GT(s.netft.records_sent, 2000u);
  // The world's clock follows the monotonic clock (< 1e-12 s per loop pass).
  EXPECT_LT(std::abs(s.world_drift_s), 1e-12 * static_cast<double>(s.loop_passes) + 1e-9);

  const std::vector<nlohmann::json> log = rig.Log();
  ASSERT_FALSE(log.empty());
  EXPECT_EQ(log.front()["kind"], "ready");
  EXPECT_EQ(log.back()["kind"], "stop");
  for (const auto& l : log) {
    ASSERT_TRUE(l.contains("t") && l.contains("mono") && l.contains("src") && l.contains("kind"))
        << l.dump();
  }
  const auto start = Select(log, "world", "start");
  ASSERT_EQ(start.size(), 1u);
  EXPECT_EQ(start[0]["why"], "the drive was first enabled");
  const auto enabled = Select(log, "epos2", "402-state");
  ASSERT_FALSE(enabled.empty());
  EXPECT_FALSE(Select(log, "world", "state").empty());
  EXPECT_FALSE(Select(log, "epos2", "sync").empty());
  EXPECT_FALSE(Select(log, "netft", "rdt-start").empty());
  EXPECT_FALSE(Select(log, "netft", "rdt-records").empty());
}

// world.start = enable (the default): before the drive is enabled nothing moves, though the
// hand's intention has a move from 0 to 25° in its first 2 s. world.start = boot: the clock runs
// from the start and the hand drags the powerless joint to where τ = 0, θ = θ_h + (k1/k_h) θ/(1 +
// θ²) = 25° + 3.7e-3 rad (SimulatedWristPhysicsTest.PowerOffLeavesTheJointToTheHand).
TEST(RigEmulatorTest, TheWorldStartsWhenTheDriveIsEnabledOrAtBoot) {
  const diagrams::WristConfig wrist;
  const double counts_per_rad = 4.0 * 500 * wrist.motor.gear_ratio / (2 * M_PI);
  for (const WorldStart start : {WorldStart::kEnable, WorldStart::kBoot}) {
    RigEmulatorConfig emulated;
    emulated.world_start = start;
    Rig rig(RigEmulatorOptions{}, emulated);
    rig.master().AddNode(1, Clock::duration::zero());  // no drive: the test reads 0x6064 itself
    rig.Idle(milliseconds(3500));
    const double counts =
        static_cast<double>(rig.master().ReadSdo(1, {0x6064, 0x00}, /*is_signed=*/true));
    if (start == WorldStart::kEnable) {
      EXPECT_EQ(counts, 0.0);
    } else {
      const double theta = wrist.target_angle;
      const double rest =
          theta + (wrist.loop.human.k1 / wrist.loop.human.k_h) * theta / (1 + theta * theta);
      // The free joint (ω_n = 12 rad/s, ζ = 0.37) has swung out to e^(−ζ ω_n 1.5 s) ≈ 1e-3 of its
      // lag at the end of the move.
      EXPECT_NEAR(counts / counts_per_rad, rest, 1e-3);
    }
  }
}

// A fault timed from the first enable arrives then: EMCY 0x2310 at enable + 0.3 s, the drive in
// fault afterwards, the master told by EMCY. The loop wakes at the fault's instant; the master
// polls every 1 ms: ±50 ms covers both threads being descheduled.
TEST(RigEmulatorTest, AFaultTimedFromTheEnableArrivesAtItsTime) {
  RigEmulatorOptions options;
  options.faults.push_back(ParseEmulatorFault("emcy@enable+0.3:0x2310"));
  Rig rig(options);
  auto drive = rig.Drive();
  drive->Configure();
  drive->StartOperational();
  drive->Enable();
  const Clock::time_point enabled = Clock::now();
  const double hold = drive->feedback().position_rad;
  rig.RunTicks(*drive, milliseconds(600), [hold](auto&) { return hold; });
  const hardware::canopen::NodeStatus& node = rig.master().node_status(1);
  ASSERT_GE(node.emcy_count, 1u);
  EXPECT_EQ(node.last_emcy.error_code, 0x2310);
  const double at = std::chrono::duration<double>(node.last_emcy_at - enabled).count();
  EXPECT_NEAR(at, 0.3, 0.05);
  EXPECT_EQ(drive->state(), epos2::Cia402State::kFault);
  const auto log = rig.Log();
  const auto applied = Select(log, "fault", "apply");
  ASSERT_EQ(applied.size(), 1u);
  EXPECT_EQ(applied[0]["fault"], "emcy@enable+0.3:0x2310");
  const auto emcy = Select(log, "epos2", "emcy");
  ASSERT_FALSE(emcy.empty());
  EXPECT_EQ(emcy[0]["code"], "0x2310");
}

// sdo-abort: the master's configuration stops at the object, naming it and the code.
TEST(RigEmulatorTest, AnAbortedObjectStopsTheMastersConfiguration) {
  RigEmulatorOptions options;
  options.faults.push_back(ParseEmulatorFault("sdo-abort@0:0x6065:0x06090031"));
  Rig rig(options);
  auto drive = rig.Drive();
  try {
    drive->Configure();
    FAIL() << "Configure() went through";
  } catch (const epos2::Epos2Error& e) {
    EXPECT_EQ(e.sdo_abort_code, 0x06090031u);
    EXPECT_NE(std::string(e.what()).find("0x6065"), std::string::npos) << e.what();
  }
  const auto log = rig.Log();
  const auto sent = Select(log, "fault", "sdo-abort-sent");
  ASSERT_FALSE(sent.empty());
  EXPECT_EQ(sent[0]["object"], "0x6065:00");
  EXPECT_EQ(sent[0]["code"], "0x06090031");
  EXPECT_EQ(rig.emulator().stats().sdo_aborts_injected, sent.size());
}

TEST(RigEmulatorTest, TheDurationEndsTheRun) {
  RigEmulatorOptions options;
  options.duration_s = 0.2;
  hardware::can::VirtualCanBus bus;
  EmulatorEventLog log(nullptr, Clock::now());
  RigEmulator emulator(options, WristEmulatedRig({}), bus.Connect("epos2"), log);
  const Clock::time_point start = Clock::now();
  const RigEmulatorOutcome outcome = emulator.Run();
  EXPECT_EQ(outcome.kind, RigEmulatorOutcome::Kind::kDurationReached);
  EXPECT_TRUE(outcome.ok());
  EXPECT_GE(Clock::now() - start, milliseconds(200));
  EXPECT_GE(emulator.stats().drive.heartbeats_sent, 0u);
}

TEST(RigEmulatorTest, SetupFailuresAreUsageErrorsOnOneLine) {
  hardware::can::VirtualCanBus bus;
  EmulatorEventLog log(nullptr, Clock::now());
  auto refused = [&](RigEmulatorOptions o, const RigEmulatorConfig& wrist = {}) -> std::string {
    try {
      RigEmulator e(o, WristEmulatedRig(wrist), bus.Connect("epos2"), log);
    } catch (const study::UsageError& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
      return what;
    }
    return "(accepted)";
  };
  RigEmulatorOptions o;
  o.netft = "localhost:49152";
  EXPECT_NE(refused(o).find("--netft 'localhost:49152'"), std::string::npos);
  o.netft = "127.0.0.1";
  EXPECT_NE(refused(o).find("expected HOST:PORT"), std::string::npos);
  o.netft = "127.0.0.1:70000";
  EXPECT_NE(refused(o).find("port '70000'"), std::string::npos);
  o.netft = "127.0.0.1:0";
  o.duration_s = 0.0;
  EXPECT_NE(refused(o).find("--duration"), std::string::npos);
  o.duration_s.reset();
  RigEmulatorConfig bad_rate;
  bad_rate.netft_rate_hz = -5;
  EXPECT_NE(refused(o, bad_rate).find("netft.rate"), std::string::npos);
  // A port in use by another box.
  RigEmulatorOptions first;
  first.netft = "127.0.0.1:0";
  RigEmulator a(first, WristEmulatedRig({}), bus.Connect("a"), log);
  RigEmulatorOptions second;
  second.netft = a.netft_endpoint();
  EXPECT_NE(refused(second).find("--netft " + a.netft_endpoint()), std::string::npos);
}

TEST(RigEmulatorTest, SlcanPtyIsPlayedAndNamed) {
  RigEmulatorOptions options;
  options.can = "slcan:pty";
  options.netft = "127.0.0.1:0";
  EmulatorEventLog log(nullptr, Clock::now());
  RigEmulator emulator(options, WristEmulatedRig({}), log);
  EXPECT_TRUE(emulator.plays_slcan_adapter());
  EXPECT_EQ(emulator.can_endpoint().rfind("/dev/pts/", 0), 0u) << emulator.can_endpoint();
  options.can = "slcan:";
  EXPECT_THROW(RigEmulator(options, WristEmulatedRig({}), log), study::UsageError);
  options.can = "socketcan:can0";  // no AF_CAN on these machines: refused with the reason
  try {
    RigEmulator e(options, WristEmulatedRig({}), log);
  } catch (const study::UsageError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("--can: socketcan:can0", 0), 0u) << e.what();
  }
}

}  // namespace
}  // namespace forcesync::emulation

// ------------------------------------------------------------------------------- the arm

namespace forcesync::emulation {
namespace {

EmulatedRig ArmRig(const ArmEmulatorConfig& config = {}) { return ArmEmulatedRig(config); }

// The arm's master: each joint's EPOS2 in current mode (−3), the default joints' units.
std::unique_ptr<epos2::Epos2Drive> ArmDrive(hardware::canopen::CanOpenMaster& master,
                                            std::uint8_t node) {
  epos2::Epos2Config c = MasterConfig(node);
  c.mode = epos2::Epos2Mode::kCurrent;
  return std::make_unique<epos2::Epos2Drive>(master, c);
}

// Both nodes on the one bus answer at their own ids: the device name, and an identity of their
// own (0x1018:04, the serial number: 1 and 2); a third id has no node.
TEST(RigEmulatorTest, TheArmsTwoNodesAnswerAtTheirIdsOnOneBus) {
  ArmEmulatorConfig config;
  config.joints[1].node_id = 7;
  Rig rig(RigEmulatorOptions{}, ArmRig(config));
  rig.master().AddNode(1, Clock::duration::zero());
  rig.master().AddNode(7, Clock::duration::zero());
  EXPECT_EQ(rig.master().ReadSdoString(1, {0x1008, 0x00}), "EPOS2 70/10");
  EXPECT_EQ(rig.master().ReadSdoString(7, {0x1008, 0x00}), "EPOS2 70/10");
  EXPECT_EQ(rig.master().ReadSdo(1, {0x1018, 0x04}, false), 1);
  EXPECT_EQ(rig.master().ReadSdo(7, {0x1018, 0x04}, false), 2);
  rig.master().AddNode(3, Clock::duration::zero());
  EXPECT_ANY_THROW(rig.master().ReadSdo(3, {0x1018, 0x04}, false));
  const auto log = rig.Log();
  const auto ready = Select(log, "emulator", "ready");
  ASSERT_EQ(ready.size(), 1u);
  EXPECT_EQ(ready[0]["rig"], "arm");
  EXPECT_EQ(ready[0]["node"], 1);
  EXPECT_EQ(ready[0]["node2"], 7);
  EXPECT_EQ(Select(log, "epos2", "boot-up").size(), 2u);
}

// Both drives configured by one master (PDOs mapped per node), started, enabled in current mode;
// one SYNC a millisecond for both. Node 1 drives 1 A, node 2 0 A: both nodes answer every SYNC
// with their TPDOs, joint 1 moves forwards (≈ ½ (M⁻¹ τ)_1 t² = 0.6 rad in 0.3 s at 1.04 N m;
// more than 0.1 rad whatever the hand does), each node's current is its setpoint (the 1 mA of
// 0x6078), and the box streams the hand's force: in the last link's frame, rotated back by
// q1 + q2 (the drives' own angles, one SYNC old) it is (−f, 0) to within 2 % of |f|.
TEST(RigEmulatorTest, InCurrentModeNode1MovesJoint1AndTheBoxStreamsTheHandsForce) {
  Rig rig(RigEmulatorOptions{}, ArmRig());
  auto d1 = ArmDrive(rig.master(), 1);
  auto d2 = ArmDrive(rig.master(), 2);
  for (auto* d : {d1.get(), d2.get()}) d->Configure();
  for (auto* d : {d1.get(), d2.get()}) d->StartOperational();
  for (auto* d : {d1.get(), d2.get()}) d->Enable();
  auto sensor = rig.Sensor();
  sensor->StartStreaming();
  const double q1_start = d1->feedback().position_rad;
  rig.RunTicksOf(
      {d1.get(), d2.get()}, milliseconds(300),
      [](std::size_t i, epos2::Epos2Drive& d) { d.SendCurrentSetpoint(i == 0 ? 1.0 : 0.0); },
      sensor.get());
  EXPECT_GT(d1->feedback().position_rad - q1_start, 0.1);
  EXPECT_NEAR(d1->feedback().current_a, 1.0, 0.002);
  EXPECT_NEAR(d2->feedback().current_a, 0.0, 0.002);
  EXPECT_EQ(d1->state(), epos2::Cia402State::kOperationEnabled);
  EXPECT_EQ(d2->state(), epos2::Cia402State::kOperationEnabled);
  ASSERT_TRUE(sensor->has_sample());
  const auto& w = sensor->latest().wrench;
  const double a = d1->feedback().position_rad + d2->feedback().position_rad;
  const double fx = std::cos(a) * w.force_N[0] - std::sin(a) * w.force_N[1];
  const double fy = std::sin(a) * w.force_N[0] + std::cos(a) * w.force_N[1];
  EXPECT_GT(std::abs(fx), 0.05);
  EXPECT_LT(std::abs(fy), 0.02 * std::abs(fx) + 1e-3);
  EXPECT_EQ(w.torque_Nm, (std::array<double, 3>{0, 0, 0}));
  d1->Stop();
  d2->Stop();
  sensor->StopStreaming();
  rig.Stop();
  const RigEmulatorStats& s = rig.emulator().stats();
  ASSERT_EQ(s.nodes.size(), 2u);
  for (const auto& n : s.nodes) {
    EXPECT_GT(n.syncs, 250u);
    EXPECT_GT(n.tpdos, 250u);
    EXPECT_GT(n.rpdos, 250u);
  }
  EXPECT_GT(s.netft.records_sent, 250u);
  const auto log = rig.Log();
  const auto state = Select(log, "world", "state");
  ASSERT_FALSE(state.empty());
  EXPECT_EQ(state.back()["demand1"], "current");
  EXPECT_EQ(state.back()["setpoint1"], 1.0);
  EXPECT_FALSE(Select(log, "netft", "rdt-records").empty());
  EXPECT_TRUE(Select(log, "netft", "rdt-records").back().contains("fx"));
}

// heartbeat-stop with node=2: node 2's heartbeat stops at 0.3 s, node 1's goes on; the master
// (consumer time 100 ms each) finds node 2 lost, node 1 not.
TEST(RigEmulatorTest, AHeartbeatStopOnNode2StopsOnlyNode2sHeartbeat) {
  RigEmulatorOptions options;
  options.faults.push_back(ParseEmulatorFault("heartbeat-stop@0.3:node=2"));
  Rig rig(options, ArmRig());
  rig.master().AddNode(1, milliseconds(100));
  rig.master().AddNode(2, milliseconds(100));
  for (const std::uint8_t node : {1, 2})
    rig.master().WriteSdo(node, {0x1017, 0x00}, 10, 2);  // heartbeat every 10 ms
  rig.Idle(milliseconds(200));
  EXPECT_FALSE(rig.master().node_status(1).heartbeat_lost);
  EXPECT_FALSE(rig.master().node_status(2).heartbeat_lost);
  rig.Idle(milliseconds(500));
  EXPECT_FALSE(rig.master().node_status(1).heartbeat_lost);
  EXPECT_TRUE(rig.master().node_status(2).heartbeat_lost);
  const auto log = rig.Log();
  const auto stopped = Select(log, "epos2", "heartbeat-stopped");
  ASSERT_EQ(stopped.size(), 1u);
  EXPECT_EQ(stopped[0]["node"], 2);
  const auto applied = Select(log, "fault", "apply");
  ASSERT_EQ(applied.size(), 1u);
  EXPECT_EQ(applied[0]["node"], 2);
}

// The other EPOS2 faults pick their node the same way (ForFaultNodes): an SDO abort armed for
// node 1 only leaves node 2 answering; sdo-silence on node 2 leaves node 1 answering; an EMCY for
// node 2 comes from node 2 alone; a can-latency without node= delays both.
TEST(RigEmulatorTest, TheDrivesFaultsActOnTheirNodeOrOnEveryNode) {
  RigEmulatorOptions options;
  options.faults.push_back(ParseEmulatorFault("sdo-abort@0:0x1018.04:node=1"));
  options.faults.push_back(ParseEmulatorFault("sdo-silence@0:node=2"));
  options.faults.push_back(ParseEmulatorFault("emcy@0:0x2310:node=2"));
  options.faults.push_back(ParseEmulatorFault("can-latency@0:50"));
  Rig rig(options, ArmRig());
  rig.master().AddNode(1, Clock::duration::zero());
  rig.master().AddNode(2, Clock::duration::zero());
  rig.Idle(milliseconds(100));
  try {
    rig.master().ReadSdo(1, {0x1018, 0x04}, false);
    FAIL() << "node 1's 0x1018:04 was not aborted";
  } catch (const hardware::canopen::SdoError& e) {
    EXPECT_NE(std::string(e.what()).find("0x08000020"), std::string::npos) << e.what();
  }
  const Clock::time_point asked = Clock::now();
  EXPECT_EQ(rig.master().ReadSdoString(1, {0x1008, 0x00}), "EPOS2 70/10");
  EXPECT_GE(Clock::now() - asked, milliseconds(50));                 // the latency on node 1 too
  EXPECT_ANY_THROW(rig.master().ReadSdo(2, {0x1018, 0x04}, false));  // silent: a timeout
  EXPECT_EQ(rig.master().node_status(1).emcy_count, 0u);
  EXPECT_GE(rig.master().node_status(2).emcy_count, 1u);
  EXPECT_EQ(rig.master().node_status(2).last_emcy.error_code, 0x2310);
  const auto log = rig.Log();
  const auto emcy = Select(log, "epos2", "emcy");
  ASSERT_FALSE(emcy.empty());
  for (const auto& l : emcy) EXPECT_EQ(l["node"], 2);
  const auto knobs = Select(log, "epos2", "knob");
  int latency_knobs = 0;
  for (const auto& l : knobs) latency_knobs += l["detail"] == "response latency [us]" ? 1 : 0;
  EXPECT_EQ(latency_knobs, 2);
}

// A fault for a node the bus does not have is refused before anything starts, naming the ids.
TEST(RigEmulatorTest, AFaultForANodeNotOnTheBusIsRefusedNamingItsNodes) {
  hardware::can::VirtualCanBus bus;
  EmulatorEventLog log(nullptr, Clock::now());
  RigEmulatorOptions options;
  options.faults.push_back(ParseEmulatorFault("heartbeat-stop@4:node=3"));
  try {
    RigEmulator e(options, ArmRig(), bus.Connect("epos2"), log);
    FAIL() << "accepted";
  } catch (const study::UsageError& e) {
    EXPECT_STREQ(e.what(),
                 "--fault 'heartbeat-stop@4:node=3': node 3 is not on the emulated bus; its "
                 "node ids: 1, 2");
  }
  try {
    RigEmulator e(options, WristEmulatedRig({}), bus.Connect("epos2"),
                  log);  // the wrist: node 1 only
    FAIL() << "accepted";
  } catch (const study::UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("its node ids: 1"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace forcesync::emulation
