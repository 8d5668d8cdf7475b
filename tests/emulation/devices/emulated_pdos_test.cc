// SYNC and the PDOs of an emulated node: CiA 301's mapping rules (and the EPOS2's wrong NMT
// state), synchronous and asynchronous RPDOs, TPDOs on every n-th SYNC and on change, a short
// RPDO.

#include "emulation/devices/emulated_pdos.h"

#include <gtest/gtest.h>

#include "emulation/devices/emulated_sdo_server.h"
#include "hardware/epos2/epos2_objects.h"
#include "tests/emulation/devices/emulated_node_bench.h"

namespace forcesync::emulation::devices {
namespace {

using canopen::NmtState;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using Bench = EmulatedNodeBench;
namespace object = hardware::epos2::object;

class EmulatedPdosTest : public ::testing::Test {
 protected:
  EmulatedPdosTest() {
    od_.set_write_hook([this](const canopen::ObjectEntry& e, std::int64_t v) {
      return EmulatedPdos::IsParameter(e.address) ? pdos_.CheckWrite(e, v, nmt_) : 0u;
    });
    od_.set_written_hook([this](const canopen::ObjectEntry& e) {
      if (EmulatedPdos::IsParameter(e.address)) pdos_.Resolve();
    });
  }
  // A write from the bus (as an SDO download lands): 0 or the abort code.
  std::uint32_t Write(canopen::ObjectAddress a, std::uint32_t value, int size) {
    std::uint8_t bytes[4];
    for (int i = 0; i < 4; ++i) bytes[i] = static_cast<std::uint8_t>(value >> (8 * i));
    return od_.WriteFromSdo(a, std::span<const std::uint8_t>(bytes, static_cast<size_t>(size)));
  }
  // RPDO1 (0x205) as one synchronous 32-bit position setting value (0x2062), by CiA 301's
  // procedure: invalid, type, count 0, the entry, count 1, valid.
  void MapPositionSetpointOnRpdo1(std::uint8_t type) {
    ASSERT_EQ(Write({0x1400, 1}, 0x80000205, 4), 0u);
    ASSERT_EQ(Write({0x1400, 2}, type, 1), 0u);
    ASSERT_EQ(Write({0x1600, 0}, 0, 1), 0u);
    ASSERT_EQ(Write({0x1600, 1}, 0x20620020, 4), 0u);
    ASSERT_EQ(Write({0x1600, 0}, 1, 1), 0u);
    ASSERT_EQ(Write({0x1400, 1}, 0x00000205, 4), 0u);
  }
  // TPDO1 (0x185) as the 32-bit position actual value (0x6064), transmission type `type`.
  void MapPositionActualOnTpdo1(std::uint8_t type) {
    ASSERT_EQ(Write({0x1800, 1}, 0xC0000185, 4), 0u);
    ASSERT_EQ(Write({0x1800, 2}, type, 1), 0u);
    ASSERT_EQ(Write({0x1A00, 0}, 0, 1), 0u);
    ASSERT_EQ(Write({0x1A00, 1}, 0x60640020, 4), 0u);
    ASSERT_EQ(Write({0x1A00, 0}, 1, 1), 0u);
    ASSERT_EQ(Write({0x1800, 1}, 0x40000185, 4), 0u);
  }

  Bench bench_;
  EmulatedSdoServer sdo_{bench_.link(), Bench::Config()};
  canopen::ObjectDictionary& od_ = sdo_.dictionary();
  std::vector<std::string> short_rpdos_;
  EmulatedPdos pdos_{bench_.link(), od_, [this](Clock::time_point, const std::string& why) {
                       short_rpdos_.push_back(why);
                     }};
  NmtState nmt_ = NmtState::kPreOperational;
};

TEST_F(EmulatedPdosTest, CiA301sMappingRulesAndTheEpos2sWrongNmtState) {
  // The default RPDO1 is valid: its mapping may not change, nor its COB-ID.
  EXPECT_EQ(Write({0x1600, 1}, 0x20620020, 4), 0x06010000u);
  EXPECT_EQ(Write({0x1400, 1}, 0x00000206, 4), 0x06090030u);
  EXPECT_EQ(Write({0x1400, 1}, 0xA0000205, 4), 0x06090030u);  // a 29-bit id
  EXPECT_EQ(Write({0x1400, 2}, 250, 1), 0x06090030u);         // no transmission type 250
  ASSERT_EQ(Write({0x1400, 1}, 0x80000205, 4), 0u);           // invalid: now it may
  EXPECT_EQ(Write({0x1600, 1}, 0x20620020, 4), 0x06010000u);  // but only with count 0
  ASSERT_EQ(Write({0x1600, 0}, 0, 1), 0u);
  EXPECT_EQ(Write({0x1600, 1}, 0x12340020, 4), 0x06020000u);  // no such object
  EXPECT_EQ(Write({0x1600, 1}, 0x10000020, 4), 0x06040041u);  // 0x1000 is not mappable
  EXPECT_EQ(Write({0x1600, 1}, 0x60410010, 4), 0x06040041u);  // the statusword: not received
  EXPECT_EQ(Write({0x1600, 1}, 0x20620010, 4), 0x06040043u);  // 16 bits of a 32-bit object
  for (std::uint8_t s = 1; s <= 3; ++s)
    ASSERT_EQ(Write({0x1600, s}, 0x20620020, 4), 0u);  // 96 bits
  EXPECT_EQ(Write({0x1600, 0}, 3, 1), 0x06040042u);    // above 64 bits
  EXPECT_EQ(Write({0x1600, 0}, 9, 1), 0x06090031u);    // above 8 objects: the count's range
  nmt_ = NmtState::kOperational;
  EXPECT_EQ(Write({0x1600, 0}, 1, 1), 0x0F00FFC0u);  // the EPOS2: not while operational
}

TEST_F(EmulatedPdosTest, ASynchronousRpdoIsAppliedAtTheNextSync) {
  MapPositionSetpointOnRpdo1(1);
  const can::CanFrame rpdo = Bench::Frame(0x205, {0x10, 0x27, 0x00, 0x00});  // 10000 qc
  EXPECT_TRUE(pdos_.HandleRpdo(rpdo, Clock::now()));
  EXPECT_EQ(od_.Get(object::kPositionModeSetting), 0);  // held for the SYNC
  pdos_.OnSync(Clock::now());
  EXPECT_EQ(od_.Get(object::kPositionModeSetting), 10000);
  EXPECT_FALSE(pdos_.HandleRpdo(Bench::Frame(0x206, {1, 2, 3, 4}), Clock::now()));  // not mapped
  EXPECT_EQ(pdos_.rpdos_received(), 1u);
  EXPECT_EQ(pdos_.syncs(), 1u);
}

TEST_F(EmulatedPdosTest, AnAsynchronousRpdoIsAppliedOnArrivalAndAShortOneIsAFault) {
  MapPositionSetpointOnRpdo1(255);
  EXPECT_TRUE(pdos_.HandleRpdo(Bench::Frame(0x205, {0x20, 0x4E, 0, 0}), Clock::now()));
  EXPECT_EQ(od_.Get(object::kPositionModeSetting), 20000);
  EXPECT_TRUE(pdos_.HandleRpdo(Bench::Frame(0x205, {0x01, 0x02}), Clock::now()));
  EXPECT_EQ(od_.Get(object::kPositionModeSetting), 20000);  // not applied
  ASSERT_EQ(short_rpdos_.size(), 1u);
  EXPECT_EQ(short_rpdos_[0], "RPDO1 with 2 bytes, mapping needs 4");
}

TEST_F(EmulatedPdosTest, SynchronousTpdosGoEveryNthSyncWithThatInstantsValues) {
  MapPositionActualOnTpdo1(2);  // every second SYNC
  // The EPOS2-like default asynchronous TPDO2..4 are switched off, as the master's start-up does.
  for (std::uint16_t comm : {0x1801, 0x1802, 0x1803})
    ASSERT_EQ(Write({comm, 1}, 0xC0000000, 4), 0u);
  bench_.Sent();
  for (int k = 1; k <= 4; ++k) {
    od_.Set(object::kPositionActual, 100 * k);
    pdos_.OnSync(Clock::now());
    pdos_.TransmitSynchronous(Clock::now());
  }
  const auto sent = bench_.Sent();
  ASSERT_EQ(sent.size(), 2u);  // at SYNC 2 and 4
  EXPECT_EQ(sent[0], Bench::Frame(0x185, {200, 0, 0, 0}));
  EXPECT_EQ(sent[1], Bench::Frame(0x185, {0x90, 0x01, 0, 0}));  // 400
  EXPECT_EQ(pdos_.tpdos_sent(), 2u);
}

TEST_F(EmulatedPdosTest, AsynchronousTpdosGoOnChangeNoFasterThanTheirInhibitTime) {
  MapPositionActualOnTpdo1(255);
  ASSERT_EQ(Write({0x1800, 1}, 0xC0000185, 4), 0u);
  ASSERT_EQ(Write({0x1800, 3}, 100, 2), 0u);  // 100 × 100 µs = 10 ms
  ASSERT_EQ(Write({0x1800, 1}, 0x40000185, 4), 0u);
  for (std::uint16_t comm : {0x1801, 0x1802, 0x1803})
    ASSERT_EQ(Write({comm, 1}, 0xC0000000, 4), 0u);
  const Clock::time_point t0 = Clock::now();
  pdos_.TransmitOnChange(t0);         // the first: at once
  pdos_.TransmitOnChange(t0 + 20ms);  // unchanged: nothing
  od_.Set(object::kPositionActual, 7);
  pdos_.TransmitOnChange(t0 + 25ms);  // changed, inhibit passed
  od_.Set(object::kPositionActual, 8);
  pdos_.TransmitOnChange(t0 + 30ms);  // changed, inhibit not passed
  pdos_.TransmitOnChange(t0 + 35ms);
  const auto sent = bench_.Sent();
  ASSERT_EQ(sent.size(), 3u);
  EXPECT_EQ(sent[1].data[0], 7);
  EXPECT_EQ(sent[2].data[0], 8);
}

}  // namespace
}  // namespace forcesync::emulation::devices
