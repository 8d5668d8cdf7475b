// The live server's client-message parser (live/client_message.cc): any text a WebSocket client
// sends. It must never crash or throw, and every refusal must say why.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "live/client_message.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const forcesync::live::ParsedClientMessage parsed = forcesync::live::ParseClientMessage(text);
  // Exactly one of a message and an error.
  if (parsed.message.has_value() == !parsed.error.empty()) __builtin_trap();
  if (parsed.message) {
    const auto& m = *parsed.message;
    if (m.subscriptions.size() > forcesync::live::kMaxItems ||
        m.assignments.size() > forcesync::live::kMaxItems ||
        m.parameter_names.size() > forcesync::live::kMaxItems)
      __builtin_trap();
  }
  const std::string binary =
      forcesync::live::DescribeBinaryClientMessage(std::span<const uint8_t>(data, size));
  if (binary.empty()) __builtin_trap();
  return 0;
}
