#pragma once

#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <string>
#include <string_view>
#include <utility>

#include "hardware/can/can_transport.h"
#include "hardware/canopen/object_address.h"

namespace forcesync::emulation::devices {

namespace can = hardware::can;
namespace canopen = hardware::canopen;

/// One protocol event of an emulated node, for its log (the rig emulator writes them as JSON
/// lines, docs/rig_emulator.md).
struct Epos2EmulatorEvent {
  std::chrono::steady_clock::time_point time{};
  /// What happened: "boot-up", "nmt", "sdo-upload", "sdo-download", "sdo-abort", "sdo-ignored",
  /// "rpdo", "rpdo-refused", "sync", "tpdo", "heartbeat-stopped", "master-heartbeat-lost",
  /// "402-state", "fault", "fault-reset", "emcy", "mode", "profile-target", "knob".
  std::string_view kind;
  std::uint8_t node = 0;
  canopen::ObjectAddress address{};  ///< the object of an SDO, or the PDO's COB-ID in .index
  std::int64_t value = 0;            ///< the value written/read, or the new state/mode
  std::uint32_t code = 0;            ///< SDO abort code or EMCY error code
  std::string detail;                ///< a readable sentence (empty for the 1 kHz SYNC/PDO events)
};

/// What the services of one emulated node share: the bus they speak on, the node id, the log,
/// and the response latency knob. Frames go out at once (Send: NMT boot-up, heartbeats, EMCY —
/// what the firmware sends by itself) or as responses (Respond: SDO responses and TPDOs, which
/// the latency knob holds back by `response_latency()` and SendDue() releases in order).
///
/// Not thread-safe: the node emulator that owns it serialises every call. Allocates only in the
/// log callback and when the latency queue grows.
class EmulatedNodeLink {
 public:
  using Clock = std::chrono::steady_clock;
  using Log = std::function<void(const Epos2EmulatorEvent&)>;

  /// `bus` must outlive the link. `log` may be empty (no log).
  EmulatedNodeLink(can::CanTransport& bus, std::uint8_t node_id, Log log);

  std::uint8_t node_id() const { return node_id_; }
  can::CanTransport& bus() { return bus_; }

  /// Sends `frame` now (the transport's Send: never blocks).
  void Send(const can::CanFrame& frame) { bus_.Send(frame); }
  /// Sends a response: now, or response_latency() later.
  void Respond(const can::CanFrame& frame, Clock::time_point now);
  /// Sends the held responses whose time has come, oldest first.
  void SendDue(Clock::time_point now);
  /// When the next held response is due (Clock::time_point::max() if none).
  Clock::time_point next_due() const;
  /// Forgets the held responses (NMT reset communication: the node's queues are cleared).
  void DropHeld() { held_.clear(); }

  /// ≥ 0 (std::invalid_argument otherwise); applies to responses from now on.
  void SetResponseLatency(Clock::duration latency);
  Clock::duration response_latency() const { return latency_; }

  /// One event to the log callback, if there is one.
  void Record(Clock::time_point time, std::string_view kind, canopen::ObjectAddress address = {},
              std::int64_t value = 0, std::uint32_t code = 0, std::string detail = {}) const;

 private:
  can::CanTransport& bus_;
  std::uint8_t node_id_;
  Log log_;
  Clock::duration latency_{};
  std::deque<std::pair<Clock::time_point, can::CanFrame>> held_;
};

}  // namespace forcesync::emulation::devices
