#include "hardware/realtime/stop_request.h"

#include <gtest/gtest.h>

#include <csignal>

namespace forcesync::hardware::realtime {
namespace {

std::atomic<int> g_previous_calls{0};
void PreviousHandler(int) { g_previous_calls.fetch_add(1); }

TEST(StopRequest, SigintAndSigtermSetTheFlagAndThePreviousHandlersComeBack) {
  struct sigaction mine {};
  mine.sa_handler = &PreviousHandler;
  sigemptyset(&mine.sa_mask);
  struct sigaction saved_int {
  }, saved_term{};
  sigaction(SIGINT, &mine, &saved_int);
  sigaction(SIGTERM, &mine, &saved_term);
  {
    StopRequest stop;
    EXPECT_FALSE(stop.requested());
    std::raise(SIGINT);
    EXPECT_TRUE(stop.requested());
    EXPECT_EQ(stop.signal_number(), SIGINT);
    std::raise(SIGTERM);
    EXPECT_EQ(stop.signal_number(), SIGTERM);
    EXPECT_EQ(stop.requests(),
              2u);  // each request counted: the second one is the operator insisting
    EXPECT_EQ(g_previous_calls.load(), 0);  // ours, not the previous one
    EXPECT_THROW(StopRequest second, std::logic_error);
  }
  std::raise(SIGINT);  // restored
  EXPECT_EQ(g_previous_calls.load(), 1);
  sigaction(SIGINT, &saved_int, nullptr);
  sigaction(SIGTERM, &saved_term, nullptr);
  StopRequest again;  // one may be made again after the first is gone
  EXPECT_FALSE(again.requested());
  EXPECT_EQ(again.requests(), 0u);
  again.Request();
  EXPECT_TRUE(again.requested());
  EXPECT_EQ(again.requests(), 1u);
}

}  // namespace
}  // namespace forcesync::hardware::realtime
