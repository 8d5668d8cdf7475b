#include "emulation/devices/emulated_nmt.h"

#include <string>

#include "hardware/canopen/cob_id.h"

namespace forcesync::emulation::devices {

using canopen::NmtCommand;
using canopen::NmtState;

void EmulatedNmt::Boot(Clock::time_point now) {
  booted_ = true;
  state_ = NmtState::kPreOperational;
  link_.Send(canopen::EncodeHeartbeat(link_.node_id(), NmtState::kBootUp));
  link_.Record(now, "boot-up", {}, 0, 0, "initialisation done: boot-up message, pre-operational");
}

bool EmulatedNmt::IsNmtFrame(const can::CanFrame& frame) {
  return frame.id == canopen::cob_id::kNmt;
}

EmulatedNmt::Reset EmulatedNmt::Command(const can::CanFrame& frame, Clock::time_point now) {
  const auto m = canopen::DecodeNmtCommand(frame);
  if (!m || (m->node != 0 && m->node != link_.node_id())) return Reset::kNone;
  const NmtCommand c = m->command;
  link_.Record(now, "nmt", {}, static_cast<std::int64_t>(c), 0,
               std::string(canopen::NmtCommandName(c)));
  switch (c) {
    case NmtCommand::kStart:
      state_ = NmtState::kOperational;
      break;
    case NmtCommand::kStop:
      state_ = NmtState::kStopped;
      break;
    case NmtCommand::kEnterPreOperational:
      state_ = NmtState::kPreOperational;
      break;
    case NmtCommand::kResetNode:
      booted_ = false;
      return Reset::kNode;
    case NmtCommand::kResetCommunication:
      booted_ = false;
      return Reset::kCommunication;
  }
  return Reset::kNone;
}

}  // namespace forcesync::emulation::devices
