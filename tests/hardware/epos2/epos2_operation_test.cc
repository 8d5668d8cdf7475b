// The drive's start-up steps as Epos2Operations stepped by the caller's own loop — the way a rig
// keeps its stop request and its other devices in hand while the drive starts — against the
// EPOS2 node emulator on a VirtualCanBus (its own thread).

#include "hardware/epos2/epos2_operation.h"

#include <gtest/gtest.h>
#include <poll.h>

#include <algorithm>
#include <memory>
#include <thread>

#include "emulation/devices/epos2_node_emulator.h"
#include "emulation/devices/ideal_joint_physics.h"
#include "hardware/can/virtual_can_bus.h"
#include "hardware/canopen/canopen_master.h"
#include "hardware/epos2/epos2_drive.h"

namespace forcesync::hardware::epos2 {
namespace {

using emulation::devices::Epos2NodeEmulator;
using emulation::devices::IdealJointPhysics;
using Clock = std::chrono::steady_clock;
using Kind = Epos2Operation::Kind;
using Status = Epos2Operation::Status;
using std::chrono::milliseconds;

class OperationOnEmulator : public ::testing::Test {
 protected:
  void StartEmulator() {
    emulator_ = std::make_unique<Epos2NodeEmulator>(
        *drive_end_, emulation::devices::Epos2EmulatorConfig{.node_id = 1, .units = Units()},
        physics_);
    thread_ = std::jthread([this](std::stop_token st) { emulator_->Run(st); });
  }
  static Epos2UnitConfig Units() {
    return {.encoder_lines_per_revolution = 500,
            .gear_ratio = 100,
            .invert_direction = false,
            .torque_constant_nm_per_a = 0.05,
            .gear_efficiency = 1.0};
  }
  static Epos2Config Config() {
    Epos2Config c;
    c.node_id = 1;
    c.mode = Epos2Mode::kPosition;
    c.units = Units();
    c.continuous_current_limit_a = 2.0;
    c.output_current_limit_a = 4.0;
    c.max_velocity_rad_s = 5.0;
    c.drive_heartbeat_timeout = milliseconds(500);
    c.master_heartbeat_timeout = milliseconds(500);
    c.state_transition_timeout = milliseconds(2000);
    c.boot_timeout = milliseconds(300);
    return c;
  }
  Epos2Drive& Drive(const Epos2Config& c = Config()) {
    drive_ = std::make_unique<Epos2Drive>(master_, c);
    return *drive_;
  }
  // The caller's loop: wait on the bus for at most 10 ms (or the operation's own time), poll,
  // step; `keep_going` may end it early, as a stop request would. The operation's status then.
  Status Run(
      Epos2Operation& op, const std::function<bool()>& keep_going = [] { return true; }) {
    op.Begin(Clock::now());
    while (op.Step(Clock::now()) == Status::kInProgress && keep_going()) {
      const Clock::time_point until =
          std::min({master_.NextDeadline(), op.wake_at(), Clock::now() + milliseconds(10)});
      const auto left = std::max<Clock::duration>(Clock::duration::zero(), until - Clock::now());
      const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(left).count();
      timespec ts{static_cast<time_t>(ns / 1000000000), static_cast<long>(ns % 1000000000)};
      pollfd p{master_end_->fd(), POLLIN, 0};
      ::ppoll(&p, 1, &ts, nullptr);
      master_.Poll(Clock::now());
    }
    return op.status();
  }

  can::VirtualCanBus bus_;
  std::unique_ptr<can::CanTransport> master_end_ = bus_.Connect("master");
  std::unique_ptr<can::CanTransport> drive_end_ = bus_.Connect("epos2");
  IdealJointPhysics physics_{{.time_constant_s = 0.005,
                              .inertia_kg_m2 = 0.01,
                              .torque_per_amp_nm = 5.0,
                              .initial_position_rad = 0.2}};
  canopen::CanOpenMaster master_{*master_end_,
                                 {.node_id = 0x7F, .heartbeat_period = milliseconds(10)}};
  std::unique_ptr<Epos2Drive> drive_;
  std::unique_ptr<Epos2NodeEmulator> emulator_;
  std::jthread thread_;
};

TEST_F(OperationOnEmulator, EveryStartUpStepRunsInTheCallersLoop) {
  StartEmulator();
  Epos2Drive& drive = Drive();
  for (Kind k : {Kind::kBootWait, Kind::kConfiguration, Kind::kPdoMapping, Kind::kOperational,
                 Kind::kEnable}) {
    SCOPED_TRACE(std::string(Epos2Operation::KindName(k)));
    Epos2Operation op(drive, k);
    ASSERT_EQ(Run(op), Status::kDone) << op.error();
    EXPECT_EQ(op.wake_at(), Clock::time_point::max());
  }
  EXPECT_EQ(emulator_->Snapshot().state, Cia402State::kOperationEnabled);
  EXPECT_NEAR(drive.feedback().position_rad, 0.2, 1e-3);  // enabled holding where it was
  Epos2Operation disable(drive, Kind::kDisable);
  ASSERT_EQ(Run(disable), Status::kDone) << disable.error();
  EXPECT_EQ(emulator_->Snapshot().state, Cia402State::kSwitchOnDisabled);
}

TEST_F(OperationOnEmulator, AnOperationLeftMidwayLeavesTheDriveToTheNextOne) {
  StartEmulator();
  Epos2Drive& drive = Drive();
  Epos2Operation boot(drive, Kind::kBootWait);
  ASSERT_EQ(Run(boot), Status::kDone);
  // The configuration left after a few of its transfers, one of them perhaps in flight.
  Epos2Operation left(drive, Kind::kConfiguration);
  int steps = 0;
  EXPECT_EQ(Run(left, [&] { return ++steps < 10; }), Status::kInProgress);
  // The next start begins afresh and completes.
  for (Kind k : {Kind::kBootWait, Kind::kConfiguration, Kind::kPdoMapping}) {
    Epos2Operation op(drive, k);
    ASSERT_EQ(Run(op), Status::kDone) << op.error();
  }
}

TEST_F(OperationOnEmulator, FailuresSayWhatTheBlockingCallsSay) {
  // No drive on the bus: the boot wait ends at boot_timeout.
  Epos2Drive& drive = Drive();
  Epos2Operation boot(drive, Kind::kBootWait);
  ASSERT_EQ(Run(boot), Status::kFailed);
  EXPECT_EQ(boot.error(),
            "EPOS2 node 1: no boot-up message within 300 ms after NMT reset communication (check "
            "power, wiring, bitrate and node id)");
  // A current limit the EPOS2 70/10 refuses: the SDO abort, named, with its code.
  StartEmulator();
  Epos2Config c = Config();
  c.continuous_current_limit_a = 12.0;
  c.output_current_limit_a = 20.0;
  c.state_transition_timeout = milliseconds(200);  // for the enable below, which cannot succeed
  drive_.reset();
  Epos2Drive& strong = Drive(c);
  Epos2Operation up(strong, Kind::kBootWait);
  ASSERT_EQ(Run(up), Status::kDone);
  Epos2Operation config(strong, Kind::kConfiguration);
  ASSERT_EQ(Run(config), Status::kFailed);
  EXPECT_EQ(config.sdo_abort_code(), 0x06090031u);
  EXPECT_NE(config.error().find("EPOS2 node 1: SDO download to node 1, object 0x6410:01: aborted "
                                "by the server with 0x06090031"),
            std::string::npos)
      << config.error();
  EXPECT_NE(config.error().find("(start-up step: motor data: continuous current limit [mA])"),
            std::string::npos)
      << config.error();
  // Enabling a drive that is not operational: no TPDO ever comes.
  Epos2Operation enable(strong, Kind::kEnable);
  ASSERT_EQ(Run(enable), Status::kFailed);
  EXPECT_NE(enable.error().find("waiting for the first TPDO1 and TPDO2"), std::string::npos)
      << enable.error();
}

}  // namespace
}  // namespace forcesync::hardware::epos2
