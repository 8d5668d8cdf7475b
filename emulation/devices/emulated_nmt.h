#pragma once

#include <chrono>

#include "emulation/devices/emulated_node_link.h"
#include "hardware/canopen/nmt.h"

namespace forcesync::emulation::devices {

/// The NMT slave of one emulated CANopen node (CiA 301 §7.2.8): its NMT state and the boot-up.
///
/// Boot() is the end of the initialisation (power on, or a reset): the boot-up message (0x700 +
/// node id, state 0) and pre-operational. Command() carries out a module control command
/// addressed to this node (or to all, node 0): start → operational, stop → stopped, enter
/// pre-operational; a reset node / reset communication is returned to the caller, which resets
/// what that reset covers across the node's services and then calls Boot() again. Each command
/// is logged ("nmt"), each boot-up too ("boot-up"). State: the NMT state and whether the node has
/// booted (powered). Not thread-safe (the node emulator serialises its services).
class EmulatedNmt {
 public:
  using Clock = std::chrono::steady_clock;
  /// What a command asks of the caller besides the state change.
  enum class Reset { kNone, kNode, kCommunication };

  explicit EmulatedNmt(EmulatedNodeLink& link) : link_(link) {}

  void Boot(Clock::time_point now);
  /// True if `frame` is on the NMT id (0x000), whether or not it is a command for this node.
  static bool IsNmtFrame(const can::CanFrame& frame);
  /// Carries out the command in `frame` if it is one for this node (else nothing, kNone).
  Reset Command(const can::CanFrame& frame, Clock::time_point now);

  canopen::NmtState state() const { return state_; }
  bool operational() const { return state_ == canopen::NmtState::kOperational; }
  bool booted() const { return booted_; }

 private:
  EmulatedNodeLink& link_;
  bool booted_ = false;
  canopen::NmtState state_ = canopen::NmtState::kBootUp;
};

}  // namespace forcesync::emulation::devices
