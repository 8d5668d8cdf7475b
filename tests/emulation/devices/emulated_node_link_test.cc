// The link the services of an emulated node share: responses held by the latency knob and sent
// in order when due, frames of the firmware's own sent at once, the log.

#include "emulation/devices/emulated_node_link.h"

#include <gtest/gtest.h>

#include "tests/emulation/devices/emulated_node_bench.h"

namespace forcesync::emulation::devices {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

TEST(EmulatedNodeLinkTest, ResponsesWaitForTheLatencyInOrderOwnFramesDoNot) {
  EmulatedNodeBench bench;
  EmulatedNodeLink& link = bench.link();
  const Clock::time_point t0 = Clock::now();
  link.SetResponseLatency(10ms);
  link.Respond(EmulatedNodeBench::Frame(0x585, {1}), t0);
  link.Respond(EmulatedNodeBench::Frame(0x185, {2}), t0 + 1ms);
  link.Send(EmulatedNodeBench::Frame(0x085, {3}));  // an EMCY goes at once
  std::vector<can::CanFrame> sent = bench.Sent();
  ASSERT_EQ(sent.size(), 1u);
  EXPECT_EQ(sent[0].id, 0x085u);
  EXPECT_EQ(link.next_due(), t0 + 10ms);
  link.SendDue(t0 + 10ms);  // the first only
  sent = bench.Sent();
  ASSERT_EQ(sent.size(), 1u);
  EXPECT_EQ(sent[0].id, 0x585u);
  link.SendDue(t0 + 11ms);
  sent = bench.Sent();
  ASSERT_EQ(sent.size(), 1u);
  EXPECT_EQ(sent[0].id, 0x185u);
  EXPECT_EQ(link.next_due(), Clock::time_point::max());
}

TEST(EmulatedNodeLinkTest, HeldResponsesAreDroppedAtAResetAndLatencyIsChecked) {
  EmulatedNodeBench bench;
  EmulatedNodeLink& link = bench.link();
  link.SetResponseLatency(5ms);
  link.Respond(EmulatedNodeBench::Frame(0x585, {1}), Clock::now());
  link.DropHeld();
  link.SendDue(Clock::now() + 1s);
  EXPECT_TRUE(bench.Sent().empty());
  EXPECT_THROW(link.SetResponseLatency(-1ms), std::invalid_argument);
  link.SetResponseLatency(0ms);
  link.Respond(EmulatedNodeBench::Frame(0x585, {2}), Clock::now());  // no latency: at once
  EXPECT_EQ(bench.Sent().size(), 1u);
}

TEST(EmulatedNodeLinkTest, EventsCarryTheNodeAndTheirFields) {
  EmulatedNodeBench bench;
  bench.link().Record(Clock::now(), "knob", {0x1017, 0}, 7, 0x1234, "a sentence");
  ASSERT_EQ(bench.events().size(), 1u);
  const Epos2EmulatorEvent& e = bench.events()[0];
  EXPECT_EQ(e.kind, "knob");
  EXPECT_EQ(e.node, EmulatedNodeBench::kNode);
  EXPECT_EQ(e.address.index, 0x1017);
  EXPECT_EQ(e.value, 7);
  EXPECT_EQ(e.code, 0x1234u);
  EXPECT_EQ(e.detail, "a sentence");
}

}  // namespace
}  // namespace forcesync::emulation::devices
