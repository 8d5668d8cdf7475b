#include "emulation/devices/emulated_emcy.h"

#include <algorithm>

#include "hardware/canopen/emcy.h"
#include "hardware/epos2/epos2_error_codes.h"
#include "hardware/epos2/epos2_objects.h"

namespace forcesync::emulation::devices {

namespace object = hardware::epos2::object;
namespace error_register = canopen::error_register;

std::uint8_t EmulatedEmcy::ErrorRegisterFor(std::uint16_t code) {
  std::uint8_t r = error_register::kGeneric;
  switch (code >> 12) {
    case 0x2:
      r |= error_register::kCurrent;
      break;
    case 0x3:
      r |= error_register::kVoltage;
      break;
    case 0x4:
      r |= error_register::kTemperature;
      break;
    case 0x8:
      if ((code >> 8) == 0x81 || (code >> 8) == 0x82)
        r |= error_register::kCommunication;
      else
        r |= error_register::kDeviceProfile;
      break;
    default:
      r |= error_register::kManufacturer;
  }
  return r;
}

void EmulatedEmcy::Raise(std::uint16_t code, Clock::time_point now) {
  last_error_code_ = code;
  const std::uint8_t reg = ErrorRegisterFor(code);
  od_.Set(object::kErrorRegister, reg);
  for (std::uint8_t s = 5; s > 1; --s)
    od_.Set({0x1003, s}, od_.Get({0x1003, static_cast<std::uint8_t>(s - 1)}));
  od_.Set({0x1003, 1}, code);
  od_.Set(object::kErrorHistoryCount,
          std::min<std::int64_t>(5, od_.Get(object::kErrorHistoryCount) + 1));
  Send(code, reg, now);
}

void EmulatedEmcy::Reset(Clock::time_point now) {
  od_.Set(object::kErrorRegister, 0);
  Send(0x0000, 0, now);
}

void EmulatedEmcy::ClearHistory() {
  for (std::uint8_t s = 1; s <= 5; ++s) od_.Set({0x1003, s}, 0);
}

void EmulatedEmcy::Send(std::uint16_t code, std::uint8_t error_register, Clock::time_point now) {
  canopen::EmcyMessage m;
  m.node = link_.node_id();
  m.error_code = code;
  m.error_register = error_register;
  link_.Send(canopen::EncodeEmcy(m));
  ++emcys_sent_;
  link_.Record(now, "emcy", {}, 0, code,
               canopen::Describe(m, &hardware::epos2::Epos2ErrorCodeText));
}

}  // namespace forcesync::emulation::devices
