// The EPOS2 drive class and the CANopen master against the EPOS2 node emulator on a VirtualCanBus
// (the emulator in a thread of its own, as a drive is a device of its own): boot, SDO
// configuration with read-back, PDO remapping, the 402 enable sequence, SYNC with PDO exchange in
// each mode, each fault knob and the master's reaction, and an allocation-free tick loop.

#include "hardware/epos2/epos2_drive.h"

#include <gtest/gtest.h>

#include <cmath>
#include <mutex>
#include <thread>

#include "emulation/devices/epos2_node_emulator.h"
#include "emulation/devices/ideal_joint_physics.h"
#include "hardware/can/virtual_can_bus.h"
#include "hardware/canopen/sdo_abort_code.h"
#include "hardware/epos2/epos2_error_codes.h"
#include "hardware/epos2/epos2_objects.h"
#include "tests/support/counting_allocator.h"

namespace forcesync::hardware::epos2 {
namespace {

using emulation::devices::DriveDemand;
using emulation::devices::Epos2EmulatorConfig;
using emulation::devices::Epos2EmulatorEvent;
using emulation::devices::Epos2NodeEmulator;
using emulation::devices::IdealJointPhysics;

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

Epos2UnitConfig WristUnits() {
  return {.encoder_lines_per_revolution = 500,
          .gear_ratio = 100,
          .invert_direction = false,
          .torque_constant_nm_per_a = 0.05,
          .gear_efficiency = 1.0};
}

class DriveOnEmulator : public ::testing::Test {
 protected:
  explicit DriveOnEmulator(bool with_log = true) : with_log_(with_log) {}

  void StartEmulator() {
    Epos2EmulatorConfig ec;
    ec.node_id = 1;
    ec.units = WristUnits();
    Epos2NodeEmulator::Log log;
    if (with_log_)
      log = [this](const Epos2EmulatorEvent& e) {
        std::lock_guard lock(log_mutex_);
        log_.push_back(e);
      };
    emulator_ = std::make_unique<Epos2NodeEmulator>(*drive_end_, ec, physics_, log);
    thread_ = std::jthread([this](std::stop_token st) { emulator_->Run(st); });
  }

  Epos2Config Config(Epos2Mode mode) {
    Epos2Config c;
    c.node_id = 1;
    c.mode = mode;
    c.units = WristUnits();
    c.continuous_current_limit_a = 2.0;
    c.output_current_limit_a = 4.0;
    c.max_following_error_rad = 0.05;  // 1592 qc
    c.max_velocity_rad_s = 5.0;
    c.profile_velocity_rad_s = 2.0;
    c.profile_acceleration_rad_s2 = 20.0;
    c.profile_deceleration_rad_s2 = 20.0;
    c.quick_stop_deceleration_rad_s2 = 50.0;
    // Heartbeat timeouts far above the 10 ms periods: this machine is shared, and a thread can
    // be descheduled for tens of milliseconds; the heartbeat tests below wait out these times.
    c.drive_heartbeat_timeout = milliseconds(200);
    c.master_heartbeat_timeout = milliseconds(200);
    c.state_transition_timeout = milliseconds(2000);
    return c;
  }

  void MakeDrive(const Epos2Config& c) { drive_ = std::make_unique<Epos2Drive>(master_, c); }

  void BringUp(Epos2Mode mode) {
    StartEmulator();
    MakeDrive(Config(mode));
    drive_->Configure();
    drive_->StartOperational();
    drive_->Enable();
  }

  /// n ticks of a 1 ms loop: drain, update, setpoint, SYNC.
  template <class Setpoint>
  void Ticks(int n, Setpoint setpoint) {
    Clock::time_point next = Clock::now();
    for (int i = 0; i < n; ++i) {
      master_.RunUntil(next);
      drive_->Update(Clock::now());
      drive_->SendSetpoint(setpoint(i));
      master_.SendSync();
      next += milliseconds(1);
    }
    master_.RunUntil(Clock::now() + milliseconds(3));
    drive_->Update(Clock::now());
  }

  bool Logged(std::string_view kind, std::uint32_t code = 0) {
    std::lock_guard lock(log_mutex_);
    for (const auto& e : log_)
      if (e.kind == kind && (code == 0 || e.code == code)) return true;
    return false;
  }

  std::vector<std::int64_t> ControlwordsWritten() {
    std::lock_guard lock(log_mutex_);
    std::vector<std::int64_t> out;
    for (const auto& e : log_)
      if (e.kind == "402-state") out.push_back(e.value);
    return out;
  }

  bool WaitForEvent(canopen::MasterEventKind kind, canopen::MasterEvent* out,
                    milliseconds timeout) {
    bool found = false;
    master_.RunUntil(
        [&] {
          canopen::MasterEvent e;
          while (master_.PopEvent(&e))
            if (e.kind == kind) {
              *out = e;
              found = true;
            }
          return found;
        },
        Clock::now() + timeout);
    return found;
  }

  bool with_log_;
  can::VirtualCanBus bus_;
  std::unique_ptr<can::CanTransport> master_end_ = bus_.Connect("master");
  std::unique_ptr<can::CanTransport> drive_end_ = bus_.Connect("epos2");
  IdealJointPhysics physics_{{.time_constant_s = 0.005,
                              .inertia_kg_m2 = 0.01,
                              .torque_per_amp_nm = 0.05 * 100,
                              .initial_position_rad = 0.3}};
  canopen::CanOpenMaster master_{*master_end_,
                                 {.node_id = 0x7F, .heartbeat_period = milliseconds(10)}};
  std::mutex log_mutex_;
  std::vector<Epos2EmulatorEvent> log_;
  std::unique_ptr<Epos2NodeEmulator> emulator_;
  std::unique_ptr<Epos2Drive> drive_;
  std::jthread thread_;  // last: joined before the emulator goes
};

TEST_F(DriveOnEmulator, ConfigureWritesAndReadsBackEveryObjectAndRemapsThePdos) {
  StartEmulator();
  MakeDrive(Config(Epos2Mode::kCurrent));
  drive_->Configure();
  using namespace object;
  EXPECT_EQ(emulator_->ObjectValue(kModesOfOperation), -3);
  EXPECT_EQ(emulator_->ObjectValue(kContinuousCurrentLimit), 2000);
  EXPECT_EQ(emulator_->ObjectValue(kOutputCurrentLimit), 4000);
  EXPECT_EQ(emulator_->ObjectValue(kMaxFollowingError), 1592);   // 0.05 rad · 31831 qc/rad
  EXPECT_EQ(emulator_->ObjectValue(kMaxProfileVelocity), 4775);  // 5 rad/s · 954.93 rpm/(rad/s)
  EXPECT_EQ(emulator_->ObjectValue(kProducerHeartbeatTime), 10);
  EXPECT_EQ(emulator_->ObjectValue(kConsumerHeartbeatTime), 0x007F00C8);  // 200 ms
  EXPECT_EQ(emulator_->ObjectValue({0x1600, 0}), 1);
  EXPECT_EQ(emulator_->ObjectValue({0x1600, 1}), 0x20300010);
  EXPECT_EQ(emulator_->ObjectValue({0x1A00, 1}), 0x60640020);
  EXPECT_EQ(emulator_->ObjectValue({0x1A01, 2}), 0x60780010);
  EXPECT_EQ(emulator_->ObjectValue({0x1801, 1}), 0x40000281);
  EXPECT_EQ(emulator_->ObjectValue({0x1802, 1}) & 0x80000000, 0x80000000);  // TPDO3 off
  EXPECT_TRUE(Logged("boot-up"));
  EXPECT_TRUE(Logged("sdo-download"));
  EXPECT_EQ(master_.node_status(1).boot_ups, 2u);  // power-on and reset communication
}

TEST_F(DriveOnEmulator, CurrentModeEnableSequenceAndPdoExchange) {
  BringUp(Epos2Mode::kCurrent);
  EXPECT_EQ(drive_->state(), Cia402State::kOperationEnabled);
  // shutdown → ready to switch on, switch on → switched on, enable operation → enabled
  const auto states = ControlwordsWritten();
  const std::vector<std::int64_t> expected = {static_cast<int>(Cia402State::kSwitchOnDisabled),
                                              static_cast<int>(Cia402State::kReadyToSwitchOn),
                                              static_cast<int>(Cia402State::kSwitchedOn),
                                              static_cast<int>(Cia402State::kOperationEnabled)};
  EXPECT_EQ(states, expected);
  const double q0 = drive_->feedback().position_rad;
  // 0.1 N m on 0.01 kg m²: α = 10 rad/s², so after 0.2 s ω ≈ 2 rad/s and Δq ≈ 0.2 rad.
  Ticks(200, [](int) { return 0.1; });
  const Epos2Feedback& f = drive_->feedback();
  EXPECT_EQ(f.state, Cia402State::kOperationEnabled);
  EXPECT_NEAR(f.current_a, 0.1 / 5.0, 0.0011);  // mA resolution
  EXPECT_NEAR(f.torque_nm, 0.1, 0.006);
  EXPECT_GT(f.velocity_rad_s, 1.5);
  EXPECT_GT(f.position_rad - q0, 0.12);
  EXPECT_GE(f.motion_count, 150u);
  // Derived tolerance: the emulator thread answers each SYNC within the 1 ms tick unless this
  // shared machine deschedules it; half the cycles missed would mean the exchange is broken.
  EXPECT_LT(drive_->missed_cycles(), 100u);
  drive_->Disable();
  EXPECT_EQ(emulator_->Snapshot().state, Cia402State::kSwitchOnDisabled);
}

TEST_F(DriveOnEmulator, PositionModeEnablesWithoutAJumpAndFollowsSetpoints) {
  BringUp(Epos2Mode::kPosition);
  EXPECT_NEAR(drive_->feedback().position_rad, 0.3, 1e-3);  // held where it stood
  Ticks(300, [](int i) { return 0.3 + 0.2 * std::min(1.0, i / 200.0); });
  EXPECT_NEAR(drive_->feedback().position_rad, 0.5, 0.01);
  EXPECT_EQ(drive_->state(), Cia402State::kOperationEnabled);
}

TEST_F(DriveOnEmulator, PositionStepBeyondTheFollowingErrorWindowFaults) {
  BringUp(Epos2Mode::kPosition);
  canopen::MasterEvent e;
  Ticks(20, [](int) { return 1.3; });  // 1 rad step, window 0.05 rad
  ASSERT_TRUE(WaitForEvent(canopen::MasterEventKind::kEmcy, &e, milliseconds(500)));
  EXPECT_EQ(e.emcy.error_code, epos2_error::kFollowingError);
  Ticks(10, [](int) { return 1.3; });
  // The fault reaction brakes on the quick stop ramp (0x6085) before the fault state.
  EXPECT_TRUE(drive_->state() == Cia402State::kFaultReactionActive ||
              drive_->state() == Cia402State::kFault)
      << Cia402StateName(drive_->state());
  EXPECT_NE(emulator_->Snapshot().demand.kind, DriveDemand::Kind::kPosition);
}

TEST_F(DriveOnEmulator, VelocityModeAndQuickStop) {
  BringUp(Epos2Mode::kVelocity);
  Ticks(100, [](int) { return 2.0; });
  EXPECT_NEAR(drive_->feedback().velocity_rad_s, 2.0, 0.02);  // 1 rpm = 1.05e-3 rad/s
  drive_->RequestQuickStop(Clock::now());
  Ticks(100, [](int) { return 2.0; });  // setpoints after a quick stop have no effect
  // 2 rad/s at 50 rad/s²: stopped after 40 ms, then "switch on disabled".
  EXPECT_EQ(drive_->transition().status, Epos2Transition::Status::kSucceeded);
  EXPECT_EQ(emulator_->Snapshot().state, Cia402State::kSwitchOnDisabled);
  EXPECT_NEAR(emulator_->Snapshot().measurement.velocity_rad_s, 0.0, 1e-9);
}

TEST_F(DriveOnEmulator, ProfilePositionMove) {
  BringUp(Epos2Mode::kProfilePosition);
  ASSERT_TRUE(drive_->StartProfileMove(0.8, Clock::now()));
  // 0.5 rad at 2 rad/s with 20 rad/s²: 0.35 s; allow 1 s.
  Clock::time_point next = Clock::now();
  for (int i = 0; i < 1000 && !drive_->profile_target_reached(); ++i) {
    master_.RunUntil(next);
    drive_->Update(Clock::now());
    master_.SendSync();
    next += milliseconds(1);
  }
  EXPECT_TRUE(drive_->profile_target_reached());
  EXPECT_TRUE(Logged("profile-target"));
  Ticks(20, [](int) { return 0.8; });
  EXPECT_NEAR(drive_->feedback().position_rad, 0.8, 0.005);
}

TEST_F(DriveOnEmulator, DriveFaultsByItselfWhenTheMastersHeartbeatStops) {
  BringUp(Epos2Mode::kCurrent);
  Ticks(20, [](int) { return 0.0; });
  // The master's process hangs: no Poll(), so no heartbeat, for well over 0x1016's 200 ms.
  std::this_thread::sleep_for(milliseconds(600));
  const auto snap = emulator_->Snapshot();
  EXPECT_EQ(snap.state, Cia402State::kFault);
  EXPECT_TRUE(snap.master_heartbeat_lost);
  EXPECT_EQ(snap.last_error_code, epos2_error::kCanLifeGuard);
  EXPECT_EQ(snap.demand.kind, DriveDemand::Kind::kPowerOff);
  EXPECT_TRUE(Logged("master-heartbeat-lost"));
  canopen::MasterEvent e;
  ASSERT_TRUE(WaitForEvent(canopen::MasterEventKind::kEmcy, &e, milliseconds(200)));
  EXPECT_EQ(e.emcy.error_code, 0x8130);
  EXPECT_NE(canopen::Describe(e.emcy, &Epos2ErrorCodeText).find("CAN Life Guard Error"),
            std::string::npos);
  // The master is back: reset the fault (rising edge of bit 7) and enable again.
  drive_->ResetFault();
  EXPECT_TRUE(Logged("fault-reset"));
  drive_->Enable();
  EXPECT_EQ(drive_->state(), Cia402State::kOperationEnabled);
}

TEST_F(DriveOnEmulator, MasterReportsTheDrivesHeartbeatLossOnce) {
  BringUp(Epos2Mode::kCurrent);
  const Clock::time_point stop = Clock::now();
  emulator_->StopHeartbeat(stop);
  canopen::MasterEvent e;
  ASSERT_TRUE(WaitForEvent(canopen::MasterEventKind::kHeartbeatLost, &e, milliseconds(3000)));
  EXPECT_EQ(e.node, 1);
  // Lost at the last heartbeat received + 200 ms: the last one left at most one period (10 ms)
  // before the stop; its delivery may be late on a loaded machine (upper bound generous).
  EXPECT_GE(e.time, stop + milliseconds(185));
  EXPECT_LE(e.time, stop + milliseconds(1200));
  EXPECT_TRUE(master_.node_status(1).heartbeat_lost);
  EXPECT_FALSE(WaitForEvent(canopen::MasterEventKind::kHeartbeatLost, &e, milliseconds(300)));
  emulator_->ResumeHeartbeat();
  ASSERT_TRUE(WaitForEvent(canopen::MasterEventKind::kHeartbeatResumed, &e, milliseconds(1000)));
}

TEST_F(DriveOnEmulator, InjectedEmcyFaultReachesTheMasterAndBlocksEnable) {
  BringUp(Epos2Mode::kCurrent);
  emulator_->InjectFault(epos2_error::kOverCurrent, Clock::now() + milliseconds(20));
  canopen::MasterEvent e;
  bool seen = false;
  Clock::time_point next = Clock::now();
  for (int i = 0; i < 500 && !seen; ++i) {
    master_.RunUntil(next);
    while (master_.PopEvent(&e))
      if (e.kind == canopen::MasterEventKind::kEmcy) seen = true;
    drive_->Update(Clock::now());
    drive_->SendSetpoint(0.0);
    master_.SendSync();
    next += milliseconds(1);
  }
  ASSERT_TRUE(seen);
  EXPECT_EQ(e.emcy.error_code, 0x2310);
  EXPECT_EQ(e.emcy.error_register & 0x03, 0x03);  // generic + current
  Ticks(60, [](int) { return 0.0; });
  EXPECT_EQ(drive_->state(), Cia402State::kFault);
  try {
    drive_->Enable();
    ADD_FAILURE() << "no Epos2Error";
  } catch (const Epos2Error& err) {
    const std::string what = err.what();
    EXPECT_NE(
        what.find("EPOS2 node 1: enable (402 operation enabled) failed: the drive is in fault"),
        std::string::npos)
        << what;
    EXPECT_NE(what.find("Over Current Error"), std::string::npos) << what;
  }
  drive_->ResetFault();
  drive_->Enable();
  EXPECT_EQ(drive_->state(), Cia402State::kOperationEnabled);
}

TEST_F(DriveOnEmulator, SdoAbortDuringStartupNamesTheObject) {
  StartEmulator();
  Epos2Config c = Config(Epos2Mode::kCurrent);
  c.continuous_current_limit_a = 12.0;  // the EPOS2 70/10 takes at most 10 A continuous
  c.output_current_limit_a = 20.0;
  MakeDrive(c);
  try {
    drive_->Configure();
    ADD_FAILURE() << "no Epos2Error";
  } catch (const Epos2Error& e) {
    EXPECT_EQ(e.sdo_abort_code, canopen::sdo_abort::kValueTooHigh);
    const std::string what = e.what();
    EXPECT_NE(what.find("node 1, object 0x6410:01"), std::string::npos) << what;
    EXPECT_NE(what.find("continuous current limit"), std::string::npos) << what;
  }
  EXPECT_TRUE(Logged("sdo-abort", canopen::sdo_abort::kValueTooHigh));
}

TEST_F(DriveOnEmulator, SdoSilenceEndsInATimeoutThatNamesTheObject) {
  StartEmulator();
  emulator_->SetSdoSilent(true);
  MakeDrive(Config(Epos2Mode::kCurrent));
  try {
    drive_->Configure();
    ADD_FAILURE() << "no Epos2Error";
  } catch (const Epos2Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("SDO upload of node 1, object 0x1000:00: timed out"), std::string::npos)
        << what;
  }
  EXPECT_TRUE(Logged("sdo-ignored"));
}

TEST_F(DriveOnEmulator, EncoderResolutionMismatchIsRefused) {
  StartEmulator();
  Epos2Config c = Config(Epos2Mode::kCurrent);
  c.units.encoder_lines_per_revolution = 512;
  MakeDrive(c);
  try {
    drive_->Configure();
    ADD_FAILURE() << "no Epos2Error";
  } catch (const Epos2Error& e) {
    EXPECT_NE(std::string(e.what()).find("encoder resolution (0x2210:01) is 500 lines"),
              std::string::npos)
        << e.what();
  }
}

TEST_F(DriveOnEmulator, PdoRulesOfCiA301AndTheEpos2WrongNmtState) {
  StartEmulator();
  MakeDrive(Config(Epos2Mode::kCurrent));
  drive_->Configure();
  // TPDO1 is valid: its mapping cannot change (CiA 301).
  try {
    master_.WriteSdo(1, {0x1A00, 0}, 0, 1);
    ADD_FAILURE() << "no SdoError";
  } catch (const canopen::SdoError& e) {
    EXPECT_EQ(e.abort_code, canopen::sdo_abort::kUnsupportedAccess);
  }
  // Mapping an object that cannot be mapped, into a disabled PDO.
  master_.WriteSdo(1, {0x1802, 1}, 0x80000381, 4);
  master_.WriteSdo(1, {0x1A02, 0}, 0, 1);
  try {
    master_.WriteSdo(1, {0x1A02, 1}, 0x60650020, 4);  // max following error: not mappable
    ADD_FAILURE() << "no SdoError";
  } catch (const canopen::SdoError& e) {
    EXPECT_EQ(e.abort_code, canopen::sdo_abort::kObjectNotMappable);
  }
  drive_->StartOperational();
  try {
    master_.WriteSdo(1, {0x1801, 2}, 1, 1);
    ADD_FAILURE() << "no SdoError";
  } catch (const canopen::SdoError& e) {
    EXPECT_EQ(e.abort_code, canopen::sdo_abort::kEpos2WrongNmtState);
    EXPECT_NE(std::string(e.what()).find("EPOS2: device is in wrong NMT state"), std::string::npos);
  }
  EXPECT_EQ(master_.ReadSdoString(1, object::kDeviceName), "EPOS2 70/10");  // segmented upload
}

TEST_F(DriveOnEmulator, ResponseLatencyKnobDelaysButKeepsTheExchange) {
  BringUp(Epos2Mode::kVelocity);
  emulator_->SetResponseLatency(std::chrono::microseconds(400));
  const auto before = drive_->feedback().motion_count;
  const auto t0 = Clock::now();
  EXPECT_EQ(master_.ReadSdo(1, object::kStatusword, false) & 0x6F, 0x27);
  EXPECT_GE(Clock::now() - t0, std::chrono::microseconds(400));
  Ticks(100, [](int) { return 1.0; });
  EXPECT_GT(drive_->feedback().motion_count, before + 50);
  EXPECT_NEAR(drive_->feedback().velocity_rad_s, 1.0, 0.02);
}

TEST_F(DriveOnEmulator, StopSwitchesOffAndLeavesOperational) {
  BringUp(Epos2Mode::kCurrent);
  drive_->Stop();
  master_.RunUntil(
      [&] { return master_.node_status(1).nmt_state == canopen::NmtState::kPreOperational; },
      Clock::now() + milliseconds(500));
  EXPECT_EQ(emulator_->Snapshot().nmt_state, canopen::NmtState::kPreOperational);
  EXPECT_EQ(emulator_->Snapshot().state, Cia402State::kSwitchOnDisabled);
}

TEST_F(DriveOnEmulator, RefusesSetpointsItCannotSend) {
  BringUp(Epos2Mode::kCurrent);
  EXPECT_FALSE(drive_->SendSetpoint(std::nan("")));
  EXPECT_FALSE(drive_->SendSetpoint(1e9));  // beyond INTEGER16 mA
  EXPECT_FALSE(drive_->SendRawSetpoint(40000));
  EXPECT_TRUE(drive_->SendSetpoint(0.1));
  EXPECT_EQ(drive_->rejected_setpoints(), 3u);
}

TEST_F(DriveOnEmulator, RefusesAMasterWithoutAUsableHeartbeat) {
  auto end = bus_.Connect("silent master");
  canopen::CanOpenMaster no_heartbeat(*end, {.node_id = 0x7E, .heartbeat_period = milliseconds(0)});
  EXPECT_THROW(Epos2Drive(no_heartbeat, Config(Epos2Mode::kCurrent)), std::invalid_argument);
  auto end2 = bus_.Connect("slow master");
  canopen::CanOpenMaster slow(*end2, {.node_id = 0x7D, .heartbeat_period = milliseconds(250)});
  EXPECT_THROW(Epos2Drive(slow, Config(Epos2Mode::kCurrent)), std::invalid_argument);
}

class DriveOnEmulatorQuiet : public DriveOnEmulator {
 protected:
  DriveOnEmulatorQuiet() : DriveOnEmulator(false) {}
};

TEST_F(DriveOnEmulatorQuiet, TickLoopAllocatesNothing) {
  BringUp(Epos2Mode::kCurrent);
  Ticks(50, [](int) { return 0.0; });  // warm up
  long allocations = -1;
  Clock::time_point next = Clock::now();
  {
    forcesync::test::AllocationCounter counter;
    canopen::MasterEvent e;
    for (int i = 0; i < 500; ++i) {
      master_.RunUntil(next);
      while (master_.PopEvent(&e)) {
      }
      drive_->Update(Clock::now());
      drive_->SendSetpoint(0.01 * std::sin(i * 0.01));
      master_.SendSync();
      next += milliseconds(1);
    }
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0);  // the master, the drive class and the emulator's thread alike
  EXPECT_EQ(drive_->state(), Cia402State::kOperationEnabled);
}

}  // namespace
}  // namespace forcesync::hardware::epos2
