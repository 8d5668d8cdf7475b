#pragma once

#include <atomic>
#include <csignal>
#include <cstdint>

namespace forcesync::hardware::realtime {

/// Ctrl-C (SIGINT) and SIGTERM as a request for a controlled stop: while a StopRequest is alive,
/// either signal sets a flag (nothing else happens in the handler: it is async-signal-safe) that
/// the loop reads each tick; the previous handlers come back when it is destroyed. One at a time
/// per process (std::logic_error otherwise). A second Ctrl-C while a stop is already requested is
/// still only a request, counted (requests()): the loop decides how to stop.
class StopRequest {
 public:
  StopRequest();
  ~StopRequest();
  StopRequest(const StopRequest&) = delete;
  StopRequest& operator=(const StopRequest&) = delete;

  bool requested() const { return flag_.load(std::memory_order_relaxed); }
  int signal_number() const { return signal_.load(std::memory_order_relaxed); }
  /// How many requests came (signals and Request()): a loop that is already stopping tells a
  /// further request (the operator insisting) by this count going up.
  std::uint64_t requests() const { return count_.load(std::memory_order_relaxed); }
  /// Sets the flag as a signal would (tests, and a caller's own stop button).
  void Request() {
    count_.fetch_add(1, std::memory_order_relaxed);
    flag_.store(true, std::memory_order_relaxed);
  }

 private:
  static void Handler(int signal);
  static std::atomic<bool> flag_;
  static std::atomic<int> signal_;
  static std::atomic<std::uint64_t> count_;  // lock-free on the targets built for
  static std::atomic<bool> installed_;
  struct sigaction previous_int_ {};
  struct sigaction previous_term_ {};
};

}  // namespace forcesync::hardware::realtime
