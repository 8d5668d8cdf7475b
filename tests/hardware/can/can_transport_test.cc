// OpenCanTransport: the URI picks the transport, and errors name the URI.

#include "hardware/can/can_transport.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "hardware/can/cannelloni_transport.h"
#include "hardware/can/slcan_adapter_transport.h"
#include "hardware/can/slcan_transport.h"
#include "tests/hardware/can/can_test_util.h"
#include "tests/support/free_udp_port.h"

namespace forcesync::hardware::can {
namespace {

using ::testing::HasSubstr;
using namespace std::chrono_literals;

TEST(OpenCanTransportTest, SlcanUriOpensTheHostSideAtTheBitrateGiven) {
  auto adapter = SlcanAdapterTransport::OnNewPseudoTerminal();
  std::atomic<bool> done{false};
  std::thread serve([&] {
    CanFrame frame;
    const auto deadline = std::chrono::steady_clock::now() + 10s;
    while (!done && std::chrono::steady_clock::now() < deadline) adapter->Receive(&frame, 10ms);
  });
  const std::string uri = adapter->uri() + "?bitrate=500000";
  std::unique_ptr<CanTransport> t;
  try {
    t = OpenCanTransport(uri);
  } catch (...) {
    done = true;
    serve.join();
    throw;
  }
  done = true;
  serve.join();
  ASSERT_NE(dynamic_cast<SlcanTransport*>(t.get()), nullptr);
  EXPECT_EQ(t->uri(), uri);
  EXPECT_EQ(adapter->bitrate(), 500000u);
  EXPECT_TRUE(adapter->channel_open());
  ASSERT_TRUE(t->Send(CanFrame::Standard(0x77, {7})));
  CanFrame got;
  ASSERT_TRUE(adapter->Receive(&got, 5s));
  EXPECT_EQ(got, CanFrame::Standard(0x77, {7}));
}

TEST(OpenCanTransportTest, CannelloniUri) {
  const std::uint16_t port = forcesync::test::FreeUdpPort();
  const std::string uri = "cannelloni:127.0.0.1:" + std::to_string(port) + "?local=0&batch=on";
  auto t = OpenCanTransport(uri);
  auto* c = dynamic_cast<CannelloniTransport*>(t.get());
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(t->uri(), uri);
  EXPECT_NE(c->local_port(), 0);
  ASSERT_TRUE(t->Send(CanFrame::Standard(0x1)));
  EXPECT_EQ(c->queued_frames(), 1);  // batch=on
}

TEST(OpenCanTransportTest, ErrorsNameTheUri) {
  try {
    OpenCanTransport("slcan:/dev/fs-no-such-tty?bitrate=125000");
    FAIL();
  } catch (const CanError& e) {
    EXPECT_THAT(e.what(), HasSubstr("slcan:/dev/fs-no-such-tty?bitrate=125000: cannot open"));
  }
  EXPECT_THROW(OpenCanTransport("slcan:/dev/ttyACM0?bitrate=1"), std::invalid_argument);
  EXPECT_THROW(OpenCanTransport("udp:127.0.0.1:1"), std::invalid_argument);
  EXPECT_THROW(OpenCanTransport("socketcan:fsnoexist0"), CanError);
}

}  // namespace
}  // namespace forcesync::hardware::can
