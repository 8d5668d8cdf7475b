#include "live/spsc_queue.h"

#include <gtest/gtest.h>

#include <atomic>
#include <thread>
#include <vector>

namespace forcesync::live {
namespace {

TEST(SpscQueue, KeepsOrderAndRefusesWhenFull) {
  SpscQueue<int> q(3);
  EXPECT_TRUE(q.TryPush(1));
  EXPECT_TRUE(q.TryPush(2));
  EXPECT_TRUE(q.TryPush(3));
  EXPECT_FALSE(q.TryPush(4));  // full: the caller drops and counts
  int v = 0;
  ASSERT_TRUE(q.TryPop(&v));
  EXPECT_EQ(v, 1);
  EXPECT_TRUE(q.TryPush(5));
  std::vector<int> rest;
  while (q.TryPop(&v)) rest.push_back(v);
  EXPECT_EQ(rest, (std::vector<int>{2, 3, 5}));
  EXPECT_FALSE(q.TryPop(&v));
}

TEST(SpscQueue, RefusesCapacityZero) { EXPECT_THROW(SpscQueue<int>(0), std::invalid_argument); }

// A producer that never waits against a slow consumer: every message is either received, in
// order, or refused at the push (counted); none is lost or duplicated.
TEST(SpscQueue, ConcurrentProducerNeverBlocksAndLosesNothingUncounted) {
  constexpr long kMessages = 200000;
  SpscQueue<long> q(64);
  std::atomic<bool> done{false};
  long refused = 0;
  std::vector<long> received;
  received.reserve(kMessages);
  std::thread consumer([&] {
    long v = 0;
    while (!done.load() || q.size_approx() > 0) {
      if (q.TryPop(&v)) {
        received.push_back(v);
      } else {
        std::this_thread::yield();
      }
    }
  });
  for (long i = 0; i < kMessages; ++i)
    if (!q.TryPush(i)) ++refused;
  done.store(true);
  consumer.join();
  EXPECT_EQ(static_cast<long>(received.size()) + refused, kMessages);
  for (size_t i = 1; i < received.size(); ++i) ASSERT_LT(received[i - 1], received[i]);
}

}  // namespace
}  // namespace forcesync::live
