#include "emulation/devices/emulated_heartbeats.h"

#include <algorithm>
#include <cstdio>

#include "hardware/canopen/cob_id.h"
#include "hardware/epos2/epos2_objects.h"

namespace forcesync::emulation::devices {

namespace object = hardware::epos2::object;

std::int64_t EmulatedHeartbeats::period_ms() const {
  return od_.Get(object::kProducerHeartbeatTime);
}

void EmulatedHeartbeats::Restart(Clock::time_point now) {
  next_heartbeat_ = now + std::chrono::milliseconds(period_ms());
}

void EmulatedHeartbeats::Configure() {
  const std::int64_t v = od_.Get(object::kConsumerHeartbeatTime);
  consumer_node_ = static_cast<std::uint8_t>((v >> 16) & 0xFF);
  const auto ms = std::chrono::milliseconds(v & 0xFFFF);
  if (consumer_node_ >= 1 && consumer_node_ <= 127 && ms.count() > 0)
    consumer_.emplace(ms);
  else
    consumer_.reset();
  master_lost_ = false;
}

bool EmulatedHeartbeats::HandleFrame(const can::CanFrame& frame, Clock::time_point now) {
  if (!consumer_ || frame.id != canopen::cob_id::kHeartbeatBase + consumer_node_) return false;
  if (auto hb = canopen::DecodeHeartbeat(frame)) consumer_->OnHeartbeat(hb->state, now);
  return true;
}

bool EmulatedHeartbeats::PollConsumer(Clock::time_point now, std::string* why) {
  if (!consumer_ || !consumer_->Poll(now)) return false;
  master_lost_ = true;
  char text[96];
  std::snprintf(text, sizeof text, "no heartbeat of node %u for %lld ms (0x1016:01)",
                unsigned{consumer_node_},
                static_cast<long long>(std::chrono::duration_cast<std::chrono::milliseconds>(
                                           consumer_->consumer_time())
                                           .count()));
  *why = text;
  link_.Record(now, "master-heartbeat-lost", object::kConsumerHeartbeatTime, consumer_node_, 0,
               text);
  return true;
}

void EmulatedHeartbeats::PollProducer(Clock::time_point now, canopen::NmtState state) {
  if (stop_at_ && now >= *stop_at_) {
    stop_at_.reset();
    stopped_ = true;
    link_.Record(now, "heartbeat-stopped", object::kProducerHeartbeatTime, 0, 0,
                 "fault knob: the node's heartbeat stops");
  }
  const std::int64_t period = period_ms();
  if (period > 0 && !stopped_ && now >= next_heartbeat_) {
    link_.Send(canopen::EncodeHeartbeat(link_.node_id(), state));
    ++sent_;
    next_heartbeat_ += std::chrono::milliseconds(period);
    if (next_heartbeat_ <= now) next_heartbeat_ = now + std::chrono::milliseconds(period);
  }
}

EmulatedHeartbeats::Clock::time_point EmulatedHeartbeats::deadline() const {
  Clock::time_point t = Clock::time_point::max();
  if (period_ms() > 0 && !stopped_) t = std::min(t, next_heartbeat_);
  if (stop_at_) t = std::min(t, *stop_at_);
  if (consumer_) t = std::min(t, consumer_->deadline());
  return t;
}

void EmulatedHeartbeats::StopAt(Clock::time_point at) {
  stop_at_ = at;
  link_.Record(Clock::now(), "knob", object::kProducerHeartbeatTime, 0, 0, "heartbeat will stop");
}

void EmulatedHeartbeats::Resume(Clock::time_point now) {
  stop_at_.reset();
  stopped_ = false;
  next_heartbeat_ = now;
  link_.Record(now, "knob", object::kProducerHeartbeatTime, 0, 0, "heartbeat resumes");
}

}  // namespace forcesync::emulation::devices
