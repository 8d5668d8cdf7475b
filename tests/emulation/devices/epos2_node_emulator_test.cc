// The EPOS2 node emulator as its services composed: frames routed to each (NMT, SYNC, SDO, the
// watched heartbeat, RPDOs only while operational), the NMT resets carried out across them, the
// knobs. Driven by Poll() from the test, against frames written in the test on a VirtualCanBus.

#include "emulation/devices/epos2_node_emulator.h"

#include <gtest/gtest.h>

#include <memory>

#include "emulation/devices/ideal_joint_physics.h"
#include "hardware/can/virtual_can_bus.h"
#include "hardware/epos2/epos2_error_codes.h"
#include "hardware/epos2/epos2_objects.h"
#include "tests/emulation/devices/emulated_node_bench.h"

namespace forcesync::emulation::devices {
namespace {

using canopen::NmtState;
using epos2::Cia402State;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
namespace object = epos2::object;

constexpr auto Frame = &EmulatedNodeBench::Frame;

class Epos2NodeEmulatorTest : public ::testing::Test {
 protected:
  Epos2NodeEmulatorTest() {
    Epos2EmulatorConfig c;
    c.node_id = 1;
    emulator_ = std::make_unique<Epos2NodeEmulator>(*node_end_, c, physics_);
    emulator_->PowerOn(t_);
    Received();
  }
  // The tester sends `f`; the emulator polls (a little later); what it answered.
  std::vector<can::CanFrame> Send(const can::CanFrame& f) {
    tester_->Send(f);
    t_ += 1ms;
    emulator_->Poll(t_);
    return Received();
  }
  std::vector<can::CanFrame> Received() {
    std::vector<can::CanFrame> out;
    can::CanFrame f;
    while (tester_->Receive(&f, 20ms)) out.push_back(f);
    return out;
  }
  // An expedited SDO download of `size` bytes to node 1.
  can::CanFrame Download(canopen::ObjectAddress a, std::uint32_t v, int size) {
    const std::uint8_t cs = size == 1 ? 0x2F : size == 2 ? 0x2B : 0x23;
    return Frame(0x601,
                 {cs, static_cast<std::uint8_t>(a.index), static_cast<std::uint8_t>(a.index >> 8),
                  a.subindex, static_cast<std::uint8_t>(v), static_cast<std::uint8_t>(v >> 8),
                  static_cast<std::uint8_t>(v >> 16), static_cast<std::uint8_t>(v >> 24)});
  }

  can::VirtualCanBus bus_;
  std::unique_ptr<can::CanTransport> node_end_ = bus_.Connect("epos2");
  std::unique_ptr<can::CanTransport> tester_ = bus_.Connect("tester");
  IdealJointPhysics physics_{
      {.time_constant_s = 0.005, .inertia_kg_m2 = 0.01, .torque_per_amp_nm = 5.0}};
  std::unique_ptr<Epos2NodeEmulator> emulator_;
  Clock::time_point t_ = Clock::now();
};

TEST_F(Epos2NodeEmulatorTest, ResetCommunicationRestoresTheCommunicationObjectsNotThe402State) {
  ASSERT_EQ(Send(Download(object::kConsumerHeartbeatTime, (0x7F << 16) | 100, 4)).size(), 1u);
  EXPECT_EQ(emulator_->ObjectValue(object::kConsumerHeartbeatTime), (0x7F << 16) | 100);
  emulator_->InjectFault(epos2::epos2_error::kOverCurrent, t_);
  Send(Frame(0x000, {0x01, 1}));  // start; the knob's fault arrives in this poll
  EXPECT_EQ(emulator_->Snapshot().state, Cia402State::kFault);
  const auto sent = Send(Frame(0x000, {0x82, 1}));  // reset communication
  ASSERT_FALSE(sent.empty());
  EXPECT_EQ(sent.front(), Frame(0x701, {0x00}));  // boot-up
  const Epos2EmulatorSnapshot s = emulator_->Snapshot();
  EXPECT_EQ(s.nmt_state, NmtState::kPreOperational);
  EXPECT_EQ(s.state, Cia402State::kFault);                               // kept
  EXPECT_EQ(emulator_->ObjectValue(object::kConsumerHeartbeatTime), 0);  // its default
  // Reset node: the application too.
  Send(Frame(0x000, {0x81, 0}));
  EXPECT_EQ(emulator_->Snapshot().state, Cia402State::kSwitchOnDisabled);
}

TEST_F(Epos2NodeEmulatorTest, PdosOnlyWhileOperationalSdoNotWhileStopped) {
  // Pre-operational: a SYNC brings no TPDO; an SDO is answered.
  EXPECT_TRUE(Send(Frame(0x080, {})).empty());
  EXPECT_EQ(emulator_->Snapshot().syncs, 0u);
  EXPECT_EQ(Send(Frame(0x601, {0x40, 0x00, 0x10, 0x00, 0, 0, 0, 0})).size(), 1u);
  // Operational: the EPOS2-like asynchronous default TPDOs go out, a SYNC is counted.
  Send(Frame(0x000, {0x01, 1}));
  Send(Frame(0x080, {}));
  EXPECT_EQ(emulator_->Snapshot().syncs, 1u);
  EXPECT_GT(emulator_->Snapshot().tpdos, 0u);
  // Stopped: no SDO answer.
  Send(Frame(0x000, {0x02, 1}));
  EXPECT_TRUE(Send(Frame(0x601, {0x40, 0x00, 0x10, 0x00, 0, 0, 0, 0})).empty());
  EXPECT_EQ(emulator_->Snapshot().sdo_ignored, 1u);
}

TEST_F(Epos2NodeEmulatorTest, TheWatchedHeartbeatsLossFaultsTheNodeWithEmcy8130) {
  Send(Download(object::kConsumerHeartbeatTime, (0x7F << 16) | 50, 4));
  Send(Frame(0x77F, {0x05}));  // the master's heartbeat: monitoring starts
  t_ += 60ms;
  emulator_->Poll(t_);
  const auto sent = Received();
  bool emcy = false;
  for (const can::CanFrame& f : sent)
    emcy = emcy || (f.id == 0x081 && f.data[0] == 0x30 && f.data[1] == 0x81);
  EXPECT_TRUE(emcy);
  const Epos2EmulatorSnapshot s = emulator_->Snapshot();
  EXPECT_TRUE(s.master_heartbeat_lost);
  EXPECT_EQ(s.state, Cia402State::kFault);
  EXPECT_EQ(s.last_error_code, epos2::epos2_error::kCanLifeGuard);
}

}  // namespace
}  // namespace forcesync::emulation::devices
