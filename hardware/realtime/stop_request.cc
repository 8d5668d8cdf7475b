#include "hardware/realtime/stop_request.h"

#include <stdexcept>

namespace forcesync::hardware::realtime {

std::atomic<bool> StopRequest::flag_{false};
std::atomic<int> StopRequest::signal_{0};
std::atomic<bool> StopRequest::installed_{false};
std::atomic<std::uint64_t> StopRequest::count_{0};
static_assert(std::atomic<std::uint64_t>::is_always_lock_free,
              "StopRequest counts requests in a signal handler: the counter must be lock-free");

void StopRequest::Handler(int signal) {
  signal_.store(signal, std::memory_order_relaxed);
  count_.fetch_add(1, std::memory_order_relaxed);
  flag_.store(true, std::memory_order_relaxed);
}

StopRequest::StopRequest() {
  if (installed_.exchange(true))
    throw std::logic_error("StopRequest: only one may be alive in a process");
  flag_.store(false);
  signal_.store(0);
  count_.store(0);
  struct sigaction action {};
  action.sa_handler = &StopRequest::Handler;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;  // no SA_RESTART: a blocking call returns EINTR and the loop looks
  sigaction(SIGINT, &action, &previous_int_);
  sigaction(SIGTERM, &action, &previous_term_);
}

StopRequest::~StopRequest() {
  sigaction(SIGINT, &previous_int_, nullptr);
  sigaction(SIGTERM, &previous_term_, nullptr);
  installed_.store(false);
}

}  // namespace forcesync::hardware::realtime
