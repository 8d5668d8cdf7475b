#pragma once

#include <chrono>
#include <cstdint>

#include "emulation/devices/emulated_node_link.h"
#include "hardware/canopen/object_dictionary.h"

namespace forcesync::emulation::devices {

/// The EMCY producer of one emulated node (CiA 301 §7.2.7) and the error objects behind it.
///
/// Raise(code): the error register 0x1001 gets the code's class (generic, plus current, voltage,
/// temperature, communication, device profile or manufacturer), the pre-defined error field
/// 0x1003 the code (newest at :01, five deep, :00 the count), and the EMCY frame (0x080 + node
/// id: code, register, five zero bytes) goes out at once, logged ("emcy"). Reset(): the errors
/// are cleared — register 0 and the EMCY "error reset" (0x0000). ClearHistory(): 0x1003:00 was
/// written (only 0 is allowed there): the field is emptied. Not thread-safe.
class EmulatedEmcy {
 public:
  using Clock = std::chrono::steady_clock;

  /// `od` must hold 0x1001 and 0x1003:00..05 (EmulatedSdoServer's dictionary does).
  EmulatedEmcy(EmulatedNodeLink& link, canopen::ObjectDictionary& od) : link_(link), od_(od) {}

  void Raise(std::uint16_t code, Clock::time_point now);
  void Reset(Clock::time_point now);
  void ClearHistory();

  /// The error register bits of `code`'s class (CiA 301 table 47 from the code's first digits).
  static std::uint8_t ErrorRegisterFor(std::uint16_t code);

  std::uint16_t last_error_code() const { return last_error_code_; }
  std::uint64_t emcys_sent() const { return emcys_sent_; }

 private:
  void Send(std::uint16_t code, std::uint8_t error_register, Clock::time_point now);

  EmulatedNodeLink& link_;
  canopen::ObjectDictionary& od_;
  std::uint16_t last_error_code_ = 0;
  std::uint64_t emcys_sent_ = 0;
};

}  // namespace forcesync::emulation::devices
