#include "emulation/can_bus_fanout.h"

#include <gtest/gtest.h>

#include <chrono>
#include <memory>

#include "hardware/can/virtual_can_bus.h"

namespace forcesync::emulation {
namespace {

using hardware::can::CanFrame;
using std::chrono::microseconds;

CanFrame Frame(std::uint32_t id, std::uint8_t byte) {
  CanFrame f;
  f.id = id;
  f.dlc = 1;
  f.data[0] = byte;
  return f;
}

// Whichever port reads first, every port gets every frame of the bus once, in bus order.
TEST(CanBusFanoutTest, EveryPortHearsEveryFrameOfTheBusInOrder) {
  hardware::can::VirtualCanBus bus;
  auto master = bus.Connect("master");
  auto rig = bus.Connect("rig");
  CanBusFanout fanout(*rig, 2);
  ASSERT_TRUE(master->Send(Frame(0x601, 1)));
  ASSERT_TRUE(master->Send(Frame(0x602, 2)));
  CanFrame f;
  for (const std::size_t port : {std::size_t{1}, std::size_t{0}}) {
    ASSERT_TRUE(fanout.port(port).Receive(&f, microseconds(100000))) << port;
    EXPECT_EQ(f.id, 0x601u);
    ASSERT_TRUE(fanout.port(port).Receive(&f, microseconds(0)));
    EXPECT_EQ(f.id, 0x602u);
    EXPECT_FALSE(fanout.port(port).Receive(&f, microseconds(0)));
  }
  EXPECT_EQ(fanout.port(0).fd(), rig->fd());
  EXPECT_EQ(fanout.overruns(), 0u);
}

// A node's frame goes to the bus and to the other nodes, not back to itself.
TEST(CanBusFanoutTest, ANodesFrameReachesTheBusAndTheOtherNodes) {
  hardware::can::VirtualCanBus bus;
  auto master = bus.Connect("master");
  auto rig = bus.Connect("rig");
  CanBusFanout fanout(*rig, 3);
  ASSERT_TRUE(fanout.port(0).Send(Frame(0x701, 5)));
  CanFrame f;
  ASSERT_TRUE(master->Receive(&f, microseconds(100000)));
  EXPECT_EQ(f.id, 0x701u);
  EXPECT_FALSE(fanout.port(0).Receive(&f, microseconds(0)));
  for (const std::size_t port : {std::size_t{1}, std::size_t{2}}) {
    ASSERT_TRUE(fanout.port(port).Receive(&f, microseconds(0)));
    EXPECT_EQ(f.id, 0x701u);
    EXPECT_EQ(f.data[0], 5);
  }
}

TEST(CanBusFanoutTest, AFullQueueLosesAndCountsTheFrame) {
  hardware::can::VirtualCanBus bus;
  auto rig = bus.Connect("rig");
  CanBusFanout fanout(*rig, 2);
  for (std::size_t i = 0; i < CanBusFanout::kQueueFrames + 3; ++i)
    fanout.port(0).Send(Frame(0x181, static_cast<std::uint8_t>(i)));
  EXPECT_EQ(fanout.overruns(), 3u);
  CanFrame f;
  ASSERT_TRUE(fanout.port(1).Receive(&f, microseconds(0)));
  EXPECT_EQ(f.data[0], 0);
}

TEST(CanBusFanoutTest, ThePortCountIsChecked) {
  hardware::can::VirtualCanBus bus;
  auto rig = bus.Connect("rig");
  EXPECT_THROW(CanBusFanout(*rig, 0), std::invalid_argument);
  EXPECT_THROW(CanBusFanout(*rig, CanBusFanout::kMaxPorts + 1), std::invalid_argument);
}

}  // namespace
}  // namespace forcesync::emulation
