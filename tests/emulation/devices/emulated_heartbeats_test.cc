// Both heartbeats of an emulated node: the producer's period and its stop knob, the consumer of
// 0x1016:01 (monitoring from the first heartbeat, the loss reported once, reconfigured by a
// write).

#include "emulation/devices/emulated_heartbeats.h"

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

class EmulatedHeartbeatsTest : public ::testing::Test {
 protected:
  Bench bench_;
  EmulatedSdoServer sdo_{bench_.link(), Bench::Config()};
  canopen::ObjectDictionary& od_ = sdo_.dictionary();
  EmulatedHeartbeats heartbeats_{bench_.link(), od_};
  const Clock::time_point t0_ = Clock::now();
};

TEST_F(EmulatedHeartbeatsTest, TheProducerSendsEveryPeriodWithTheNmtState) {
  od_.Set(object::kProducerHeartbeatTime, 10);
  heartbeats_.Restart(t0_);
  EXPECT_EQ(heartbeats_.deadline(), t0_ + 10ms);
  heartbeats_.PollProducer(t0_ + 9ms, NmtState::kPreOperational);
  EXPECT_TRUE(bench_.Sent().empty());
  heartbeats_.PollProducer(t0_ + 10ms, NmtState::kPreOperational);
  heartbeats_.PollProducer(t0_ + 20ms, NmtState::kOperational);
  const auto sent = bench_.Sent();
  ASSERT_EQ(sent.size(), 2u);
  EXPECT_EQ(sent[0], Bench::Frame(0x705, {0x7F}));
  EXPECT_EQ(sent[1], Bench::Frame(0x705, {0x05}));
  EXPECT_EQ(heartbeats_.heartbeats_sent(), 2u);
  // A write of 0x1017 sends the next one at once.
  heartbeats_.ProducerTimeWritten(t0_ + 21ms);
  EXPECT_EQ(heartbeats_.deadline(), t0_ + 21ms);
  // 0: no heartbeat.
  od_.Set(object::kProducerHeartbeatTime, 0);
  heartbeats_.PollProducer(t0_ + 1s, NmtState::kOperational);
  EXPECT_EQ(heartbeats_.deadline(), Clock::time_point::max());
}

TEST_F(EmulatedHeartbeatsTest, TheStopKnobStopsItAtItsTimeAndResumeRestartsIt) {
  od_.Set(object::kProducerHeartbeatTime, 10);
  heartbeats_.Restart(t0_);
  heartbeats_.StopAt(t0_ + 15ms);
  heartbeats_.PollProducer(t0_ + 10ms, NmtState::kOperational);
  heartbeats_.PollProducer(t0_ + 15ms, NmtState::kOperational);
  heartbeats_.PollProducer(t0_ + 40ms, NmtState::kOperational);
  EXPECT_EQ(bench_.Sent().size(), 1u);  // the one at 10 ms
  EXPECT_TRUE(heartbeats_.stopped());
  heartbeats_.Resume(t0_ + 50ms);
  heartbeats_.PollProducer(t0_ + 50ms, NmtState::kOperational);
  EXPECT_EQ(bench_.Sent().size(), 1u);
  EXPECT_FALSE(heartbeats_.stopped());
  const auto kinds = bench_.Kinds();
  EXPECT_EQ(kinds, (std::vector<std::string>{"knob", "heartbeat-stopped", "knob"}));
}

TEST_F(EmulatedHeartbeatsTest, TheConsumerWatchesFromTheFirstHeartbeatAndReportsTheLossOnce) {
  od_.Set(object::kConsumerHeartbeatTime, (0x7F << 16) | 100);  // node 127, 100 ms
  heartbeats_.Configure();
  std::string why;
  EXPECT_FALSE(heartbeats_.PollConsumer(t0_ + 1s, &why));  // not seen yet: not watched
  EXPECT_TRUE(heartbeats_.HandleFrame(Bench::Frame(0x77F, {0x05}), t0_ + 1s));
  EXPECT_FALSE(heartbeats_.HandleFrame(Bench::Frame(0x77E, {0x05}), t0_ + 1s));  // another node
  EXPECT_FALSE(heartbeats_.PollConsumer(t0_ + 1s + 99ms, &why));
  EXPECT_TRUE(heartbeats_.PollConsumer(t0_ + 1s + 101ms, &why));
  EXPECT_EQ(why, "no heartbeat of node 127 for 100 ms (0x1016:01)");
  EXPECT_TRUE(heartbeats_.master_lost());
  EXPECT_FALSE(heartbeats_.PollConsumer(t0_ + 2s, &why));  // once
  EXPECT_EQ(bench_.Kinds(), std::vector<std::string>{"master-heartbeat-lost"});
  heartbeats_.ClearLoss();
  EXPECT_FALSE(heartbeats_.master_lost());
  // 0 (or a node out of 1..127): no consumer, no frame taken.
  od_.Set(object::kConsumerHeartbeatTime, 0);
  heartbeats_.Configure();
  EXPECT_FALSE(heartbeats_.HandleFrame(Bench::Frame(0x77F, {0x05}), t0_ + 3s));
}

}  // namespace
}  // namespace forcesync::emulation::devices
