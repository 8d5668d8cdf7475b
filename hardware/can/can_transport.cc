#include "hardware/can/can_transport.h"

#include "hardware/can/can_uri.h"
#include "hardware/can/cannelloni_transport.h"
#include "hardware/can/slcan_transport.h"
#include "hardware/can/socketcan_transport.h"

namespace forcesync::hardware::can {

std::unique_ptr<CanTransport> OpenCanTransport(std::string_view uri) {
  const CanUri parsed = ParseCanUri(uri);
  switch (parsed.scheme) {
    case CanScheme::kSocketCan:
      return std::make_unique<SocketCanTransport>(parsed.text, parsed.device);
    case CanScheme::kSlcan: {
      SlcanTransport::Options options;
      options.bitrate = parsed.bitrate;
      options.tty_baud = parsed.tty_baud;
      return std::make_unique<SlcanTransport>(parsed.text, parsed.device, options);
    }
    case CanScheme::kCannelloni: {
      CannelloniTransport::Options options;
      options.host = parsed.host;
      options.port = parsed.port;
      options.local_port = parsed.local_port;
      options.batch = parsed.batch;
      options.accept_any_source_port = parsed.accept_any_source_port;
      return std::make_unique<CannelloniTransport>(parsed.text, options);
    }
  }
  throw std::invalid_argument("CAN URI \"" + std::string(uri) + "\": unknown scheme");
}

}  // namespace forcesync::hardware::can
