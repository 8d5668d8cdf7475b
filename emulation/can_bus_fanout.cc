#include "emulation/can_bus_fanout.h"

#include <stdexcept>

namespace forcesync::emulation {

using hardware::can::CanFrame;
using hardware::can::CanTransport;

class CanBusFanout::Port final : public CanTransport {
 public:
  explicit Port(CanBusFanout& hub) : hub_(hub) {}
  bool Send(const CanFrame& frame) override {
    hub_.Deliver(frame, this);
    return hub_.bus_.Send(frame);
  }
  bool Receive(CanFrame* frame, std::chrono::microseconds) override {
    if (queue_.empty()) hub_.ReadBus();
    return queue_.Pop(frame);
  }
  bool Flush() override { return hub_.bus_.Flush(); }
  int fd() const override { return hub_.bus_.fd(); }
  const hardware::can::CanTransportStats& stats() const override { return hub_.bus_.stats(); }
  const std::string& uri() const override { return hub_.bus_.uri(); }
  bool Queue(const CanFrame& frame) { return queue_.Push(frame); }

 private:
  CanBusFanout& hub_;
  hardware::can::CanFrameRing<kQueueFrames> queue_;
};

CanBusFanout::CanBusFanout(CanTransport& bus, std::size_t ports) : bus_(bus) {
  if (ports < 1 || ports > kMaxPorts)
    throw std::invalid_argument("CanBusFanout: " + std::to_string(ports) + " ports; allowed 1.." +
                                std::to_string(kMaxPorts));
  for (std::size_t i = 0; i < ports; ++i) ports_.push_back(std::make_unique<Port>(*this));
}

CanBusFanout::~CanBusFanout() = default;

CanTransport& CanBusFanout::port(std::size_t i) { return *ports_.at(i); }

void CanBusFanout::Deliver(const CanFrame& frame, const Port* except) {
  for (const auto& p : ports_)
    if (p.get() != except && !p->Queue(frame)) ++overruns_;
}

bool CanBusFanout::ReadBus() {
  CanFrame f;
  bool any = false;
  while (bus_.Receive(&f, std::chrono::microseconds(0))) {
    Deliver(f, nullptr);
    any = true;
  }
  return any;
}

}  // namespace forcesync::emulation
