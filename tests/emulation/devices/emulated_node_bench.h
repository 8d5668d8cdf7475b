#pragma once

// A test bench for one service of an emulated node (tests/emulation/devices): a VirtualCanBus
// with the node's endpoint (behind an EmulatedNodeLink whose log the bench keeps) and the
// tester's, on which the test writes request frames byte by byte and reads what the node sent.

#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <initializer_list>
#include <memory>
#include <string>
#include <vector>

#include "emulation/devices/emulated_node_link.h"
#include "emulation/devices/epos2_emulator_config.h"
#include "hardware/can/virtual_can_bus.h"

namespace forcesync::emulation::devices {

class EmulatedNodeBench {
 public:
  using Clock = std::chrono::steady_clock;
  static constexpr std::uint8_t kNode = 5;

  EmulatedNodeBench()
      : node_end_(bus_.Connect("node")),
        tester_(bus_.Connect("tester")),
        link_(*node_end_, kNode, [this](const Epos2EmulatorEvent& e) { events_.push_back(e); }) {}

  /// The emulated EPOS2 of the bench: node kNode, default units.
  static Epos2EmulatorConfig Config() {
    Epos2EmulatorConfig c;
    c.node_id = kNode;
    return c;
  }

  EmulatedNodeLink& link() { return link_; }
  can::CanTransport& node_end() { return *node_end_; }

  /// Every frame the node sent so far (waits a little for the first).
  std::vector<can::CanFrame> Sent() {
    std::vector<can::CanFrame> out;
    can::CanFrame f;
    auto wait = std::chrono::microseconds(20000);
    while (tester_->Receive(&f, wait)) {
      out.push_back(f);
      wait = std::chrono::microseconds(0);
    }
    return out;
  }
  /// The tester sends `frame` to the node; the node's endpoint receives it.
  can::CanFrame ToNode(const can::CanFrame& frame) {
    tester_->Send(frame);
    can::CanFrame f;
    EXPECT_TRUE(node_end_->Receive(&f, std::chrono::milliseconds(100)));
    return f;
  }

  /// The kinds logged so far, in order.
  std::vector<std::string> Kinds() const {
    std::vector<std::string> out;
    for (const auto& e : events_) out.emplace_back(e.kind);
    return out;
  }
  const std::vector<Epos2EmulatorEvent>& events() const { return events_; }
  void ClearEvents() { events_.clear(); }

  static can::CanFrame Frame(std::uint32_t id, std::initializer_list<std::uint8_t> bytes) {
    can::CanFrame f;
    f.id = id;
    f.dlc = static_cast<std::uint8_t>(bytes.size());
    std::uint8_t i = 0;
    for (std::uint8_t b : bytes) f.data[i++] = b;
    return f;
  }

 private:
  can::VirtualCanBus bus_;
  std::unique_ptr<can::CanTransport> node_end_;
  std::unique_ptr<can::CanTransport> tester_;
  std::vector<Epos2EmulatorEvent> events_;
  EmulatedNodeLink link_;
};

}  // namespace forcesync::emulation::devices
