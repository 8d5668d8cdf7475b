#include "tests/hardware/can/can_test_util.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>

#include <algorithm>
#include <cerrno>

namespace forcesync::hardware::can::test {
namespace {

using Clock = std::chrono::steady_clock;

int MillisLeft(Clock::time_point deadline) {
  const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
  return left.count() < 0 ? 0 : static_cast<int>(left.count());
}

}  // namespace

bool WriteAll(int fd, const std::string& bytes) {
  const auto deadline = Clock::now() + std::chrono::seconds(5);
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && errno != EAGAIN && errno != EINTR) return false;
    pollfd p{fd, POLLOUT, 0};
    if (::poll(&p, 1, MillisLeft(deadline)) <= 0) return false;
  }
  return true;
}

std::string ReadUntil(int fd, const std::string& text, std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  std::string got;
  while (got.size() < text.size() ||
         got.compare(got.size() - text.size(), text.size(), text) != 0) {
    char buffer[256];
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n > 0) {
      got.append(buffer, static_cast<std::size_t>(n));
      continue;
    }
    if (n < 0 && errno != EAGAIN && errno != EINTR) break;
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, MillisLeft(deadline)) <= 0) break;
  }
  return got;
}

std::string ReadAvailable(int fd, std::chrono::milliseconds quiet,
                          std::chrono::milliseconds limit) {
  const auto deadline = Clock::now() + limit;
  std::string got;
  for (;;) {
    char buffer[4096];
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n > 0) {
      got.append(buffer, static_cast<std::size_t>(n));
      if (Clock::now() >= deadline) break;
      continue;
    }
    if (n < 0 && errno != EAGAIN && errno != EINTR) break;
    pollfd p{fd, POLLIN, 0};
    const int wait = std::min(static_cast<int>(quiet.count()), MillisLeft(deadline));
    if (::poll(&p, 1, wait) <= 0) break;
  }
  return got;
}

ScriptedAdapter::ScriptedAdapter(int fd, std::vector<Step> steps)
    : fd_(fd), steps_(std::move(steps)) {
  thread_ = std::thread([this] {
    std::size_t seen = 0;  // bytes of received_ already matched by earlier steps
    for (const Step& step : steps_) {
      const auto deadline = Clock::now() + std::chrono::seconds(5);
      for (;;) {
        const std::size_t at = received_.find(step.expect, seen);
        if (at != std::string::npos) {
          seen = at + step.expect.size();
          break;
        }
        char buffer[256];
        const ssize_t n = ::read(fd_, buffer, sizeof buffer);
        if (n > 0) {
          received_.append(buffer, static_cast<std::size_t>(n));
          continue;
        }
        pollfd p{fd_, POLLIN, 0};
        if (Clock::now() >= deadline || ::poll(&p, 1, MillisLeft(deadline)) < 0) return;
      }
      if (!step.reply.empty() && !WriteAll(fd_, step.reply)) return;
    }
    ok_ = true;
  });
}

ScriptedAdapter::~ScriptedAdapter() {
  if (thread_.joinable()) thread_.join();
}

bool ScriptedAdapter::Finish() {
  if (thread_.joinable()) thread_.join();
  return ok_;
}

std::vector<ScriptedAdapter::Step> LawicelOpenSteps(const std::string& bitrate_code) {
  return {{"C\r", "\a"}, {"S" + bitrate_code + "\r", "\r"}, {"V\r", "V1013\r"}, {"O\r", "\r"}};
}

}  // namespace forcesync::hardware::can::test
