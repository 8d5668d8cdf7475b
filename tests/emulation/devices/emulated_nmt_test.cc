// The NMT slave: boot-up message, the module control commands (for this node and for all), the
// resets handed back to the node, and frames that are not commands for it.

#include "emulation/devices/emulated_nmt.h"

#include <gtest/gtest.h>

#include "tests/emulation/devices/emulated_node_bench.h"

namespace forcesync::emulation::devices {
namespace {

using canopen::NmtState;
using Clock = std::chrono::steady_clock;
using Bench = EmulatedNodeBench;

TEST(EmulatedNmtTest, BootSendsTheBootUpMessageAndEntersPreOperational) {
  Bench bench;
  EmulatedNmt nmt(bench.link());
  EXPECT_FALSE(nmt.booted());
  nmt.Boot(Clock::now());
  EXPECT_TRUE(nmt.booted());
  EXPECT_EQ(nmt.state(), NmtState::kPreOperational);
  const auto sent = bench.Sent();
  ASSERT_EQ(sent.size(), 1u);
  EXPECT_EQ(sent[0], Bench::Frame(0x705, {0x00}));  // 0x700 + node, state 0 (boot-up)
  EXPECT_EQ(bench.Kinds(), std::vector<std::string>{"boot-up"});
}

TEST(EmulatedNmtTest, CommandsForThisNodeOrAllChangeTheState) {
  Bench bench;
  EmulatedNmt nmt(bench.link());
  nmt.Boot(Clock::now());
  EXPECT_EQ(nmt.Command(Bench::Frame(0x000, {0x01, 5}), Clock::now()), EmulatedNmt::Reset::kNone);
  EXPECT_TRUE(nmt.operational());
  EXPECT_EQ(nmt.Command(Bench::Frame(0x000, {0x02, 0}), Clock::now()), EmulatedNmt::Reset::kNone);
  EXPECT_EQ(nmt.state(), NmtState::kStopped);  // node 0: all nodes
  nmt.Command(Bench::Frame(0x000, {0x80, 5}), Clock::now());
  EXPECT_EQ(nmt.state(), NmtState::kPreOperational);
  // Another node's command, a malformed one and an unknown command byte change nothing.
  nmt.Command(Bench::Frame(0x000, {0x01, 6}), Clock::now());
  nmt.Command(Bench::Frame(0x000, {0x01}), Clock::now());
  nmt.Command(Bench::Frame(0x000, {0x55, 5}), Clock::now());
  EXPECT_EQ(nmt.state(), NmtState::kPreOperational);
  EXPECT_EQ(bench.Kinds(), (std::vector<std::string>{"boot-up", "nmt", "nmt", "nmt"}));
  EXPECT_TRUE(EmulatedNmt::IsNmtFrame(Bench::Frame(0x000, {})));
  EXPECT_FALSE(EmulatedNmt::IsNmtFrame(Bench::Frame(0x080, {})));
}

TEST(EmulatedNmtTest, ResetsAreHandedToTheNodeWhichBootsAgain) {
  Bench bench;
  EmulatedNmt nmt(bench.link());
  nmt.Boot(Clock::now());
  nmt.Command(Bench::Frame(0x000, {0x01, 5}), Clock::now());
  bench.Sent();
  EXPECT_EQ(nmt.Command(Bench::Frame(0x000, {0x82, 5}), Clock::now()),
            EmulatedNmt::Reset::kCommunication);
  EXPECT_FALSE(nmt.booted());
  EXPECT_TRUE(bench.Sent().empty());  // the boot-up is the node's, after its reset
  nmt.Boot(Clock::now());
  EXPECT_EQ(nmt.state(), NmtState::kPreOperational);
  EXPECT_EQ(bench.Sent().size(), 1u);
  EXPECT_EQ(nmt.Command(Bench::Frame(0x000, {0x81, 0}), Clock::now()), EmulatedNmt::Reset::kNode);
}

}  // namespace
}  // namespace forcesync::emulation::devices
