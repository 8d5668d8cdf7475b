#pragma once

// Helpers of the hardware/can tests: bounded reads and writes on a pty master or a socket, free UDP
// ports on 127.0.0.1, and a scripted peer that plays an slcan adapter byte by byte.

#include <poll.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace forcesync::hardware::can::test {

/// Writes all of `bytes` to `fd` (non-blocking fds included), waiting at most 5 s in total.
bool WriteAll(int fd, const std::string& bytes);

/// Reads from `fd` until `text` ends what was read, or `timeout` passes; returns what was read.
std::string ReadUntil(int fd, const std::string& text,
                      std::chrono::milliseconds timeout = std::chrono::milliseconds(5000));

/// Reads what arrives on `fd` within `quiet` after the last byte (at most `limit` in total).
std::string ReadAvailable(int fd, std::chrono::milliseconds quiet = std::chrono::milliseconds(50),
                          std::chrono::milliseconds limit = std::chrono::milliseconds(5000));

/// Plays the adapter end of an slcan link on `fd` in a thread: for each step, reads until the
/// expected command has arrived, then writes the reply. Stops after the last step, or when a step
/// does not see its command within 5 s. received() is every byte read.
class ScriptedAdapter {
 public:
  struct Step {
    std::string expect;
    std::string reply;
  };
  ScriptedAdapter(int fd, std::vector<Step> steps);
  ~ScriptedAdapter();
  /// Waits for the thread; true if every expected command arrived.
  bool Finish();
  const std::string& received() const { return received_; }

 private:
  int fd_;
  std::vector<Step> steps_;
  std::string received_;
  bool ok_ = false;
  std::thread thread_;
};

/// The open sequence of SlcanTransport at 1 Mbit/s answered as a Lawicel adapter does (closed
/// channel: C refused with BEL).
std::vector<ScriptedAdapter::Step> LawicelOpenSteps(const std::string& bitrate_code = "8");

}  // namespace forcesync::hardware::can::test
