#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "hardware/can/can_frame_ring.h"
#include "hardware/can/can_transport.h"

namespace forcesync::emulation {

/// One CAN bus shared by several emulated nodes: the rig emulator's transport (the pty it plays
/// the adapter on, the cannelloni tunnel, …) split into one CanTransport port per node, as the
/// nodes of a real bus all hear every frame on it.
///
///   bus ──Receive──▶ every port's queue ──▶ node i's Receive()
///   node i's Send() ──▶ bus, and every other port's queue (the nodes hear each other)
///
/// A port's Receive() reads the bus first when its own queue is empty, handing each frame read to
/// every port; so whichever node is polled first, every node sees every frame once, in bus order.
/// fd(), stats(), uri() and Flush() are the bus's (a host polls the bus's fd once for all ports).
/// Parameters: the number of ports, 1..kMaxPorts; each port queues up to kQueueFrames frames
/// unread (a frame for a full queue is lost and counted in overruns()). Nothing allocates after
/// construction. Not thread-safe: the ports are used from one thread (the emulator's loop).
class CanBusFanout {
 public:
  static constexpr std::size_t kMaxPorts = 8;
  static constexpr std::size_t kQueueFrames = 256;

  /// `bus` must outlive the fan-out. std::invalid_argument for a port count outside
  /// 1..kMaxPorts.
  CanBusFanout(hardware::can::CanTransport& bus, std::size_t ports);
  ~CanBusFanout();
  CanBusFanout(const CanBusFanout&) = delete;
  CanBusFanout& operator=(const CanBusFanout&) = delete;

  hardware::can::CanTransport& port(std::size_t i);
  std::size_t ports() const { return ports_.size(); }
  /// Frames lost to full port queues.
  std::uint64_t overruns() const { return overruns_; }

 private:
  class Port;
  void Deliver(const hardware::can::CanFrame& frame, const Port* except);
  bool ReadBus();

  hardware::can::CanTransport& bus_;
  std::vector<std::unique_ptr<Port>> ports_;
  std::uint64_t overruns_ = 0;
};

}  // namespace forcesync::emulation
