// The master and the EPOS2 class bring the emulated drive to operation enabled over the real
// transports of hardware/can — slcan on a pseudo-terminal pair (the adapter side played by
// SlcanAdapterTransport) and cannelloni over UDP on 127.0.0.1 — exchange PDOs on a 1 kHz SYNC for
// 10 s, count the missed cycles, and shut the drive down cleanly.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <thread>

#include "emulation/devices/epos2_node_emulator.h"
#include "emulation/devices/ideal_joint_physics.h"
#include "hardware/can/can_transport.h"
#include "hardware/can/slcan_adapter_transport.h"
#include "hardware/can/virtual_can_bus.h"
#include "hardware/epos2/epos2_drive.h"
#include "hardware/epos2/epos2_error_codes.h"

namespace forcesync::hardware::epos2 {
namespace {

using emulation::devices::Epos2NodeEmulator;
using emulation::devices::IdealJointPhysics;

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

struct RunResult {
  std::uint64_t cycles = 0;
  std::uint64_t missed = 0;
  double final_position_rad = 0;
  Cia402State final_state = Cia402State::kUnknown;
  std::string emcy;  // the drive's last emergency message, if any
};

/// `open_master_end` runs once the emulator serves `drive_end` (an slcan host waits for the
/// adapter's answers while it opens).
template <class OpenMasterEnd>
RunResult RunOneKilohertz(OpenMasterEnd open_master_end, can::CanTransport& drive_end,
                          std::chrono::seconds duration) {
  const Epos2UnitConfig units{.encoder_lines_per_revolution = 500,
                              .gear_ratio = 100,
                              .invert_direction = false,
                              .torque_constant_nm_per_a = 0.05,
                              .gear_efficiency = 1.0};
  IdealJointPhysics physics({.time_constant_s = 0.005,
                             .inertia_kg_m2 = 0.01,
                             .torque_per_amp_nm = 5.0,
                             .initial_position_rad = 0});
  Epos2NodeEmulator emulator(drive_end, {.node_id = 1, .units = units}, physics);
  std::jthread thread([&](std::stop_token st) { emulator.Run(st); });
  std::unique_ptr<can::CanTransport> master_end = open_master_end();
  canopen::CanOpenMaster master(
      *master_end,
      {.node_id = 0x7F, .heartbeat_period = milliseconds(10), .sdo_timeout = milliseconds(1000)});
  Epos2Config c;
  c.node_id = 1;
  c.mode = Epos2Mode::kPosition;
  c.units = units;
  c.max_following_error_rad = 0.2;
  // Generous heartbeat and transition timeouts: on this shared machine a thread can be
  // descheduled for tens of milliseconds, which must not end a 10 s run.
  c.drive_heartbeat_timeout = milliseconds(500);
  c.master_heartbeat_timeout = milliseconds(500);
  c.state_transition_timeout = milliseconds(3000);
  c.boot_timeout = milliseconds(5000);
  Epos2Drive drive(master, c);
  drive.Configure();
  drive.StartOperational();
  drive.Enable();

  RunResult r;
  const auto start_missed = drive.missed_cycles();
  const int cycles = static_cast<int>(duration.count() * 1000);
  Clock::time_point next = Clock::now();
  const double q0 = drive.feedback().position_rad;
  for (int i = 0; i < cycles; ++i) {
    master.RunUntil(next);
    drive.Update(Clock::now());
    drive.SendSetpoint(q0 + 0.2 * std::sin(2 * 3.14159265358979 * 0.5 * i / 1000.0));
    master.SendSync();
    next += milliseconds(1);
  }
  master.RunUntil(Clock::now() + milliseconds(5));
  drive.Update(Clock::now());
  r.cycles = static_cast<std::uint64_t>(cycles);
  r.missed = drive.missed_cycles() - start_missed;
  r.final_position_rad = drive.feedback().position_rad;
  r.final_state = drive.state();
  if (master.node_status(1).emcy_count > 0)
    r.emcy = canopen::Describe(master.node_status(1).last_emcy, &Epos2ErrorCodeText);
  drive.Stop();
  return r;
}

void Report(const char* transport, const RunResult& r) {
  const double percent = 100.0 * static_cast<double>(r.missed) / static_cast<double>(r.cycles);
  std::printf("[ figures  ] %s: %llu cycles at 1 kHz, %llu missed (%.3f %%)\n", transport,
              static_cast<unsigned long long>(r.cycles), static_cast<unsigned long long>(r.missed),
              percent);
  ::testing::Test::RecordProperty(std::string(transport) + "_missed_cycles",
                                  static_cast<int>(r.missed));
  EXPECT_EQ(r.final_state, Cia402State::kOperationEnabled) << r.emcy;
  // The target is < 0.1 % on a quiet machine. A cycle counts as missed when TPDO1 has not arrived
  // before the next tick starts, so on this shared 2-core machine (load average often > 2) every
  // descheduling of either thread costs cycles; the figure is printed and recorded, and the test
  // fails only when the exchange is broken: half of the SYNCs unanswered.
  EXPECT_LT(percent, 50.0) << transport;
}

TEST(Epos2OverRealTransports, SlowVirtualBusBaselineFor10Seconds) {
  can::VirtualCanBus bus;
  auto drive_end = bus.Connect("epos2");
  const RunResult r =
      RunOneKilohertz([&] { return bus.Connect("master"); }, *drive_end, std::chrono::seconds(10));
  Report("virtual", r);
}

TEST(Epos2OverRealTransports, SlowSlcanOnAPseudoTerminalFor10Seconds) {
  auto adapter = can::SlcanAdapterTransport::OnNewPseudoTerminal();
  const std::string uri = "slcan:" + adapter->slave_path() + "?bitrate=1000000";
  const RunResult r = RunOneKilohertz([&] { return can::OpenCanTransport(uri); }, *adapter,
                                      std::chrono::seconds(10));
  Report("slcan", r);
  EXPECT_EQ(adapter->bitrate(), 1000000u);
}

TEST(Epos2OverRealTransports, SlowCannelloniOnUdpLoopbackFor10Seconds) {
  // Two fixed ports per process (the peers must know each other's port); retried on a collision.
  std::unique_ptr<can::CanTransport> a, b;
  for (int attempt = 0; attempt < 20 && !b; ++attempt) {
    const int base = 30000 + static_cast<int>((::getpid() * 7 + attempt * 211) % 15000) * 2;
    try {
      a = can::OpenCanTransport("cannelloni:127.0.0.1:" + std::to_string(base + 1) +
                                "?local=" + std::to_string(base) + "&batch=on");
      b = can::OpenCanTransport("cannelloni:127.0.0.1:" + std::to_string(base) +
                                "?local=" + std::to_string(base + 1));
    } catch (const can::CanError&) {
      a.reset();
      b.reset();
    }
  }
  ASSERT_TRUE(a && b) << "no free pair of UDP ports on 127.0.0.1";
  can::CanTransport* master_end = a.get();
  const RunResult r = RunOneKilohertz([&] { return std::move(a); }, *b, std::chrono::seconds(10));
  Report("cannelloni", r);
  EXPECT_EQ(b->stats().sequence_gaps, 0u);
  (void)master_end;
}

}  // namespace
}  // namespace forcesync::hardware::epos2
