// The PDO layout configured on the EPOS2, its start-up sequence, and the bus load it causes.

#include "hardware/epos2/epos2_pdo_layout.h"

#include <gtest/gtest.h>

#include <cstdio>

#include "hardware/epos2/epos2_startup_sequence.h"

namespace forcesync::hardware::epos2 {
namespace {

using std::chrono::milliseconds;

TEST(Epos2PdoLayout, MappingEntriesAndCobIds) {
  const Epos2PdoLayout current(1, Epos2Mode::kCurrent);
  EXPECT_EQ(current.setpoint_rpdo().communication.cob_id, 0x201u);
  EXPECT_EQ(current.setpoint_rpdo().communication.transmission_type, 1);
  EXPECT_EQ(current.setpoint_rpdo().map.mapping_entry(0), 0x20300010u);  // 0x2030 INT16
  EXPECT_EQ(current.controlword_rpdo().communication.cob_id, 0x301u);
  EXPECT_EQ(current.controlword_rpdo().communication.transmission_type, 255);
  EXPECT_EQ(current.controlword_rpdo().map.mapping_entry(0), 0x60400010u);
  EXPECT_EQ(current.motion_tpdo().communication.cob_id, 0x40000181u);
  EXPECT_EQ(current.motion_tpdo().map.mapping_entry(0), 0x60640020u);
  EXPECT_EQ(current.motion_tpdo().map.mapping_entry(1), 0x606C0020u);
  EXPECT_EQ(current.status_tpdo().communication.cob_id, 0x40000281u);
  EXPECT_EQ(current.status_tpdo().map.mapping_entry(0), 0x60410010u);
  EXPECT_EQ(current.status_tpdo().map.mapping_entry(1), 0x60780010u);
  EXPECT_EQ(Epos2PdoLayout(5, Epos2Mode::kPosition).setpoint_rpdo().map.mapping_entry(0),
            0x20620020u);
  EXPECT_EQ(Epos2PdoLayout(5, Epos2Mode::kVelocity).setpoint_rpdo().map.mapping_entry(0),
            0x206B0020u);
  EXPECT_EQ(Epos2PdoLayout(5, Epos2Mode::kProfilePosition).setpoint_rpdo().map.mapping_entry(0),
            0x607A0020u);
  int disabled = 0;
  for (const auto& p : current.all()) disabled += p.enabled ? 0 : 1;
  EXPECT_EQ(disabled, 4);  // RPDO3/4, TPDO3/4
}

TEST(Epos2PdoLayout, StartupSequenceBeginsSafelyAndEndsWithThePdos) {
  Epos2Config c;
  c.node_id = 1;
  c.mode = Epos2Mode::kCurrent;
  const auto w = Epos2StartupWrites(c, 0x7F);
  ASSERT_GE(w.size(), 15u);
  EXPECT_EQ(w[0].address, (canopen::ObjectAddress{0x6040, 0}));
  EXPECT_EQ(w[0].value, 0);
  EXPECT_EQ(w[1].address, (canopen::ObjectAddress{0x6060, 0}));
  EXPECT_EQ(w[1].value, -3);
  EXPECT_EQ(w[2].address, (canopen::ObjectAddress{0x6410, 1}));
  EXPECT_EQ(w[2].value, 1000);  // 1 A
  EXPECT_EQ(w[3].value, 2000);  // 2 A output limit
  bool consumer = false;
  for (const auto& s : w)
    if (s.address == canopen::ObjectAddress{0x1016, 1}) {
      EXPECT_EQ(s.value, 0x007F0064);  // master node 0x7F, 100 ms
      consumer = true;
    }
  EXPECT_TRUE(consumer);
  EXPECT_EQ(w.back().address, (canopen::ObjectAddress{0x1803, 1}));  // TPDO4 disabled last
  EXPECT_EQ(w.back().value, 0x80000000 | 0x40000481);
}

TEST(Epos2PdoLayout, BusLoadPerJointAtOneKilohertz) {
  // Worst-case bits (47 + 8n + floor((34 + 8n - 1)/4)): SYNC 55, RPDO1 (4 bytes) 95,
  // TPDO1 (8 bytes) 135, TPDO2 (4 bytes) 95; heartbeats (1 byte, 65 bits) every 20 ms (master)
  // and 10 ms (drive).
  const Epos2PdoLayout every_sync(1, Epos2Mode::kPosition, 1);
  const double full =
      canopen::CanBusLoad(every_sync.BusFrames(1000, milliseconds(0), milliseconds(0)), 1e6);
  EXPECT_NEAR(full, (55 + 95 + 135 + 95) / 1000.0, 1e-12);  // 38.0 %
  const double with_heartbeats =
      canopen::CanBusLoad(every_sync.BusFrames(1000, milliseconds(20), milliseconds(10)), 1e6);
  EXPECT_NEAR(with_heartbeats, 0.380 + 65 * 50 / 1e6 + 65 * 100 / 1e6, 1e-12);  // 38.975 %
  // Three joints on one bus share one SYNC and one master heartbeat, and send the statusword
  // TPDO every 4th SYNC: 55/3 + 95 + 135 + 95/4 + 65·50/3/1000 + 65·100/1000 bits per ms.
  const Epos2PdoLayout shared(1, Epos2Mode::kPosition, 4);
  const auto frames = shared.BusFrames(1000, milliseconds(20), milliseconds(10));
  double per_joint = 0;
  for (const auto& f : frames) {
    const double share = (f.name == "SYNC" || f.name == "master heartbeat") ? 1.0 / 3 : 1.0;
    per_joint += canopen::CanFrameBitsWorstCase(f.data_bytes) * f.rate_hz * share / 1e6;
  }
  EXPECT_NEAR(per_joint, (55.0 / 3 + 95 + 135 + 95.0 / 4 + 3.25 / 3 + 6.5) / 1000, 1e-12);
  EXPECT_LT(per_joint, 0.30);  // 27.97 %: three joints fit on one 1 Mbit/s bus
}

// The arm on one bus (issue 17): two joints in current mode (RPDO1 INT16 mA: 2 bytes, 75 bits),
// one SYNC (55) and one master heartbeat (65 bits every 20 ms) for both, each joint's TPDO1
// (135), TPDO2 (95) and drive heartbeat (65 bits every 10 ms). With the statusword every SYNC the
// bus is 68.1 % loaded at 1 kHz — over the 60 % a rig leaves for retries and SDO traffic; every
// 2nd SYNC it is 58.6 %, the layout the arm uses; in position mode (RPDO1 4 bytes) every 2nd
// SYNC is 62.6 %, and every 4th 57.9 %.
TEST(Epos2PdoLayout, TwoArmJointsInCurrentModeLoadTheBusAtMostSixtyPercent) {
  auto load = [](Epos2Mode mode, std::uint8_t every) {
    const std::vector<Epos2PdoLayout> joints = {Epos2PdoLayout(1, mode, every),
                                                Epos2PdoLayout(2, mode, every)};
    const auto frames = BusFramesOfJoints(joints, 1000, milliseconds(20), milliseconds(10));
    int syncs = 0, master_heartbeats = 0, node2 = 0;
    for (const auto& f : frames) {
      syncs += f.name == "SYNC";
      master_heartbeats += f.name == "master heartbeat";
      node2 += f.name.rfind("node 2 ", 0) == 0;
    }
    EXPECT_EQ(syncs, 1);
    EXPECT_EQ(master_heartbeats, 1);
    EXPECT_EQ(node2, 4);  // RPDO1, TPDO1, TPDO2, its heartbeat
    return canopen::CanBusLoad(frames, 1e6);
  };
  const double shared = 55 + 65 * 50 / 1000.0;  // bits per ms
  EXPECT_NEAR(load(Epos2Mode::kCurrent, 1), (shared + 2 * (75 + 135 + 95 + 6.5)) / 1000, 1e-12);
  EXPECT_GT(load(Epos2Mode::kCurrent, 1), 0.60);
  const double arm = load(Epos2Mode::kCurrent, 2);
  EXPECT_NEAR(arm, (shared + 2 * (75 + 135 + 95 / 2.0 + 6.5)) / 1000, 1e-12);  // 58.6 %
  EXPECT_LE(arm, 0.60);
  EXPECT_GT(load(Epos2Mode::kPosition, 2), 0.60);
  EXPECT_LE(load(Epos2Mode::kPosition, 4), 0.60);
  std::printf("two joints, current mode, statusword every 2nd SYNC: bus load %.1f %%\n", 100 * arm);
}

}  // namespace
}  // namespace forcesync::hardware::epos2
