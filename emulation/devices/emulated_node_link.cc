#include "emulation/devices/emulated_node_link.h"

#include <stdexcept>

namespace forcesync::emulation::devices {

EmulatedNodeLink::EmulatedNodeLink(can::CanTransport& bus, std::uint8_t node_id, Log log)
    : bus_(bus), node_id_(node_id), log_(std::move(log)) {}

void EmulatedNodeLink::Respond(const can::CanFrame& frame, Clock::time_point now) {
  if (latency_.count() > 0) {
    held_.emplace_back(now + latency_, frame);
    return;
  }
  bus_.Send(frame);
}

void EmulatedNodeLink::SendDue(Clock::time_point now) {
  while (!held_.empty() && held_.front().first <= now) {
    bus_.Send(held_.front().second);
    held_.pop_front();
  }
}

EmulatedNodeLink::Clock::time_point EmulatedNodeLink::next_due() const {
  return held_.empty() ? Clock::time_point::max() : held_.front().first;
}

void EmulatedNodeLink::SetResponseLatency(Clock::duration latency) {
  if (latency.count() < 0)
    throw std::invalid_argument("Epos2NodeEmulator: response latency must be >= 0");
  latency_ = latency;
}

void EmulatedNodeLink::Record(Clock::time_point time, std::string_view kind,
                              canopen::ObjectAddress address, std::int64_t value,
                              std::uint32_t code, std::string detail) const {
  if (!log_) return;
  Epos2EmulatorEvent e;
  e.time = time;
  e.kind = kind;
  e.node = node_id_;
  e.address = address;
  e.value = value;
  e.code = code;
  e.detail = std::move(detail);
  log_(e);
}

}  // namespace forcesync::emulation::devices
