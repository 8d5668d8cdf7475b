#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>

#include "emulation/devices/emulated_node_link.h"
#include "hardware/canopen/heartbeat_consumer.h"
#include "hardware/canopen/nmt.h"
#include "hardware/canopen/object_dictionary.h"

namespace forcesync::emulation::devices {

/// The heartbeats of one emulated node, both ways (CiA 301 §7.2.8.3.2):
/// - producer: every 0x1017 ms (0: none) a heartbeat with the NMT state, the first one a period
///   after the boot-up (Restart) or at once after 0x1017 is written (ProducerTimeWritten); the
///   fault knob StopAt(at) stops it from `at` on (logged "heartbeat-stopped"), Resume() restarts
///   it now;
/// - consumer: of the node and time in 0x1016:01 (node << 16 | ms; 0 or a node outside 1..127:
///   none), configured whenever 0x1016:01 is written or reset (Configure). Monitoring starts with
///   the first heartbeat of that node, as CiA 301 says; PollConsumer() reports the loss once,
///   logged "master-heartbeat-lost" with `why` — the node then faults (the EPOS2: EMCY 0x8130).
/// Not thread-safe.
class EmulatedHeartbeats {
 public:
  using Clock = std::chrono::steady_clock;

  /// `od` must hold 0x1016:01 and 0x1017.
  EmulatedHeartbeats(EmulatedNodeLink& link, const canopen::ObjectDictionary& od)
      : link_(link), od_(od) {}

  void Restart(Clock::time_point now);
  void ProducerTimeWritten(Clock::time_point now) { next_heartbeat_ = now; }
  void Configure();

  /// A frame of the watched node's heartbeat id: taken (true), whether it decodes or not.
  bool HandleFrame(const can::CanFrame& frame, Clock::time_point now);
  /// True once when the watched heartbeat became overdue; `*why` says which and for how long.
  bool PollConsumer(Clock::time_point now, std::string* why);
  /// The stop knob's time, then the producer's heartbeat if due (with `state`).
  void PollProducer(Clock::time_point now, canopen::NmtState state);
  /// The earliest of the producer's next heartbeat, the stop knob, the consumer's deadline.
  Clock::time_point deadline() const;

  void StopAt(Clock::time_point at);
  void Resume(Clock::time_point now);
  /// The loss is forgotten (a fault reset of the node).
  void ClearLoss() { master_lost_ = false; }

  bool stopped() const { return stopped_; }
  bool master_lost() const { return master_lost_; }
  std::uint64_t heartbeats_sent() const { return sent_; }

 private:
  std::int64_t period_ms() const;

  EmulatedNodeLink& link_;
  const canopen::ObjectDictionary& od_;
  Clock::time_point next_heartbeat_{};
  std::optional<Clock::time_point> stop_at_;
  bool stopped_ = false;
  std::uint8_t consumer_node_ = 0;
  std::optional<canopen::HeartbeatConsumer> consumer_;
  bool master_lost_ = false;
  std::uint64_t sent_ = 0;
};

}  // namespace forcesync::emulation::devices
