// The EMCY producer: the error register by the code's class, the error history, the frame's
// bytes (CiA 301 §7.2.7), the error reset.

#include "emulation/devices/emulated_emcy.h"

#include <gtest/gtest.h>

#include "emulation/devices/emulated_sdo_server.h"
#include "tests/emulation/devices/emulated_node_bench.h"

namespace forcesync::emulation::devices {
namespace {

using Clock = std::chrono::steady_clock;
using Bench = EmulatedNodeBench;

TEST(EmulatedEmcyTest, TheErrorRegisterFollowsTheCodesClass) {
  EXPECT_EQ(EmulatedEmcy::ErrorRegisterFor(0x2310), 0x03);  // generic | current
  EXPECT_EQ(EmulatedEmcy::ErrorRegisterFor(0x3210), 0x05);  // generic | voltage
  EXPECT_EQ(EmulatedEmcy::ErrorRegisterFor(0x4210), 0x09);  // generic | temperature
  EXPECT_EQ(EmulatedEmcy::ErrorRegisterFor(0x8130), 0x11);  // generic | communication
  EXPECT_EQ(EmulatedEmcy::ErrorRegisterFor(0x8210), 0x11);  // a PDO length error: communication
  EXPECT_EQ(EmulatedEmcy::ErrorRegisterFor(0x8611), 0x21);  // generic | device profile
  EXPECT_EQ(EmulatedEmcy::ErrorRegisterFor(0xFF0A), 0x81);  // generic | manufacturer
}

TEST(EmulatedEmcyTest, RaiseFillsTheRegisterTheHistoryAndSendsTheFrame) {
  Bench bench;
  EmulatedSdoServer sdo(bench.link(), Bench::Config());
  canopen::ObjectDictionary& od = sdo.dictionary();
  EmulatedEmcy emcy(bench.link(), od);
  emcy.Raise(0x8611, Clock::now());
  emcy.Raise(0x2310, Clock::now());
  EXPECT_EQ(od.Get({0x1001, 0}), 0x03);
  EXPECT_EQ(od.Get({0x1003, 0}), 2);
  EXPECT_EQ(od.Get({0x1003, 1}), 0x2310);  // newest first
  EXPECT_EQ(od.Get({0x1003, 2}), 0x8611);
  const auto sent = bench.Sent();
  ASSERT_EQ(sent.size(), 2u);
  EXPECT_EQ(sent[0], Bench::Frame(0x085, {0x11, 0x86, 0x21, 0, 0, 0, 0, 0}));
  EXPECT_EQ(sent[1], Bench::Frame(0x085, {0x10, 0x23, 0x03, 0, 0, 0, 0, 0}));
  EXPECT_EQ(emcy.last_error_code(), 0x2310);
  EXPECT_EQ(emcy.emcys_sent(), 2u);
  for (int i = 0; i < 6; ++i) emcy.Raise(0x1000, Clock::now());
  EXPECT_EQ(od.Get({0x1003, 0}), 5);  // five deep
  EXPECT_EQ(bench.Kinds().back(), "emcy");
}

TEST(EmulatedEmcyTest, ResetClearsTheRegisterAndSaysSoHistoryIsClearedApart) {
  Bench bench;
  EmulatedSdoServer sdo(bench.link(), Bench::Config());
  canopen::ObjectDictionary& od = sdo.dictionary();
  EmulatedEmcy emcy(bench.link(), od);
  emcy.Raise(0x8130, Clock::now());
  bench.Sent();
  emcy.Reset(Clock::now());
  EXPECT_EQ(od.Get({0x1001, 0}), 0);
  EXPECT_EQ(od.Get({0x1003, 1}), 0x8130);  // the history is kept
  const auto sent = bench.Sent();
  ASSERT_EQ(sent.size(), 1u);
  EXPECT_EQ(sent[0], Bench::Frame(0x085, {0, 0, 0, 0, 0, 0, 0, 0}));  // "error reset"
  emcy.ClearHistory();
  EXPECT_EQ(od.Get({0x1003, 1}), 0);
}

}  // namespace
}  // namespace forcesync::emulation::devices
