// Once open, Send() and Receive() allocate nothing (counted with tests/support's allocator).

#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "hardware/can/cannelloni_transport.h"
#include "hardware/can/slcan_adapter_transport.h"
#include "hardware/can/slcan_transport.h"
#include "tests/hardware/can/can_test_util.h"
#include "tests/support/counting_allocator.h"
#include "tests/support/free_udp_port.h"

namespace forcesync::hardware::can {
namespace {

using namespace std::chrono_literals;

// Sends `count` frames each way between `a` and `b` and checks what arrives; returns false on a
// mismatch (no gtest macros inside the counted region: they may allocate).
bool Exchange(CanTransport& a, CanTransport& b, int count) {
  for (int i = 0; i < count; ++i) {
    const CanFrame f = CanFrame::Extended(static_cast<std::uint32_t>(i),
                                          {static_cast<std::uint8_t>(i), 0x5A, 0xA5});
    CanFrame got;
    if (!a.Send(f) || !a.Flush() || !b.Receive(&got, 5s) || !(got == f)) return false;
    const CanFrame r = CanFrame::Remote(static_cast<std::uint32_t>(i) & 0x7FF, 8);
    if (!b.Send(r) || !b.Flush() || !a.Receive(&got, 5s) || !(got == r)) return false;
    if (a.Receive(&got, 0us)) return false;  // nothing else pending
  }
  return true;
}

TEST(NoAllocationTest, SlcanHostAndAdapter) {
  auto adapter = SlcanAdapterTransport::OnNewPseudoTerminal();
  std::atomic<bool> opened{false};
  std::thread serve([&] {
    CanFrame frame;
    const auto deadline = std::chrono::steady_clock::now() + 10s;
    while (!opened && std::chrono::steady_clock::now() < deadline) adapter->Receive(&frame, 10ms);
  });
  std::unique_ptr<SlcanTransport> host;
  try {
    host = std::make_unique<SlcanTransport>(adapter->uri(), adapter->slave_path(),
                                            SlcanTransport::Options{});
  } catch (...) {
    opened = true;
    serve.join();
    throw;
  }
  opened = true;
  serve.join();
  ASSERT_TRUE(Exchange(*host, *adapter, 10));  // warm up
  long allocations = 0;
  bool ok = false;
  {
    forcesync::test::AllocationCounter counter;
    ok = Exchange(*host, *adapter, 500);
    allocations = counter.count();
  }
  EXPECT_TRUE(ok);
  EXPECT_EQ(allocations, 0);
}

TEST(NoAllocationTest, CannelloniPair) {
  std::unique_ptr<CannelloniTransport> a, b;
  for (int attempt = 0; attempt < 5 && !b; ++attempt) {
    const std::uint16_t b_port = forcesync::test::FreeUdpPort();
    CannelloniTransport::Options ao;
    ao.host = "127.0.0.1";
    ao.port = b_port;
    ao.local_port = 0;
    a = std::make_unique<CannelloniTransport>("cannelloni:a", ao);
    CannelloniTransport::Options bo;
    bo.host = "127.0.0.1";
    bo.port = a->local_port();
    bo.local_port = b_port;
    bo.batch = true;
    try {
      b = std::make_unique<CannelloniTransport>("cannelloni:b", bo);
    } catch (const CanError&) {
    }
  }
  ASSERT_TRUE(b);
  ASSERT_TRUE(Exchange(*a, *b, 10));
  long allocations = 0;
  bool ok = false;
  {
    forcesync::test::AllocationCounter counter;
    ok = Exchange(*a, *b, 500);
    allocations = counter.count();
  }
  EXPECT_TRUE(ok);
  EXPECT_EQ(allocations, 0);
}

}  // namespace
}  // namespace forcesync::hardware::can
