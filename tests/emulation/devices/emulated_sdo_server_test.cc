// The EPOS2's object dictionary and its SDO server, against request bytes written from CiA 301
// §7.2.4.3: expedited upload and download, the aborts of the dictionary and of the EPOS2's
// value rules, the segmented upload of the device name, the silence knob and NMT stopped.

#include "emulation/devices/emulated_sdo_server.h"

#include <gtest/gtest.h>

#include "hardware/epos2/epos2_objects.h"
#include "tests/emulation/devices/emulated_node_bench.h"

namespace forcesync::emulation::devices {
namespace {

using canopen::NmtState;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using Bench = EmulatedNodeBench;
namespace object = hardware::epos2::object;

class EmulatedSdoServerTest : public ::testing::Test {
 protected:
  // One request to 0x605, the node's answer on 0x585.
  can::CanFrame Ask(std::initializer_list<std::uint8_t> request,
                    NmtState nmt = NmtState::kPreOperational) {
    const can::CanFrame f = bench_.ToNode(Bench::Frame(0x605, request));
    EXPECT_TRUE(sdo_.IsRequest(f));
    sdo_.HandleRequest(f, Clock::now(), nmt);
    const auto sent = bench_.Sent();
    return sent.empty() ? can::CanFrame{} : sent.front();
  }
  // The abort code of an abort response (0 if it is none).
  static std::uint32_t AbortOf(const can::CanFrame& f) {
    if (f.data[0] != 0x80) return 0;
    return f.data[4] | (f.data[5] << 8) | (f.data[6] << 16) | (std::uint32_t{f.data[7]} << 24);
  }

  Bench bench_;
  static Epos2EmulatorConfig Config() {
    Epos2EmulatorConfig c = Bench::Config();
    c.units.encoder_lines_per_revolution = 500;
    return c;
  }
  EmulatedSdoServer sdo_{bench_.link(), Config()};
};

TEST_F(EmulatedSdoServerTest, UploadsTheIdentityAndTheEncoderResolution) {
  // 0x1000 device type 0x00020192: expedited, 4 bytes indicated (0x43).
  EXPECT_EQ(Ask({0x40, 0x00, 0x10, 0x00, 0, 0, 0, 0}),
            Bench::Frame(0x585, {0x43, 0x00, 0x10, 0x00, 0x92, 0x01, 0x02, 0x00}));
  // 0x1018:01 maxon's vendor id 0xFB.
  EXPECT_EQ(Ask({0x40, 0x18, 0x10, 0x01, 0, 0, 0, 0}),
            Bench::Frame(0x585, {0x43, 0x18, 0x10, 0x01, 0xFB, 0x00, 0x00, 0x00}));
  // 0x2210:01 the encoder lines from the configuration: 500.
  EXPECT_EQ(Ask({0x40, 0x10, 0x22, 0x01, 0, 0, 0, 0}),
            Bench::Frame(0x585, {0x43, 0x10, 0x22, 0x01, 0xF4, 0x01, 0x00, 0x00}));
  EXPECT_EQ(bench_.Kinds(), (std::vector<std::string>{"sdo-upload", "sdo-upload", "sdo-upload"}));
}

TEST_F(EmulatedSdoServerTest, DownloadsLandAndTheDictionaryRefusesWhatItCannotHold) {
  // 0x6410:01 continuous current limit = 2000 mA (2 bytes, 0x2B).
  EXPECT_EQ(Ask({0x2B, 0x10, 0x64, 0x01, 0xD0, 0x07, 0, 0}),
            Bench::Frame(0x585, {0x60, 0x10, 0x64, 0x01, 0, 0, 0, 0}));
  EXPECT_EQ(sdo_.dictionary().Get(object::kContinuousCurrentLimit), 2000);
  EXPECT_EQ(AbortOf(Ask({0x2B, 0x10, 0x64, 0x01, 0x11, 0x27, 0, 0})), 0x06090031u);  // 10001 mA
  EXPECT_EQ(AbortOf(Ask({0x23, 0x00, 0x10, 0x00, 1, 0, 0, 0})), 0x06010002u);        // read-only
  EXPECT_EQ(AbortOf(Ask({0x40, 0x34, 0x12, 0x00, 0, 0, 0, 0})), 0x06020000u);  // no such object
  EXPECT_EQ(AbortOf(Ask({0x40, 0x18, 0x10, 0x09, 0, 0, 0, 0})), 0x06090011u);  // no such sub
  EXPECT_EQ(AbortOf(Ask({0x23, 0x10, 0x64, 0x01, 0xD0, 0x07, 0, 0})), 0x06070012u);  // 4 for 2
  EXPECT_EQ(bench_.Kinds().back(), "sdo-abort");
}

TEST_F(EmulatedSdoServerTest, TheEpos2sValueRules) {
  canopen::ObjectDictionary& od = sdo_.dictionary();
  const canopen::ObjectEntry& mode = *od.Find(object::kModesOfOperation);
  for (std::int64_t m : {-3, -2, -1, 1}) EXPECT_EQ(sdo_.CheckValue(mode, m), 0u) << m;
  EXPECT_EQ(sdo_.CheckValue(mode, 3), 0x06090030u);  // homing: not emulated
  od.Set(object::kContinuousCurrentLimit, 2000);
  const canopen::ObjectEntry& output = *od.Find(object::kOutputCurrentLimit);
  EXPECT_EQ(sdo_.CheckValue(output, 4000), 0u);
  EXPECT_EQ(sdo_.CheckValue(output, 4001), 0x06090031u);  // above 2 × continuous
  od.Set(object::kMaxProfileVelocity, 3000);
  EXPECT_EQ(sdo_.CheckValue(*od.Find(object::kProfileVelocity), 3001), 0x06090031u);
  const canopen::ObjectEntry& velocity = *od.Find(object::kVelocityModeSetting);
  EXPECT_EQ(sdo_.CheckValue(velocity, -3000), 0u);
  EXPECT_EQ(sdo_.CheckValue(velocity, -3001), 0x06090032u);
  EXPECT_EQ(sdo_.CheckValue(*od.Find(object::kErrorHistoryCount), 1), 0x06090030u);
  EXPECT_EQ(sdo_.CheckValue(*od.Find(object::kErrorHistoryCount), 0), 0u);
}

TEST_F(EmulatedSdoServerTest, TheDeviceNameComesBySegmentedUpload) {
  // Initiate: segmented, size indicated (0x41), 11 bytes ("EPOS2 70/10").
  EXPECT_EQ(Ask({0x40, 0x08, 0x10, 0x00, 0, 0, 0, 0}),
            Bench::Frame(0x585, {0x41, 0x08, 0x10, 0x00, 11, 0, 0, 0}));
  // Segment 1 (toggle 0): 7 bytes; segment 2 (toggle 1): 4 bytes, last (0x10 | (3 << 1) | 1).
  EXPECT_EQ(Ask({0x60, 0, 0, 0, 0, 0, 0, 0}),
            Bench::Frame(0x585, {0x00, 'E', 'P', 'O', 'S', '2', ' ', '7'}));
  EXPECT_EQ(Ask({0x70, 0, 0, 0, 0, 0, 0, 0}),
            Bench::Frame(0x585, {0x17, '0', '/', '1', '0', 0, 0, 0}));
}

TEST_F(EmulatedSdoServerTest, AnAbandonedSegmentedTransferIsAbortedAfterASecond) {
  Ask({0x40, 0x08, 0x10, 0x00, 0, 0, 0, 0});
  const Clock::time_point due = sdo_.deadline();
  EXPECT_NE(due, Clock::time_point::max());
  sdo_.Poll(due - 1ms);
  EXPECT_TRUE(bench_.Sent().empty());
  sdo_.Poll(due);
  const auto sent = bench_.Sent();
  ASSERT_EQ(sent.size(), 1u);
  EXPECT_EQ(AbortOf(sent[0]), 0x05040000u);  // SDO protocol timed out
  EXPECT_EQ(sdo_.deadline(), Clock::time_point::max());
}

TEST_F(EmulatedSdoServerTest, NoAnswerWhenSilencedOrStopped) {
  sdo_.SetSilent(true);
  EXPECT_EQ(Ask({0x40, 0x00, 0x10, 0x00, 0, 0, 0, 0}).id, 0u);
  sdo_.SetSilent(false);
  EXPECT_EQ(Ask({0x40, 0x00, 0x10, 0x00, 0, 0, 0, 0}, NmtState::kStopped).id, 0u);
  EXPECT_EQ(sdo_.requests(), 2u);
  EXPECT_EQ(sdo_.ignored(), 2u);
  ASSERT_EQ(bench_.events().size(), 2u);
  EXPECT_EQ(bench_.events()[0].detail, "SDO silence knob");
  EXPECT_EQ(bench_.events()[1].detail, "NMT stopped");
  // In operational the SDO server answers as in pre-operational.
  EXPECT_EQ(Ask({0x40, 0x00, 0x10, 0x00, 0, 0, 0, 0}, NmtState::kOperational).id, 0x585u);
}

TEST_F(EmulatedSdoServerTest, AnswersWaitForTheLinksLatency) {
  bench_.link().SetResponseLatency(50ms);
  const can::CanFrame f = bench_.ToNode(Bench::Frame(0x605, {0x40, 0x00, 0x10, 0x00, 0, 0, 0, 0}));
  const Clock::time_point t = Clock::now();
  sdo_.HandleRequest(f, t, NmtState::kPreOperational);
  EXPECT_TRUE(bench_.Sent().empty());
  bench_.link().SendDue(t + 50ms);
  EXPECT_EQ(bench_.Sent().size(), 1u);
}

}  // namespace
}  // namespace forcesync::emulation::devices
