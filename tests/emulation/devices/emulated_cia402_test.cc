// The CiA 402 device control of an emulated EPOS2: the state machine by controlword (as the
// firmware runs it), quick stop and fault reaction on the 0x6085 ramp, fault reset on the rising
// edge only, the modes' demands, the following error, the profile position handshake.

#include "emulation/devices/emulated_cia402.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "emulation/devices/emulated_sdo_server.h"
#include "emulation/devices/ideal_joint_physics.h"
#include "hardware/epos2/epos2_error_codes.h"
#include "hardware/epos2/epos2_objects.h"
#include "tests/emulation/devices/emulated_node_bench.h"

namespace forcesync::emulation::devices {
namespace {

using epos2::Cia402State;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using Bench = EmulatedNodeBench;
namespace object = epos2::object;
namespace cw = epos2::controlword;

class EmulatedCia402Test : public ::testing::Test {
 protected:
  EmulatedCia402Test() {
    cia402_.set_on_fault_reset([this] { ++fault_resets_; });
    cia402_.PowerOn(t_);
  }
  void Controlword(std::uint16_t c) {
    od_.Set(object::kControlword, c);
    cia402_.OnControlword(c, t_);
  }
  void Mode(epos2::Epos2Mode m) {
    od_.Set(object::kModesOfOperation, static_cast<std::int8_t>(m));
    cia402_.OnModeWritten(static_cast<std::int8_t>(m), t_);
  }
  void Enable() {
    Controlword(cw::kShutdown);
    Controlword(cw::kEnableOperation);  // 0x0F from ready to switch on: straight to enabled
  }
  void Run(Clock::duration d) {
    t_ += d;
    cia402_.Advance(t_);
  }

  static constexpr epos2::Epos2UnitConfig kUnits{.encoder_lines_per_revolution = 500,
                                                 .gear_ratio = 100,
                                                 .invert_direction = false,
                                                 .torque_constant_nm_per_a = 0.05,
                                                 .gear_efficiency = 1.0};
  Bench bench_;
  static Epos2EmulatorConfig Config() {
    Epos2EmulatorConfig c = Bench::Config();
    c.units = kUnits;
    return c;
  }
  EmulatedSdoServer sdo_{bench_.link(), Config()};
  canopen::ObjectDictionary& od_ = sdo_.dictionary();
  EmulatedEmcy emcy_{bench_.link(), od_};
  IdealJointPhysics physics_{
      {.time_constant_s = 0.005, .inertia_kg_m2 = 0.01, .torque_per_amp_nm = 5.0}};
  EmulatedCia402 cia402_{bench_.link(), od_, kUnits, physics_, emcy_};
  Clock::time_point t_ = Clock::now();
  int fault_resets_ = 0;
};

TEST_F(EmulatedCia402Test, TheStateMachineByControlword) {
  EXPECT_EQ(cia402_.state(), Cia402State::kSwitchOnDisabled);  // power on: transitions 0, 1
  EXPECT_EQ(cia402_.statusword() & 0x006F, 0x0040);
  Controlword(cw::kShutdown);  // 2
  EXPECT_EQ(cia402_.state(), Cia402State::kReadyToSwitchOn);
  Controlword(cw::kSwitchOn);  // 3
  EXPECT_EQ(cia402_.state(), Cia402State::kSwitchedOn);
  Controlword(cw::kEnableOperation);  // 4
  EXPECT_EQ(cia402_.state(), Cia402State::kOperationEnabled);
  Controlword(cw::kDisableOperation);  // 5
  EXPECT_EQ(cia402_.state(), Cia402State::kSwitchedOn);
  Controlword(cw::kShutdown);  // 6
  EXPECT_EQ(cia402_.state(), Cia402State::kReadyToSwitchOn);
  Controlword(cw::kDisableVoltage);  // 7
  EXPECT_EQ(cia402_.state(), Cia402State::kSwitchOnDisabled);
  Controlword(cw::kEnableOperation);  // not allowed from switch on disabled
  EXPECT_EQ(cia402_.state(), Cia402State::kSwitchOnDisabled);
  Enable();
  EXPECT_EQ(cia402_.state(), Cia402State::kOperationEnabled);
  Controlword(cw::kDisableVoltage);  // 9
  EXPECT_EQ(cia402_.state(), Cia402State::kSwitchOnDisabled);
  EXPECT_EQ(bench_.Kinds().front(), "402-state");
}

TEST_F(EmulatedCia402Test, QuickStopBrakesOnTheRampThenSwitchesOff) {
  Mode(epos2::Epos2Mode::kVelocity);
  Enable();
  od_.Set(object::kVelocityModeSetting, 1910);  // ≈ 2 rad/s at the joint (gear 100)
  cia402_.OnSetpointWritten();
  Run(100ms);
  EXPECT_GT(physics_.Measure().velocity_rad_s, 1.5);
  od_.Set(object::kQuickStopDeceleration, 95493);  // ≈ 100 rad/s² at the joint
  Controlword(cw::kQuickStop);                     // 11
  EXPECT_EQ(cia402_.state(), Cia402State::kQuickStopActive);
  EXPECT_EQ(cia402_.demand().kind, DriveDemand::Kind::kVelocity);  // the ramp
  Run(100ms);                                                      // v / a ≈ 20 ms
  EXPECT_EQ(cia402_.state(), Cia402State::kSwitchOnDisabled);      // quick stop option code 2
  EXPECT_EQ(cia402_.demand().kind, DriveDemand::Kind::kPowerOff);
}

TEST_F(EmulatedCia402Test, AFaultRaisesItsEmcyBrakesAndResetsOnlyOnTheRisingEdge) {
  Mode(epos2::Epos2Mode::kPosition);
  Enable();
  bench_.Sent();
  cia402_.EnterFault(epos2::epos2_error::kOverCurrent, t_, "a test");
  EXPECT_EQ(cia402_.state(), Cia402State::kFaultReactionActive);
  Run(10ms);
  EXPECT_EQ(cia402_.state(), Cia402State::kFault);
  EXPECT_EQ(cia402_.faults(), 1u);
  const auto sent = bench_.Sent();
  ASSERT_EQ(sent.size(), 1u);
  EXPECT_EQ(sent[0].id, 0x085u);  // the EMCY, 0x2310
  EXPECT_EQ(sent[0].data[0], 0x10);
  EXPECT_EQ(sent[0].data[1], 0x23);
  Controlword(cw::kFaultReset);  // 0x0080 after 0x000F: bit 7 rises
  EXPECT_EQ(cia402_.state(), Cia402State::kSwitchOnDisabled);
  EXPECT_EQ(fault_resets_, 1);
  cia402_.EnterFault(epos2::epos2_error::kOverCurrent, t_, "again");  // not enabled: at once
  EXPECT_EQ(cia402_.state(), Cia402State::kFault);
  Controlword(cw::kFaultReset);  // bit 7 stays high: no edge, no reset
  EXPECT_EQ(cia402_.state(), Cia402State::kFault);
  Controlword(cw::kFaultResetLow);
  Controlword(cw::kFaultReset);
  EXPECT_EQ(cia402_.state(), Cia402State::kSwitchOnDisabled);
  EXPECT_EQ(fault_resets_, 2);
}

TEST_F(EmulatedCia402Test, EachModesDemandAndTheFollowingError) {
  Mode(epos2::Epos2Mode::kCurrent);
  od_.Set(object::kOutputCurrentLimit, 3000);
  Enable();
  od_.Set(object::kCurrentModeSetting, 5000);  // clamped to 0x6410:02
  cia402_.OnSetpointWritten();
  EXPECT_EQ(cia402_.demand().kind, DriveDemand::Kind::kCurrent);
  EXPECT_DOUBLE_EQ(cia402_.demand().value, 3.0);
  Controlword(cw::kDisableVoltage);
  EXPECT_EQ(cia402_.demand().kind, DriveDemand::Kind::kPowerOff);
  Mode(epos2::Epos2Mode::kPosition);
  Enable();
  od_.Set(object::kMaxFollowingError, 100);     // qc
  od_.Set(object::kPositionModeSetting, 5000);  // a step far beyond it
  cia402_.OnSetpointWritten();
  EXPECT_EQ(cia402_.demand().kind, DriveDemand::Kind::kPosition);
  Run(1ms);
  EXPECT_EQ(cia402_.state(), Cia402State::kFaultReactionActive);
  EXPECT_EQ(emcy_.last_error_code(), epos2::epos2_error::kFollowingError);
  // The actual values follow the physics.
  cia402_.UpdateActuals();
  EXPECT_EQ(od_.Get(object::kPositionActual),
            epos2::Epos2Units(kUnits).PositionToCounts(physics_.Measure().position_rad));
}

TEST_F(EmulatedCia402Test, ProfilePositionHandshakeAndTargetReached) {
  Mode(epos2::Epos2Mode::kProfilePosition);
  Enable();
  od_.Set(object::kTargetPosition, 2000);  // qc
  Controlword(cw::kEnableOperation | cw::kNewSetPoint | cw::kChangeSetImmediately);
  EXPECT_TRUE(cia402_.statusword() & epos2::statusword::kSetPointAcknowledge);
  EXPECT_FALSE(cia402_.statusword() & epos2::statusword::kTargetReached);
  Controlword(cw::kEnableOperation);
  EXPECT_FALSE(cia402_.statusword() & epos2::statusword::kSetPointAcknowledge);
  for (int i = 0; i < 3000 && !(cia402_.statusword() & epos2::statusword::kTargetReached); ++i)
    Run(1ms);
  EXPECT_TRUE(cia402_.statusword() & epos2::statusword::kTargetReached);
  EXPECT_DOUBLE_EQ(cia402_.demand().value, epos2::Epos2Units(kUnits).CountsToPosition(2000));
  const auto kinds = bench_.Kinds();
  EXPECT_EQ(std::count(kinds.begin(), kinds.end(), "profile-target"), 1);
}

TEST_F(EmulatedCia402Test, AResetOfTheApplicationStartsFromNotReadyToSwitchOn) {
  Enable();
  cia402_.ResetApplication();
  EXPECT_EQ(cia402_.state(), Cia402State::kNotReadyToSwitchOn);
  EXPECT_EQ(cia402_.controlword(), 0);
  cia402_.PowerOn(t_);
  EXPECT_EQ(cia402_.state(), Cia402State::kSwitchOnDisabled);
  EXPECT_EQ(cia402_.next_step(), Clock::time_point::max());  // power stage off: no stepping
  Enable();
  EXPECT_EQ(cia402_.next_step(), t_ + 1ms);
}

}  // namespace
}  // namespace forcesync::emulation::devices
